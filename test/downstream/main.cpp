// Built against the INSTALLED harmonic_nav core by scripts/test, as a user's project would be:
// loads a map_server map, builds its C-space and plans across it with Dijkstra and A*. Exits
// non-zero when a fact that must hold does not.
#include <harmonic_nav/core/cspace.hpp>
#include <harmonic_nav/core/map_io.hpp>
#include <harmonic_nav/core/planning/dijkstra.hpp>
#include <harmonic_nav/core/version.hpp>

#include <cmath>
#include <cstdio>

namespace hn = harmonic_nav;

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: downstream_example MAP.yaml\n");
    return 2;
  }
  try {
    const hn::LoadedMap map = hn::loadMap(argv[1]);
    hn::CSpaceOptions opt;
    opt.robot_radius = 0.1;
    const hn::CSpace cs = hn::buildCSpace(map.grid, opt);
    // The two free cells farthest apart along the map's diagonal.
    hn::Cell a{-1, -1}, b{-1, -1};
    const hn::GridInfo& info = map.grid.info();
    for (int i = 0; i < info.width + info.height && a.x < 0; ++i)
      for (int y = 0; y < info.height && a.x < 0; ++y) {
        const int x = i - y;
        if (x >= 0 && x < info.width && cs.isFree(x, y)) a = hn::Cell{x, y};
      }
    for (int i = info.width + info.height - 2; i >= 0 && b.x < 0; --i)
      for (int y = info.height - 1; y >= 0 && b.x < 0; --y) {
        const int x = i - y;
        if (x >= 0 && x < info.width && cs.isFree(x, y)) b = hn::Cell{x, y};
      }
    if (a.x < 0 || b.x < 0) {
      std::fprintf(stderr, "no free cell in %s\n", argv[1]);
      return 1;
    }
    hn::planning::GridSearch search(hn::planning::maskFromCSpace(cs));
    const hn::planning::GridPlan d = search.dijkstra(a, b);
    const hn::planning::GridPlan s = search.astar(a, b);
    if (!d.found() || !s.found() || std::abs(d.length - s.length) > 1e-9) {
      std::fprintf(stderr, "dijkstra: %s, astar: %s\n", d.summary.c_str(), s.summary.c_str());
      return 1;
    }
    std::printf("downstream: harmonic_nav %s, %s %d x %d, path (%d,%d)->(%d,%d) %.3f m\n",
                hn::version(), argv[1], info.width, info.height, a.x, a.y, b.x, b.y, d.length_m);
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "downstream: %s\n", e.what());
    return 1;
  }
}
