// harmonic_nav_plan adapter of the reduced visibility graph planner
// (include/harmonic_nav/core/planning/visibility.hpp): any-angle shortest paths around the
// C-space's obstacle polygons. JSON keys: length_m, length_cells, rings, ring_corners,
// kept_corners, nodes, expansions, segment_tests, edges_visible, plan_ms, clearance_*.
#include <string>

#include "cli.hpp"
#include "harmonic_nav/core/planning/visibility.hpp"
#include "path_stats.hpp"

namespace cli = harmonic_nav::cli;
namespace pl = harmonic_nav::planning;

namespace {

cli::PlannerRegistrar reg_visibility(
    {"visibility",
     "reduced visibility graph of the C-space's obstacle polygons (bitangent edges), A*: any-angle "
     "shortest path",
     {{"simplify", true,
       "[m] Douglas-Peucker tolerance of the obstacle polygons (default 0 = exact)"}},
     [](cli::PlanContext& ctx) {
       pl::VisibilityOptions o;
       o.simplify_tolerance = ctx.args.getDouble("simplify", o.simplify_tolerance);
       try {
         o.validate();
       } catch (const std::invalid_argument& e) {
         throw cli::UsageError(std::string("--simplify: ") + e.what());
       }
       const auto mask = pl::maskFromCSpace(ctx.cspace);
       const pl::VisibilityPlan p = pl::planVisibility(mask, ctx.start, ctx.goal, o);
       cli::PlanResult r;
       r.status = pl::toString(p.status);
       if (!p.found())
         r.reason = p.summary;
       else
         cli::addPolylinePath(ctx, p.xs, p.ys, r);
       if (p.found()) {
         ctx.json["length_m"] = p.length_m;
         ctx.json["length_cells"] = p.length;
       }
       ctx.json["simplify_m"] = o.simplify_tolerance;
       ctx.json["rings"] = p.rings;
       ctx.json["ring_corners"] = p.ring_corners;
       ctx.json["kept_corners"] = p.kept_corners;
       ctx.json["nodes"] = p.nodes;
       ctx.json["expansions"] = p.expansions;
       ctx.json["segment_tests"] = p.segment_tests;
       ctx.json["edges_visible"] = p.edges_visible;
       ctx.json["plan_ms"] = p.time_ms;
       ctx.json["summary"] = p.summary;
       return r;
     }});

}  // namespace
