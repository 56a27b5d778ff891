// harmonic_nav_plan adapters of the global grid planners: dijkstra, astar, dt, pt, wavefront,
// voronoi, each run through navigation::GlobalPlanner (the global_planner node's dispatcher,
// include/harmonic_nav/core/navigation/global_plan.hpp). Each plans on the C-space's free cells,
// fills the path (cell centres in the map frame), the status, and adds JSON keys: length_m,
// length_cells, expansions, plan_ms, clearance_min_m / clearance_mean_m (along the path) and
// planner-specific ones; the picture shows the planner's field.
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "cli.hpp"
#include "harmonic_nav/core/error.hpp"
#include "harmonic_nav/core/navigation/global_plan.hpp"
#include "harmonic_nav/core/planning/distance_transform.hpp"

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
          std::string("4 or 8 (default ") + pl::toString(fallback) +
              "; 8 = octile moves, no corner cutting)"};
}
cli::OptionSpec metricOption(pl::DistanceMetric fallback) {
  return {"metric", true,
          std::string("octile | chamfer34 | chamfer5711 (default ") + pl::toString(fallback) + ")"};
}

namespace nav = harmonic_nav::navigation;

cli::OptionSpec toleranceOption() {
  return {"goal-tolerance", true,
          "[m] navfn default_tolerance: nearest reachable cell within it (default " +
              cli::showDefault(nav::GlobalPlannerOptions{}.default_tolerance) + ")"};
}

/// Runs one method through navigation::GlobalPlanner (the global_planner node's dispatcher and
/// start/goal rule; the CLI has already refused a blocked start or goal) and reports it.
cli::PlanResult runGlobal(cli::PlanContext& ctx, nav::GlobalPlannerOptions o) {
  o.default_tolerance = ctx.args.getDouble("goal-tolerance", o.default_tolerance);
  o.clear_start = false;
  try {
    o.validate();
  } catch (const std::invalid_argument& e) {
    throw cli::UsageError(e.what());
  }
  nav::GlobalPlanner gp(ctx.cspace, o);
  nav::GlobalPlanResult g = gp.plan(ctx.start_pose, ctx.goal_pose, -1.0, true);
  const pl::GridPlan& p = g.plan;
  switch (o.method) {
    case nav::GlobalMethod::kDistanceTransform:
      ctx.json["passes"] = p.passes;
      ctx.json["metric"] = pl::toString(o.path_transform.transform.metric);
      break;
    case nav::GlobalMethod::kPathTransform:
      ctx.json["passes"] = p.passes;
      ctx.json["alpha"] = o.path_transform.alpha;
      ctx.json["obstacle_term"] = pl::toString(o.path_transform.term);
      break;
    case nav::GlobalMethod::kVoronoi:
      ctx.json["ridge_nodes"] = g.stats.ridge_nodes;
      ctx.json["ridge_edges"] = g.stats.ridge_edges;
      ctx.json["roadmap_ms"] = g.stats.roadmap_ms;
      break;
    default: break;
  }
  cli::PlanResult r = finish(ctx, p);
  if (!g.field.empty()) r.potential = std::move(g.field);
  r.potential_log_scale = false;
  return r;
}

nav::GlobalPlannerOptions withMethod(nav::GlobalMethod m) {
  nav::GlobalPlannerOptions o;
  o.method = m;
  return o;
}

const std::vector<cli::OptionSpec> kSearchOptions = {
    connectivityOption(nav::GlobalPlannerOptions{}.connectivity),
    toleranceOption(),
    {"cost-weight", true,
     "graded costs: a move costs length * (1 + w * mean costmap cost / 252) (default " +
         cli::showDefault(nav::GlobalPlannerOptions::kDefaultCostWeight) + ")"},
};

const std::vector<cli::OptionSpec> kAStarOptions = [] {
  std::vector<cli::OptionSpec> v = kSearchOptions;
  v.push_back({"weight", true,
               "weighted A*: f = g + W h, path within W of optimal, W >= 1 (default " +
                   cli::showDefault(nav::GlobalPlannerOptions{}.weight) + " = optimal A*)"});
  return v;
}();

cli::PlanResult runSearch(cli::PlanContext& ctx, nav::GlobalMethod m) {
  nav::GlobalPlannerOptions o = withMethod(m);
  o.connectivity = connectivityArg(ctx.args, o.connectivity);
  o.cost_weight = ctx.args.getDouble("cost-weight", o.cost_weight);
  if (m == nav::GlobalMethod::kAStar) o.weight = ctx.args.getDouble("weight", o.weight);
  if (!(o.weight >= 1.0) || !std::isfinite(o.weight))
    throw cli::UsageError("--weight must be finite and >= 1 (got " + hn::showNumber(o.weight) +
                          ")");
  return runGlobal(ctx, o);
}

cli::PlannerRegistrar reg_dijkstra(
    {"dijkstra", "grid Dijkstra (exact bucket queue), octile moves without corner cutting",
     kSearchOptions,
     [](cli::PlanContext& ctx) { return runSearch(ctx, nav::GlobalMethod::kDijkstra); }});

cli::PlannerRegistrar reg_astar(
    {"astar", "grid A* with the admissible octile heuristic (--weight W: weighted A*)",
     kAStarOptions,
     [](cli::PlanContext& ctx) { return runSearch(ctx, nav::GlobalMethod::kAStar); }});

/// --metric and --connectivity of the transforms (path_transform.transform).
void readTransform(const cli::Args& args, pl::DistanceTransformOptions& t) {
  t.metric = metricArg(args, t.metric);
  t.connectivity = connectivityArg(args, t.connectivity);
}

const pl::DistanceTransformOptions kTransformDefaults =
    nav::GlobalPlannerOptions{}.path_transform.transform;

cli::PlannerRegistrar reg_dt(
    {"dt",
     "Jarvis distance transform (raster scans until no change), steepest descent",
     {metricOption(kTransformDefaults.metric), connectivityOption(kTransformDefaults.connectivity),
      toleranceOption()},
     [](cli::PlanContext& ctx) {
       nav::GlobalPlannerOptions o = withMethod(nav::GlobalMethod::kDistanceTransform);
       readTransform(ctx.args, o.path_transform.transform);
       return runGlobal(ctx, o);
     }});

cli::PlannerRegistrar reg_pt(
    {"pt",
     "Zelinsky path transform: min length + alpha * sum obstacle(cell), steepest descent",
     {{"alpha", true,
       "weight of the obstacle term [cells] (default " +
           cli::showDefault(pl::PathTransformOptions{}.alpha) + "; 0 = distance transform)"},
      {"obstacle-term", true,
       std::string("linear | quadratic | costmap (default ") +
           pl::toString(pl::PathTransformOptions{}.term) + ")"},
      {"influence", true,
       "[m] influence distance of the obstacle term (default " +
           cli::showDefault(pl::PathTransformOptions{}.influence_distance) + ")"},
      metricOption(kTransformDefaults.metric),
      connectivityOption(kTransformDefaults.connectivity),
      toleranceOption()},
     [](cli::PlanContext& ctx) {
       nav::GlobalPlannerOptions o = withMethod(nav::GlobalMethod::kPathTransform);
       pl::PathTransformOptions& pt = o.path_transform;
       pt.alpha = ctx.args.getDouble("alpha", pt.alpha);
       pt.influence_distance = ctx.args.getDouble("influence", pt.influence_distance);
       try {
         if (ctx.args.has("obstacle-term"))
           pt.term = pl::obstacleTermFromString(ctx.args.get("obstacle-term"));
       } catch (const std::invalid_argument& e) {
         throw cli::UsageError(std::string("--obstacle-term: ") + e.what());
       }
       readTransform(ctx.args, pt.transform);
       return runGlobal(ctx, o);
     }});

cli::PlannerRegistrar reg_wavefront(
    {"wavefront",
     "wavefront numbering from the goal (breadth-first), descend the numbers",
     {connectivityOption(nav::GlobalPlannerOptions{}.connectivity), toleranceOption()},
     [](cli::PlanContext& ctx) {
       nav::GlobalPlannerOptions o = withMethod(nav::GlobalMethod::kWavefront);
       o.connectivity = connectivityArg(ctx.args, o.connectivity);
       return runGlobal(ctx, o);
     }});

cli::PlannerRegistrar reg_voronoi(
    {"voronoi", "Voronoi roadmap (EDT ridge of maximal clearance) searched with graph Dijkstra",
     {{"min-separation", true,
       "[cells] nearest obstacles of neighbouring cells this far apart make a ridge (default " +
           cli::showDefault(pl::VoronoiOptions{}.min_site_separation) + ")"},
      toleranceOption()},
     [](cli::PlanContext& ctx) {
       nav::GlobalPlannerOptions o = withMethod(nav::GlobalMethod::kVoronoi);
       o.voronoi.min_site_separation =
           ctx.args.getDouble("min-separation", o.voronoi.min_site_separation);
       return runGlobal(ctx, o);
     }});

}  // namespace
