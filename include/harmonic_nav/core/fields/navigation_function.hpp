// Rimon-Koditschek navigation functions on sphere worlds (seed 001, "navigation functions":
// smooth, uniformly maximal on the boundary of free space, Morse, a unique minimum at the goal).
//
// A sphere world is a disc workspace |q - c0| <= r0 with disjoint disc obstacles |q - ci| < ri
// inside it. With the obstacle functions
//
//   beta_0 = r0^2 - |q - c0|^2,   beta_i = |q - ci|^2 - ri^2,   beta = prod_i beta_i
//
// (positive exactly in free space, zero on its boundary) and gamma = |q - q_goal|^2,
//
//   phi_k = gamma / (gamma^k + beta)^(1/k)                               (Rimon-Koditschek 1992)
//
// is a navigation function for every k above a bound that depends on the world (the theorem
// gives existence; its closed-form bound is very conservative). For smaller k, obstacles leave
// spurious local minima, typically in their "shadow" behind them as seen from the goal.
//
// Numerics: phi_k^k = 1 / (1 + beta / gamma^k), so phi_k is an increasing function of
//
//   psi_k = k log gamma - log beta         (-inf at the goal, +inf on the boundary)
//
// and both have the same critical points in free space. The descent below runs on psi (with
// large k, phi is 1 - O(1e-16) over most of the world and its differences vanish in double
// precision), and phi itself is computed from psi. grad phi = phi r/(1+r) grad psi / k with
// r = beta / gamma^k, so the two gradients point the same way.
//
// Header-only; standard library and Eigen only.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "harmonic_nav/core/fields/field.hpp"

namespace harmonic_nav {
namespace fields {

/// A disc [m].
struct Sphere {
  Vec2 centre = Vec2::Zero();
  double radius = 0.0;
};

/// The workspace disc and its disc obstacles.
struct SphereWorld {
  Sphere boundary{Vec2::Zero(), 10.0};
  std::vector<Sphere> obstacles;

  /// Throws std::invalid_argument naming the sphere and value: radii finite and > 0, every
  /// obstacle strictly inside the boundary, obstacles pairwise disjoint (closures apart).
  void validate() const {
    auto num = [](double v) {
      std::ostringstream s;
      s << v;
      return s.str();
    };
    auto finite = [](const Vec2& v) { return std::isfinite(v.x()) && std::isfinite(v.y()); };
    if (!finite(boundary.centre) || !(boundary.radius > 0.0) || !std::isfinite(boundary.radius))
      throw std::invalid_argument(
          "SphereWorld.boundary: centre must be finite and radius a finite number > 0 (got " +
          num(boundary.radius) + ")");
    for (std::size_t i = 0; i < obstacles.size(); ++i) {
      const Sphere& o = obstacles[i];
      const std::string name = "SphereWorld.obstacles[" + std::to_string(i) + "]";
      if (!finite(o.centre) || !(o.radius > 0.0) || !std::isfinite(o.radius))
        throw std::invalid_argument(name +
                                    ": centre must be finite and radius a finite number > 0 (got " +
                                    num(o.radius) + ")");
      if (!((o.centre - boundary.centre).norm() + o.radius < boundary.radius))
        throw std::invalid_argument(name + " (centre " + num(o.centre.x()) + "," +
                                    num(o.centre.y()) + ", radius " + num(o.radius) +
                                    ") is not strictly inside the boundary");
      for (std::size_t j = 0; j < i; ++j)
        if (!((o.centre - obstacles[j].centre).norm() > o.radius + obstacles[j].radius))
          throw std::invalid_argument(name + " overlaps or touches obstacles[" + std::to_string(j) +
                                      "]");
    }
  }

  /// Distance [m] from q to the nearest boundary of free space (< 0 outside free space).
  double clearance(const Vec2& q) const {
    double d = boundary.radius - (q - boundary.centre).norm();
    for (const Sphere& o : obstacles) d = std::min(d, (q - o.centre).norm() - o.radius);
    return d;
  }
  bool isFree(const Vec2& q) const { return clearance(q) > 0.0; }
};

/// A random sphere world: `count` obstacles of radius in [min_radius, max_radius], each at
/// least `gap` from the boundary and from the others (rejection sampling, deterministic).
struct RandomSphereWorldOptions {
  std::uint32_t seed = 1;
  int count = 6;
  double boundary_radius = 10.0;                         ///< [m], centred at the origin
  double min_radius = 0.8, max_radius = 2.0, gap = 0.5;  ///< [m]
  void validate() const {
    if (count < 0 || count > 200)
      throw std::invalid_argument("RandomSphereWorldOptions.count must be in 0..200 (got " +
                                  std::to_string(count) + ")");
    if (!(boundary_radius > 0.0) || !std::isfinite(boundary_radius))
      throw std::invalid_argument(
          "RandomSphereWorldOptions.boundary_radius must be a finite number > 0");
    if (!(min_radius > 0.0) || !(max_radius >= min_radius) ||
        !(2 * max_radius + 2 * gap < boundary_radius))
      throw std::invalid_argument(
          "RandomSphereWorldOptions: need 0 < min_radius <= max_radius and 2 (max_radius + gap) < "
          "boundary_radius");
    if (!(gap >= 0.0)) throw std::invalid_argument("RandomSphereWorldOptions.gap must be >= 0");
  }
};

inline SphereWorld randomSphereWorld(const RandomSphereWorldOptions& o) {
  o.validate();
  SphereWorld w;
  w.boundary = Sphere{Vec2::Zero(), o.boundary_radius};
  std::mt19937 rng(o.seed);
  std::uniform_real_distribution<double> ur(o.min_radius, o.max_radius),
      uc(-o.boundary_radius, o.boundary_radius);
  for (int tries = 0; static_cast<int>(w.obstacles.size()) < o.count; ++tries) {
    if (tries > 100000)
      throw std::invalid_argument("randomSphereWorld: could not place " + std::to_string(o.count) +
                                  " obstacles (placed " + std::to_string(w.obstacles.size()) + ")");
    const Sphere s{Vec2(uc(rng), uc(rng)), ur(rng)};
    if (s.centre.norm() + s.radius + o.gap >= o.boundary_radius) continue;
    bool ok = true;
    for (const Sphere& t : w.obstacles)
      ok = ok && (s.centre - t.centre).norm() > s.radius + t.radius + o.gap;
    if (ok) w.obstacles.push_back(s);
  }
  return w;
}

/// phi_k of a sphere world and goal (see the file comment). value() is phi in [0, 1] (1 outside
/// free space), gradient() its analytic gradient, hessian() central differences of it.
class NavigationFunction : public Field {
 public:
  NavigationFunction(SphereWorld world, const Vec2& goal, double k)
      : w_(std::move(world)), goal_(goal), k_(k) {
    w_.validate();
    if (!(k_ >= 1.0) || !std::isfinite(k_))
      throw std::invalid_argument("NavigationFunction: k must be a finite number >= 1 (got " +
                                  std::to_string(k_) + ")");
    if (!w_.isFree(goal_))
      throw std::invalid_argument("NavigationFunction: the goal is not in free space");
  }
  const SphereWorld& world() const { return w_; }
  const Vec2& goal() const { return goal_; }
  double k() const { return k_; }

  /// log beta and its gradient; log beta = -inf (gradient zero) outside free space.
  double logBeta(const Vec2& q, Vec2* grad = nullptr) const {
    const Vec2 d0 = q - w_.boundary.centre;
    double b = w_.boundary.radius * w_.boundary.radius - d0.squaredNorm();
    if (!(b > 0.0)) return kNegInf(grad);
    double lb = std::log(b);
    Vec2 g = -2.0 * d0 / b;
    for (const Sphere& o : w_.obstacles) {
      const Vec2 d = q - o.centre;
      b = d.squaredNorm() - o.radius * o.radius;
      if (!(b > 0.0)) return kNegInf(grad);
      lb += std::log(b);
      g += 2.0 * d / b;
    }
    if (grad) *grad = g;
    return lb;
  }

  /// psi = k log gamma - log beta: -inf at the goal, +inf outside free space.
  double psi(const Vec2& q, Vec2* grad = nullptr) const {
    Vec2 gb;
    const double lb = logBeta(q, &gb);
    if (lb == -std::numeric_limits<double>::infinity()) {
      if (grad) grad->setZero();
      return std::numeric_limits<double>::infinity();
    }
    const Vec2 dg = q - goal_;
    const double gamma = dg.squaredNorm();
    if (!(gamma > 0.0)) {
      if (grad) grad->setZero();
      return -std::numeric_limits<double>::infinity();
    }
    if (grad) *grad = 2.0 * k_ * dg / gamma - gb;
    return k_ * std::log(gamma) - lb;
  }

  FieldSample sample(const Vec2& q) const override {
    FieldSample s;
    s.value = value(q);
    s.gradient = gradient(q);
    const double h = 1e-5 * std::max(1.0, w_.boundary.radius);
    const Vec2 ex(h, 0.0), ey(0.0, h);
    s.hessian.col(0) = (gradient(q + ex) - gradient(q - ex)) / (2 * h);
    s.hessian.col(1) = (gradient(q + ey) - gradient(q - ey)) / (2 * h);
    s.hessian = 0.5 * (s.hessian + s.hessian.transpose()).eval();
    return s;
  }
  double value(const Vec2& q) const override {
    const double p = psi(q);
    if (p == std::numeric_limits<double>::infinity()) return 1.0;
    if (p == -std::numeric_limits<double>::infinity()) return 0.0;
    // phi = (1 + r)^(-1/k), r = beta / gamma^k = exp(-psi)
    return std::exp(-softplus(-p) / k_);
  }
  Vec2 gradient(const Vec2& q) const override {
    Vec2 gp;
    const double p = psi(q, &gp);
    if (!std::isfinite(p)) return Vec2::Zero();
    const double phi = std::exp(-softplus(-p) / k_);
    const double r_over = 1.0 / (1.0 + std::exp(p));  // r / (1 + r) with r = exp(-p)
    return phi * r_over / k_ * gp;
  }

 private:
  static double kNegInf(Vec2* grad) {
    if (grad) grad->setZero();
    return -std::numeric_limits<double>::infinity();
  }
  static double softplus(double x) {
    return x > 30.0 ? x : std::log1p(std::exp(x));
  }  // log(1 + e^x)

  SphereWorld w_;
  Vec2 goal_;
  double k_;
};

struct NavDescentOptions {
  double step = 0.05;            ///< largest step [m]; also at most half the clearance
  double goal_tolerance = 0.02;  ///< reached within this [m]
  int max_steps = 20000;
  double min_step = 1e-9;  ///< stuck when no step this long decreases psi [m]
  void validate() const {
    if (!(step > 0.0) || !std::isfinite(step))
      throw std::invalid_argument("NavDescentOptions.step must be a finite number > 0 [m] (got " +
                                  std::to_string(step) + ")");
    if (!(goal_tolerance > 0.0) || !std::isfinite(goal_tolerance))
      throw std::invalid_argument(
          "NavDescentOptions.goal_tolerance must be a finite number > 0 [m] (got " +
          std::to_string(goal_tolerance) + ")");
    if (max_steps < 1)
      throw std::invalid_argument("NavDescentOptions.max_steps must be >= 1 (got " +
                                  std::to_string(max_steps) + ")");
    if (!(min_step > 0.0) || !(min_step < step))
      throw std::invalid_argument("NavDescentOptions.min_step must be in (0, step) [m]");
  }
};

enum class NavDescentStatus { kReached, kStuck, kMaxSteps, kInvalidStart };
inline const char* toString(NavDescentStatus s) {
  switch (s) {
    case NavDescentStatus::kReached:
      return "reached";
    case NavDescentStatus::kStuck:
      return "stuck";
    case NavDescentStatus::kMaxSteps:
      return "max_steps";
    case NavDescentStatus::kInvalidStart:
      return "invalid_start";
  }
  return "?";
}

struct NavDescentResult {
  NavDescentStatus status = NavDescentStatus::kMaxSteps;
  std::vector<Vec2> path;  ///< start first; the goal last when reached
  int steps = 0;
  double length = 0.0;                                             ///< [m]
  double min_clearance = std::numeric_limits<double>::infinity();  ///< along the path's points [m]
  bool reached() const { return status == NavDescentStatus::kReached; }
  std::string summary() const {
    std::ostringstream s;
    s << toString(status) << ": " << steps << " steps, length " << length << " m, min clearance "
      << min_clearance << " m";
    if (!path.empty()) s << ", ends at (" << path.back().x() << ", " << path.back().y() << ")";
    return s.str();
  }
};

/// Gradient descent on psi (the direction of -grad phi): unit direction, step min(step, half
/// the clearance, distance to the goal), halved until psi decreases (so psi decreases
/// monotonically and every point is in free space). Stuck when no step >= min_step decreases
/// psi: a critical point other than the goal (a spurious minimum, or a saddle reached exactly).
inline NavDescentResult descend(const NavigationFunction& nf, const Vec2& start,
                                const NavDescentOptions& o) {
  o.validate();
  NavDescentResult r;
  const SphereWorld& w = nf.world();
  Vec2 q = start;
  r.path.push_back(q);
  if (!w.isFree(q)) {
    r.status = NavDescentStatus::kInvalidStart;
    return r;
  }
  r.min_clearance = w.clearance(q);
  Vec2 g;
  double p = nf.psi(q, &g);
  for (;;) {
    if ((q - nf.goal()).norm() <= o.goal_tolerance) {
      r.status = NavDescentStatus::kReached;
      break;
    }
    if (r.steps >= o.max_steps) {
      r.status = NavDescentStatus::kMaxSteps;
      break;
    }
    const double gn = g.norm();
    if (!(gn > 0.0)) {
      r.status = NavDescentStatus::kStuck;
      break;
    }
    const Vec2 d = -g / gn;
    double t = std::min({o.step, 0.5 * w.clearance(q), (q - nf.goal()).norm()});
    Vec2 next = q, gnext = Vec2::Zero();
    double pnext = p;
    for (; t >= o.min_step; t *= 0.5) {
      next = q + t * d;
      pnext = nf.psi(next, &gnext);
      if (pnext < p) break;
    }
    if (!(t >= o.min_step)) {
      r.status = NavDescentStatus::kStuck;
      break;
    }
    r.length += (next - q).norm();
    q = next;
    p = pnext;
    g = gnext;
    ++r.steps;
    r.path.push_back(q);
    r.min_clearance = std::min(r.min_clearance, w.clearance(q));
  }
  return r;
}

/// Free points spread over the world: uniform in the boundary disc, rejected within `margin`
/// [m] of the boundary of free space or of the goal (deterministic for a seed).
inline std::vector<Vec2> sampleFreeStarts(const SphereWorld& w, const Vec2& goal, int n,
                                          std::uint32_t seed, double margin = 0.05) {
  std::vector<Vec2> out;
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> ua(0.0, 2.0 * 3.14159265358979323846), u01(0.0, 1.0);
  for (int tries = 0; static_cast<int>(out.size()) < n && tries < 1000 * std::max(1, n); ++tries) {
    const double rad = w.boundary.radius * std::sqrt(u01(rng)), a = ua(rng);
    const Vec2 q = w.boundary.centre + rad * Vec2(std::cos(a), std::sin(a));
    if (w.clearance(q) > margin && (q - goal).norm() > margin) out.push_back(q);
  }
  return out;
}

/// Critical points of phi (= those of psi) in free space, other than the goal.
struct CriticalPoints {
  std::vector<Vec2> minima;      ///< spurious local minima (Hessian of psi positive definite)
  std::vector<Vec2> saddles;     ///< Hessian indefinite
  std::vector<Vec2> maxima;      ///< Hessian negative definite
  std::vector<Vec2> degenerate;  ///< |det H| below 1e-9 of |H|^2: not Morse
  /// Sum of (-1)^index with the goal as one more minimum: 1 - obstacles for a Morse function
  /// on a sphere world (Euler characteristic of the disc with holes).
  int eulerSum() const {
    return 1 + static_cast<int>(minima.size()) - static_cast<int>(saddles.size()) +
           static_cast<int>(maxima.size());
  }
};

/// Finds the critical points by a grid scan (spacing `h` [m] over the boundary's square; a
/// cell whose four corner gradients of psi change sign in both components seeds Newton's method
/// on grad psi, Hessian by central differences of the analytic gradient), classified by the
/// Hessian there and merged within h / 2. Seeds within 2 h of the goal are skipped (the goal is
/// the one minimum a navigation function has).
inline CriticalPoints findCriticalPoints(const NavigationFunction& nf, double h) {
  if (!(h > 0.0) || !std::isfinite(h))
    throw std::invalid_argument("findCriticalPoints: spacing must be a finite number > 0 [m]");
  const SphereWorld& w = nf.world();
  const double R = w.boundary.radius;
  const int n = static_cast<int>(std::ceil(2.0 * R / h)) + 1;
  if (n > 4000)
    throw std::invalid_argument("findCriticalPoints: spacing too small (> 4000 x 4000 nodes)");
  const Vec2 o = w.boundary.centre - Vec2(R, R);
  std::vector<Vec2> g(static_cast<std::size_t>(n) * n);
  std::vector<char> ok(g.size(), 0);
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const Vec2 q = o + h * Vec2(i, j);
      Vec2 gr;
      const double p = nf.psi(q, &gr);
      const std::size_t k = static_cast<std::size_t>(j) * n + i;
      ok[k] = std::isfinite(p);
      g[k] = gr;
    }
  const double e = 1e-6 * R;
  auto grad = [&](const Vec2& q) {
    Vec2 gr;
    nf.psi(q, &gr);
    return gr;
  };
  auto hess = [&](const Vec2& q) {
    Mat2 H;
    H.col(0) = (grad(q + Vec2(e, 0)) - grad(q - Vec2(e, 0))) / (2 * e);
    H.col(1) = (grad(q + Vec2(0, e)) - grad(q - Vec2(0, e))) / (2 * e);
    return Mat2(0.5 * (H + H.transpose()));
  };
  CriticalPoints cp;
  std::vector<Vec2> found;
  for (int j = 0; j + 1 < n; ++j)
    for (int i = 0; i + 1 < n; ++i) {
      const double inf = std::numeric_limits<double>::infinity();
      double lo[2] = {inf, inf}, hi[2] = {-inf, -inf};
      bool all = true;
      for (int c = 0; c < 4 && all; ++c) {
        const std::size_t k = static_cast<std::size_t>(j + c / 2) * n + i + c % 2;
        all = ok[k] != 0;
        for (int d = 0; d < 2 && all; ++d) {
          lo[d] = std::min(lo[d], g[k][d]);
          hi[d] = std::max(hi[d], g[k][d]);
        }
      }
      if (!all || !(lo[0] <= 0 && hi[0] >= 0 && lo[1] <= 0 && hi[1] >= 0)) continue;
      Vec2 q = o + h * Vec2(i + 0.5, j + 0.5);
      if ((q - nf.goal()).norm() < 2 * h) continue;
      bool conv = false;
      for (int it = 0; it < 40 && w.isFree(q); ++it) {
        const Mat2 H = hess(q);
        const double det = H(0, 0) * H(1, 1) - H(0, 1) * H(1, 0);
        if (!(std::abs(det) > 0.0)) break;
        const Vec2 gq = grad(q);
        const Vec2 dq((H(1, 1) * gq.x() - H(0, 1) * gq.y()) / det,
                      (-H(1, 0) * gq.x() + H(0, 0) * gq.y()) / det);
        q -= dq;
        if (dq.norm() < 1e-12 * R) {
          conv = true;
          break;
        }
      }
      const Vec2 seed = o + h * Vec2(i + 0.5, j + 0.5);
      if (!conv || !w.isFree(q) || (q - seed).norm() > 2 * h || (q - nf.goal()).norm() < h)
        continue;
      bool dup = false;
      for (const Vec2& f : found) dup = dup || (f - q).norm() < 0.5 * h;
      if (dup) continue;
      found.push_back(q);
      const Mat2 H = hess(q);
      const double det = H(0, 0) * H(1, 1) - H(0, 1) * H(1, 0), sz = H.squaredNorm();
      if (std::abs(det) <= 1e-9 * sz)
        cp.degenerate.push_back(q);
      else if (det < 0)
        cp.saddles.push_back(q);
      else if (H(0, 0) > 0)
        cp.minima.push_back(q);
      else
        cp.maxima.push_back(q);
    }
  return cp;
}

struct KSearchOptions {
  int k_min = 1, k_max = 40;  ///< integer k tried in order
  int starts = 100;           ///< sampled starts descended for each k
  std::uint32_t seed = 1;
  /// Also require that findCriticalPoints finds no spurious minimum and no degenerate point.
  bool check_critical_points = true;
  double critical_spacing = 0.0;  ///< [m] its grid spacing; 0 = the boundary's diameter / 400
  NavDescentOptions descent;
  void validate() const {
    if (k_min < 1 || k_max < k_min)
      throw std::invalid_argument("KSearchOptions: need 1 <= k_min <= k_max (got " +
                                  std::to_string(k_min) + ", " + std::to_string(k_max) + ")");
    if (starts < 1)
      throw std::invalid_argument("KSearchOptions.starts must be >= 1 (got " +
                                  std::to_string(starts) + ")");
    descent.validate();
  }
};

struct KTrial {
  int k = 0;
  int reached = 0, tried = 0;
  std::vector<Vec2> stuck_at;  ///< where the failed descents ended
  bool checked = false;        ///< critical points searched (KSearchOptions::check_critical_points)
  CriticalPoints critical;
  bool passed() const {
    return reached == tried &&
           (!checked || (critical.minima.empty() && critical.degenerate.empty()));
  }
};

struct KSearchResult {
  bool found = false;
  int k = 0;                   ///< the smallest k that passed (KTrial::passed)
  std::vector<KTrial> trials;  ///< one per k tried
  std::string summary() const {
    std::ostringstream s;
    if (found) {
      const KTrial& t = trials.back();
      s << "k = " << k << ": all " << t.tried << " sampled descents reach the goal";
      if (t.checked)
        s << "; critical points besides the goal: " << t.critical.saddles.size()
          << " non-degenerate saddles, no minimum";
    } else {
      s << "no k in the range: last " << (trials.empty() ? 0 : trials.back().reached) << " reached";
    }
    s << " (" << trials.size() << " values of k tried)";
    return s.str();
  }
};

/// The rule: the smallest integer k in [k_min, k_max] for which gradient descent reaches the
/// goal from every one of `starts` sampled free starts and (check_critical_points) the
/// critical points other than the goal are non-degenerate saddles only.
inline KSearchResult searchK(const SphereWorld& w, const Vec2& goal, const KSearchOptions& o) {
  o.validate();
  KSearchResult res;
  const std::vector<Vec2> starts = sampleFreeStarts(w, goal, o.starts, o.seed);
  for (int k = o.k_min; k <= o.k_max; ++k) {
    const NavigationFunction nf(w, goal, k);
    KTrial t;
    t.k = k;
    for (const Vec2& s : starts) {
      const NavDescentResult d = descend(nf, s, o.descent);
      ++t.tried;
      if (d.reached())
        ++t.reached;
      else
        t.stuck_at.push_back(d.path.back());
    }
    if (o.check_critical_points) {
      t.checked = true;
      const double h =
          o.critical_spacing > 0.0 ? o.critical_spacing : 2.0 * w.boundary.radius / 400.0;
      t.critical = findCriticalPoints(nf, h);
    }
    res.trials.push_back(t);
    if (t.passed()) {
      res.found = true;
      res.k = k;
      break;
    }
  }
  return res;
}

}  // namespace fields
}  // namespace harmonic_nav
