// bench_collision: ns per query of the collision wrapper (include/harmonic_nav/core/collision)
// against raw libccd calls on the same random convex polygon pairs in the same run.
//
//   build/<dir>/bench_collision [pairs] [repeats]      (defaults 2000 pairs, 31 repeats)
//
// For each query kind it runs all pairs once per repeat and prints the median ns per query
// over the repeats, for the wrapper and for raw libccd (a minimal prism support function
// written here, the way a direct libccd user would), and their ratio. Raw libccd is called
// here on purpose, as the reference; the library itself keeps libccd in collision_ccd.cpp.
// The GJK distance has no libccd counterpart (libccd 2.1 has none); libccd's EPA is timed and
// its depth compared with the exact separating-axis depth, which is why the wrapper's
// GJK-penetration uses the project's own 2D EPA.
#include <ccd/ccd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <random>
#include <string>
#include <vector>

#include "harmonic_nav/core/collision/collision.hpp"
#include "harmonic_nav/core/collision/sat.hpp"

using namespace harmonic_nav;
using namespace harmonic_nav::collision;

namespace {

// ---- raw libccd reference -------------------------------------------------------------------
struct RawPrism {
  const Vec2* v;
  int n;
  double c, s, tx, ty, h, cx, cy;
};
void rawSupport(const void* obj, const ccd_vec3_t* dir, ccd_vec3_t* out) {
  const RawPrism& p = *static_cast<const RawPrism*>(obj);
  const double lx = p.c * dir->v[0] + p.s * dir->v[1], ly = -p.s * dir->v[0] + p.c * dir->v[1];
  int best = 0;
  double bd = p.v[0].x() * lx + p.v[0].y() * ly;
  for (int i = 1; i < p.n; ++i) {
    const double d = p.v[i].x() * lx + p.v[i].y() * ly;
    if (d > bd) bd = d, best = i;
  }
  const Vec2& q = p.v[best];
  out->v[0] = p.c * q.x() - p.s * q.y() + p.tx;
  out->v[1] = p.s * q.x() + p.c * q.y() + p.ty;
  out->v[2] = dir->v[2] >= 0.0 ? p.h : -p.h;
}
void rawCentre(const void* obj, ccd_vec3_t* out) {
  const RawPrism& p = *static_cast<const RawPrism*>(obj);
  out->v[0] = p.cx;
  out->v[1] = p.cy;
  out->v[2] = 0.0;
}

struct Pair {
  Shape a, b;
  Pose2D pa, pb;
  RawPrism ra, rb;
  PlacedShape wa, wb;  // the wrapper's placed shapes, prepared like the raw prisms
  bool intersecting;
  double mtd;
};

RawPrism rawOf(const Shape& s, const Pose2D& p, double h) {
  RawPrism r;
  r.v = s.core().data();
  r.n = static_cast<int>(s.core().size());
  r.c = std::cos(p.yaw);
  r.s = std::sin(p.yaw);
  r.tx = p.x;
  r.ty = p.y;
  r.h = h;
  Vec2 m = Vec2::Zero();
  for (const Vec2& q : s.core()) m += q;
  m /= r.n;
  r.cx = r.c * m.x() - r.s * m.y() + p.x;
  r.cy = r.s * m.x() + r.c * m.y() + p.y;
  return r;
}

std::vector<Pair> makePairs(int n, bool want_intersecting, std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0), pos(-1.5, 1.5), ang(-kPi, kPi);
  std::uniform_int_distribution<int> nv(3, 12);
  std::vector<Pair> out;
  out.reserve(static_cast<std::size_t>(n));
  while (static_cast<int>(out.size()) < n) {
    auto poly = [&]() {
      std::vector<Vec2> p;
      const int k = nv(rng);
      for (int i = 0; i < k; ++i) p.emplace_back(u(rng), u(rng));
      return Shape::polygon(ConvexPolygon::hullOf(p));
    };
    Pair p{poly(),
           poly(),
           Pose2D{pos(rng), pos(rng), ang(rng)},
           Pose2D{pos(rng), pos(rng), ang(rng)},
           {},
           {},
           {},
           {},
           false,
           0.0};
    p.intersecting = satOverlap(p.a.worldCore(p.pa), p.b.worldCore(p.pb), &p.mtd);
    if (p.intersecting != want_intersecting) continue;
    out.push_back(std::move(p));
  }
  for (Pair& p : out) {  // same prism heights as the wrapper (collision_ccd.cpp)
    const double h = 2.0 * (p.a.boundingRadius() + p.b.boundingRadius()) + 1.0;
    p.ra = rawOf(p.a, p.pa, h);
    p.rb = rawOf(p.b, p.pb, 0.5 * h);
    p.wa = PlacedShape(p.a, p.pa);
    p.wb = PlacedShape(p.b, p.pb);
  }
  return out;
}

volatile double g_sink = 0.0;

double timeOnce(const std::vector<Pair>& pairs, const std::function<double(const Pair&)>& f) {
  double acc = 0.0;
  const auto t0 = std::chrono::steady_clock::now();
  for (const Pair& p : pairs) acc += f(p);
  const auto t1 = std::chrono::steady_clock::now();
  g_sink = g_sink + acc;
  return std::chrono::duration<double, std::nano>(t1 - t0).count() /
         static_cast<double>(pairs.size());
}

double median(std::vector<double> t) {
  std::sort(t.begin(), t.end());
  return t[t.size() / 2];
}

double g_last_ratio = 0.0;  // median over repeats of f_i / g_i, set by medianNs

/// Median ns per query of f and of g, timed alternately (f, g, f, g, ...) so that frequency
/// changes and other load on the machine hit both alike; g_last_ratio gets the median of the
/// per-repeat ratios f_i / g_i (robust to load that comes and goes between repeats).
std::pair<double, double> medianNs(const std::vector<Pair>& pairs, int repeats,
                                   const std::function<double(const Pair&)>& f,
                                   const std::function<double(const Pair&)>& g = nullptr) {
  std::vector<double> tf, tg, ratio;
  timeOnce(pairs, f);  // warm-up
  if (g) timeOnce(pairs, g);
  for (int r = 0; r < repeats; ++r) {
    tf.push_back(timeOnce(pairs, f));
    if (g) {
      tg.push_back(timeOnce(pairs, g));
      ratio.push_back(tf.back() / tg.back());
    }
  }
  g_last_ratio = g ? median(ratio) : 0.0;
  return {median(tf), g ? median(tg) : 0.0};
}

ccd_t rawCcd() {
  ccd_t c;
  CCD_INIT(&c);
  c.support1 = rawSupport;
  c.support2 = rawSupport;
  c.center1 = rawCentre;
  c.center2 = rawCentre;
  c.max_iterations = 1000;
  return c;
}

}  // namespace

int main(int argc, char** argv) {
  const int n = argc > 1 ? std::max(10, std::atoi(argv[1])) : 2000;
  const int repeats = argc > 2 ? std::max(3, std::atoi(argv[2])) : 31;
  std::mt19937 rng(20261213);
  const std::vector<Pair> hit = makePairs(n, true, rng), miss = makePairs(n, false, rng);
  const ccd_t raw = rawCcd();
  CcdOptions mpr;
  mpr.algorithm = Algorithm::kMPR;

  std::printf(
      "bench_collision: %d intersecting + %d separated random convex polygon pairs (3..12 "
      "vertices), "
      "median of %d repeats, ns per query\n",
      n, n, repeats);
  std::printf("%-34s %-12s %10s %10s %8s\n", "query", "pairs", "wrapper", "raw ccd", "ratio");
  std::printf("(ratio: median over repeats of wrapper/raw timed back to back)\n");
  auto row = [&](const char* name, const char* set, double w, double r) {
    if (r > 0)
      std::printf("%-34s %-12s %10.1f %10.1f %8.3f\n", name, set, w, r, g_last_ratio);
    else
      std::printf("%-34s %-12s %10.1f %10s %8s\n", name, set, w, "-", "-");
  };
  for (int s = 0; s < 2; ++s) {
    const auto& P = s == 0 ? hit : miss;
    const char* set = s == 0 ? "intersecting" : "separated";
    const auto [wg, rg] = medianNs(
        P, repeats,
        [](const Pair& p) {
          return static_cast<double>(intersect(p.wa, p.wb, Algorithm::kGJK) ==
                                     CollisionStatus::kIntersecting);
        },
        [&](const Pair& p) { return static_cast<double>(ccdGJKIntersect(&p.ra, &p.rb, &raw)); });
    row("intersect GJK (libccd)", set, wg, rg);
    const auto [wm, rm] = medianNs(
        P, repeats,
        [](const Pair& p) {
          return static_cast<double>(intersect(p.wa, p.wb, Algorithm::kMPR) ==
                                     CollisionStatus::kIntersecting);
        },
        [&](const Pair& p) { return static_cast<double>(ccdMPRIntersect(&p.ra, &p.rb, &raw)); });
    row("intersect MPR (libccd)", set, wm, rm);
    const auto [wpm, rpm] = medianNs(
        P, repeats, [&](const Pair& p) { return penetration(p.wa, p.wb, mpr).depth; },
        [&](const Pair& p) {
          ccd_real_t d = 0;
          ccd_vec3_t dir, pos;
          ccdMPRPenetration(&p.ra, &p.rb, &raw, &d, &dir, &pos);
          return static_cast<double>(d);
        });
    row("penetration MPR (libccd)", set, wpm, rpm);
    const auto [wpe, rpe] = medianNs(
        P, repeats, [](const Pair& p) { return penetration(p.wa, p.wb).depth; },
        [&](const Pair& p) {
          ccd_real_t d = 0;
          ccd_vec3_t dir, pos;
          ccdGJKPenetration(&p.ra, &p.rb, &raw, &d, &dir, &pos);
          return static_cast<double>(d);
        });
    std::printf("%-34s %-12s %10.1f %10.1f %8.3f   (own 2D EPA vs libccd's EPA: different code)\n",
                "penetration GJK+EPA", set, wpe, rpe, g_last_ratio);
    const double wd =
        medianNs(P, repeats, [](const Pair& p) { return distance(p.wa, p.wb).distance; }).first;
    row("distance (own 2D GJK)", set, wd, 0.0);
  }
  // Accuracy of the two EPAs on the intersecting pairs against the exact SAT depth.
  int bad_ccd = 0, bad_own = 0;
  double worst_ccd = 0.0, worst_own = 0.0;
  for (const Pair& p : hit) {
    ccd_real_t d = 0;
    ccd_vec3_t dir, pos;
    ccdGJKPenetration(&p.ra, &p.rb, &raw, &d, &dir, &pos);
    const double own = penetration(p.wa, p.wb).depth;
    worst_ccd = std::max(worst_ccd, std::fabs(d - p.mtd));
    worst_own = std::max(worst_own, std::fabs(own - p.mtd));
    bad_ccd += std::fabs(d - p.mtd) > 1e-3;
    bad_own += std::fabs(own - p.mtd) > 1e-3;
  }
  std::printf(
      "EPA depth vs exact SAT depth on %d intersecting pairs: libccd wrong by > 1 mm on %d (worst "
      "%.3g m), "
      "own 2D EPA on %d (worst %.3g m)\n",
      n, bad_ccd, worst_ccd, bad_own, worst_own);
  return 0;
}
