// Classical artificial potential fields (seed 001, after Khatib 1986 and Latombe 1991).
//
//   parabolic well   U = 1/2 K rho_g^2                               (rho_g = |q - q_goal| [m])
//   conic well       U = K' rho_g
//   combined well    parabolic for rho_g <= d*, conic beyond with K' = K d* and offset -1/2 K d*^2,
//                    so that value and gradient are continuous at the switch distance d* [m]
//   Khatib repulsion U_k = 1/2 zeta (1/rho_k - 1/rho0)^2 for rho_k <= rho0, else 0, one term per
//                    convex obstacle part k (rho_k = distance to part k [m], rho0 influence [m])
//   GNRON repulsion  U_k = 1/2 zeta (1/rho_k - 1/rho0)^2 rho_g^n: the goal is again the global
//                    minimum even when it lies within rho0 of an obstacle (seed 001, Eq. 3.11)
//
// Distances to convex polygons and discs are computed here (signed: negative inside), with their
// gradient and Hessian, so that every field below has analytic derivatives. Inside an obstacle,
// or closer than `min_distance`, the repulsion continues linearly in rho (finite, still pushing
// outward), so a steering law never sees an infinity.
//
// Header-only; standard library and Eigen only.
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "harmonic_nav/core/fields/field.hpp"

namespace harmonic_nav {
namespace fields {

/// Signed distance [m] to a shape, with gradient and Hessian (zero on a polygon's edge region).
struct DistanceSample {
  double distance = 0.0;          ///< < 0 inside
  Vec2 gradient = Vec2::Zero();   ///< unit outward direction
  Mat2 hessian = Mat2::Zero();
};

/// A convex obstacle part: a convex polygon (counter-clockwise vertices, >= 3) or a disc.
class ConvexObstacle {
 public:
  static ConvexObstacle disc(const Vec2& centre, double radius) {
    if (!std::isfinite(centre.x()) || !std::isfinite(centre.y()))
      throw std::invalid_argument("ConvexObstacle::disc: centre must be finite");
    if (!(radius >= 0.0) || !std::isfinite(radius))
      throw std::invalid_argument("ConvexObstacle::disc: radius must be finite and >= 0 [m] (got " +
                                  std::to_string(radius) + ")");
    ConvexObstacle o;
    o.centre_ = centre;
    o.radius_ = radius;
    return o;
  }
  /// A convex polygon; vertices in either orientation (reordered counter-clockwise). Throws
  /// std::invalid_argument when there are fewer than 3 vertices, a vertex is not finite, the
  /// area is zero or the polygon is not convex (naming the vertex).
  static ConvexObstacle polygon(std::vector<Vec2> v) {
    if (v.size() < 3) throw std::invalid_argument("ConvexObstacle::polygon: needs >= 3 vertices");
    for (std::size_t i = 0; i < v.size(); ++i)
      if (!std::isfinite(v[i].x()) || !std::isfinite(v[i].y()))
        throw std::invalid_argument("ConvexObstacle::polygon: vertex " + std::to_string(i) +
                                    " is not finite");
    for (std::size_t i = 0; i < v.size(); ++i)
      if (!((v[(i + 1) % v.size()] - v[i]).norm() > 0.0))
        throw std::invalid_argument("ConvexObstacle::polygon: vertices " + std::to_string(i) +
                                    " and " + std::to_string((i + 1) % v.size()) + " coincide");
    double a2 = 0.0;
    for (std::size_t i = 0; i < v.size(); ++i) a2 += cross(v[i], v[(i + 1) % v.size()]);
    if (!(std::abs(a2) > 0.0)) throw std::invalid_argument("ConvexObstacle::polygon: zero area");
    if (a2 < 0) std::reverse(v.begin(), v.end());
    const std::size_t n = v.size();
    for (std::size_t i = 0; i < n; ++i) {
      const Vec2 e0 = v[(i + 1) % n] - v[i], e1 = v[(i + 2) % n] - v[(i + 1) % n];
      if (cross(e0, e1) < -1e-12 * (e0.norm() * e1.norm()))
        throw std::invalid_argument("ConvexObstacle::polygon: not convex at vertex " +
                                    std::to_string((i + 1) % n));
    }
    ConvexObstacle o;
    o.vertices_ = std::move(v);
    return o;
  }
  /// An axis-aligned box [x0, x1] x [y0, y1].
  static ConvexObstacle box(double x0, double y0, double x1, double y1) {
    return polygon({Vec2(x0, y0), Vec2(x1, y0), Vec2(x1, y1), Vec2(x0, y1)});
  }

  bool isDisc() const { return vertices_.empty(); }
  const std::vector<Vec2>& vertices() const { return vertices_; }
  const Vec2& centre() const { return centre_; }
  double radius() const { return radius_; }

  /// Signed distance from q to the obstacle, with its derivatives.
  DistanceSample distance(const Vec2& q) const {
    DistanceSample s;
    if (isDisc()) return pointDistance(q, centre_, radius_);
    const std::size_t n = vertices_.size();
    // Inside test and the largest signed edge distance (exact signed distance inside).
    double best_in = -std::numeric_limits<double>::infinity();
    std::size_t best_edge = 0;
    for (std::size_t i = 0; i < n; ++i) {
      const Vec2 a = vertices_[i], b = vertices_[(i + 1) % n];
      const Vec2 e = (b - a).normalized();
      const Vec2 nrm(e.y(), -e.x());  // outward for a counter-clockwise polygon
      const double d = nrm.dot(q - a);
      if (d > best_in) {
        best_in = d;
        best_edge = i;
      }
    }
    if (best_in <= 0.0) {
      const Vec2 a = vertices_[best_edge], b = vertices_[(best_edge + 1) % n];
      const Vec2 e = (b - a).normalized();
      s.distance = best_in;
      s.gradient = Vec2(e.y(), -e.x());
      return s;
    }
    // Outside: nearest point over all edges (segment distance).
    double best = std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < n; ++i) {
      const Vec2 a = vertices_[i], b = vertices_[(i + 1) % n];
      const Vec2 ab = b - a;
      const double t = (q - a).dot(ab) / ab.squaredNorm();
      if (t <= 0.0 || t >= 1.0) {
        const Vec2 v = t <= 0.0 ? a : b;
        const double d = (q - v).norm();
        if (d < best) {
          best = d;
          s = pointDistance(q, v, 0.0);
        }
      } else {
        const Vec2 e = ab.normalized();
        const Vec2 nrm(e.y(), -e.x());
        const double d = nrm.dot(q - a);
        if (d >= 0.0 && d < best) {
          best = d;
          s.distance = d;
          s.gradient = nrm;
          s.hessian.setZero();
        }
      }
    }
    return s;
  }

 private:
  static double cross(const Vec2& a, const Vec2& b) { return a.x() * b.y() - a.y() * b.x(); }
  static DistanceSample pointDistance(const Vec2& q, const Vec2& c, double r) {
    DistanceSample s;
    const Vec2 d = q - c;
    const double len = d.norm();
    s.distance = len - r;
    if (len > 0.0) {
      const Vec2 u = d / len;
      s.gradient = u;
      s.hessian = (Mat2::Identity() - u * u.transpose()) / len;
    } else {
      s.gradient = Vec2(1.0, 0.0);  // any direction: the centre is a critical point of |q - c|
    }
    return s;
  }

  std::vector<Vec2> vertices_;
  Vec2 centre_ = Vec2::Zero();
  double radius_ = 0.0;
};

/// Which attractive well.
enum class WellKind { kParabolic, kConic, kCombined };
inline const char* toString(WellKind k) {
  switch (k) {
    case WellKind::kParabolic: return "parabolic";
    case WellKind::kConic: return "conic";
    case WellKind::kCombined: return "combined";
  }
  return "?";
}

/// An attractive well at `goal`: parabolic (gain K), conic (slope K) or combined (parabolic
/// with gain K inside `switch_distance`, conic with slope K * switch_distance outside).
class AttractiveWell : public Field {
 public:
  AttractiveWell(WellKind kind, const Vec2& goal, double gain, double switch_distance = 1.0)
      : kind_(kind), goal_(goal), K_(gain), ds_(switch_distance) {
    if (!std::isfinite(goal_.x()) || !std::isfinite(goal_.y()))
      throw std::invalid_argument("AttractiveWell.goal must be finite");
    if (!(K_ > 0.0) || !std::isfinite(K_))
      throw std::invalid_argument("AttractiveWell.gain must be a finite number > 0 (got " +
                                  std::to_string(K_) + ")");
    if (kind_ == WellKind::kCombined && (!(ds_ > 0.0) || !std::isfinite(ds_)))
      throw std::invalid_argument(
          "AttractiveWell.switch_distance must be a finite number > 0 [m] (got " +
          std::to_string(ds_) + ")");
  }
  WellKind kind() const { return kind_; }
  const Vec2& goal() const { return goal_; }

  FieldSample sample(const Vec2& q) const override {
    const Vec2 d = q - goal_;
    const double r = d.norm();
    FieldSample s;
    const bool parabolic =
        kind_ == WellKind::kParabolic || (kind_ == WellKind::kCombined && r <= ds_);
    if (parabolic) {
      s.value = 0.5 * K_ * r * r;
      s.gradient = K_ * d;
      s.hessian = K_ * Mat2::Identity();
      return s;
    }
    const double slope = kind_ == WellKind::kConic ? K_ : K_ * ds_;
    const double offset = kind_ == WellKind::kConic ? 0.0 : -0.5 * K_ * ds_ * ds_;
    s.value = slope * r + offset;
    if (r > 0.0) {
      const Vec2 u = d / r;
      s.gradient = slope * u;
      s.hessian = slope * (Mat2::Identity() - u * u.transpose()) / r;
    }
    return s;
  }

 private:
  WellKind kind_;
  Vec2 goal_;
  double K_, ds_;
};

/// Khatib's repulsion of one convex obstacle part, optionally GNRON-corrected (times rho_g^n).
class KhatibRepulsion : public Field {
 public:
  struct Options {
    double zeta = 1.0;          ///< gain zeta [m^2 for dimensionless U]
    double rho0 = 1.0;          ///< influence distance [m]; no repulsion beyond it
    double min_distance =
        1e-3;  ///< [m]; below it (and inside) the potential continues linearly in rho
    bool gnron = false;         ///< multiply by rho_goal^n (seed 001, Eq. 3.11)
    double n = 2.0;  ///< exponent of rho_goal when gnron (> 0; >= 2 keeps H finite at the goal)
    Vec2 goal = Vec2::Zero();   ///< the goal, used when gnron [m]
    void validate() const {
      if (!(zeta > 0.0) || !std::isfinite(zeta))
        throw std::invalid_argument("KhatibRepulsion::Options.zeta must be a finite number > 0");
      if (!(rho0 > 0.0) || !std::isfinite(rho0))
        throw std::invalid_argument(
            "KhatibRepulsion::Options.rho0 must be a finite distance > 0 [m]");
      if (!(min_distance > 0.0) || !(min_distance < rho0))
        throw std::invalid_argument(
            "KhatibRepulsion::Options.min_distance must be in (0, rho0) [m]");
      if (gnron && (!(n > 0.0) || !std::isfinite(n)))
        throw std::invalid_argument("KhatibRepulsion::Options.n must be a finite number > 0");
      if (gnron && (!std::isfinite(goal.x()) || !std::isfinite(goal.y())))
        throw std::invalid_argument("KhatibRepulsion::Options.goal must be finite");
    }
  };

  KhatibRepulsion(ConvexObstacle obstacle, const Options& options)
      : obs_(std::move(obstacle)), o_(options) {
    o_.validate();
  }
  const ConvexObstacle& obstacle() const { return obs_; }
  const Options& options() const { return o_; }

  FieldSample sample(const Vec2& q) const override {
    FieldSample s;
    const DistanceSample ds = obs_.distance(q);
    if (ds.distance >= o_.rho0) return s;
    // R(rho) = 1/2 zeta (1/rho - 1/rho0)^2 and its rho-derivatives, linear below min_distance.
    const double rm = o_.min_distance;
    double R, R1, R2;
    auto at = [&](double rho, double& v, double& d1, double& d2) {
      const double a = 1.0 / rho - 1.0 / o_.rho0;
      v = 0.5 * o_.zeta * a * a;
      d1 = -o_.zeta * a / (rho * rho);
      d2 = o_.zeta * (1.0 / (rho * rho * rho * rho) + 2.0 * a / (rho * rho * rho));
    };
    if (ds.distance >= rm) {
      at(ds.distance, R, R1, R2);
    } else {
      double v0, d10, d20;
      at(rm, v0, d10, d20);
      R = v0 + d10 * (ds.distance - rm);
      R1 = d10;
      R2 = 0.0;
    }
    const Vec2 gR = R1 * ds.gradient;
    const Mat2 HR = R2 * ds.gradient * ds.gradient.transpose() + R1 * ds.hessian;
    if (!o_.gnron) {
      s.value = R;
      s.gradient = gR;
      s.hessian = HR;
      return s;
    }
    // P(q) = rho_g^n ; grad P = n rho_g^(n-2) d ; H_P = n rho_g^(n-2) I + n (n-2) rho_g^(n-4) d d^T
    const Vec2 d = q - o_.goal;
    const double rg2 = d.squaredNorm();
    double P = 0.0;
    Vec2 gP = Vec2::Zero();
    Mat2 HP = Mat2::Zero();
    if (rg2 > 0.0) {
      const double rg = std::sqrt(rg2);
      P = std::pow(rg, o_.n);
      const double c1 = o_.n * std::pow(rg, o_.n - 2.0);
      gP = c1 * d;
      HP = c1 * Mat2::Identity() +
           o_.n * (o_.n - 2.0) * std::pow(rg, o_.n - 4.0) * d * d.transpose();
    } else if (o_.n == 2.0) {
      HP = 2.0 * Mat2::Identity();
    }
    s.value = R * P;
    s.gradient = gR * P + R * gP;
    s.hessian = HR * P + gR * gP.transpose() + gP * gR.transpose() + R * HP;
    return s;
  }

 private:
  ConvexObstacle obs_;
  Options o_;
};

/// Options of a whole APF: attractive well plus one Khatib term per obstacle part.
struct ApfOptions {
  WellKind well = WellKind::kCombined;
  double gain = 1.0;              ///< K [1/m^2] (parabolic) or slope [1/m] (conic)
  double switch_distance = 1.0;   ///< d* of the combined well [m]
  KhatibRepulsion::Options
      repulsion;  ///< zeta, rho0, min_distance, gnron, n (goal set by ApfField)
  /// The APF of seed 001's scenarios (harmonic_nav_steering's APF section and test_apf): the
  /// combined well (gain 1, d* 1 m) and Khatib repulsion with zeta 0.1, rho0 0.8 m, n 2, with
  /// or without the goal-distance factor.
  static ApfOptions seed001(bool gnron) {
    ApfOptions o;
    o.well = WellKind::kCombined;
    o.gain = 1.0;
    o.switch_distance = 1.0;
    o.repulsion.zeta = 0.1;
    o.repulsion.rho0 = 0.8;
    o.repulsion.gnron = gnron;
    o.repulsion.n = 2.0;
    return o;
  }
  void validate() const {
    if (!(gain > 0.0) || !std::isfinite(gain))
      throw std::invalid_argument("ApfOptions.gain must be a finite number > 0");
    if (well == WellKind::kCombined &&
        (!(switch_distance > 0.0) || !std::isfinite(switch_distance)))
      throw std::invalid_argument("ApfOptions.switch_distance must be a finite number > 0 [m]");
    KhatibRepulsion::Options r = repulsion;
    r.goal = Vec2::Zero();
    try {
      r.validate();
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(std::string("ApfOptions.repulsion: ") + e.what());
    }
  }
};

/// U = U_att + sum_k U_rep,k. Keeps the two parts apart for escapes that treat them differently
/// (the vortex field rotates only the repulsive gradient).
class ApfField : public Field {
 public:
  ApfField(const Vec2& goal, std::vector<ConvexObstacle> obstacles, const ApfOptions& options)
      : goal_(goal), obstacles_(std::move(obstacles)), o_(options) {
    o_.validate();
    attractive_ = std::make_shared<AttractiveWell>(o_.well, goal_, o_.gain, o_.switch_distance);
    auto rep = std::make_shared<SumField>();
    KhatibRepulsion::Options ro = o_.repulsion;
    ro.goal = goal_;
    for (const auto& ob : obstacles_) rep->add(std::make_shared<KhatibRepulsion>(ob, ro));
    repulsive_ = rep;
  }
  const Vec2& goal() const { return goal_; }
  const std::vector<ConvexObstacle>& obstacles() const { return obstacles_; }
  const ApfOptions& options() const { return o_; }
  const Field& attractive() const { return *attractive_; }
  const Field& repulsive() const { return *repulsive_; }

  /// Smallest signed distance from q to any obstacle part [m] (+inf without obstacles).
  double clearance(const Vec2& q) const {
    double d = std::numeric_limits<double>::infinity();
    for (const auto& ob : obstacles_) d = std::min(d, ob.distance(q).distance);
    return d;
  }

  FieldSample sample(const Vec2& q) const override {
    FieldSample a = attractive_->sample(q);
    const FieldSample r = repulsive_->sample(q);
    a.value += r.value;
    a.gradient += r.gradient;
    a.hessian += r.hessian;
    return a;
  }

 private:
  Vec2 goal_;
  std::vector<ConvexObstacle> obstacles_;
  ApfOptions o_;
  std::shared_ptr<AttractiveWell> attractive_;
  std::shared_ptr<SumField> repulsive_;
};

}  // namespace fields
}  // namespace harmonic_nav
