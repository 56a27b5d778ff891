// The headless swarm simulator (include/harmonic_nav/core/swarm/simulator.hpp).
#include "harmonic_nav/core/swarm/simulator.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <numeric>
#include <sstream>
#include <utility>

#include "harmonic_nav/core/error.hpp"
#include "harmonic_nav/core/geometry.hpp"
#include "harmonic_nav/core/sim/footprint.hpp"
#include "harmonic_nav/core/sim/raycast.hpp"

namespace harmonic_nav {
namespace swarm {

namespace {

Vec2 rotate(const Vec2& v, double yaw) {
  const double c = std::cos(yaw), s = std::sin(yaw);
  return Vec2(c * v.x() - s * v.y(), s * v.x() + c * v.y());
}

int findRoot(std::vector<int>& parent, int i) {
  while (parent[static_cast<std::size_t>(i)] != i) {
    parent[static_cast<std::size_t>(i)] =
        parent[static_cast<std::size_t>(parent[static_cast<std::size_t>(i)])];
    i = parent[static_cast<std::size_t>(i)];
  }
  return i;
}

}  // namespace

const char* toString(SimStatus s) {
  switch (s) {
    case SimStatus::kReached:
      return "reached";
    case SimStatus::kIncomplete:
      return "incomplete";
    case SimStatus::kCollision:
      return "collision";
  }
  return "?";
}

double SimOptions::goalRadius() const {
  return goal_radius > 0.0 ? goal_radius
                           : robot.spacing * (1.5 + 0.55 * std::sqrt(static_cast<double>(robots)));
}

KinematicsOptions SimOptions::kinematics() const {
  KinematicsOptions k;
  k.model = DriveModel::kHolonomic;
  k.max_vel_x = k.max_vel_y = robot.max_speed;
  k.min_vel_x = -robot.max_speed;
  k.max_vel_theta = 1.0;
  // Point-mass robots as in the seed: any commanded speed is reached within one period.
  k.acc_lim_x = k.acc_lim_y = 1.001 * robot.max_speed / robot.dt;
  k.acc_lim_theta = 1.0 / robot.dt;
  return k;
}

void SimOptions::validate() const {
  robot.validate();
  auto bad = [](const char* key, double v, const char* rule) {
    throw InputError("SimOptions", std::string("key '") + key + "'",
                     std::string(rule) + " (got " + std::to_string(v) + ")");
  };
  if (robots < 1) bad("robots", robots, "must be >= 1");
  if (!(time_limit > 0.0) || !std::isfinite(time_limit))
    bad("time_limit", time_limit, "must be > 0");
  if (!(goal_sensing > 0.0) || goal_sensing > 1.0)
    bad("goal_sensing", goal_sensing, "must be in (0, 1]");
  if (beams < 8) bad("beams", beams, "must be >= 8");
  if (!(goal_detect_factor >= 0.0) || !std::isfinite(goal_detect_factor))
    bad("goal_detect_factor", goal_detect_factor, "must be >= 0");
  if (!(start_jitter >= 0.0) || start_jitter > 0.3)
    bad("start_jitter", start_jitter, "must be in [0, 0.3]");
  if (!(goal_radius >= 0.0) || !std::isfinite(goal_radius))
    bad("goal_radius", goal_radius, "must be >= 0");
  if (!(settle_time >= 0.0) || !std::isfinite(settle_time))
    bad("settle_time", settle_time, "must be >= 0");
}

std::string SimResult::summary() const {
  std::ostringstream s;
  s << toString(status) << ": " << reached << "/" << robots << " reached, " << trapped
    << " trapped, " << collisions << " collisions, min separation " << min_separation
    << " m, spacing error " << spacing_error << " m, groups max " << groups_max << ", " << time
    << " s";
  return s.str();
}

Simulator::Simulator(Scenario scenario, SimOptions options)
    : scenario_(std::move(scenario)), options_(std::move(options)) {
  options_.validate();
  if (scenario_.map.info().empty()) throw InputError(scenario_.name, "map", "the map is empty");
  placeInitial();
}

void Simulator::placeInitial() {
  const double du = options_.robot.spacing;
  std::mt19937 rng(options_.seed);
  std::uniform_real_distribution<double> jitter(-options_.start_jitter * du,
                                                options_.start_jitter * du);
  std::uniform_real_distribution<double> heading(-kPi, kPi);
  // Hexagonal lattice points around the start, nearest first.
  std::vector<Vec2> lattice;
  const int half = static_cast<int>(std::ceil(std::sqrt(static_cast<double>(options_.robots)))) + 6;
  for (int j = -half; j <= half; ++j)
    for (int i = -half; i <= half; ++i)
      lattice.emplace_back(scenario_.start +
                           du * Vec2(i + 0.5 * (std::abs(j) % 2), j * std::sqrt(3.0) / 2.0));
  std::stable_sort(lattice.begin(), lattice.end(), [&](const Vec2& a, const Vec2& b) {
    return (a - scenario_.start).squaredNorm() < (b - scenario_.start).squaredNorm();
  });
  sim::Footprint clearance;
  clearance.radius = options_.robot.robot_radius + 0.15 * du;
  std::vector<Pose2D> poses;
  for (const Vec2& q : lattice) {
    if (static_cast<int>(poses.size()) == options_.robots) break;
    const Vec2 p = q + Vec2(jitter(rng), jitter(rng));
    const Pose2D pose{p.x(), p.y(), heading(rng)};
    if (!sim::checkCollision(scenario_.map, clearance, pose).collides()) poses.push_back(pose);
  }
  if (static_cast<int>(poses.size()) < options_.robots)
    throw InputError(scenario_.name, "start",
                     "no room for " + std::to_string(options_.robots) + " robots around the start");
  std::vector<int> order(poses.size());
  std::iota(order.begin(), order.end(), 0);
  std::shuffle(order.begin(), order.end(), rng);
  const int sensors =
      std::max(1, static_cast<int>(std::lround(options_.goal_sensing * options_.robots)));
  std::vector<bool> senses(poses.size(), false);
  for (int k = 0; k < sensors && k < static_cast<int>(order.size()); ++k)
    senses[static_cast<std::size_t>(order[static_cast<std::size_t>(k)])] = true;
  setRobots(poses, senses);
}

void Simulator::setRobots(const std::vector<Pose2D>& poses, const std::vector<bool>& senses_goal) {
  robots_.assign(poses.size(), RobotState());
  for (std::size_t i = 0; i < poses.size(); ++i) {
    robots_[i].pose = poses[i];
    robots_[i].senses_goal = i < senses_goal.size() && senses_goal[i];
    robots_[i].still_anchor = Vec2(poses[i].x, poses[i].y);
  }
  options_.robots = static_cast<int>(poses.size());
  trajectories_.assign(poses.size(), {});
  if (options_.record)
    for (std::size_t i = 0; i < poses.size(); ++i)
      trajectories_[i].emplace_back(poses[i].x, poses[i].y);
  pair_contact_.assign(poses.size() * poses.size(), 0);
  time_ = 0.0;
  steps_ = collisions_ = traps_ = 0;
  groups_max_ = groups();
  min_separation_ = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < poses.size(); ++i)
    for (std::size_t j = i + 1; j < poses.size(); ++j)
      min_separation_ =
          std::min(min_separation_, std::hypot(poses[i].x - poses[j].x, poses[i].y - poses[j].y));
  all_reached_since_ = -1.0;
}

Perception Simulator::sense(std::size_t i) const {
  Perception s;
  const RobotState& r = robots_[i];
  const Vec2 p(r.pose.x, r.pose.y);
  const double sb = options_.robot.sensingBoundary();
  for (std::size_t j = 0; j < robots_.size(); ++j) {
    if (j == i) continue;
    const Vec2 d = Vec2(robots_[j].pose.x, robots_[j].pose.y) - p;
    if (d.norm() > sb) continue;
    SensedNeighbour n;
    n.position = rotate(d, -r.pose.yaw);
    n.velocity = rotate(robots_[j].velocity, -r.pose.yaw);
    s.neighbours.push_back(n);
  }
  sim::LaserOptions laser;
  const int n = options_.beams;
  laser.num_beams = n;
  laser.angle_min = -kPi;
  laser.angle_max = -kPi + 2.0 * kPi * (n - 1) / n;
  laser.range_min = 0.0;
  laser.range_max = sb;
  const sim::ScanResult scan = sim::simulateScan(scenario_.map, r.pose, laser);
  s.ranges.assign(scan.ranges.begin(), scan.ranges.end());
  const double detect = options_.goalRadius() + options_.goal_detect_factor * sb;
  if (r.senses_goal || (scenario_.goal - p).norm() <= detect) {
    s.goal_sensed = true;
    s.goal = rotate(scenario_.goal - p, -r.pose.yaw);
  }
  s.odometry = rotate(r.velocity, -r.pose.yaw);
  return s;
}

int Simulator::groups() const {
  const std::size_t n = robots_.size();
  std::vector<int> parent(n);
  std::iota(parent.begin(), parent.end(), 0);
  const double link = 2.0 * options_.robot.spacing;
  int count = static_cast<int>(n);
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = i + 1; j < n; ++j) {
      if (std::hypot(robots_[i].pose.x - robots_[j].pose.x, robots_[i].pose.y - robots_[j].pose.y) >
          link)
        continue;
      const int a = findRoot(parent, static_cast<int>(i)),
                b = findRoot(parent, static_cast<int>(j));
      if (a != b) parent[static_cast<std::size_t>(a)] = b, --count;
    }
  return count;
}

void Simulator::step() {
  const std::size_t n = robots_.size();
  std::vector<Twist2D> commands(n);
  for (std::size_t i = 0; i < n; ++i) {
    ControlOutput out = control(options_.robot, sense(i), robots_[i].memory);
    robots_[i].memory = std::move(out.memory);
    robots_[i].mode = out.mode;
    if (out.trapped_now) ++traps_;
    commands[i] = out.twist;
  }
  apply(commands);
}

void Simulator::apply(const std::vector<Twist2D>& commands) {
  const double dt = options_.robot.dt;
  const std::size_t n = robots_.size();
  const KinematicsOptions kin = options_.kinematics();
  sim::Footprint fp;
  fp.radius = options_.robot.robot_radius;
  for (std::size_t i = 0; i < n; ++i) {
    RobotState& r = robots_[i];
    const Twist2D cmd = i < commands.size() ? commands[i] : Twist2D();
    const Twist2D tw = limitTwist(cmd, r.twist, kin, dt);
    const Pose2D next = integrate(r.pose, tw, dt);
    if (sim::checkCollision(scenario_.map, fp, next).collides()) {
      if (!r.in_contact) ++collisions_;
      r.in_contact = true;
      r.velocity = Vec2::Zero();
      r.twist = Twist2D();
    } else {
      r.in_contact = false;
      r.velocity = Vec2(next.x - r.pose.x, next.y - r.pose.y) / dt;
      r.pose = next;
      r.twist = tw;
    }
  }
  ++steps_;
  time_ = steps_ * dt;  // not a running sum: no drift
  const double contact = 2.0 * options_.robot.robot_radius;
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = i + 1; j < n; ++j) {
      const double d =
          std::hypot(robots_[i].pose.x - robots_[j].pose.x, robots_[i].pose.y - robots_[j].pose.y);
      min_separation_ = std::min(min_separation_, d);
      std::uint8_t& c = pair_contact_[i * n + j];
      if (d < contact && !c) ++collisions_;
      c = d < contact ? 1 : 0;
    }
  groups_max_ = std::max(groups_max_, groups());
  const double rg = options_.goalRadius(), du = options_.robot.spacing;
  bool all = true;
  for (std::size_t i = 0; i < n; ++i) {
    RobotState& r = robots_[i];
    const Vec2 p(r.pose.x, r.pose.y);
    if (options_.record) trajectories_[i].push_back(p);
    if ((p - r.still_anchor).norm() > 0.5 * du) r.still_anchor = p, r.still_since = time_;
    if ((p - scenario_.goal).norm() > rg) all = false;
  }
  if (!all)
    all_reached_since_ = -1.0;
  else if (all_reached_since_ < 0.0)
    all_reached_since_ = time_;
}

bool Simulator::done() const {
  return time_ >= options_.time_limit - 1e-9 ||
         (all_reached_since_ >= 0.0 && time_ - all_reached_since_ >= options_.settle_time - 1e-9);
}

SimResult Simulator::result() const {
  return finish(0.0);
}

SimResult Simulator::run() {
  const auto t0 = std::chrono::steady_clock::now();
  while (time_ < options_.time_limit - 1e-9) {
    step();
    if (all_reached_since_ >= 0.0 && time_ - all_reached_since_ >= options_.settle_time - 1e-9)
      break;
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return finish(wall);
}

SimResult Simulator::finish(double wall) const {
  SimResult res;
  const std::size_t n = robots_.size();
  const double rg = options_.goalRadius(), du = options_.robot.spacing;
  res.robots = static_cast<int>(n);
  std::vector<bool> in_goal(n, false);
  for (std::size_t i = 0; i < n; ++i) {
    const Vec2 p(robots_[i].pose.x, robots_[i].pose.y);
    in_goal[i] = (p - scenario_.goal).norm() <= rg;
    if (in_goal[i]) {
      ++res.reached;
      continue;
    }
    bool trapped = false;
    if (!scenario_.dead_ends.empty()) {
      for (const Box& b : scenario_.dead_ends) trapped = trapped || b.contains(p);
    } else {
      trapped = time_ - robots_[i].still_since >= 10.0;
    }
    if (trapped) ++res.trapped;
  }
  double sum = 0.0;
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = i + 1; j < n; ++j) {
      if (!in_goal[i] || !in_goal[j]) continue;
      const double d =
          std::hypot(robots_[i].pose.x - robots_[j].pose.x, robots_[i].pose.y - robots_[j].pose.y);
      if (d < 1.5 * du) sum += std::abs(d - du), ++res.neighbour_pairs;
    }
  res.spacing_error = res.neighbour_pairs > 0 ? sum / res.neighbour_pairs : 0.0;
  res.collisions = collisions_;
  res.min_separation = std::isfinite(min_separation_) ? min_separation_ : 0.0;
  res.groups_max = groups_max_;
  res.traps = traps_;
  res.time = all_reached_since_ >= 0.0 ? all_reached_since_ : time_;
  res.steps = steps_;
  res.wall_seconds = wall;
  res.trajectories = trajectories_;
  res.status = collisions_ > 0             ? SimStatus::kCollision
               : res.reached == res.robots ? SimStatus::kReached
                                           : SimStatus::kIncomplete;
  return res;
}

SimResult runSwarm(const Scenario& scenario, const SimOptions& options) {
  return Simulator(scenario, options).run();
}

}  // namespace swarm
}  // namespace harmonic_nav
