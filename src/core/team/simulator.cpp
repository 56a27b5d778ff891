// The headless team simulator (include/harmonic_nav/core/team/simulator.hpp): the world, the
// channel, the faults and the step loop. Each robot's decisions are in team_robot.cpp.
#include "harmonic_nav/core/team/simulator.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <sstream>

#include "harmonic_nav/core/error.hpp"
#include "harmonic_nav/core/harmonic/solver.hpp"
#include "team_impl.hpp"

namespace harmonic_nav {
namespace team {

const char* toString(TeamStatus s) {
  switch (s) {
    case TeamStatus::kCompleted:
      return "completed";
    case TeamStatus::kIncomplete:
      return "incomplete";
    case TeamStatus::kCollision:
      return "collision";
  }
  return "?";
}

std::string TeamResult::summary() const {
  std::ostringstream s;
  s << toString(status) << ": " << targets_returned << "/" << targets_total << " targets returned, "
    << sectors_searched << "/" << sectors_total << " sectors searched, " << time << " s, " << steps
    << " steps, collisions " << collisions_robot_robot << " robot-robot / " << collisions_obstacle
    << " obstacle, min separation " << min_separation << " m, messages " << messages_sent
    << " sent / " << messages_dropped << " dropped";
  if (!reason.empty()) s << " (" << reason << ")";
  return s.str();
}

using detail::Impl;

struct TeamSimulator::Impl : detail::Impl {
  using detail::Impl::Impl;
};

TeamSimulator::TeamSimulator(TeamScenario scenario, TeamOptions options)
    : scenario_(std::move(scenario)), impl_(nullptr) {
  options.validate();
  if (static_cast<int>(scenario_.starts.size()) < options.robots)
    throw InputError(scenario_.name, "starts", "fewer starts than robots");
  impl_ = new Impl(scenario_, std::move(options));
}

TeamSimulator::~TeamSimulator() {
  delete impl_;
}

double TeamSimulator::time() const {
  return impl_->steps * impl_->o.dt;
}
void TeamSimulator::step() {
  impl_->step();
}
bool TeamSimulator::done() const {
  return impl_->done();
}
TeamResult TeamSimulator::result() const {
  return impl_->result(0.0);
}
const KBase& TeamSimulator::kbase(int i) const {
  return impl_->robots.at(static_cast<std::size_t>(i)).kb;
}
GenericMode TeamSimulator::mode(int i) const {
  return impl_->robots.at(static_cast<std::size_t>(i)).ms.mode;
}

const HelpNego& TeamSimulator::nego(int i) const {
  return impl_->robots.at(static_cast<std::size_t>(i)).nego;
}
bool TeamSimulator::alive(int i) const {
  return impl_->robots.at(static_cast<std::size_t>(i)).alive;
}

TeamResult TeamSimulator::run() {
  const auto t0 = std::chrono::steady_clock::now();
  while (!impl_->done()) impl_->step();
  return impl_->result(
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
}

TeamResult runTeam(const TeamScenario& scenario, const TeamOptions& options) {
  return TeamSimulator(scenario, options).run();
}

namespace detail {

Impl::Impl(const TeamScenario& scenario, TeamOptions options)
    : sc(scenario), o(std::move(options)), rng(o.seed) {
  const GridInfo& info = sc.map.info();
  truth = sc.map;
  for (const ObstacleInfo& ob : sc.obstacles) stampDisc(truth, ob.centre, ob.radius);
  known_edt = euclideanDistanceTransform(
      info, [&](std::size_t i) { return sc.map.data()[i] < 0 || sc.map.data()[i] >= 65; });
  auto maskOf = [&](double clear) {
    Grid<std::uint8_t> m(info, 0);
    for (std::size_t i = 0; i < info.size(); ++i) m.data()[i] = known_edt.data()[i] >= clear;
    return m;
  };
  const double wm = o.wallMargin(info.resolution);
  base_mask_robot = maskOf(o.robot_radius + wm);
  base_mask_pair = maskOf(o.pairRadius() + wm);
  if (o.nav.field_model == FieldModel::kHarmonic) {
    auto solve = [&](const Grid<std::uint8_t>& mask) {
      Grid<std::uint8_t> cls(info, 1);
      for (std::size_t i = 0; i < info.size(); ++i) cls.data()[i] = mask.data()[i] ? 0 : 1;
      Cell g;
      info.worldToCell(sc.goal.x(), sc.goal.y(), g);
      harmonic::HarmonicSolver solver(cls, g);
      solver.solve();
      Grid<double> phi = solver.logField();
      for (double& v : phi) v = std::isfinite(v) ? -v : std::numeric_limits<double>::infinity();
      return std::make_shared<const fields::GridField>(std::move(phi));
    };
    harmonic_robot = solve(base_mask_robot);
    harmonic_pair = solve(base_mask_pair);
  }
  targets.resize(sc.targets.size());
  for (std::size_t k = 0; k < sc.targets.size(); ++k) targets[k].position = sc.targets[k].position;
  robots.reserve(static_cast<std::size_t>(o.robots));
  for (int i = 0; i < o.robots; ++i) {
    robots.emplace_back(i, o.nego);
    Robot& r = robots.back();
    r.pos = sc.starts[static_cast<std::size_t>(i)];
    r.stuck_anchor = r.pos;
    r.rng.seed(o.seed * 7919u + static_cast<std::uint32_t>(i) + 1u);
    if (o.record) r.trajectory.push_back(r.pos);
    for (int j = 0; j < o.robots; ++j) {  // the roster: everyone starts at its start, step 0
      PoseEntry p;
      p.position = sc.starts[static_cast<std::size_t>(j)];
      r.kb.setPose(j, p);
    }
    r.mask_robot = base_mask_robot;
    r.mask_pair = base_mask_pair;
    r.search_robot = std::make_unique<planning::GridSearchF>(r.mask_robot);
    r.search_pair = std::make_unique<planning::GridSearchF>(r.mask_pair);
  }
  for (const auto& f : o.faults)
    robots[static_cast<std::size_t>(f.first)].fail_at =
        std::min(robots[static_cast<std::size_t>(f.first)].fail_at, f.second);
  min_sep = std::numeric_limits<double>::infinity();
  pair_contact.assign(robots.size() * robots.size(), 0);
}

void Impl::stampDisc(OccupancyGrid& g, const Vec2& c, double radius) {
  const GridInfo& info = g.info();
  Cell lo, hi;
  info.worldToCell(c.x() - radius, c.y() - radius, lo);
  info.worldToCell(c.x() + radius, c.y() + radius, hi);
  for (int y = std::max(0, lo.y); y <= std::min(info.height - 1, hi.y); ++y)
    for (int x = std::max(0, lo.x); x <= std::min(info.width - 1, hi.x); ++x) {
      double wx, wy;
      info.cellToWorld(Cell{x, y}, wx, wy);
      if (std::hypot(wx - c.x(), wy - c.y()) <= radius) g(x, y) = occupancy::kOccupied;
    }
}

void Impl::send(Message m) {
  if (outbox) {
    outbox(m);
    return;
  }
  for (std::size_t j = 0; j < robots.size(); ++j) {
    if (static_cast<int>(j) == m.from) continue;
    if (m.type == Message::kNego && m.nego.to >= 0 && m.nego.to != static_cast<int>(j)) continue;
    ++messages_sent;
    if (o.drop > 0.0 && uniform(rng) < o.drop) {
      ++messages_dropped;
      continue;
    }
    Message c = m;
    c.to = static_cast<int>(j);
    c.deliver_at = now() + o.delay;
    queue.push_back(std::move(c));
  }
}

void Impl::deliver() {
  std::vector<Message> due;
  std::vector<Message> later;
  for (Message& m : queue) (m.deliver_at <= now() + 1e-9 ? due : later).push_back(std::move(m));
  queue.swap(later);
  for (const Message& m : due) {
    Robot& r = robots[static_cast<std::size_t>(m.to)];
    if (!r.alive) continue;
    if (m.type == Message::kShare) {
      r.kb.merge(m.share);
    } else {
      auto cost = [&](const NegoMessage& in) { return (Vec2(in.x, in.y) - r.pos).norm(); };
      for (const NegoMessage& a : r.nego.receive(m.nego, now(), robotFree(r), cost)) sendNego(r, a);
    }
  }
}

void Impl::sendNego(const Robot& r, const NegoMessage& n) {
  Message m;
  m.type = Message::kNego;
  m.from = r.id;
  m.nego = n;
  if (n.kind == NegoKind::kAward) ++negotiations;
  send(std::move(m));
}

void Impl::faults() {
  for (Robot& r : robots) {
    if (!r.alive || now() < r.fail_at - 1e-9) continue;
    r.alive = false;
    r.vel = Vec2::Zero();
    if (r.carrying >= 0 && r.bond < 0) {
      // A small target falls beside the robot, on its side of most room, where a teammate can
      // reach it.
      WorldTargetState& t = targets[static_cast<std::size_t>(r.carrying)];
      const GridInfo& info = sc.map.info();
      double best = -1.0;
      for (int k = 0; k < 8; ++k) {
        const double a = k * kPi / 4;
        const Vec2 p = r.pos + (2 * o.robot_radius + 0.05) * Vec2(std::cos(a), std::sin(a));
        Cell c;
        if (!info.worldToCell(p.x(), p.y(), c)) continue;
        double room = known_edt(c.x, c.y);
        for (const ObstacleInfo& ob : sc.obstacles)
          room = std::min(room, (p - ob.centre).norm() - ob.radius);
        if (room > best) best = room, t.position = p;
      }
    }
    for (WorldTargetState& t : targets) {  // drops what it holds or carries; a bond breaks
      if (t.holder == r.id) t.holder = -1;
      if (t.carrier == r.id || t.helper == r.id) {
        const int other = t.carrier == r.id ? t.helper : t.carrier;
        t.carrier = t.helper = -1;
        if (other >= 0) robots[static_cast<std::size_t>(other)].bond_broken = true;
      }
    }
    r.carrying = r.bond = -1;
    r.bonded_helper = false;
  }
}

void Impl::sense(Robot& r) {
  const double sr = o.sensing_radius;
  auto fresh = [&](auto fn) {
    KBase d;
    fn(d);
    if (r.kb.merge(d)) r.fresh.merge(d);
  };
  fresh([&](KBase& d) {
    // A sector is searched when the robot's sweep covers its whole square: within the sensing
    // radius less the distance from the sector's point to its farthest corner.
    for (std::size_t s = 0; s < sc.sectors.size(); ++s) {
      const Sector& q = sc.sectors[s];
      const double far = std::hypot(std::max(q.point.x() - q.x0, q.x1 - q.point.x()),
                                    std::max(q.point.y() - q.y0, q.y1 - q.point.y()));
      if ((q.point - r.pos).norm() <= std::max(0.1, sr - far))
        d.searched.insert(static_cast<int>(s));
    }
    for (std::size_t k = 0; k < sc.obstacles.size(); ++k)
      if ((sc.obstacles[k].centre - r.pos).norm() - sc.obstacles[k].radius <= sr)
        d.obstacles.emplace(static_cast<int>(k), sc.obstacles[k]);
    for (std::size_t k = 0; k < targets.size(); ++k) {
      const WorldTargetState& t = targets[k];
      if (t.returned || (t.position - r.pos).norm() > sr) continue;
      d.targets.emplace(static_cast<int>(k), TargetInfo{sc.targets[k].position, sc.targets[k].big});
      // A target on the ground that the KBase has carried by a silent robot, or elsewhere:
      // found again where it lies.
      const TargetState ks = r.kb.state(static_cast<int>(k));
      const bool on_ground = t.carrier < 0 && t.holder < 0;
      if (on_ground && ((ks.phase == TargetPhase::kCarried && ks.robot != r.id) ||
                        (ks.position - t.position).norm() > 0.05)) {
        TargetState ns;
        ns.phase = TargetPhase::kFound;
        ns.position = t.position;
        ns.stamp = steps;
        ns.writer = r.id;
        d.states[static_cast<int>(k)] = ns;
      }
    }
    PoseEntry p;
    p.stamp = steps;
    p.position = r.pos;
    p.mode = static_cast<int>(r.ms.mode);
    d.teammates[r.id] = p;
  });
}

void Impl::share(Robot& r) {
  if (now() - r.last_share < o.share_period - 1e-9) return;
  r.last_share = now();
  Message m;
  m.type = Message::kShare;
  m.from = r.id;
  ++r.broadcasts;
  m.share = r.broadcasts % o.full_every == 0 ? r.kb : r.fresh;
  r.fresh = KBase();
  send(std::move(m));
}

bool Impl::bodiesFree(const std::vector<Vec2>& c, const std::vector<double>& rad) const {
  for (std::size_t b = 0; b < c.size(); ++b) {
    sim::Footprint fp;
    fp.radius = rad[b];
    if (sim::checkCollision(truth, fp, Pose2D{c[b].x(), c[b].y(), 0.0}).collides()) return false;
  }
  return true;
}

void Impl::move(Robot& r, const Vec2& v) {
  // The bodies that move together: the robot, or the bonded pair and its target.
  std::vector<int> group{r.id};
  int tgt = r.carrying;
  if (r.bond >= 0) group.push_back(r.bond);
  std::vector<Vec2> c;
  std::vector<double> rad;
  for (int g : group)
    c.push_back(robots[static_cast<std::size_t>(g)].pos + v * o.dt), rad.push_back(o.robot_radius);
  if (tgt >= 0) {  // the carried target moves with them
    c.push_back(targets[static_cast<std::size_t>(tgt)].position + v * o.dt);
    rad.push_back(o.target_radius);
  }
  if (!bodiesFree(c, rad)) {
    if (!r.in_contact) ++collisions_obstacle;
    r.in_contact = true;
    for (int g : group) robots[static_cast<std::size_t>(g)].vel = Vec2::Zero();
    return;
  }
  r.in_contact = false;
  for (int g : group) {
    Robot& m = robots[static_cast<std::size_t>(g)];
    m.vel = v;
    m.pos += v * o.dt;
  }
  if (tgt >= 0) targets[static_cast<std::size_t>(tgt)].position += v * o.dt;
}

void Impl::step() {
  faults();
  deliver();
  for (Robot& r : robots)
    if (r.alive) sense(r);
  std::vector<Vec2> cmd(robots.size(), Vec2::Zero());
  std::vector<char> mover(robots.size(), 0);
  for (Robot& r : robots) {
    if (!r.alive) continue;
    const SpecificMode before = specific(r);
    bool moves = false;
    decide(r, cmd[static_cast<std::size_t>(r.id)], moves);
    mover[static_cast<std::size_t>(r.id)] = moves;
    if (!(specific(r).state == before.state))
      switches.push_back(ModeSwitch{r.id, before, specific(r), now()});
    mode_time[static_cast<std::size_t>(r.ms.mode)] += o.dt;
  }
  stepMotion(cmd, mover);
  for (Robot& r : robots)
    if (r.alive) share(r);
}

void Impl::stepMotion(const std::vector<Vec2>& cmd, const std::vector<char>& mover) {
  // Holonomic, point-mass-like bases: the project's kinematics clamp and integrate each command.
  for (Robot& r : robots) {
    if (!r.alive || !mover[static_cast<std::size_t>(r.id)]) continue;
    const Twist2D want{cmd[static_cast<std::size_t>(r.id)].x(),
                       cmd[static_cast<std::size_t>(r.id)].y(), 0.0};
    const Twist2D tw = limitTwist(want, Twist2D{r.vel.x(), r.vel.y(), 0.0}, kinematics(), o.dt);
    const Pose2D next = integrate(Pose2D{0.0, 0.0, 0.0}, tw, o.dt);
    move(r, Vec2(next.x, next.y) / o.dt);
  }
  for (Robot& r : robots) {
    if (!mover[static_cast<std::size_t>(r.id)] && r.bond < 0) r.vel = Vec2::Zero();
  }
  ++steps;
  const double contact = 2 * o.robot_radius;
  const std::size_t n = robots.size();
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = i + 1; j < n; ++j) {
      const double d = (robots[i].pos - robots[j].pos).norm();
      min_sep = std::min(min_sep, d);
      std::uint8_t& c = pair_contact[i * n + j];
      if (d < contact && !c) ++collisions_rr;
      c = d < contact ? 1 : 0;
    }
  for (Robot& r : robots) {
    const Vec2 d = r.pos - r.last_pos;
    if (d.norm() > 1e-6) {
      const double h = std::atan2(d.y(), d.x());
      if (r.has_heading) heading_sum += std::abs(wrapAngle(h - r.heading));
      r.heading = h;
      r.has_heading = true;
    }
    r.last_pos = r.pos;
    if (o.record) r.trajectory.push_back(r.pos);
  }
  int returned = 0;
  for (const WorldTargetState& t : targets) returned += t.returned;
  if (returned == static_cast<int>(targets.size()) && completed_at < 0) completed_at = now();
}

KinematicsOptions Impl::kinematics() const {
  KinematicsOptions k;
  k.model = DriveModel::kHolonomic;
  k.max_vel_x = k.max_vel_y = o.max_speed;
  k.min_vel_x = -o.max_speed;
  k.max_vel_theta = 1.0;
  k.acc_lim_x = k.acc_lim_y = 1.001 * o.max_speed / o.dt;  // the seed's fixed-step point robots
  k.acc_lim_theta = 1.0 / o.dt;
  return k;
}

bool Impl::done() const {
  if (completed_at >= 0.0 || now() >= o.time_limit - 1e-9) return true;
  for (const Robot& r : robots)
    if (r.alive) return false;
  return true;
}

TeamResult Impl::result(double wall) const {
  TeamResult res;
  res.robots = static_cast<int>(robots.size());
  res.targets_total = static_cast<int>(targets.size());
  for (const WorldTargetState& t : targets) res.targets_returned += t.returned;
  res.sectors_total = static_cast<int>(sc.sectors.size());
  std::set<int> searched;
  for (const Robot& r : robots) searched.insert(r.kb.searched.begin(), r.kb.searched.end());
  res.sectors_searched = static_cast<int>(searched.size());
  res.time = completed_at >= 0.0 ? completed_at : now();
  res.steps = steps;
  res.collisions_robot_robot = collisions_rr;
  res.collisions_obstacle = collisions_obstacle;
  res.min_separation = std::isfinite(min_sep) ? min_sep : 0.0;
  res.heading_change_sum = heading_sum;
  res.messages_sent = messages_sent;
  res.messages_dropped = messages_dropped;
  res.mode_time = mode_time;
  res.safety_stops = safety_stops;
  res.negotiations = negotiations;
  res.escapes = escapes;
  res.wall_seconds = wall;
  for (const Robot& r : robots) res.trajectories.push_back(r.trajectory);
  res.switches = switches;
  const bool completed = res.targets_returned == res.targets_total;
  if (collisions_rr + collisions_obstacle > 0) {
    res.status = TeamStatus::kCollision;
  } else {
    res.status = completed ? TeamStatus::kCompleted : TeamStatus::kIncomplete;
  }
  if (!completed) {
    int alive = 0;
    for (const Robot& r : robots) alive += r.alive;
    std::ostringstream s;
    s << (alive == 0 ? "every robot failed" : "time limit") << ": " << res.targets_returned
      << " of " << res.targets_total << " targets returned, "
      << (res.sectors_total - res.sectors_searched) << " sectors unsearched, " << alive
      << " robots alive";
    res.reason = s.str();
  } else if (res.status == TeamStatus::kCollision) {
    res.reason = "collisions";
  }
  return res;
}

}  // namespace detail
}  // namespace team
}  // namespace harmonic_nav
