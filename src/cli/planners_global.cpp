// harmonic_nav_plan adapters of the global grid planners (include/harmonic_nav/core/planning/):
// dijkstra, astar, dt, pt, wavefront, voronoi. Each plans on the C-space's free cells, fills
// the path (cell centres in the map frame), the status, and adds JSON keys: length_m,
// length_cells, expansions, plan_ms, clearance_min_m / clearance_mean_m (along the path) and
// planner-specific ones; the picture shows the planner's field.
#include <algorithm>
#include <limits>
#include <string>

#include "cli.hpp"
#include "harmonic_nav/core/planning/dijkstra.hpp"
#include "harmonic_nav/core/planning/distance_transform.hpp"
#include "harmonic_nav/core/planning/path_transform.hpp"
#include "harmonic_nav/core/planning/voronoi.hpp"
#include "harmonic_nav/core/planning/wavefront.hpp"

namespace hn = harmonic_nav;
namespace cli = harmonic_nav::cli;
namespace pl = harmonic_nav::planning;

namespace {

// The options' own default when --connectivity is not given.
pl::Connectivity connectivityArg(const cli::Args& args, pl::Connectivity fallback) {
  const std::string c = args.get("connectivity", pl::toString(fallback));
  if (c == "8") return pl::Connectivity::kEight;
  if (c == "4") return pl::Connectivity::kFour;
  throw cli::UsageError("--connectivity must be 4 or 8 (got '" + c + "')");
}

pl::DistanceMetric metricArg(const cli::Args& args, pl::DistanceMetric fallback) {
  try {
    return pl::distanceMetricFromString(args.get("metric", pl::toString(fallback)));
  } catch (const std::invalid_argument& e) {
    throw cli::UsageError(std::string("--metric: ") + e.what());
  }
}

/// Converts a GridPlan into the CLI's result and JSON keys.
cli::PlanResult finish(cli::PlanContext& ctx, const pl::GridPlan& p) {
  cli::PlanResult r;
  r.status = pl::toString(p.status);
  if (!p.found()) {
    r.reason = p.summary;
  } else {
    for (const hn::Cell& c : p.cells) r.path.push_back(ctx.map.info().cellCentre(c));
    double cmin = std::numeric_limits<double>::infinity(), csum = 0.0;
    for (const hn::Cell& c : p.cells) {
      const double d = ctx.cspace.clearance[c];
      cmin = std::min(cmin, d);
      csum += d;
    }
    ctx.json["clearance_min_m"] = cmin;
    ctx.json["clearance_mean_m"] = csum / static_cast<double>(p.cells.size());
    ctx.json["length_m"] = p.length_m;
    ctx.json["length_cells"] = p.length;
    ctx.json["cost"] = p.cost;
    if (p.goal_used != ctx.goal) ctx.json["goal_used_cell"] = {p.goal_used.x, p.goal_used.y};
  }
  ctx.json["expansions"] = p.expansions;
  ctx.json["plan_ms"] = p.time_ms;
  ctx.json["summary"] = p.summary;
  return r;
}

// Every planner's --connectivity (the options structs all default to 8).
cli::OptionSpec connectivityOption(pl::Connectivity fallback) {
  return {"connectivity", true,
          std::string("4 or 8 (default ") + pl::toString(fallback) + "; 8 = octile moves, no corner cutting)"};
}
cli::OptionSpec metricOption(pl::DistanceMetric fallback) {
  return {"metric", true, std::string("octile | chamfer34 | chamfer5711 (default ") + pl::toString(fallback) + ")"};
}

constexpr double kDefaultCostWeight = 0.0;  // --cost-weight: graded costs off

const std::vector<cli::OptionSpec> kSearchOptions = {
    connectivityOption(pl::GridSearchOptions{}.connectivity),
    {"goal-tolerance", true,
     "[m] navfn default_tolerance: nearest reachable cell within it (default " +
         cli::showDefault(pl::GridSearchOptions{}.goal_tolerance) + ")"},
    {"cost-weight", true,
     "graded costs: a move costs length * (1 + w * mean costmap cost / 252) (default " +
         cli::showDefault(kDefaultCostWeight) + ")"},
};

const std::vector<cli::OptionSpec> kAStarOptions = [] {
  std::vector<cli::OptionSpec> v = kSearchOptions;
  v.push_back({"weight", true,
               "weighted A*: f = g + W h, path within W of optimal, W >= 1 (default " +
                   cli::showDefault(pl::GridSearchOptions{}.weight) + " = optimal A*)"});
  return v;
}();

cli::PlanResult runSearch(cli::PlanContext& ctx, bool astar) {
  pl::GridSearchOptions o;
  o.connectivity = connectivityArg(ctx.args, o.connectivity);
  if (astar) o.weight = ctx.args.getDouble("weight", o.weight);
  if (!(o.weight >= 1.0) || !std::isfinite(o.weight))
    throw cli::UsageError("--weight must be finite and >= 1 (got " + hn::showNumber(o.weight) + ")");
  o.goal_tolerance = ctx.args.getDouble("goal-tolerance", o.goal_tolerance);
  const double cw = ctx.args.getDouble("cost-weight", kDefaultCostWeight);
  try {
    o.validate();
    if (!(cw >= 0.0)) throw std::invalid_argument("--cost-weight must be >= 0");
  } catch (const std::invalid_argument& e) {
    throw cli::UsageError(e.what());
  }
  const hn::Grid<std::uint8_t> mask = pl::maskFromCSpace(ctx.cspace);
  hn::Grid<float> pen;
  if (cw > 0.0) pen = pl::penaltyFromCostmap(ctx.cspace, cw);
  pl::GridSearch gs(mask, cw > 0.0 ? &pen : nullptr);
  const pl::GridPlan p = astar ? gs.astar(ctx.start, ctx.goal, o) : gs.dijkstra(ctx.start, ctx.goal, o);
  cli::PlanResult r = finish(ctx, p);
  r.potential = gs.field();  // cost from the start over the cells the search settled
  r.potential_log_scale = false;
  return r;
}

cli::PlannerRegistrar reg_dijkstra({"dijkstra",
                                    "grid Dijkstra (exact bucket queue), octile moves without corner cutting",
                                    kSearchOptions, [](cli::PlanContext& ctx) { return runSearch(ctx, false); }});

cli::PlannerRegistrar reg_astar({"astar", "grid A* with the admissible octile heuristic (--weight W: weighted A*)",
                                 kAStarOptions,
                                 [](cli::PlanContext& ctx) { return runSearch(ctx, true); }});

const std::vector<cli::OptionSpec> kTransformOptions = {
    metricOption(pl::DistanceTransformOptions{}.metric),
    connectivityOption(pl::DistanceTransformOptions{}.connectivity),
};

cli::PlannerRegistrar reg_dt({"dt", "Jarvis distance transform (raster scans until no change), steepest descent",
                              kTransformOptions, [](cli::PlanContext& ctx) {
                                pl::DistanceTransformOptions o;
                                o.metric = metricArg(ctx.args, o.metric);
                                o.connectivity = connectivityArg(ctx.args, o.connectivity);
                                try {
                                  o.validate();
                                } catch (const std::invalid_argument& e) {
                                  throw cli::UsageError(e.what());
                                }
                                const hn::Grid<std::uint8_t> mask = pl::maskFromCSpace(ctx.cspace);
                                const pl::DistanceTransform dt = pl::distanceTransform(mask, {ctx.goal}, o);
                                const pl::GridPlan p = pl::descendTransform(dt, mask, ctx.start);
                                ctx.json["passes"] = dt.passes;
                                ctx.json["metric"] = pl::toString(o.metric);
                                cli::PlanResult r = finish(ctx, p);
                                r.potential = dt.value;
                                r.potential_log_scale = false;
                                return r;
                              }});

cli::PlannerRegistrar reg_pt(
    {"pt",
     "Zelinsky path transform: min length + alpha * sum obstacle(cell), steepest descent",
     {{"alpha", true,
       "weight of the obstacle term [cells] (default " + cli::showDefault(pl::PathTransformOptions{}.alpha) +
           "; 0 = distance transform)"},
      {"obstacle-term", true,
       std::string("linear | quadratic | costmap (default ") + pl::toString(pl::PathTransformOptions{}.term) + ")"},
      {"influence", true,
       "[m] influence distance of the obstacle term (default " +
           cli::showDefault(pl::PathTransformOptions{}.influence_distance) + ")"},
      metricOption(pl::PathTransformOptions{}.transform.metric),
      connectivityOption(pl::PathTransformOptions{}.transform.connectivity)},
     [](cli::PlanContext& ctx) {
       pl::PathTransformOptions o;
       o.alpha = ctx.args.getDouble("alpha", o.alpha);
       o.influence_distance = ctx.args.getDouble("influence", o.influence_distance);
       try {
         if (ctx.args.has("obstacle-term")) o.term = pl::obstacleTermFromString(ctx.args.get("obstacle-term"));
       } catch (const std::invalid_argument& e) {
         throw cli::UsageError(std::string("--obstacle-term: ") + e.what());
       }
       o.transform.metric = metricArg(ctx.args, o.transform.metric);
       o.transform.connectivity = connectivityArg(ctx.args, o.transform.connectivity);
       try {
         o.validate();
       } catch (const std::invalid_argument& e) {
         throw cli::UsageError(e.what());
       }
       const hn::Grid<std::uint8_t> mask = pl::maskFromCSpace(ctx.cspace);
       const hn::Grid<double> cost = pl::pathTransformCellCost(ctx.cspace, o);
       const pl::DistanceTransform pt = pl::pathTransform(mask, {ctx.goal}, cost, o.transform);
       const pl::GridPlan p = pl::descendPathTransform(pt, mask, cost, ctx.start);
       ctx.json["passes"] = pt.passes;
       ctx.json["alpha"] = o.alpha;
       ctx.json["obstacle_term"] = pl::toString(o.term);
       cli::PlanResult r = finish(ctx, p);
       r.potential = pt.value;
       r.potential_log_scale = false;
       return r;
     }});

cli::PlannerRegistrar reg_wavefront({"wavefront", "wavefront numbering from the goal (breadth-first), descend the numbers",
                                     {connectivityOption(pl::WavefrontOptions{}.connectivity)},
                                     [](cli::PlanContext& ctx) {
                                       pl::WavefrontOptions o;
                                       o.connectivity = connectivityArg(ctx.args, o.connectivity);
                                       const hn::Grid<std::uint8_t> mask = pl::maskFromCSpace(ctx.cspace);
                                       const pl::Wavefront wf = pl::computeWavefront(mask, ctx.goal, o);
                                       const pl::GridPlan p = pl::descendWavefront(wf, mask, ctx.start);
                                       cli::PlanResult r = finish(ctx, p);
                                       hn::Grid<double> f(wf.number.info(), std::numeric_limits<double>::infinity());
                                       for (std::size_t i = 0; i < f.size(); ++i)
                                         if (wf.number[i] >= 0) f[i] = wf.number[i];
                                       r.potential = std::move(f);
                                       r.potential_log_scale = false;
                                       return r;
                                     }});

cli::PlannerRegistrar reg_voronoi(
    {"voronoi", "Voronoi roadmap (EDT ridge of maximal clearance) searched with graph Dijkstra",
     {{"min-separation", true,
       "[cells] nearest obstacles of neighbouring cells this far apart make a ridge (default " +
           cli::showDefault(pl::VoronoiOptions{}.min_site_separation) + ")"}},
     [](cli::PlanContext& ctx) {
       pl::VoronoiOptions o;
       o.min_site_separation = ctx.args.getDouble("min-separation", o.min_site_separation);
       try {
         o.validate();
       } catch (const std::invalid_argument& e) {
         throw cli::UsageError(e.what());
       }
       const hn::Grid<std::uint8_t> mask = pl::maskFromCSpace(ctx.cspace);
       const pl::VoronoiRoadmap rm = pl::buildVoronoiRoadmap(mask, o);
       const pl::GridPlan p = pl::planVoronoi(rm, mask, ctx.start, ctx.goal);
       ctx.json["ridge_nodes"] = rm.graph.size();
       ctx.json["ridge_edges"] = rm.edges;
       ctx.json["roadmap_ms"] = rm.time_ms;
       cli::PlanResult r = finish(ctx, p);
       hn::Grid<double> f(rm.clearance.info(), std::numeric_limits<double>::infinity());
       for (std::size_t i = 0; i < f.size(); ++i)
         if (rm.ridge[i]) f[i] = rm.clearance[i];  // the ridge, coloured by clearance
       r.potential = std::move(f);
       r.potential_log_scale = false;
       return r;
     }});

}  // namespace
