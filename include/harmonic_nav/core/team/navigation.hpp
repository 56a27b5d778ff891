// The per-mode navigation functions of a team robot (seed 002, Sec. 5-6) and the control law.
//
//   phi_i^X(q) = V_A^X(q_i) + O^X(q_i) + sum_{j != i} V_R(q_i, q_j)          (seed Eq. 3)
//
// built from the project's fields (fields/gaussian.hpp) as a fields::SumField:
//   V_A^X  Gaussian attractors of mode X: in Search the unsearched sector (or found target) the
//          robot goes to, in the transport modes the goal, for a helper the side of the big
//          target opposite its initiator. On a map with walls the attractor is put on the grid
//          shortest path to that point, `lookahead` metres ahead (a carrot), so that walls the
//          Gaussians do not model never hold a robot in a local minimum.
//   O^X    Gaussian repulsors of the known fixed obstacles (the discs in the KBase and the wall
//          points a short scan of the known map returns), sigma = obstacle radius + body radius
//          + margin, steepness C.
//   V_R    Gaussian repulsors of the teammates the robot senses, sigma = the two radii + margin.
// The law picks the unit direction: modified Newton (steering/modified_newton.hpp, the seed's
// Eq. 7-8, fixed step) or steepest descent (steering/steepest_descent.hpp) on the same phi.
// Header-only; standard library and Eigen only. ROS-free.
#pragma once

#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "harmonic_nav/core/error.hpp"
#include "harmonic_nav/core/fields/gaussian.hpp"
#include "harmonic_nav/core/steering/modified_newton.hpp"
#include "harmonic_nav/core/steering/steepest_descent.hpp"

namespace harmonic_nav {
namespace team {

enum class Law { kNewton, kSteepest };
inline const char* toString(Law l) {
  return l == Law::kNewton ? "newton" : "steepest";
}

/// Where the transport modes' attractor and wall part come from: the seed's Gaussians (the
/// goal attractor on the grid path, wall points as repulsors), or the project's harmonic
/// potential of the known map toward the goal (phi = -log u, harmonic/, fields/grid_field.hpp),
/// which has no local minimum among the walls. The search modes use the Gaussians either way;
/// found obstacles and teammates are Gaussian repulsors either way.
enum class FieldModel { kGaussian, kHarmonic };
inline const char* toString(FieldModel m) {
  return m == FieldModel::kGaussian ? "gaussian" : "harmonic";
}

struct NavigationOptions {
  Law law = Law::kNewton;
  FieldModel field_model = FieldModel::kGaussian;
  steering::ModifiedNewtonOptions newton;  ///< delta of the modified Newton law
  double attractor_sigma = 1.0;            ///< [m] sigma of the Gaussian attractors, > 0
  double lookahead = 1.0;                  ///< [m] carrot distance along the grid path, > 0
  double obstacle_margin = 0.12;           ///< [m] added to the repulsors' sigma, >= 0
  int obstacle_steepness = 2;              ///< C of the obstacle repulsors, 1..16
  double obstacle_weight = 1.0;            ///< weight of an obstacle repulsor, > 0
  double robot_margin = 0.15;              ///< [m] added to the robot repulsors' sigma, >= 0
  double robot_weight = 1.0;               ///< weight of a robot repulsor, > 0
  double range_factor = 2.5;  ///< repulsors farther than this * sigma are left out, > 1
  void validate() const {
    newton.validate();
    auto bad = [](const char* key, double v, const char* rule) {
      throw InputError("NavigationOptions", std::string("key '") + key + "'",
                       std::string(rule) + " (got " + std::to_string(v) + ")");
    };
    if (!(attractor_sigma > 0.0) || !std::isfinite(attractor_sigma))
      bad("attractor_sigma", attractor_sigma, "must be > 0");
    if (!(lookahead > 0.0) || !std::isfinite(lookahead)) bad("lookahead", lookahead, "must be > 0");
    if (!(obstacle_margin >= 0.0) || !std::isfinite(obstacle_margin))
      bad("obstacle_margin", obstacle_margin, "must be >= 0");
    if (obstacle_steepness < 1 || obstacle_steepness > 16)
      bad("obstacle_steepness", obstacle_steepness, "must be in 1..16");
    if (!(obstacle_weight > 0.0) || !std::isfinite(obstacle_weight))
      bad("obstacle_weight", obstacle_weight, "must be > 0");
    if (!(robot_margin >= 0.0) || !std::isfinite(robot_margin))
      bad("robot_margin", robot_margin, "must be >= 0");
    if (!(robot_weight > 0.0) || !std::isfinite(robot_weight))
      bad("robot_weight", robot_weight, "must be > 0");
    if (!(range_factor > 1.0) || !std::isfinite(range_factor))
      bad("range_factor", range_factor, "must be > 1");
  }
};

/// A disc that repels: centre and radius [m].
struct Repulsor {
  Vec2 centre = Vec2::Zero();
  double radius = 0.0;
};

/// What the navigation function of one robot (or bonded pair) in one mode is made of.
struct NavigationInput {
  Vec2 position = Vec2::Zero();     ///< q_i: the robot, or the centre of a bonded pair
  double body_radius = 0.1;         ///< [m] of the robot or the pair
  bool has_attractor = false;       ///< false: only the repulsors (e.g. an idle robot)
  Vec2 attractor = Vec2::Zero();    ///< the mode's attractor (the carrot)
  std::vector<Repulsor> obstacles;  ///< known fixed obstacles and wall points
  std::vector<Repulsor> robots;     ///< sensed teammates (their body radius)
};

/// phi_i^X as a sum of the project's Gaussian fields (seed Eq. 3).
inline fields::SumField navigationFunction(const NavigationInput& in, const NavigationOptions& o) {
  fields::SumField phi;
  if (in.has_attractor)
    phi.add(std::make_shared<fields::GaussianAttractor>(in.attractor, o.attractor_sigma));
  for (const Repulsor& r : in.obstacles) {
    const double sigma = r.radius + in.body_radius + o.obstacle_margin;
    if ((r.centre - in.position).norm() > o.range_factor * sigma) continue;
    phi.add(std::make_shared<fields::GaussianRepulsor>(r.centre, sigma, o.obstacle_steepness),
            o.obstacle_weight);
  }
  for (const Repulsor& r : in.robots) {
    const double sigma = r.radius + in.body_radius + o.robot_margin;
    if ((r.centre - in.position).norm() > o.range_factor * sigma) continue;
    phi.add(std::make_shared<fields::GaussianRepulsor>(r.centre, sigma, 1), o.robot_weight);
  }
  return phi;
}

/// The unit direction of the control law at q (zero on a flat field).
inline Vec2 lawDirection(const fields::Field& phi, const Vec2& q, const NavigationOptions& o) {
  const fields::FieldSample s = phi.sample(q);
  return o.law == Law::kNewton ? steering::modifiedNewtonDirection(s.gradient, s.hessian, o.newton)
                               : steering::steepestDescentDirection(s.gradient);
}

}  // namespace team
}  // namespace harmonic_nav
