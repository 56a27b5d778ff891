// One team robot's decision making (src/core/team/team_impl.hpp): the mode switches, the choice
// of attractor per mode, the grid path the attractor rides on, the navigation function and the
// control law (include/harmonic_nav/core/team/navigation.hpp) and the safety filter.
#include <algorithm>
#include <cmath>
#include <limits>

#include "harmonic_nav/core/sim/raycast.hpp"
#include "team_impl.hpp"

namespace harmonic_nav {
namespace team {
namespace detail {

namespace {

Vec2 rotate(const Vec2& v, double a) {
  const double c = std::cos(a), s = std::sin(a);
  return Vec2(c * v.x() - s * v.y(), s * v.x() + c * v.y());
}

}  // namespace

SpecificMode Impl::specific(const Robot& r) const {
  SpecificMode s;
  s.state = r.ms;
  s.unsearched = static_cast<int>(sc.sectors.size()) - static_cast<int>(r.kb.searched.size());
  s.obstacles = static_cast<int>(r.kb.obstacles.size());
  s.targets = static_cast<int>(r.kb.targets.size());
  return s;
}

bool Impl::robotFree(const Robot& r) const {
  return r.alive && r.ms.mode == GenericMode::kSearch && r.task < 0 && r.carrying < 0;
}

bool Impl::teammateLost(const Robot& r, int j) const {
  if (j < 0 || j == r.id) return false;
  const auto it = r.kb.teammates.find(j);
  const double stamp = it == r.kb.teammates.end() ? 0.0 : static_cast<double>(it->second.stamp);
  return (steps - stamp) * o.dt > o.lost_after;
}

void Impl::switchTo(Robot& r, ModeEvent e) {
  const auto n = switchMode(r.ms, e);
  if (n) r.ms = *n;
}

void Impl::writeState(Robot& r, int target, TargetPhase phase, int robot, int helper,
                      const Vec2& p) {
  KBase d;
  TargetState s;
  s.phase = phase;
  s.robot = robot;
  s.helper = helper;
  s.position = p;
  s.stamp = steps;
  s.writer = r.id;
  d.states[target] = s;
  if (r.kb.merge(d)) r.fresh.merge(d);
}

Vec2 Impl::where(const Robot& r, const TargetState& s) const {
  // A target carried by a teammate that failed lies where that teammate was last heard of.
  if (s.phase == TargetPhase::kCarried && s.robot >= 0 && s.robot != r.id) {
    const auto it = r.kb.teammates.find(s.robot);
    if (it != r.kb.teammates.end()) return it->second.position;
  }
  return s.position;
}

bool Impl::chooseTask(Robot& r, Vec2& aim, bool claim_targets) {
  if (claim_targets) {
    int best = -1;
    double bd = std::numeric_limits<double>::infinity();
    for (const auto& kt : r.kb.targets) {
      const TargetState s = r.kb.state(kt.first);
      const bool free = s.phase == TargetPhase::kFound ||
                        (s.phase != TargetPhase::kReturned && s.robot != r.id &&
                         teammateLost(r, s.robot) && (s.helper < 0 || teammateLost(r, s.helper)));
      if (!free) continue;
      const double d = (where(r, s) - r.pos).norm();
      if (d < bd) bd = d, best = kt.first;
    }
    if (best >= 0) {
      const Vec2 p = where(r, r.kb.state(best));
      writeState(r, best, TargetPhase::kClaimed, r.id, -1, p);
      r.task = best;
      aim = p;
      return true;
    }
  }
  if (r.sector >= 0 && (r.kb.searched.count(r.sector) || r.unreachable.count(r.sector)))
    r.sector = -1;
  if (r.sector < 0) {
    double bc = std::numeric_limits<double>::infinity();
    for (std::size_t k = 0; k < sc.sectors.size(); ++k) {
      const int s = static_cast<int>(k);
      if (r.kb.searched.count(s) || r.unreachable.count(s)) continue;
      const Vec2& p = sc.sectors[k].point;
      const double mine = (p - r.pos).norm();
      double other = std::numeric_limits<double>::infinity();
      for (const auto& t : r.kb.teammates)
        if (t.first != r.id && !teammateLost(r, t.first))
          other = std::min(other, (p - t.second.position).norm());
      const double c = mine + std::max(0.0, mine - other);
      if (c < bc) bc = c, r.sector = s;
    }
  }
  if (r.sector < 0) return false;
  aim = sc.sectors[static_cast<std::size_t>(r.sector)].point;
  return true;
}

Vec2 Impl::carrot(Robot& r, const Vec2& aim, bool pair) {
  const GridInfo& info = sc.map.info();
  // The masks: the known map with the known obstacles and the teammates taken as failed (they
  // stand where they stopped) grown by the body.
  std::vector<int> lost;
  for (const auto& t : r.kb.teammates)
    if (teammateLost(r, t.first)) lost.push_back(t.first);
  if (static_cast<int>(r.kb.obstacles.size()) != r.mask_obstacles || lost != r.mask_lost) {
    r.mask_robot = base_mask_robot;
    r.mask_pair = base_mask_pair;
    const double wm = o.wallMargin(info.resolution);
    std::vector<std::pair<int, ObstacleInfo>> discs(r.kb.obstacles.begin(), r.kb.obstacles.end());
    for (int j : lost)
      discs.emplace_back(-1, ObstacleInfo{r.kb.teammates[j].position, o.robot_radius});
    r.mask_lost = lost;
    for (const auto& ob : discs) {
      Grid<std::uint8_t>* masks[2] = {&r.mask_robot, &r.mask_pair};
      const double grow[2] = {o.robot_radius + wm, o.pairRadius() + wm};
      for (int m = 0; m < 2; ++m) {
        const double R = ob.second.radius + grow[m];
        Cell lo, hi;
        info.worldToCell(ob.second.centre.x() - R, ob.second.centre.y() - R, lo);
        info.worldToCell(ob.second.centre.x() + R, ob.second.centre.y() + R, hi);
        for (int y = std::max(0, lo.y); y <= std::min(info.height - 1, hi.y); ++y)
          for (int x = std::max(0, lo.x); x <= std::min(info.width - 1, hi.x); ++x) {
            double wx, wy;
            info.cellToWorld(Cell{x, y}, wx, wy);
            if (std::hypot(wx - ob.second.centre.x(), wy - ob.second.centre.y()) <= R)
              (*masks[m])(x, y) = 0;
          }
      }
    }
    r.search_robot->updateMask(r.mask_robot);
    r.search_pair->updateMask(r.mask_pair);
    r.mask_obstacles = static_cast<int>(r.kb.obstacles.size());
    r.planned_at = -1e9;
  }
  const Vec2 q = pair ? targets[static_cast<std::size_t>(r.carrying)].position : r.pos;
  if ((aim - r.path_aim).norm() > 0.3 || now() - r.planned_at >= o.replan_period - 1e-9) {
    planning::GridSearchF& search = pair ? *r.search_pair : *r.search_robot;
    auto nearestFree = [&](const Vec2& p) {
      Cell c;
      info.worldToCell(p.x(), p.y(), c);
      for (int rad = 0; rad <= 6; ++rad)
        for (int dy = -rad; dy <= rad; ++dy)
          for (int dx = -rad; dx <= rad; ++dx)
            if (std::max(std::abs(dx), std::abs(dy)) == rad &&
                search.traversable(Cell{c.x + dx, c.y + dy}))
              return Cell{c.x + dx, c.y + dy};
      return c;
    };
    planning::GridSearchOptions go;
    go.clear_start = true;
    go.goal_tolerance = 0.3;
    const planning::GridPlan plan = search.astar(nearestFree(q), nearestFree(aim), go);
    r.path.clear();
    if (plan.found()) {
      for (const Cell& c : plan.cells) {
        double x, y;
        info.cellToWorld(c, x, y);
        r.path.emplace_back(x, y);
      }
    } else if (r.task < 0 && r.sector >= 0 && !pair) {
      r.unreachable.insert(r.sector);
    }
    r.path_aim = aim;
    r.planned_at = now();
  }
  if (r.path.empty()) return aim;
  std::size_t best = 0;
  double bd = std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < r.path.size(); ++k) {
    const double d = (r.path[k] - q).norm();
    if (d < bd) bd = d, best = k;
  }
  for (std::size_t k = best; k < r.path.size(); ++k)
    if ((r.path[k] - q).norm() >= o.nav.lookahead) return r.path[k];
  return aim;
}

Vec2 Impl::safe(Robot& r, const Vec2& v, bool pair) {
  std::vector<Vec2> bodies{r.pos};
  std::vector<double> radius{o.robot_radius};
  std::vector<int> group{r.id};
  if (pair) {
    bodies.push_back(robots[static_cast<std::size_t>(r.bond)].pos);
    radius.push_back(o.robot_radius);
    group.push_back(r.bond);
    bodies.push_back(targets[static_cast<std::size_t>(r.carrying)].position);
    radius.push_back(o.target_radius);
  }
  const GridInfo& info = sc.map.info();
  const double wm = o.wallMargin(info.resolution), rm = o.robotMargin();
  auto clearance = [&](const Vec2& p) {
    Cell c;
    if (!info.worldToCell(p.x(), p.y(), c)) return -1.0;
    return static_cast<double>(known_edt(c.x, c.y));
  };
  auto ok = [&](const Vec2& u) {
    for (std::size_t b = 0; b < bodies.size(); ++b) {
      const Vec2 p = bodies[b], n = p + u * o.dt;
      const double rb = radius[b];
      const double cn = clearance(n);
      if (cn < rb + wm && !(cn >= clearance(p) && cn > rb + 0.75 * info.resolution + 0.01))
        return false;
      for (const auto& ob : r.kb.obstacles) {
        const double dn = (n - ob.second.centre).norm(), need = ob.second.radius + rb;
        if (dn < need + wm &&
            !(dn >= (p - ob.second.centre).norm() && dn > need + 0.75 * info.resolution + 0.01))
          return false;
      }
      for (const Robot& m : robots) {
        if (std::find(group.begin(), group.end(), m.id) != group.end()) continue;
        const double d0 = (p - m.pos).norm();
        if (d0 > o.sensing_radius) continue;
        const double dn = (n - m.pos).norm(), need = rb + o.robot_radius;
        if (dn < need + rm && !(dn >= d0 - 1e-12 && dn > need + 0.01)) return false;
      }
    }
    return true;
  };
  if (v.norm() < 1e-12) return v;
  static const double kAngles[] = {0, 25, -25, 50, -50, 75, -75, 100, -100};
  static const double kSpeeds[] = {1.0, 0.5, 0.25};
  for (double s : kSpeeds)
    for (double a : kAngles) {
      const Vec2 u = rotate(v, a * kPi / 180.0) * s;
      if (ok(u)) {
        if (a != 0 || s != 1.0) ++safety_stops;
        return u;
      }
    }
  ++safety_stops;
  return Vec2::Zero();
}

Vec2 Impl::navigate(Robot& r, const Vec2& aim_in, bool has_aim, bool pair, bool to_goal) {
  const Vec2 q = pair ? targets[static_cast<std::size_t>(r.carrying)].position : r.pos;
  const double body = pair ? o.pairRadius() : o.robot_radius;
  Vec2 aim = aim_in;
  const bool escaping = now() < r.escape_until;
  Vec2 c = q;
  if (has_aim) c = carrot(r, aim, pair);
  const bool harmonic = to_goal && o.nav.field_model == FieldModel::kHarmonic;
  NavigationInput in;
  in.position = q;
  in.body_radius = body;
  in.has_attractor = has_aim && !harmonic;
  in.attractor = c;
  for (const auto& ob : r.kb.obstacles)
    in.obstacles.push_back(Repulsor{ob.second.centre, ob.second.radius});
  sim::LaserOptions laser;
  laser.num_beams = 16;
  laser.angle_min = -kPi;
  laser.angle_max = kPi - 2 * kPi / 16;
  laser.range_min = 0.0;
  laser.range_max = body + 0.5;
  const sim::ScanResult scan = sim::simulateScan(sc.map, Pose2D{q.x(), q.y(), 0.0}, laser);
  for (int k = 0; k < laser.num_beams && !harmonic; ++k) {
    const double rg = scan.ranges[static_cast<std::size_t>(k)];
    if (!std::isfinite(rg)) continue;
    const double a = laser.angle_min + k * laser.angleIncrement();
    in.obstacles.push_back(
        Repulsor{q + rg * Vec2(std::cos(a), std::sin(a)), 0.5 * sc.map.info().resolution});
  }
  const int partner = r.ms.mode == GenericMode::kAssignmentReply ? r.nego.partner() : -1;
  const Vec2 tpos = partner >= 0 && r.nego.target() >= 0
                        ? targets[static_cast<std::size_t>(r.nego.target())].position
                        : Vec2(1e18, 1e18);
  bool crowded = false;
  for (const Robot& m : robots) {
    if (m.id == r.id || m.id == r.bond || (m.pos - q).norm() > o.sensing_radius) continue;
    if (m.id == partner && (r.pos - tpos).norm() < 1.0) continue;  // joining it at the target
    in.robots.push_back(Repulsor{m.pos, o.robot_radius});
    crowded = crowded || (m.pos - q).norm() < 2 * (body + o.robot_radius) + o.nav.robot_margin;
  }
  Vec2 v = Vec2::Zero();
  if (has_aim && escaping) {
    // Out of a local minimum of phi: straight along the grid path (planned on the known map
    // with the obstacles grown by the body), or a random direction when there is none.
    Vec2 next = r.escape_dir;
    for (const Vec2& p : r.path)
      if ((p - q).norm() >= 0.3 && (p - q).norm() <= 0.6) {
        next = (p - q).normalized();
        break;
      }
    v = o.max_speed * next;
  } else if (has_aim && (aim - q).norm() < o.max_speed * o.dt) {
    v = (aim - q) / o.dt;
  } else if (has_aim || crowded) {
    fields::SumField phi = navigationFunction(in, o.nav);
    if (harmonic) phi.add(pair ? harmonic_pair : harmonic_robot);
    v = o.max_speed * lawDirection(phi, q, o.nav);
  }
  v = safe(r, v, pair);
  // Stuck: no progress for a while although there is somewhere to go -> a short random escape.
  if (!has_aim || (q - r.stuck_anchor).norm() > 0.25) {
    r.stuck_anchor = q;
    r.stuck_since = now();
  } else if (now() - r.stuck_since > 4.0 && !escaping) {
    std::uniform_real_distribution<double> ang(-kPi, kPi);
    r.escape_dir = rotate(Vec2(1, 0), ang(r.rng));
    r.escape_until = now() + 3.0;
    ++escapes;
    r.stuck_since = now();
  }
  return v;
}

void Impl::decide(Robot& r, Vec2& cmd, bool& moves) {
  cmd = Vec2::Zero();
  moves = false;
  for (const NegoMessage& m : r.nego.tick(now())) sendNego(r, m);
  if (r.nego.partner() >= 0 && teammateLost(r, r.nego.partner()))
    r.nego.lost(r.nego.partner(), now());
  if (r.nego.takeYielded() && r.ms.mode == GenericMode::kAssignmentInitiate) {
    WorldTargetState& t = targets[static_cast<std::size_t>(r.task)];
    if (t.holder == r.id) t.holder = -1;
    writeState(r, r.task, TargetPhase::kFound, -1, -1, t.position);
    r.task = -1;
    switchTo(r, ModeEvent::kYielded);
  }
  const NegoRole role = r.nego.role();
  const bool dropped = r.nego.takeDropped();
  if (r.ms.mode == GenericMode::kAssignmentReply && (dropped || role == NegoRole::kFree))
    switchTo(r, ModeEvent::kNotAwarded);
  if (r.ms.mode == GenericMode::kSearch && r.task < 0 &&
      (role == NegoRole::kCandidate || role == NegoRole::kHelper))
    switchTo(r, ModeEvent::kHeardInitiate);
  // A bond broken by the partner's failure: this robot now holds the big target alone.
  if (r.bond_broken) {
    r.bond_broken = false;
    r.bonded_helper = false;
    r.bond = -1;
    const int t = r.task;
    r.carrying = -1;
    if (t >= 0) {
      targets[static_cast<std::size_t>(t)].holder = r.id;
      r.nego.partnerLost();
      switchTo(r, ModeEvent::kPartnerLost);
      r.nego.initiate(t, targets[static_cast<std::size_t>(t)].position.x(),
                      targets[static_cast<std::size_t>(t)].position.y(), now(), steps);
      writeState(r, t, TargetPhase::kClaimed, r.id, -1,
                 targets[static_cast<std::size_t>(t)].position);
    }
  }
  if (r.bonded_helper) return;  // moved by its leader
  Vec2 aim = Vec2::Zero();
  bool has_aim = false, pair = false;
  switch (r.ms.mode) {
    case GenericMode::kSearch: {
      if (r.task >= 0) {
        WorldTargetState& t = targets[static_cast<std::size_t>(r.task)];
        const TargetState ks = r.kb.state(r.task);
        const bool mine = ks.phase == TargetPhase::kClaimed && ks.robot == r.id;
        const bool on_ground = !t.returned && t.carrier < 0 && t.holder < 0;
        const bool here = (t.position - r.pos).norm() <= o.pickup_distance;
        const bool gone = (ks.position - r.pos).norm() < 0.1 && !(here && on_ground);
        if (!mine || gone || (here && !on_ground)) {
          r.task = -1;
        } else if (here) {
          if (!sc.targets[static_cast<std::size_t>(r.task)].big) {
            t.carrier = r.id;
            t.position = r.pos;  // carried on top of the robot
            r.carrying = r.task;
            writeState(r, r.task, TargetPhase::kCarried, r.id, -1, t.position);
            switchTo(r, ModeEvent::kPickedSmall);
          } else {
            t.holder = r.id;
            switchTo(r, ModeEvent::kReachedBig);
            r.nego.initiate(r.task, t.position.x(), t.position.y(), now(), steps);
          }
          return;
        } else {
          aim = ks.position;
          has_aim = true;
        }
      }
      if (r.task < 0) has_aim = chooseTask(r, aim, true);
      break;
    }
    case GenericMode::kAssignmentReply: {
      if (role == NegoRole::kHelper && r.nego.target() >= 0) {
        const int tid = r.nego.target(), ini = r.nego.partner();
        WorldTargetState& t = targets[static_cast<std::size_t>(tid)];
        Robot& lead = robots[static_cast<std::size_t>(ini)];
        const Vec2 tp = (t.position - r.pos).norm() <= o.sensing_radius
                            ? t.position
                            : Vec2(r.nego.targetX(), r.nego.targetY());
        const auto tm = r.kb.teammates.find(ini);
        const Vec2 lp = (lead.pos - r.pos).norm() <= o.sensing_radius || tm == r.kb.teammates.end()
                            ? lead.pos
                            : tm->second.position;
        // The spot beside the target: opposite the initiator unless another robot (a failed
        // one, say) stands there; the free side of most room.
        const double bd = o.bondDistance();
        const double a0 = std::atan2(tp.y() - lp.y(), tp.x() - lp.x());
        const double room_needed = 2 * o.robot_radius + o.robotMargin() + 0.02;
        double best = -1.0;
        for (int k = 0; k < 32; ++k) {
          if (k == 16 && best >= room_needed - 0.02) break;  // room at the pick-up distance
          const double rad = 0.9 * (k < 16 ? o.pickup_distance : bd);
          const double a = a0 + (k % 2 ? 1 : -1) * (((k % 16) + 1) / 2) * kPi / 8;
          const Vec2 p = tp + rad * Vec2(std::cos(a), std::sin(a));
          Cell c;
          if (!sc.map.info().worldToCell(p.x(), p.y(), c) ||
              known_edt(c.x, c.y) < o.robot_radius + o.wallMargin(sc.map.info().resolution))
            continue;
          double room = std::numeric_limits<double>::infinity();
          for (const Robot& m : robots)
            if (m.id != r.id) room = std::min(room, (m.pos - p).norm());
          const double score = std::min(room, room_needed) - 0.001 * k;
          if (score > best) best = score, aim = p;
        }
        if (best < 0) aim = tp;
        has_aim = true;
        const bool here = (t.position - r.pos).norm() <= bd;
        if (here && t.holder == ini && lead.alive &&
            lead.ms.mode == GenericMode::kAssignmentInitiate) {
          t.holder = -1;
          t.carrier = ini;
          t.helper = r.id;
          lead.carrying = tid;
          lead.bond = r.id;
          lead.task = tid;
          r.bonded_helper = true;
          r.task = tid;
          const SpecificMode lb = specific(lead);
          switchTo(r, ModeEvent::kBonded);
          switchTo(lead, ModeEvent::kBonded);
          switches.push_back(ModeSwitch{lead.id, lb, specific(lead), now()});
          writeState(lead, tid, TargetPhase::kCarried, ini, r.id, t.position);
          return;
        }
        if (here && t.holder < 0 && t.carrier < 0 && !t.returned &&
            (!lead.alive || teammateLost(r, ini))) {
          t.holder = r.id;  // the initiator failed: this robot takes the target over
          r.task = tid;
          r.nego.partnerLost();
          switchTo(r, ModeEvent::kPartnerLost);
          r.nego.initiate(tid, t.position.x(), t.position.y(), now(), steps);
          writeState(r, tid, TargetPhase::kClaimed, r.id, -1, t.position);
          return;
        }
      } else {
        has_aim = chooseTask(r, aim, false);
      }
      break;
    }
    case GenericMode::kAssignmentInitiate:
      return;  // holds the target, waits for the helper
    case GenericMode::kTransportSObject:
    case GenericMode::kTransportBObject: {
      pair = r.ms.mode == GenericMode::kTransportBObject;
      if (pair && r.bond < 0) return;
      WorldTargetState& t = targets[static_cast<std::size_t>(r.carrying)];
      if ((t.position - sc.goal).norm() <= o.goal_radius) {
        t.returned = true;
        t.carrier = t.helper = -1;
        writeState(r, r.carrying, TargetPhase::kReturned, r.id, pair ? r.bond : -1, t.position);
        if (pair) {
          Robot& h = robots[static_cast<std::size_t>(r.bond)];
          const SpecificMode hb = specific(h);
          h.bonded_helper = false;
          h.task = -1;
          h.nego.release(now());
          switchTo(h, ModeEvent::kDelivered);
          switches.push_back(ModeSwitch{h.id, hb, specific(h), now()});
          for (const NegoMessage& m : r.nego.release(now())) sendNego(r, m);
          r.bond = -1;
        }
        r.carrying = r.task = -1;
        switchTo(r, ModeEvent::kDelivered);
        return;
      }
      aim = sc.goal;
      has_aim = true;
      break;
    }
  }
  const bool to_goal =
      r.ms.mode == GenericMode::kTransportSObject || r.ms.mode == GenericMode::kTransportBObject;
  cmd = navigate(r, aim, has_aim, pair, to_goal);
  moves = true;
}

}  // namespace detail
}  // namespace team
}  // namespace harmonic_nav
