// Cost of the simulator's per-cycle work on real maps: one laser scan (exact grid traversal)
// against a reference ray marcher (fixed steps of a tenth of a cell, the simple way), and one
// SimBase step (kinematics + footprint collision check), so that sim_base's CPU use at its
// rates can be judged. Prints medians of repeated runs; never fails on speed.
//
//   bench_sim [REPEATS]      (default 15)
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <string>
#include <vector>

#include "harmonic_nav/core/map_io.hpp"
#include "harmonic_nav/core/sim/raycast.hpp"
#include "harmonic_nav/core/sim/sim_base.hpp"

using namespace harmonic_nav;
using namespace harmonic_nav::sim;

namespace {

double seconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

template <class F>
double median(int repeats, F&& f) {
  std::vector<double> t;
  for (int r = 0; r < repeats; ++r) {
    const double t0 = seconds();
    f();
    t.push_back(seconds() - t0);
  }
  std::sort(t.begin(), t.end());
  return t[t.size() / 2];
}

// Reference: march along the ray in steps of resolution / 10.
double marchRay(const OccupancyGrid& g, double x, double y, double a, double max_range) {
  const double step = g.resolution() / 10.0;
  const double dx = std::cos(a) * step, dy = std::sin(a) * step;
  for (double t = 0.0; t <= max_range; t += step, x += dx, y += dy) {
    Cell c;
    if (!g.info().worldToCell(x, y, c)) return INFINITY;
    if (g[c] >= 65) return t;
  }
  return INFINITY;
}

// Free poses, each with the footprint clear of obstacles.
std::vector<Pose2D> freePoses(const OccupancyGrid& g, int n, double radius, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> ux(0, g.width()), uy(0, g.height()), ua(-M_PI, M_PI);
  Footprint f;
  f.radius = radius;
  std::vector<Pose2D> out;
  while (static_cast<int>(out.size()) < n) {
    Pose2D p;
    g.info().gridToWorld(ux(rng), uy(rng), p.x, p.y);
    p.yaw = ua(rng);
    if (!checkCollision(g, f, p).collides()) out.push_back(p);
  }
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  const int repeats = argc > 1 ? std::max(1, std::atoi(argv[1])) : 15;
  const std::string root = HARMONIC_NAV_SOURCE_DIR;
  const char* maps[] = {"maps/lse_arena/lse_arena.yaml", "maps/intel_lab/intel.yaml",
                        "maps/willow_full/willow-full-0.05.yaml"};
  std::printf("bench_sim: medians of %d runs; laser 271 beams over 270 deg, range 8 m\n", repeats);
  std::printf("%-40s %9s %10s %11s %7s %10s %8s\n", "map", "cells", "scan [us]", "march [us]",
              "ratio", "step [us]", "agree %");
  for (const char* m : maps) {
    LoadedMap lm;
    try {
      lm = loadMap(root + "/" + m);
    } catch (const std::exception& e) {
      std::printf("%-40s skipped: %s\n", m, e.what());
      continue;
    }
    const OccupancyGrid& g = lm.grid;
    const std::vector<Pose2D> poses = freePoses(g, 20, 0.2, 7);
    LaserOptions lo;
    lo.range_max = 8.0;
    // Agreement of the two ray casters: the marcher overshoots by up to one step, and it can
    // step across the corner of a cell (a chord shorter than a step) -- there it misses thin
    // diagonal walls that the exact traversal hits (the unit tests check the traversal against
    // an exact ray/square oracle).
    int agree = 0, beams = 0;
    for (const Pose2D& p : poses) {
      const ScanResult s = simulateScan(g, p, lo);
      for (int i = 0; i < lo.num_beams; ++i) {
        const double a = p.yaw + lo.angle_min + i * lo.angleIncrement();
        const double r = marchRay(g, p.x, p.y, a, lo.range_max);
        const double e = s.ranges[i];
        ++beams;
        if ((std::isinf(r) && std::isinf(e)) || std::abs(r - e) <= 0.11 * g.resolution()) ++agree;
      }
    }
    volatile double sink = 0.0;
    const double t_scan = median(repeats, [&] {
      for (const Pose2D& p : poses) sink = sink + simulateScan(g, p, lo).hits;
    }) / poses.size();
    const double t_march = median(repeats, [&] {
      for (const Pose2D& p : poses)
        for (int i = 0; i < lo.num_beams; ++i)
          sink = sink + marchRay(g, p.x, p.y, p.yaw + lo.angle_min + i * lo.angleIncrement(),
                                 lo.range_max);
    }) / poses.size();
    // One SimBase step at 50 Hz (kinematics + disc collision check).
    SimBaseOptions so;
    so.footprint.radius = 0.2;
    SimBase base(so, poses[0]);
    base.setMap(g);
    base.step(0.0);
    double t = 0.0;
    const int steps = 500;
    const double t_step = median(repeats, [&] {
      for (int i = 0; i < steps; ++i) {
        t += 0.02;
        base.command({0.0, 0.0, 0.5}, t);  // turning in place: never collides, always checked
        base.step(t);
      }
    }) / steps;
    std::printf("%-40s %9zu %10.1f %11.1f %7.1f %10.2f %8.2f\n", m, g.size(), t_scan * 1e6,
                t_march * 1e6, t_march / t_scan, t_step * 1e6, 100.0 * agree / beams);
  }
  std::printf(
      "ratio = march / scan (the reference marcher takes that many times longer); agree %% = "
      "beams\n"
      "where both give the same range within 0.11 cell (or both no return)\n");
  return 0;
}
