// The swarm controller (include/harmonic_nav/core/swarm/controller.hpp): one robot, one step.
#include "harmonic_nav/core/swarm/controller.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "harmonic_nav/core/error.hpp"
#include "harmonic_nav/core/geometry.hpp"

namespace harmonic_nav {
namespace swarm {

namespace {

void require(bool ok, const char* key, double value, const char* rule) {
  if (!ok)
    throw InputError("SwarmOptions", std::string("key '") + key + "'",
                     std::string(rule) + " (got " + std::to_string(value) + ")");
}

double angleBetween(const Vec2& a, const Vec2& b) {
  return std::abs(wrapAngle(std::atan2(b.y(), b.x()) - std::atan2(a.y(), a.x())));
}

Vec2 unit(const Vec2& v) {
  const double n = v.norm();
  return n > 1e-12 ? Vec2(v / n) : Vec2(Vec2::Zero());
}

struct Beam {
  double angle;  // own frame
  double range;  // capped at SB (SB: free)
  bool free;
  Vec2 dir;
  Vec2 point() const { return range * dir; }
};

/// True when `dir` points at a remembered dead-end mark: into the cone that a disc of radius
/// dead_end_radius * SB around the mark subtends (at least dead_end_angle / 4 wide).
bool towardDeadEnd(const SwarmOptions& o, const std::vector<Vec2>& dead_ends, const Vec2& dir) {
  const double r = o.dead_end_radius * o.sensingBoundary();
  for (const Vec2& d : dead_ends) {
    const double dist = d.norm();
    const double cone =
        dist <= r ? o.dead_end_angle : std::max(std::asin(r / dist), 0.25 * o.dead_end_angle);
    if (dist < 1e-6 || angleBetween(dir, d) < cone) return true;
  }
  return false;
}

/// The passageways s_j inside the half-plane around `axis` (A_T, or Af) as runs of free beams;
/// returns the direction of the favourite vector f_jmax = max w_j / d_j, or zero when none is
/// wide enough. Bounds of a run are the neighbouring hits, or the area's edge at SB (w_j is
/// then shortened, as the seed says).
Vec2 favouriteDirection(const SwarmOptions& o, const std::vector<Beam>& beams, const Vec2& axis,
                        const std::vector<Vec2>& bars, double* best_f = nullptr) {
  const double sb = o.sensingBoundary();
  const double axis_angle = std::atan2(axis.y(), axis.x());
  // Beams of the area, ordered by their angle relative to the axis, from -pi/2 to pi/2.
  std::vector<std::pair<double, const Beam*>> area;
  for (const Beam& b : beams) {
    const double rel = wrapAngle(b.angle - axis_angle);
    if (std::abs(rel) <= 0.5 * kPi + 1e-9) area.emplace_back(rel, &b);
  }
  std::sort(area.begin(), area.end(),
            [](const auto& a, const auto& b) { return a.first < b.first; });
  // A beam toward a known dead end is no way: it ends a run like a hit does.
  std::vector<char> open(area.size());
  for (std::size_t k = 0; k < area.size(); ++k)
    open[k] = area[k].second->free && !towardDeadEnd(o, bars, area[k].second->dir);
  auto edge = [&](double rel) {
    const double a = axis_angle + rel;
    return Vec2(sb * std::cos(a), sb * std::sin(a));
  };
  const double min_width =
      std::max(2.0 * (o.robot_radius + o.safety_margin) + 0.1, 0.5 * o.spacing);
  Vec2 best = Vec2::Zero();
  double best_value = 0.0;
  std::size_t i = 0;
  while (i < area.size()) {
    if (!open[i]) {
      ++i;
      continue;
    }
    std::size_t j = i;
    while (j + 1 < area.size() && open[j + 1]) ++j;
    const Vec2 lo = i > 0 ? area[i - 1].second->point() : edge(-0.5 * kPi);
    const Vec2 hi = j + 1 < area.size() ? area[j + 1].second->point() : edge(0.5 * kPi);
    const double w = (hi - lo).norm();
    // The way through: the middle beam of the run (the chord's centre can lie behind an
    // obstacle's corner); d_j is the distance to the chord's centre.
    const Vec2 dir = area[(i + j) / 2].second->dir;
    const double d = std::max(0.5 * (hi + lo).norm(), 1e-3);
    if (w >= min_width) {
      const double f = w / d;
      if (f > best_value) {
        best_value = f;
        best = dir;
      }
    }
    i = j + 1;
  }
  if (best_f) *best_f = best_value;
  return best;
}

/// An obstacle inside the corridor of width d_u along `dir` within SB.
bool corridorBlocked(const SwarmOptions& o, const std::vector<Beam>& beams, const Vec2& dir) {
  const double half = o.robot_radius + 0.5 * o.spacing;
  for (const Beam& b : beams) {
    if (b.free) continue;
    const Vec2 p = b.point();
    const double along = p.dot(dir);
    if (along <= 0.0) continue;
    const double lateral = std::abs(dir.x() * p.y() - dir.y() * p.x());
    if (lateral < half) return true;
  }
  return false;
}

/// The way along the robot's course: the long-term heading, turned back toward the course line
/// (through `course` along the heading) by up to 45 degrees when the robot is off it.
Vec2 courseDirection(const RobotMemory& m, double du) {
  const Vec2 h = unit(m.heading);
  if (!m.course_fixed) return h;
  const Vec2 c = m.course;
  const Vec2 perp = c - c.dot(h) * h;  // from the robot to the line, across the heading
  // Up to 45 degrees back to the line; a search's new line, up to 60.
  const double steep = m.sweeps > 0 ? std::sqrt(3.0) : 1.0;
  return unit(h + steep * std::min(1.0, perp.norm() / (2.0 * du)) * unit(perp));
}

}  // namespace

void SwarmOptions::validate() const {
  auto fin = [](double v) { return std::isfinite(v); };
  require(fin(spacing) && spacing > 0.0, "spacing", spacing, "must be finite and > 0");
  require(fin(sensing_factor) && sensing_factor > 1.0, "sensing_factor", sensing_factor,
          "must be > 1");
  require(fin(robot_radius) && robot_radius > 0.0 && robot_radius < 0.5 * spacing, "robot_radius",
          robot_radius, "must be > 0 and < spacing / 2");
  require(fin(travel_speed) && travel_speed > 0.0, "travel_speed", travel_speed, "must be > 0");
  require(fin(max_speed) && max_speed >= travel_speed, "max_speed", max_speed,
          "must be >= travel_speed");
  require(fin(gain) && gain > 0.0, "gain", gain, "must be > 0");
  require(fin(virtual_factor) && virtual_factor > 0.0, "virtual_factor", virtual_factor,
          "must be > 0");
  require(fin(safety_margin) && safety_margin >= 0.0, "safety_margin", safety_margin,
          "must be >= 0");
  require(fin(dt) && dt > 0.0, "dt", dt, "must be > 0");
  require(fin(goal_slow_factor) && goal_slow_factor > 0.0, "goal_slow_factor", goal_slow_factor,
          "must be > 0");
  require(stall_steps >= 1, "stall_steps", stall_steps, "must be >= 1");
  require(fin(stall_speed) && stall_speed > 0.0, "stall_speed", stall_speed, "must be > 0");
  require(fin(escape_time) && escape_time > 0.0, "escape_time", escape_time, "must be > 0");
  require(fin(dead_end_angle) && dead_end_angle > 0.0 && dead_end_angle < kPi, "dead_end_angle",
          dead_end_angle, "must be in (0, pi)");
  require(fin(dead_end_range_factor) && dead_end_range_factor >= 1.0, "dead_end_range_factor",
          dead_end_range_factor, "must be >= 1");
  require(fin(dead_end_radius) && dead_end_radius > 0.0, "dead_end_radius", dead_end_radius,
          "must be > 0");
  require(fin(lost_time) && lost_time > 0.0, "lost_time", lost_time, "must be > 0");
  require(max_dead_ends >= 1, "max_dead_ends", max_dead_ends, "must be >= 1");
  require(fin(search_distance) && search_distance > 0.0, "search_distance", search_distance,
          "must be > 0");
  require(fin(search_offset) && search_offset > 0.0, "search_offset", search_offset, "must be > 0");
  require(fin(stray_time) && stray_time >= 0.0, "stray_time", stray_time, "must be >= 0");
  require(fin(stray_duration) && stray_duration > 0.0, "stray_duration", stray_duration,
          "must be > 0");
}

double Perception::beamAngle(std::size_t k, std::size_t n) {
  return -kPi + 2.0 * kPi * static_cast<double>(k) / static_cast<double>(n);
}

const char* toString(Mode m) {
  switch (m) {
    case Mode::kHold:
      return "hold";
    case Mode::kMaintain:
      return "maintain";
    case Mode::kPartition:
      return "partition";
    case Mode::kUnify:
      return "unify";
    case Mode::kEscape:
      return "escape";
    case Mode::kAtGoal:
      return "at_goal";
  }
  return "?";
}

Vec2 trianglePoint(const Vec2& a, const Vec2& b, double d, const Vec2& toward) {
  const Vec2 ab = b - a;
  const double len = ab.norm();
  if (len > 2.0 * d || len < 1e-9) {
    const Vec2 u = unit(toward - a);
    return a + d * (u.norm() > 0.0 ? u : Vec2(1.0, 0.0));
  }
  const Vec2 m = 0.5 * (a + b);
  const double h = std::sqrt(std::max(0.0, d * d - 0.25 * len * len));
  const Vec2 n(-ab.y() / len, ab.x() / len);
  const Vec2 p1 = m + h * n, p2 = m - h * n;
  return (p1 - toward).squaredNorm() <= (p2 - toward).squaredNorm() ? p1 : p2;
}

ControlOutput control(const SwarmOptions& o, const Perception& s, const RobotMemory& memory) {
  ControlOutput out;
  RobotMemory mem = memory;
  const double sb = o.sensingBoundary(), du = o.spacing, dt = o.dt;
  const Vec2 odo = s.odometry.allFinite() ? s.odometry : Vec2(Vec2::Zero());

  // --- memory: dead-reckon the dead ends, smooth the odometry --------------------------------
  for (Vec2& d : mem.dead_ends) d -= odo * dt;
  mem.course -= odo * dt;
  mem.home -= odo * dt;
  mem.dead_ends.erase(
      std::remove_if(mem.dead_ends.begin(), mem.dead_ends.end(),
                     [&](const Vec2& d) { return d.norm() > o.dead_end_range_factor * sb; }),
      mem.dead_ends.end());
  mem.smoothed_velocity = 0.95 * mem.smoothed_velocity + 0.05 * odo;  // ~2 s at dt = 0.1

  // --- the scan, cut at SB -------------------------------------------------------------------
  std::vector<Beam> beams;
  beams.reserve(s.ranges.size());
  double nearest_range = std::numeric_limits<double>::infinity();
  Vec2 nearest_dir = Vec2::Zero();
  for (std::size_t k = 0; k < s.ranges.size(); ++k) {
    Beam b;
    b.angle = Perception::beamAngle(k, s.ranges.size());
    b.dir = Vec2(std::cos(b.angle), std::sin(b.angle));
    const double r = s.ranges[k];
    b.free = !(r < sb);  // +inf, NaN and anything at or beyond SB
    b.range = b.free ? sb : std::max(0.0, r);
    if (!b.free && b.range < nearest_range) nearest_range = b.range, nearest_dir = b.dir;
    beams.push_back(b);
  }
  const bool obstacle_near = std::isfinite(nearest_range);
  // A mark the robot stands near with no wall within SB is no dead end (a queue, or the trail
  // of an escape in the open): forget it.
  if (!obstacle_near && !(o.escape && mem.escape_left > 0.0))
    mem.dead_ends.erase(
        std::remove_if(mem.dead_ends.begin(), mem.dead_ends.end(),
                       [&](const Vec2& d) { return d.norm() < o.dead_end_radius * sb; }),
        mem.dead_ends.end());
  const std::vector<Vec2>& bars = o.escape ? mem.dead_ends : std::vector<Vec2>();

  // Neighbours that count: with escape, those near a known dead end are left out (they are
  // trapped ones this robot has already left).
  std::vector<int> cand;
  for (std::size_t j = 0; j < s.neighbours.size(); ++j) {
    const Vec2& p = s.neighbours[j].position;
    if (!p.allFinite() || p.norm() > sb || p.norm() < 1e-9) continue;
    bool near_dead_end = false;
    for (const Vec2& d : bars)
      if ((p - d).norm() < 0.8 * sb) near_dead_end = true;
    if (!near_dead_end) cand.push_back(static_cast<int>(j));
  }

  // --- traveling direction T_i ---------------------------------------------------------------
  Vec2 T = Vec2::Zero();
  double speed = 0.0;
  bool at_goal = false;
  bool on_course = false;  // T is the robot's own course (a lost follower)
  bool straying = false;   // a lost robot leaving its resting group (no triangle pull)
  const bool escaping = o.escape && mem.escape_left > 0.0;
  if (escaping) {
    // Steer out along the freest beam within 60 degrees of the escape direction.
    double best = -1.0;
    Vec2 dir = mem.escape_dir;
    for (const Beam& b : beams)
      if (angleBetween(b.dir, mem.escape_dir) < kPi / 3.0) {
        const double score = b.range + 0.3 * b.dir.dot(mem.escape_dir);
        if (score > best) best = score, dir = b.dir;
      }
    mem.escape_dir = unit(0.7 * mem.escape_dir + 0.3 * dir);
    T = mem.escape_dir;
    speed = o.travel_speed;
    // The way out is part of the dead end: drop a dead-end mark every second while escaping.
    mem.escape_elapsed += dt;
    if (mem.escape_elapsed - mem.last_mark >= 1.0 - 1e-9) {
      mem.dead_ends.push_back(Vec2::Zero());
      mem.last_mark = mem.escape_elapsed;
    }
    mem.escape_left -= dt;
    // Escape lasts escape_time, then until a way toward the robot's wish opens that is not
    // the dead end (or 4 x escape_time).
    const Vec2 aim = s.goal_sensed && s.goal.norm() > 1e-9 ? Vec2(unit(s.goal))
                     : mem.heading.norm() > 0.2            ? courseDirection(mem, du)
                                                           : mem.travel;
    if (mem.escape_left <= 0.0 && mem.escape_elapsed < 4.0 * o.escape_time && aim.norm() > 0.0) {
      const Vec2 way = favouriteDirection(o, beams, aim, mem.dead_ends);
      if (way.norm() == 0.0 || corridorBlocked(o, beams, way))
        mem.escape_left = dt;  // one more step
      else
        mem.travel = way;  // out: go on that way (a follower's heading until it meets a group)
    }
    out.mode = Mode::kEscape;
  } else if (s.goal_sensed && s.goal.allFinite() && s.goal.norm() > 1e-9) {
    // Toward the goal, slowing within goal_slow_factor * d_u and stopping at d_u from it (the
    // goal sensors ring the goal; the others gather around them).
    T = unit(s.goal);
    const double g = s.goal.norm();
    speed = o.travel_speed * std::clamp((g - du) / (o.goal_slow_factor * du), 0.0, 1.0);
    at_goal = g < (1.0 + o.goal_slow_factor) * du;
    out.mode = at_goal ? Mode::kAtGoal : Mode::kMaintain;
  } else {
    // Follow the neighbours moving ahead: their mean motion.
    Vec2 mean = Vec2::Zero();
    for (int j : cand) mean += s.neighbours[static_cast<std::size_t>(j)].velocity;
    if (!cand.empty()) mean /= static_cast<double>(cand.size());
    // Damped (0.85), so that a group of followers alone comes to rest. A lost robot (alone,
    // out of a dead end, or idle for lost_time) follows only a group that moves with purpose
    // (faster than its own course speed), so that lost ones do not hold each other up.
    const bool lost = cand.empty() || mem.traps > 0 || mem.idle >= o.lost_time;
    const double follow_min = (lost ? 0.75 : 0.2) * o.travel_speed;
    // A lost robot at rest in the open (no goal, no wall within SB: not trapped) for
    // stray_time is held by its resting group as a trapped one is by walls: it strays, along
    // its own course for stray_duration, without the group's triangle pull.
    straying = lost && mem.stray_left > 0.0;
    // A searching robot follows nobody: two lost ones each following the other's motion
    // chased each other in front of a wall.
    const bool follows = mean.norm() > follow_min && !(lost && mem.sweeps > 0) && !straying;
    if (follows) {
      T = unit(mean);
      speed = std::min(0.85 * mean.norm(), o.travel_speed);
    } else if (lost && (mem.heading.norm() > 0.2 || mem.travel.norm() > 0.0)) {
      // Alone, out of a dead end, or lost (no goal and nobody moving for lost_time): keep on,
      // slowly, the way the swarm was going (the long-term heading) until a moving group or
      // the goal is met.
      T = mem.heading.norm() > 0.2 ? courseDirection(mem, du) : mem.travel;
      speed = o.travel_speed;
      on_course = true;
    }
    mem.progress = lost ? mem.progress + dt * odo.dot(unit(mem.heading)) : 0.0;
    // The search: lost, search_distance * SB on along its course since, and the course runs
    // into a wall across it that is no known dead end: the robot has gone past what it was
    // looking for. It turns back along a
    // line search_offset * SB to one side (the first time toward the line of its course through
    // where it started, else the freer side), and keeps that side at the next wall
    // (boustrophedon) unless a wall is there.
    if (on_course && mem.progress >= o.search_distance * sb && mem.heading.norm() > 0.2) {
      const Vec2 h = unit(mem.heading);
      const Vec2 left(-h.y(), h.x());
      // Across: no way around it within 60 degrees of the course (partition gets the robot
      // round an obstacle; a wall whose ends are out of sight is the end of the course).
      const Vec2 round = favouriteDirection(o, beams, h, bars);
      const bool across = corridorBlocked(o, beams, h) &&
                          (round.norm() == 0.0 || angleBetween(round, h) > kPi / 3.0);
      // Walls on both sides make it a passageway's closed end: escape's business.
      const bool passage = corridorBlocked(o, beams, left) && corridorBlocked(o, beams, -left);
      // A line back toward where the robot started ends without a wall: the swarm set off
      // from there toward the goal, so the search stays in the far part of the room.
      const bool homeward = mem.sweeps > 0 && mem.home.dot(h) > 0.0;
      if ((across || homeward) && !passage && !towardDeadEnd(o, bars, h)) {
        Vec2 side = mem.sweep_side - mem.sweep_side.dot(h) * h;
        if (side.norm() < 0.5) {
          const Vec2 off = mem.home - mem.home.dot(h) * h;
          double free_left = 0.0;  // range-weighted openness of the left minus the right
          for (const Beam& b : beams) free_left += b.range * b.dir.dot(left);
          side = off.norm() > 0.5 * du     ? Vec2(unit(off))
                 : free_left >= -1e-6 * sb ? left
                                           : Vec2(-left);
        }
        side = unit(side);
        if (corridorBlocked(o, beams, side)) side = -side;
        mem.sweep_side = side;
        mem.heading = -mem.heading;
        mem.course = o.search_offset * sb * side;
        mem.course_fixed = true;
        mem.progress = 0.0;
        ++mem.sweeps;
        T = courseDirection(mem, du);
      }
    }
    out.mode = T.norm() > 0.0 ? Mode::kMaintain : Mode::kHold;
    // Idle: no group to follow, or one that goes nowhere (the robot itself makes no headway).
    const bool headway = mem.smoothed_velocity.norm() >= o.stall_speed;
    mem.idle = mean.norm() > follow_min && headway ? 0.0 : mem.idle + dt;
    if (straying) {
      mem.stray_left = std::max(0.0, mem.stray_left - dt);
      mem.at_rest = 0.0;
    } else {
      mem.stray_left = 0.0;
      mem.at_rest = lost && on_course && !headway && !obstacle_near ? mem.at_rest + dt : 0.0;
      if (o.stray_time > 0.0 && mem.at_rest >= o.stray_time - 1e-9) {
        mem.stray_left = o.stray_duration;
        mem.at_rest = 0.0;
        ++mem.strays;
      }
    }
  }
  if (s.goal_sensed || escaping) mem.at_rest = mem.stray_left = 0.0;
  if (s.goal_sensed) mem.idle = 0.0, mem.progress = 0.0;

  // --- the way blocked? partition -------------------------------------------------------------
  const Vec2 wish = T.norm() > 0.0 ? T : mem.travel;
  bool backing = false;  // a detour away from a known dead end: not a heading to remember
  bool barred = false;   // a known dead end lies along the wish
  if (wish.norm() > 0.0 && !escaping) {
    barred = !at_goal && towardDeadEnd(o, bars, wish);
    out.blocked = corridorBlocked(o, beams, wish) || barred;
  }
  if (T.norm() > 0.0 && out.blocked && o.partition && !escaping && !at_goal) {
    const Vec2 f = favouriteDirection(o, beams, T, bars);
    if (f.norm() > 0.0) {
      T = f;
      out.mode = Mode::kPartition;
    } else if (towardDeadEnd(o, bars, T)) {
      // Only the known dead end lies ahead: back away from it along the best way behind.
      const Vec2 back = favouriteDirection(o, beams, -T, bars);
      if (back.norm() > 0.0) T = back, out.mode = Mode::kPartition, backing = true;
    }
  } else if (T.norm() > 0.0 && !o.partition && !escaping && towardDeadEnd(o, bars, T)) {
    // Without partition the only way to avoid a known dead end is to turn from it.
    const Vec2 f = favouriteDirection(o, beams, T, bars);
    if (f.norm() > 0.0) T = f;
  }

  // A lost robot turned from its course by a wall or a dead end moves its course line to where
  // it is: the line must not pull it back in front of what blocks it.
  if (on_course && out.mode == Mode::kPartition && barred) mem.course = Vec2::Zero();

  // --- neighbour selection: r_n1 in A_T (or A_U, A_E), else the virtual point; then r_n2 ------
  auto pos = [&](int j) { return s.neighbours[static_cast<std::size_t>(j)].position; };
  int n1 = -1;
  Vec2 p1 = Vec2::Zero();
  bool have_p1 = false;
  if (escaping) {
    // A_E: neighbours away from the dead end (outside its 60-degree cone): join another group.
    const Vec2 dead = mem.dead_ends.empty() ? Vec2(-mem.escape_dir) : mem.dead_ends.back();
    double bestd = std::numeric_limits<double>::infinity();
    for (int j : cand) {
      const Vec2 p = pos(j);
      if (angleBetween(p, dead) > kPi / 3.0 && p.dot(T) > 0.0 && p.norm() < bestd)
        bestd = p.norm(), n1 = j;
    }
  }
  if (!escaping && o.unification && T.norm() > 0.0) {
    // A_U: the part of A_T where no robot of the robot's own local group (D_u: within 2 d_u,
    // the group's links) lies within 30 degrees; a robot there, beyond 2 d_u, belongs to
    // another group: link to it.
    std::vector<int> du_set;
    for (int j : cand)
      if (pos(j).norm() <= 2.0 * du) du_set.push_back(j);
    double bestd = std::numeric_limits<double>::infinity();
    for (int j : cand) {
      const Vec2 p = pos(j);
      if (p.norm() <= 2.0 * du || p.dot(T) <= 0.0) continue;
      bool covered = false;
      for (int k : du_set)
        if (angleBetween(p, pos(k)) < kPi / 6.0) covered = true;
      if (!covered && !du_set.empty() && p.norm() < bestd) bestd = p.norm(), n1 = j;
    }
    if (n1 >= 0) out.mode = Mode::kUnify;
  }
  if (n1 < 0 && T.norm() > 0.0) {
    double bestd = std::numeric_limits<double>::infinity();
    for (int j : cand)
      if (pos(j).dot(T) > 0.0 && pos(j).norm() < bestd) bestd = pos(j).norm(), n1 = j;
  }
  // The virtual point needs a heading of the robot's own (goal, favourite vector, escape): a
  // follower's T_i comes from its neighbours, and a virtual point on it would propel the group.
  const bool own_heading = s.goal_sensed || escaping || out.mode == Mode::kPartition;
  if (n1 >= 0) {
    p1 = pos(n1);
    have_p1 = true;
  } else if (T.norm() > 0.0 && own_heading) {
    p1 = o.virtualDistance() * T;  // the virtual point p_v
    have_p1 = true;
  } else {
    double bestd = std::numeric_limits<double>::infinity();
    for (int j : cand)
      if (pos(j).norm() < bestd) bestd = pos(j).norm(), n1 = j;
    if (n1 >= 0) p1 = pos(n1), have_p1 = true;
  }
  int n2 = -1;
  if (have_p1) {
    double best = std::numeric_limits<double>::infinity();
    for (int j : cand) {
      if (j == n1) continue;
      const double cost = pos(j).norm() + (pos(j) - p1).norm();
      if (cost < best) best = cost, n2 = j;
    }
  }
  out.n1 = n1;
  out.n2 = n2;

  // --- maintenance: the local triangle (p_n1, p_n2, p_t) with sides d_u ----------------------
  Vec2 v = speed * T;
  Vec2 target = Vec2::Zero();
  if (have_p1 && n2 >= 0) {
    target = trianglePoint(p1, pos(n2), du, Vec2::Zero());
  } else if (have_p1 && n1 >= 0) {
    target = p1 - du * unit(p1);
  }
  // Near the goal the swarm gathers: the triangle does not push a robot away from the goal
  // (it would hold the last ones out of the goal region behind a loose packing).
  Vec2 pull = target;
  if (at_goal && T.norm() > 0.0) pull -= std::min(0.0, pull.dot(T)) * T;
  if (have_p1 && (n1 >= 0 || n2 >= 0) && !straying) v += o.gain * pull;
  out.target = target;

  // Keep off every robot closer than 0.8 d_u, and off obstacles closer than d_u / 2.
  for (int j : cand) {
    const Vec2 p = pos(j);
    const double d = p.norm();
    if (d < 0.8 * du) v -= o.gain * (0.8 * du - d) * unit(p);
  }
  if (obstacle_near && nearest_range < 0.5 * du)
    v -= o.travel_speed * (0.5 * du - nearest_range) / (0.5 * du) * nearest_dir;
  if (v.norm() > o.max_speed) v *= o.max_speed / v.norm();

  // --- safety: half-planes v . u <= b from every hit and every neighbour ----------------------
  std::vector<std::pair<Vec2, double>> cons;
  for (const Beam& b : beams)
    if (!b.free && b.range < o.max_speed * dt + o.robot_radius + o.safety_margin + 0.2)
      cons.emplace_back(b.dir, (b.range - o.robot_radius - o.safety_margin) / dt);
  for (std::size_t j = 0; j < s.neighbours.size(); ++j) {
    const Vec2& p = s.neighbours[j].position;
    const double d = p.norm();
    if (!p.allFinite() || d < 1e-9 || d > 2.0 * o.max_speed * dt + 2.0 * o.robot_radius + 0.5)
      continue;
    cons.emplace_back(p / d, (d - 2.0 * o.robot_radius - o.safety_margin) / (2.0 * dt));
  }
  for (int pass = 0; pass < 3; ++pass)
    for (const auto& c : cons) {
      const double excess = v.dot(c.first) - std::max(0.0, c.second);
      if (excess > 0.0) v -= excess * c.first;
    }
  double alpha = 1.0;
  for (const auto& c : cons) {
    const double along = v.dot(c.first);
    if (along > 1e-12) alpha = std::min(alpha, std::max(0.0, c.second) / along);
  }
  v *= std::clamp(alpha, 0.0, 1.0);

  // --- escape: stalled with an obstacle within SB -> trapped ---------------------------------
  if (o.escape && !escaping && !at_goal) {
    const bool stalled = mem.smoothed_velocity.norm() < o.stall_speed;
    // The seed's rule (section 5.4): an arena border within SB and the robot's position
    // unchanged for several steps. The wall need not be in the way: a robot held still in a
    // passageway by the robots in front of it is as trapped as the first one, pressed against
    // the passageway's closed end. A known dead end along the wish is a border the robot
    // remembers (a goal sensor held in the open in front of one stayed there).
    if (stalled && wish.norm() > 0.0 && (obstacle_near || barred))
      ++mem.stalled;
    else
      mem.stalled = 0;
    if (mem.stalled >= o.stall_steps) {
      // The way out: the longest free beam pointing away from the blocked way.
      double best = -std::numeric_limits<double>::infinity();
      Vec2 dir = -wish;
      for (const Beam& b : beams) {
        if (b.dir.dot(wish) >= 0.0) continue;
        const double score = b.range - 0.2 * b.dir.dot(wish);
        if (score > best) best = score, dir = b.dir;
      }
      mem.escape_dir = unit(dir);
      mem.escape_left = o.escape_time;
      mem.escape_elapsed = mem.last_mark = 0.0;
      mem.stalled = 0;
      ++mem.traps;
      mem.dead_ends.push_back(0.5 * std::min(nearest_range, sb) * unit(wish));
      if (static_cast<int>(mem.dead_ends.size()) > o.max_dead_ends)
        mem.dead_ends.erase(mem.dead_ends.begin());
      out.trapped_now = true;
      out.mode = Mode::kEscape;
    }
  }
  if (escaping && mem.escape_left <= 0.0) mem.escape_left = 0.0;
  while (static_cast<int>(mem.dead_ends.size()) > o.max_dead_ends)
    mem.dead_ends.erase(mem.dead_ends.begin());

  // The heading memory: from the goal, a favourite vector or the group's motion; a robot that
  // has escaped a dead end keeps its way out instead of its neighbours' motion.
  const bool from_group = !s.goal_sensed && out.mode != Mode::kPartition;
  if (T.norm() > 0.0 && !escaping && !out.trapped_now && !backing && !(from_group && mem.traps > 0))
    mem.travel = T;
  // The long-term heading: where the swarm was going before any dead end (the goal, or the
  // group's motion while none was found), a slow average.
  // Only in the open (no obstacle within SB): the swarm's course, not its moves around walls.
  // It is frozen at the first obstacle met (once it is long enough), and the course line is the
  // line through that point along it.
  // A searching robot keeps the line of its sweep.
  if (T.norm() > 0.0 && !escaping && !backing && mem.traps == 0 && mem.sweeps == 0 &&
      out.mode != Mode::kPartition && out.mode != Mode::kAtGoal && !obstacle_near) {
    mem.heading = 0.98 * mem.heading + 0.02 * T;
    mem.course = Vec2::Zero();
    mem.course_fixed = mem.heading.norm() > 0.5;
  }
  out.travel = T;
  out.twist.vx = v.x();
  out.twist.vy = v.y();
  out.twist.wz = 0.0;
  out.memory = std::move(mem);
  return out;
}

}  // namespace swarm
}  // namespace harmonic_nav
