// The team split at the robot's boundary (include/harmonic_nav/core/team/agent.hpp). A TeamAgent
// keeps a view of the world (detail::Impl, the headless simulator's state) in which only its own
// robot is real: the teammates are where it senses them (far away when out of range), the
// targets and obstacles are those it senses. Its decisions are the headless simulator's own
// (Impl::decide); what they change in the world view (a target picked up, held, bonded,
// delivered) becomes an action for the TeamWorld, which owns the world and decides.
#include "harmonic_nav/core/team/agent.hpp"

#include <algorithm>
#include <limits>

#include "harmonic_nav/core/error.hpp"
#include "team_impl.hpp"

namespace harmonic_nav {
namespace team {

namespace {

using detail::Impl;
using detail::Robot;
using detail::WorldTargetState;

/// Where the view puts what the robot does not sense.
Vec2 far(int k) {
  return Vec2(1e6 + 10.0 * k, 1e6);
}

TeamOptions agentOptions(TeamOptions o) {
  o.faults.clear();
  o.record = false;
  o.drop = 0.0;
  o.delay = 0.0;
  return o;
}

TeamScenario knownPart(TeamScenario sc) {
  sc.obstacles.clear();
  sc.targets.clear();
  return sc;
}

}  // namespace

const char* toString(ActionKind k) {
  switch (k) {
    case ActionKind::kPick:
      return "pick";
    case ActionKind::kHold:
      return "hold";
    case ActionKind::kUnhold:
      return "unhold";
    case ActionKind::kBond:
      return "bond";
    case ActionKind::kDeliver:
      return "deliver";
  }
  return "?";
}

// ---------------------------------------------------------------------------------------------
// TeamAgent

TeamAgent::TeamAgent(const TeamScenario& known, TeamOptions options, int self)
    : self_(self), known_(knownPart(known)), impl_(nullptr) {
  options.validate();
  if (self < 0 || self >= options.robots)
    throw InputError("TeamAgent", "self", "robot " + std::to_string(self) + " is not in the team");
  if (static_cast<int>(known_.starts.size()) < options.robots)
    throw InputError(known_.name, "starts", "fewer starts than robots");
  impl_ = new Impl(known_, agentOptions(std::move(options)));
}

TeamAgent::~TeamAgent() {
  delete impl_;
}

void TeamAgent::receive(const KBase& share) {
  shares_in_.push_back(share);
}
void TeamAgent::receive(const NegoMessage& nego) {
  negos_in_.push_back(nego);
}
const KBase& TeamAgent::kbase() const {
  return impl_->robots[static_cast<std::size_t>(self_)].kb;
}
GenericMode TeamAgent::mode() const {
  return impl_->robots[static_cast<std::size_t>(self_)].ms.mode;
}
const HelpNego& TeamAgent::nego() const {
  return impl_->robots[static_cast<std::size_t>(self_)].nego;
}
int TeamAgent::task() const {
  return impl_->robots[static_cast<std::size_t>(self_)].task;
}
int TeamAgent::sector() const {
  return impl_->robots[static_cast<std::size_t>(self_)].sector;
}

AgentOutput TeamAgent::step(const Perception& p) {
  Impl& w = *impl_;
  Robot& r = w.robots[static_cast<std::size_t>(self_)];
  AgentOutput out;
  w.steps = static_cast<int>(p.step);
  r.alive = p.alive;
  out.mode = r.ms.mode;
  if (!p.alive) return out;
  r.pos = p.position;
  r.vel = p.velocity;
  // The view: sensed obstacles (kept: facts), targets and teammates (this step's only).
  for (const auto& ob : p.obstacles) {
    if (ob.first < 0) continue;
    const auto k = static_cast<std::size_t>(ob.first);
    if (k >= known_.obstacles.size()) known_.obstacles.resize(k + 1, ObstacleInfo{far(0), 0.0});
    known_.obstacles[k] = ob.second;
  }
  for (WorldTargetState& t : w.targets) {
    t.position = far(0);
    t.carrier = t.holder = t.helper = -1;
    t.returned = false;
  }
  for (const SensedTarget& s : p.targets) {
    if (s.id < 0) continue;
    const auto k = static_cast<std::size_t>(s.id);
    ensureTargets(k + 1);
    known_.targets[k] = WorldTarget{s.found, s.big};
    WorldTargetState& t = w.targets[k];
    t.position = s.position;
    t.carrier = s.carrier;
    t.holder = s.holder;
    t.helper = s.helper;
    t.returned = s.returned;
  }
  for (Robot& m : w.robots) {
    if (m.id == self_) continue;
    m.pos = far(m.id);
    m.alive = true;
    m.ms.mode = GenericMode::kSearch;
  }
  for (const SensedRobot& s : p.robots) {
    if (s.id < 0 || s.id >= static_cast<int>(w.robots.size()) || s.id == self_) continue;
    Robot& m = w.robots[static_cast<std::size_t>(s.id)];
    m.pos = s.position;
    m.alive = s.alive;
    m.ms.mode = s.mode;
  }
  // Events of the world.
  if (p.bonded_target >= 0 && r.ms.mode == GenericMode::kAssignmentInitiate) {
    const int tid = p.bonded_target;
    ensureTargets(static_cast<std::size_t>(tid) + 1);
    r.carrying = tid;
    r.bond = p.bonded_helper;
    r.task = tid;
    w.switchTo(r, ModeEvent::kBonded);
    const Vec2 tp = static_cast<std::size_t>(tid) < w.targets.size()
                        ? w.targets[static_cast<std::size_t>(tid)].position
                        : r.pos;
    w.writeState(r, tid, TargetPhase::kCarried, self_, p.bonded_helper, tp);
  }
  if (p.delivered && r.bonded_helper) {
    r.bonded_helper = false;
    r.task = -1;
    r.nego.release(w.now());
    w.switchTo(r, ModeEvent::kDelivered);
  }
  if (p.bond_broken) r.bond_broken = true;
  // Messages, sensing, decision, ShareInfo: the headless step's order.
  w.outbox = [&out](const detail::Message& m) {
    if (m.type == detail::Message::kShare)
      out.shares.push_back(m.share);
    else
      out.negos.push_back(m.nego);
  };
  for (KBase& s : shares_in_) {
    detail::Message m;
    m.type = detail::Message::kShare;
    m.to = self_;
    m.deliver_at = -1e18;
    m.share = std::move(s);
    w.queue.push_back(std::move(m));
  }
  for (const NegoMessage& n : negos_in_) {
    if (n.to >= 0 && n.to != self_) continue;
    detail::Message m;
    m.type = detail::Message::kNego;
    m.from = n.from;
    m.to = self_;
    m.deliver_at = -1e18;
    m.nego = n;
    w.queue.push_back(std::move(m));
  }
  shares_in_.clear();
  negos_in_.clear();
  w.deliver();
  // Every target the robot may refer to (its KBase's, its negotiation's) has a place in the view.
  int top = r.nego.target();
  for (const auto& t : r.kb.targets) top = std::max(top, t.first);
  for (const auto& t : r.kb.states) top = std::max(top, t.first);
  if (top >= 0) ensureTargets(static_cast<std::size_t>(top) + 1);
  for (const auto& t : r.kb.targets) {
    WorldTarget& k = known_.targets[static_cast<std::size_t>(t.first)];
    if (k.position.x() > 1e5) k = WorldTarget{t.second.position, t.second.big};
  }
  w.sense(r);
  const std::vector<WorldTargetState> before = w.targets;
  bool moves = false;
  w.decide(r, out.command, moves);
  out.moves = moves;
  for (std::size_t k = 0; k < w.targets.size() && k < before.size(); ++k) {
    const WorldTargetState &a = before[k], &b = w.targets[k];
    const int t = static_cast<int>(k);
    if (!a.returned && b.returned) {
      out.actions.push_back(TeamAction{ActionKind::kDeliver, t, -1});
      continue;
    }
    if (a.carrier != self_ && b.carrier == self_)
      out.actions.push_back(TeamAction{ActionKind::kPick, t, -1});
    if (a.helper != self_ && b.helper == self_)
      out.actions.push_back(TeamAction{ActionKind::kBond, t, b.carrier});
    if (a.holder != self_ && b.holder == self_)
      out.actions.push_back(TeamAction{ActionKind::kHold, t, -1});
    if (a.holder == self_ && b.holder != self_ && b.carrier < 0)
      out.actions.push_back(TeamAction{ActionKind::kUnhold, t, -1});
  }
  w.share(r);
  w.outbox = nullptr;
  w.switches.clear();
  out.mode = r.ms.mode;
  return out;
}

void TeamAgent::ensureTargets(std::size_t n) {
  Impl& w = *impl_;
  if (n <= w.targets.size()) return;
  const std::size_t old = w.targets.size();
  w.targets.resize(n);
  known_.targets.resize(n, WorldTarget{far(0), false});
  for (std::size_t j = old; j < n; ++j) w.targets[j].position = far(0);
}

// ---------------------------------------------------------------------------------------------
// TeamWorld

TeamWorld::TeamWorld(TeamScenario scenario, TeamOptions options)
    : scenario_(std::move(scenario)), impl_(nullptr) {
  options.validate();
  if (static_cast<int>(scenario_.starts.size()) < options.robots)
    throw InputError(scenario_.name, "starts", "fewer starts than robots");
  options.faults.clear();
  impl_ = new Impl(scenario_, std::move(options));
  events_.resize(impl_->robots.size());
}

TeamWorld::~TeamWorld() {
  delete impl_;
}

const TeamOptions& TeamWorld::options() const {
  return impl_->o;
}
double TeamWorld::time() const {
  return impl_->now();
}
std::int64_t TeamWorld::steps() const {
  return impl_->steps;
}
int TeamWorld::robots() const {
  return static_cast<int>(impl_->robots.size());
}
bool TeamWorld::done() const {
  return impl_->done();
}
TeamResult TeamWorld::result() const {
  return impl_->result(0.0);
}
Vec2 TeamWorld::position(int i) const {
  return impl_->robots.at(static_cast<std::size_t>(i)).pos;
}
bool TeamWorld::alive(int i) const {
  return impl_->robots.at(static_cast<std::size_t>(i)).alive;
}
GenericMode TeamWorld::mode(int i) const {
  return impl_->robots.at(static_cast<std::size_t>(i)).ms.mode;
}
int TeamWorld::bond(int i) const {
  return impl_->robots.at(static_cast<std::size_t>(i)).bond;
}
Vec2 TeamWorld::targetPosition(int t) const {
  return impl_->targets.at(static_cast<std::size_t>(t)).position;
}
bool TeamWorld::targetReturned(int t) const {
  return impl_->targets.at(static_cast<std::size_t>(t)).returned;
}
int TeamWorld::targetCarrier(int t) const {
  return impl_->targets.at(static_cast<std::size_t>(t)).carrier;
}

Perception TeamWorld::perceive(int i) {
  const Impl& w = *impl_;
  const Robot& r = w.robots.at(static_cast<std::size_t>(i));
  Perception p = events_[static_cast<std::size_t>(i)];
  events_[static_cast<std::size_t>(i)] = Perception();
  p.step = w.steps;
  p.alive = r.alive;
  p.position = r.pos;
  p.velocity = r.vel;
  const double sr = w.o.sensing_radius;
  for (std::size_t k = 0; k < scenario_.obstacles.size(); ++k)
    if ((scenario_.obstacles[k].centre - r.pos).norm() - scenario_.obstacles[k].radius <= sr)
      p.obstacles.emplace_back(static_cast<int>(k), scenario_.obstacles[k]);
  for (std::size_t k = 0; k < w.targets.size(); ++k) {
    const WorldTargetState& t = w.targets[k];
    if ((t.position - r.pos).norm() > sr) continue;
    SensedTarget s;
    s.id = static_cast<int>(k);
    s.found = scenario_.targets[k].position;
    s.position = t.position;
    s.big = scenario_.targets[k].big;
    s.carrier = t.carrier;
    s.holder = t.holder;
    s.helper = t.helper;
    s.returned = t.returned;
    p.targets.push_back(s);
  }
  // Teammates within the sensing radius of the robot or of a bonded pair's bodies.
  const double reach = sr + 2.0 * w.o.pairRadius();
  for (const Robot& m : w.robots) {
    if (m.id == i || (m.pos - r.pos).norm() > reach) continue;
    p.robots.push_back(SensedRobot{m.id, m.pos, m.alive, m.ms.mode});
  }
  return p;
}

void TeamWorld::step(const std::vector<Vec2>& command, const std::vector<char>& moves,
                     const std::vector<GenericMode>& modes,
                     const std::vector<std::vector<TeamAction>>& actions,
                     const std::vector<char>& failed) {
  Impl& w = *impl_;
  const std::size_t n = w.robots.size();
  if (command.size() != n || moves.size() != n || modes.size() != n || actions.size() != n ||
      failed.size() != n)
    throw InputError("TeamWorld", "step", "one command, mode, action list and flag per robot");
  for (std::size_t i = 0; i < n; ++i)
    if (failed[i] && w.robots[i].alive) w.robots[i].fail_at = w.now();
  w.faults();
  for (Robot& r : w.robots) {
    if (!r.bond_broken) continue;
    r.bond_broken = false;
    r.bond = r.carrying = -1;
    r.bonded_helper = false;
    events_[static_cast<std::size_t>(r.id)].bond_broken = true;
  }
  for (std::size_t i = 0; i < n; ++i)
    if (w.robots[i].alive) w.robots[i].ms.mode = modes[i];
  const double eps = 1e-6;
  for (std::size_t i = 0; i < n; ++i) {
    Robot& r = w.robots[i];
    if (!r.alive) continue;
    for (const TeamAction& a : actions[i]) {
      if (a.target < 0 || a.target >= static_cast<int>(w.targets.size())) {
        ++refused_;
        continue;
      }
      WorldTargetState& t = w.targets[static_cast<std::size_t>(a.target)];
      const bool big = scenario_.targets[static_cast<std::size_t>(a.target)].big;
      const double d = (t.position - r.pos).norm();
      const bool ground = !t.returned && t.carrier < 0;
      bool ok = false;
      switch (a.kind) {
        case ActionKind::kPick:
          ok = !big && ground && t.holder < 0 && r.carrying < 0 && d <= w.o.pickup_distance + eps;
          if (ok) {
            t.carrier = r.id;
            t.position = r.pos;
            r.carrying = a.target;
          }
          break;
        case ActionKind::kHold:
          ok =
              big && ground && (t.holder < 0 || t.holder == r.id) && d <= w.o.bondDistance() + 0.05;
          if (ok) t.holder = r.id;
          break;
        case ActionKind::kUnhold:
          ok = t.holder == r.id;
          if (ok) t.holder = -1;
          break;
        case ActionKind::kBond: {
          const bool lead_ok = a.partner >= 0 && a.partner < static_cast<int>(n) &&
                               a.partner != r.id &&
                               w.robots[static_cast<std::size_t>(a.partner)].alive &&
                               w.robots[static_cast<std::size_t>(a.partner)].ms.mode ==
                                   GenericMode::kAssignmentInitiate;
          ok = big && ground && lead_ok && t.holder == a.partner && d <= w.o.bondDistance() + eps;
          if (ok) {
            Robot& lead = w.robots[static_cast<std::size_t>(a.partner)];
            t.holder = -1;
            t.carrier = lead.id;
            t.helper = r.id;
            lead.carrying = a.target;
            lead.bond = r.id;
            r.bonded_helper = true;
            events_[static_cast<std::size_t>(lead.id)].bonded_target = a.target;
            events_[static_cast<std::size_t>(lead.id)].bonded_helper = r.id;
          } else {
            events_[i].bond_broken = true;  // the helper's agent ends the bond it assumed
          }
          break;
        }
        case ActionKind::kDeliver:
          ok = t.carrier == r.id && !t.returned &&
               (t.position - scenario_.goal).norm() <= w.o.goal_radius + eps;
          if (ok) {
            t.returned = true;
            t.carrier = t.helper = -1;
            if (r.bond >= 0) {
              Robot& h = w.robots[static_cast<std::size_t>(r.bond)];
              h.bonded_helper = false;
              events_[static_cast<std::size_t>(h.id)].delivered = true;
              r.bond = -1;
            }
            r.carrying = -1;
          }
          break;
      }
      if (!ok) ++refused_;
    }
  }
  std::vector<char> mover(n, 0);
  for (std::size_t i = 0; i < n; ++i) {
    const Robot& r = w.robots[i];
    mover[i] = r.alive && !r.bonded_helper && moves[i];
    if (r.alive) w.mode_time[static_cast<std::size_t>(r.ms.mode)] += w.o.dt;
  }
  w.stepMotion(command, mover);
}

}  // namespace team
}  // namespace harmonic_nav
