// harmonic_nav_plan adapter of the cell decomposition planners
// (include/harmonic_nav/core/planning/cell_decomposition.hpp): --decomposition trapezoidal
// (exact vertical cells) or quadtree (mixed cells, --min-leaf). The picture colours each cell
// (a pseudo-random shade per cell, so neighbours differ). JSON keys: length_m, length_cells,
// decomposition, cells, portals, mixed_leaves, mixed_free_cells, cells_passed, graph_nodes,
// graph_edges, expansions, decomposition_ms, plan_ms, clearance_*.
#include <cstdint>
#include <limits>
#include <string>

#include "cli.hpp"
#include "harmonic_nav/core/planning/cell_decomposition.hpp"
#include "path_stats.hpp"

namespace hn = harmonic_nav;
namespace cli = harmonic_nav::cli;
namespace pl = harmonic_nav::planning;

namespace {

cli::PlannerRegistrar reg_cells(
    {"cells",
     "cell decomposition (trapezoidal or quadtree), Dijkstra over the cells' portals",
     {{"decomposition", true,
       "trapezoidal (exact vertical cells) | quadtree (mixed cells) (default trapezoidal)"},
      {"min-leaf", true,
       "quadtree: mixed squares of this side [cells] or less count as blocked (default 1 = "
       "exact)"},
      {"portal-span", true,
       "[cells] shared edges longer than this are cut into portals of at most this length "
       "(default 16; 0 = one per shared edge)"}},
     [](cli::PlanContext& ctx) {
       pl::CellDecompositionOptions o;
       try {
         o.method = pl::decompositionFromString(ctx.args.get("decomposition", "trapezoidal"));
       } catch (const std::invalid_argument& e) {
         throw cli::UsageError(std::string("--decomposition: ") + e.what());
       }
       o.min_leaf = ctx.args.getInt("min-leaf", o.min_leaf);
       o.portal_span = ctx.args.getInt("portal-span", o.portal_span);
       if (o.portal_span < 0)
         throw cli::UsageError("--portal-span must be >= 0 (got " + ctx.args.get("portal-span") +
                               ")");
       if (ctx.args.has("min-leaf") && o.method != pl::Decomposition::kQuadtree)
         throw cli::UsageError("--min-leaf applies to --decomposition quadtree only");
       try {
         o.validate();
       } catch (const std::invalid_argument& e) {
         throw cli::UsageError(std::string("--min-leaf: ") + e.what());
       }
       const auto mask = pl::maskFromCSpace(ctx.cspace);
       const pl::CellDecomposition dec = pl::decompose(mask, o);
       const pl::CellPlan p = pl::planCells(dec, mask, ctx.start, ctx.goal);
       cli::PlanResult r;
       r.status = pl::toString(p.status);
       if (!p.found()) {
         r.reason = p.summary;
       } else {
         std::vector<double> xs, ys;
         for (const hn::Cell& c : p.waypoints) {
           xs.push_back(c.x + 0.5);
           ys.push_back(c.y + 0.5);
         }
         cli::addPolylinePath(ctx, xs, ys, r);
         ctx.json["length_m"] = p.length_m;
         ctx.json["length_cells"] = p.length;
         ctx.json["cells_passed"] = p.cells.size();
       }
       ctx.json["decomposition"] = pl::toString(o.method);
       ctx.json["portal_span"] = o.portal_span;
       if (o.method == pl::Decomposition::kQuadtree) ctx.json["min_leaf"] = o.min_leaf;
       ctx.json["cells"] = dec.cells.size();
       ctx.json["portals"] = dec.portals.size();
       ctx.json["mixed_leaves"] = dec.mixed_leaves;
       ctx.json["mixed_free_cells"] = dec.mixed_free_cells;
       ctx.json["graph_nodes"] = p.graph_nodes;
       ctx.json["graph_edges"] = p.graph_edges;
       ctx.json["expansions"] = p.expansions;
       ctx.json["decomposition_ms"] = dec.time_ms;
       ctx.json["plan_ms"] = dec.time_ms + p.time_ms;
       ctx.json["summary"] = p.found() ? p.summary : dec.summary();
       // The picture: one shade per cell (a multiplicative hash of its index, ranked by drawField).
       hn::Grid<double> shade(dec.cell_of.info(), std::numeric_limits<double>::infinity());
       for (std::size_t i = 0; i < shade.size(); ++i)
         if (dec.cell_of[i] >= 0)
           shade[i] =
               static_cast<double>((static_cast<std::uint32_t>(dec.cell_of[i]) * 2654435761u) >> 8);
       r.potential = std::move(shade);
       r.potential_log_scale = false;
       return r;
     }});

}  // namespace
