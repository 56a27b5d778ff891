// Map loading figures: median wall time of loadMap() for each ROS map in maps/ and of the
// MovingAI .map / .map.scen parsers on test/data/movingai, each against a reference measured in
// the same run (reading the same files' bytes into memory). Prints figures; never fails.
//   cmake --build BUILD --target bench_map_io && BUILD/bench_map_io [repeats]
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "harmonic_nav/core/map_io.hpp"
#include "harmonic_nav/core/movingai.hpp"

namespace hn = harmonic_nav;

namespace {

template <class F>
double medianMs(int repeats, F&& f) {
  std::vector<double> t;
  for (int i = 0; i < repeats; ++i) {
    const auto a = std::chrono::steady_clock::now();
    f();
    const auto b = std::chrono::steady_clock::now();
    t.push_back(std::chrono::duration<double, std::milli>(b - a).count());
  }
  std::sort(t.begin(), t.end());
  return t[t.size() / 2];
}

std::size_t readBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  std::vector<char> bytes(static_cast<std::size_t>(in.tellg()));
  in.seekg(0);
  in.read(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  return bytes.size();
}

}  // namespace

int main(int argc, char** argv) {
  const int repeats = argc > 1 ? std::max(1, std::atoi(argv[1])) : 15;
  const std::string root = HARMONIC_NAV_SOURCE_DIR;
  std::printf("map_io load times, median of %d runs (reference: reading the files' bytes)\n",
              repeats);
  std::printf("%-34s %11s %9s %9s %8s  %s\n", "file", "cells", "load ms", "read ms", "ratio",
              "free/occupied/unknown");
  const char* ros[] = {"lse_arena/lse_arena.yaml", "turtlebot3_world/map.yaml",
                       "intel_lab/intel.yaml", "willow_full/willow-full-0.05.yaml"};
  for (const char* m : ros) {
    const std::string yaml = root + "/maps/" + m;
    hn::LoadedMap lm;
    try {
      lm = hn::loadMap(yaml);
    } catch (const std::exception& e) {
      std::printf("%-34s  cannot load: %s\n", m, e.what());
      continue;
    }
    volatile std::size_t sink = 0;
    const double load = medianMs(repeats, [&] { sink = sink + hn::loadMap(yaml).grid.size(); });
    const double read =
        medianMs(repeats, [&] { sink = sink + readBytes(yaml) + readBytes(lm.image_path); });
    const hn::OccupancyCounts c = hn::countOccupancy(lm.grid, 0, 100);
    std::printf("%-34s %11zu %9.3f %9.3f %8.1f  %zu/%zu/%zu\n", m, lm.grid.size(), load, read,
                load / read, c.free, c.occupied, c.unknown);
  }
  const char* mai[] = {"maze512-4-0", "32room_000", "den520d", "Boston_0_512"};
  for (const char* m : mai) {
    const std::string map = root + "/test/data/movingai/" + m + ".map";
    const std::string scen = map + ".scen";
    try {
      const hn::MovingAiMap mm = hn::loadMovingAiMap(map);
      volatile std::size_t sink = 0;
      const double lm =
          medianMs(repeats, [&] { sink = sink + hn::loadMovingAiMap(map).grid.size(); });
      const double rm = medianMs(repeats, [&] { sink = sink + readBytes(map); });
      const double ls =
          medianMs(repeats, [&] { sink = sink + hn::loadScenarios(scen, &mm).scenarios.size(); });
      const double rs = medianMs(repeats, [&] { sink = sink + readBytes(scen); });
      std::printf("%-34s %11zu %9.3f %9.3f %8.1f\n", (std::string(m) + ".map").c_str(),
                  mm.grid.size(), lm, rm, lm / rm);
      std::printf("%-34s %11zu %9.3f %9.3f %8.1f  (problems)\n",
                  (std::string(m) + ".map.scen").c_str(),
                  hn::loadScenarios(scen, &mm).scenarios.size(), ls, rs, ls / rs);
    } catch (const std::exception& e) {
      std::printf("%-34s  cannot load: %s\n", m, e.what());
    }
  }
  return 0;
}
