// Benchmark of the exact EDT and the C-space build on the project's maps, against OpenCV's
// exact L2 transform (cv2.distanceTransform, DIST_MASK_PRECISE, one thread) measured in the same
// run by bench/opencv_edt.py on the same binary image.
//
// usage: bench_edt [--runs N] [--python PATH] [--no-opencv] [--maps DIR] [--movingai DIR]
//                  [--only NAME]
//   defaults: 21 runs, /usr/bin/python3, maps/ and test/data/movingai/ of the source tree.
//
// Prints one row per map: size, median ms (wall clock and thread CPU) and Mcells/s of (a) the
// EDT alone (distances in
// metres), (b) the EDT with nearest-obstacle indices, (c) buildCSpace with robot_radius 0.2 m
// (other options default), OpenCV's median ms, the ratio ours/OpenCV for (a), and the largest
// difference between our distances and OpenCV's (in cells; both are exact, so it should be ~0).
// A benchmark prints figures; it never fails on speed.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <string>
#include <vector>

#include <time.h>    // clock_gettime
#include <unistd.h>  // getpid

#include "harmonic_nav/core/cspace.hpp"
#include "harmonic_nav/core/edt.hpp"
#include "harmonic_nav/core/map_io.hpp"
#include "harmonic_nav/core/movingai.hpp"

namespace fs = std::filesystem;
using namespace harmonic_nav;

namespace {

double median(std::vector<double> t) {
  std::sort(t.begin(), t.end());
  const std::size_t n = t.size();
  return n % 2 ? t[n / 2] : 0.5 * (t[n / 2 - 1] + t[n / 2]);
}

double threadCpuMs() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) * 1e3 + static_cast<double>(ts.tv_nsec) * 1e-6;
}

struct Timing {
  double wall_ms = 0.0;  ///< median wall time
  double cpu_ms = 0.0;   ///< median CPU time of this thread (less disturbed by a loaded machine)
};

Timing timeIt(int runs, const std::function<void()>& f) {
  std::vector<double> wall, cpu;
  f();  // warm-up (page faults, caches)
  for (int i = 0; i < runs; ++i) {
    const auto t0 = std::chrono::steady_clock::now();
    const double c0 = threadCpuMs();
    f();
    cpu.push_back(threadCpuMs() - c0);
    wall.push_back(
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
  }
  return {median(wall), median(cpu)};
}

struct Case {
  std::string name;
  OccupancyGrid grid;
};

// Binary PGM for OpenCV: 0 on obstacles, 255 elsewhere; rows top first (image order).
void writeMaskPgm(const std::string& path, const GridInfo& info,
                  const std::vector<std::uint8_t>& mask) {
  std::ofstream f(path, std::ios::binary);
  f << "P5\n" << info.width << " " << info.height << "\n255\n";
  std::vector<char> row(static_cast<std::size_t>(info.width));
  for (int r = 0; r < info.height; ++r) {
    const int y = info.height - 1 - r;
    for (int x = 0; x < info.width; ++x)
      row[static_cast<std::size_t>(x)] = mask[info.index(x, y)] ? 0 : char(255);
    f.write(row.data(), static_cast<std::streamsize>(row.size()));
  }
}

bool runOpenCv(const std::string& python, const std::string& script, const std::string& pgm,
               const std::string& out_f32, int runs, Timing& t) {
  const std::string cmd =
      python + " " + script + " " + pgm + " " + std::to_string(runs) + " " + out_f32;
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) return false;
  std::string text;
  char buf[512];
  while (std::fgets(buf, sizeof buf, p)) text += buf;
  if (pclose(p) != 0) return false;
  const auto k = text.find("\"median_ms\":");
  const auto c = text.find("\"cpu_median_ms\":");
  if (k == std::string::npos || c == std::string::npos) return false;
  t.wall_ms = std::strtod(text.c_str() + k + 12, nullptr);
  t.cpu_ms = std::strtod(text.c_str() + c + 16, nullptr);
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  int runs = 21;
  std::string python = "/usr/bin/python3";
  bool opencv = true;
  std::string src = HARMONIC_NAV_SOURCE_DIR;
  std::string maps_dir = src + "/maps", mai_dir = src + "/test/data/movingai";
  std::string only;  // run only the maps whose name contains this
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto next = [&]() -> std::string {
      if (i + 1 >= argc) {
        std::cerr << "bench_edt: " << a << " needs a value\n";
        std::exit(2);
      }
      return argv[++i];
    };
    if (a == "--runs") runs = std::max(1, std::atoi(next().c_str()));
    else if (a == "--python") python = next();
    else if (a == "--no-opencv") opencv = false;
    else if (a == "--maps") maps_dir = next();
    else if (a == "--movingai") mai_dir = next();
    else if (a == "--only") only = next();
    else {
      std::cerr << "usage: bench_edt [--runs N] [--python PATH] [--no-opencv] [--maps DIR] "
                   "[--movingai DIR] [--only NAME]\n";
      return 2;
    }
  }
  const std::string script = src + "/bench/opencv_edt.py";

  std::vector<Case> cases;
  std::vector<fs::path> files;
  if (fs::is_directory(maps_dir))
    for (const auto& d : fs::recursive_directory_iterator(maps_dir))
      if (d.path().extension() == ".yaml") files.push_back(d.path());
  std::sort(files.begin(), files.end());
  for (const auto& f : files) {
    try {
      cases.push_back({f.parent_path().filename().string(), loadMap(f.string()).grid});
    } catch (const std::exception& e) {
      std::cerr << "bench_edt: skipping " << f << ": " << e.what() << "\n";
    }
  }
  files.clear();
  if (fs::is_directory(mai_dir))
    for (const auto& d : fs::directory_iterator(mai_dir))
      if (d.path().extension() == ".map") files.push_back(d.path());
  std::sort(files.begin(), files.end());
  for (const auto& f : files) {
    try {
      cases.push_back({f.filename().string(), loadMovingAiMap(f.string()).grid});
    } catch (const std::exception& e) {
      std::cerr << "bench_edt: skipping " << f << ": " << e.what() << "\n";
    }
  }

  std::printf(
      "bench_edt: median of %d runs (after one warm-up); OpenCV %s\n", runs,
      opencv ? "cv2.distanceTransform(DIST_L2, DIST_MASK_PRECISE), cv2.setNumThreads(1)" : "off");
  std::printf(
      "wall: median wall-clock ms; cpu: median thread CPU ms; Mc/s: Mcells per CPU second;\n"
      "ratio: ours/OpenCV for the EDT alone, by wall and by CPU time\n");
  std::printf("%-17s %9s | %7s %7s %6s | %8s %7s | %8s %7s %6s | %8s %7s | %5s %5s | %8s\n", "map",
              "cells", "edt ms", "cpu", "Mc/s", "+nearest", "cpu", "cspace", "cpu", "Mc/s",
              "opencv", "cpu", "ratio", "cpu", "max|diff|");
  const std::string tmp =
      (fs::temp_directory_path() / ("bench_edt_" + std::to_string(::getpid()))).string();
  volatile double sink = 0.0;
  for (const Case& c : cases) {
    if (!only.empty() && c.name.find(only) == std::string::npos) continue;
    const GridInfo& info = c.grid.info();
    std::vector<std::uint8_t> mask(info.size());
    for (std::size_t i = 0; i < info.size(); ++i) mask[i] = c.grid[i] >= 65 ? 1 : 0;
    const std::uint8_t* mk = mask.data();
    Grid<float> dist;
    const Timing edt = timeIt(runs, [&] {
      dist = euclideanDistanceTransform(info, [mk](std::size_t i) { return mk[i] != 0; });
      sink = sink + dist[0];
    });
    Grid<std::int32_t> nearest;
    const Timing near = timeIt(runs, [&] {
      auto d2 =
          euclideanDistanceTransform(info, [mk](std::size_t i) { return mk[i] != 0; }, &nearest);
      sink = sink + d2[0] + nearest[0];
    });
    CSpaceOptions opt;
    opt.robot_radius = 0.2;
    const Timing cs = timeIt(runs, [&] {
      CSpace built = buildCSpace(c.grid, opt);
      sink = sink + built.cost[0];
    });
    const double mcells = static_cast<double>(info.size()) / 1e3;  // cells / (ms * 1e3) = Mcells/s
    Timing cv{NAN, NAN};
    double max_diff = NAN;
    if (opencv) {
      const std::string pgm = tmp + ".pgm", f32 = tmp + ".f32";
      writeMaskPgm(pgm, info, mask);
      if (runOpenCv(python, script, pgm, f32, runs, cv)) {
        std::ifstream f(f32, std::ios::binary);
        std::vector<float> theirs(info.size());
        f.read(reinterpret_cast<char*>(theirs.data()),
               static_cast<std::streamsize>(theirs.size() * sizeof(float)));
        if (static_cast<std::size_t>(f.gcount()) == theirs.size() * sizeof(float)) {
          max_diff = 0.0;
          for (int r = 0; r < info.height; ++r)
            for (int x = 0; x < info.width; ++x) {
              const double ours = dist(x, info.height - 1 - r) / info.resolution;
              const double t = theirs[static_cast<std::size_t>(r) * info.width + x];
              if (std::isfinite(ours)) max_diff = std::max(max_diff, std::fabs(ours - t));
            }
        }
      } else {
        std::cerr << "bench_edt: OpenCV reference failed (" << python << " " << script << ")\n";
      }
      std::remove(pgm.c_str());
      std::remove(f32.c_str());
    }
    const std::string size = std::to_string(info.width) + "x" + std::to_string(info.height);
    std::printf(
        "%-17s %9s | %7.3f %7.3f %6.1f | %8.3f %7.3f | %8.3f %7.3f %6.1f | %8.3f %7.3f | %5.2f "
        "%5.2f | %8.2g\n",
        c.name.c_str(), size.c_str(), edt.wall_ms, edt.cpu_ms, mcells / edt.cpu_ms, near.wall_ms,
        near.cpu_ms, cs.wall_ms, cs.cpu_ms, mcells / cs.cpu_ms, cv.wall_ms, cv.cpu_ms,
        edt.wall_ms / cv.wall_ms, edt.cpu_ms / cv.cpu_ms, max_diff);
  }
  return sink == 12345.678 ? 1 : 0;
}
