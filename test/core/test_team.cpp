// core/team/: the KBase join (any order, any duplication of the same messages gives the same
// KBase), the mode machine's acyclic switching graph, HelpNego (one helper per target, no
// deadlock when two robots find big targets at once, lost messages) and the team simulator
// (completion, faults while bonded and while the awarded helper, lossy channel, determinism).
#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <random>
#include <set>
#include <vector>

#include "harmonic_nav/core/map_io.hpp"
#include "harmonic_nav/core/team/helpnego.hpp"
#include "harmonic_nav/core/team/kbase.hpp"
#include "harmonic_nav/core/team/modes.hpp"
#include "harmonic_nav/core/team/simulator.hpp"

namespace tm_ = harmonic_nav::team;
using tm_::KBase;
using tm_::Vec2;

namespace {

// A random message set drawn from one consistent world (an id's facts never differ).
std::vector<KBase> randomMessages(std::mt19937& rng, int count) {
  std::uniform_int_distribution<int> id(0, 9), phase(0, 3), stamp(0, 30), robot(-1, 3);
  std::uniform_real_distribution<double> xy(0.0, 10.0);
  std::vector<Vec2> obstacle_at(10), target_at(10);
  for (int k = 0; k < 10; ++k) obstacle_at[k] = Vec2(k, 2.0 * k), target_at[k] = Vec2(k, -k);
  std::vector<KBase> out(static_cast<std::size_t>(count));
  for (KBase& m : out) {
    for (int k = 0; k < 4; ++k) m.searched.insert(id(rng) * 7 + id(rng));
    const int o = id(rng), t = id(rng);
    m.obstacles[o] = tm_::ObstacleInfo{obstacle_at[o], 0.1 * o + 0.2};
    m.targets[t] = tm_::TargetInfo{target_at[t], t % 3 == 0};
    tm_::TargetState s;
    s.phase = static_cast<tm_::TargetPhase>(phase(rng));
    s.robot = robot(rng);
    s.helper = robot(rng);
    s.position = Vec2(xy(rng), xy(rng));
    s.stamp = stamp(rng);
    s.writer = robot(rng);
    m.states[id(rng)] = s;
    tm_::PoseEntry p;
    p.stamp = stamp(rng);
    p.position = Vec2(xy(rng), xy(rng));
    p.mode = phase(rng);
    m.teammates[robot(rng) + 1] = p;
  }
  return out;
}

}  // namespace

TEST(TeamKBase, MergeIsIdempotentCommutativeUnderPermutationAndDuplication) {
  std::mt19937 rng(42);
  for (int trial = 0; trial < 200; ++trial) {
    const std::vector<KBase> msgs = randomMessages(rng, 12);
    KBase ref;
    for (const KBase& m : msgs) ref.merge(m);
    // Any order, every message delivered one to three times.
    std::vector<KBase> delivery;
    std::uniform_int_distribution<int> times(1, 3);
    for (const KBase& m : msgs)
      for (int k = times(rng); k > 0; --k) delivery.push_back(m);
    std::shuffle(delivery.begin(), delivery.end(), rng);
    KBase got;
    for (const KBase& m : delivery) got.merge(m);
    ASSERT_EQ(got, ref) << "trial " << trial;
    // Idempotent: merging anything already in changes nothing; merging KBases is the same join.
    for (const KBase& m : msgs) ASSERT_FALSE(got.merge(m));
    KBase a, b;
    for (std::size_t k = 0; k < msgs.size() / 2; ++k) a.merge(msgs[k]);
    for (std::size_t k = msgs.size() / 2; k < msgs.size(); ++k) b.merge(msgs[k]);
    KBase ab = a, ba = b;
    ab.merge(b);
    ba.merge(a);
    ASSERT_EQ(ab, ref);
    ASSERT_EQ(ba, ref);
  }
}

TEST(TeamKBase, ReturnedTargetStaysReturnedAndLaterWritesWin) {
  KBase kb;
  tm_::TargetState claimed;
  claimed.phase = tm_::TargetPhase::kClaimed;
  claimed.robot = 1;
  claimed.stamp = 10;
  claimed.writer = 1;
  EXPECT_TRUE(kb.setState(3, claimed));
  tm_::TargetState found = claimed;
  found.phase = tm_::TargetPhase::kFound;
  found.stamp = 5;  // older: ignored
  EXPECT_FALSE(kb.setState(3, found));
  EXPECT_EQ(kb.state(3).phase, tm_::TargetPhase::kClaimed);
  tm_::TargetState returned = claimed;
  returned.phase = tm_::TargetPhase::kReturned;
  returned.stamp = 11;
  EXPECT_TRUE(kb.setState(3, returned));
  found.stamp = 1000;  // newer, but the target is back home
  EXPECT_FALSE(kb.setState(3, found));
  EXPECT_EQ(kb.state(3).phase, tm_::TargetPhase::kReturned);
  EXPECT_EQ(kb.returned(), 1);
}

namespace {

// Kahn's algorithm: true when the directed graph has no cycle.
template <class Node>
bool acyclic(const std::set<std::pair<Node, Node>>& edges) {
  std::map<Node, int> indeg;
  std::map<Node, std::vector<Node>> out;
  for (const auto& e : edges) {
    indeg[e.first];
    ++indeg[e.second];
    out[e.first].push_back(e.second);
  }
  std::vector<Node> ready;
  for (const auto& n : indeg)
    if (n.second == 0) ready.push_back(n.first);
  std::size_t seen = 0;
  while (!ready.empty()) {
    const Node n = ready.back();
    ready.pop_back();
    ++seen;
    for (const Node& m : out[n])
      if (--indeg[m] == 0) ready.push_back(m);
  }
  return seen == indeg.size();
}

using Key = decltype(tm_::SpecificMode().key());

}  // namespace

TEST(TeamModes, TheSeedsSwitchesExistAndTheGraphIsAcyclic) {
  using G = tm_::GenericMode;
  using E = tm_::ModeEvent;
  const tm_::ModeState search;
  EXPECT_EQ(tm_::switchMode(search, E::kPickedSmall)->mode, G::kTransportSObject);
  EXPECT_EQ(tm_::switchMode(search, E::kReachedBig)->mode, G::kAssignmentInitiate);
  EXPECT_EQ(tm_::switchMode(search, E::kHeardInitiate)->mode, G::kAssignmentReply);
  EXPECT_FALSE(tm_::switchMode(search, E::kBonded));
  EXPECT_FALSE(tm_::switchMode(search, E::kDelivered));
  // Without the two switch counters the seed's three knowledge counts repeat: Search ->
  // TransportSObject -> Search with nothing new found would be a cycle.
  const tm_::ModeState back =
      *tm_::switchMode(*tm_::switchMode(search, E::kPickedSmall), E::kDelivered);
  EXPECT_EQ(back.mode, G::kSearch);
  EXPECT_FALSE(back == search);
  // Random event sequences with growing knowledge: every switch raises the key, and the graph
  // of specific modes met has no cycle.
  std::mt19937 rng(7);
  std::set<std::pair<Key, Key>> edges;
  for (int run = 0; run < 300; ++run) {
    tm_::SpecificMode s;
    s.unsearched = 20;
    for (int k = 0; k < 60; ++k) {
      const auto e = static_cast<E>(std::uniform_int_distribution<int>(0, 7)(rng));
      const auto n = tm_::switchMode(s.state, e);
      if (std::uniform_int_distribution<int>(0, 3)(rng) == 0 && s.unsearched > 0) --s.unsearched;
      if (std::uniform_int_distribution<int>(0, 9)(rng) == 0) ++s.targets;
      if (!n) continue;
      tm_::SpecificMode t = s;
      t.state = *n;
      ASSERT_LT(s.key(), t.key()) << tm_::toString(e);
      edges.insert({s.key(), t.key()});
      s = t;
    }
  }
  EXPECT_GT(edges.size(), 100u);
  EXPECT_TRUE(acyclic(edges));
  // The checker finds a cycle when there is one.
  std::set<std::pair<int, int>> cyc{{1, 2}, {2, 3}, {3, 1}};
  EXPECT_FALSE(acyclic(cyc));
}

namespace {

// Runs HelpNego sessions among n robots over a lossy channel; `holding` robots initiate at 0.
struct NegoWorld {
  std::vector<tm_::HelpNego> robots;
  std::vector<Vec2> pos;
  std::vector<std::pair<double, tm_::NegoMessage>> queue;
  std::mt19937 rng{3};
  double drop = 0.0, t = 0.0;
  NegoWorld(int n, double drop_rate) : drop(drop_rate) {
    for (int i = 0; i < n; ++i) robots.emplace_back(i), pos.emplace_back(i * 1.0, 0.0);
  }
  void send(const std::vector<tm_::NegoMessage>& ms) {
    for (const auto& m : ms)
      if (std::uniform_real_distribution<double>(0, 1)(rng) >= drop) queue.emplace_back(t + 0.1, m);
  }
  void step(const std::set<int>& holders) {
    t += 0.1;
    std::vector<std::pair<double, tm_::NegoMessage>> due, later;
    for (auto& q : queue) (q.first <= t + 1e-9 ? due : later).push_back(q);
    queue.swap(later);
    for (const auto& q : due)
      for (std::size_t i = 0; i < robots.size(); ++i) {
        const int id = static_cast<int>(i);
        const bool free = !holders.count(id) || robots[i].role() != tm_::NegoRole::kInitiator;
        auto cost = [&](const tm_::NegoMessage& m) { return (Vec2(m.x, m.y) - pos[i]).norm(); };
        send(robots[i].receive(q.second, t, free, cost));
      }
    for (auto& r : robots) send(r.tick(t));
  }
};

}  // namespace

TEST(TeamHelpNego, TwoRobotsHoldingBigTargetsAtOnceDoNotDeadlock) {
  for (double drop : {0.0, 0.3}) {
    NegoWorld w(2, drop);
    w.robots[0].initiate(10, 0.0, 0.0, 0.0, 5);
    w.robots[1].initiate(11, 1.0, 0.0, 0.0, 5);  // same step: the robot id breaks the tie
    bool yielded = false;
    int k = 0;
    for (; k < 600; ++k) {
      w.step({0, 1});
      yielded = yielded || w.robots[1].takeYielded();
      if (w.robots[0].accepted() && w.robots[1].role() == tm_::NegoRole::kHelper) break;
    }
    ASSERT_LT(k, 600) << "no helper found, drop " << drop;
    EXPECT_TRUE(yielded);
    EXPECT_EQ(w.robots[0].partner(), 1);
    EXPECT_EQ(w.robots[1].partner(), 0);
    EXPECT_EQ(w.robots[1].target(), 10);
  }
}

TEST(TeamHelpNego, OneHelperPerTargetAndTheNearestIsAwarded) {
  NegoWorld w(5, 0.2);
  w.robots[0].initiate(20, 0.0, 0.0, 0.0, 1);
  w.robots[4].initiate(21, 4.0, 0.0, 0.0, 1);
  for (int k = 0; k < 400; ++k) {
    w.step({0, 4});
    std::map<int, int> helpers;  // target -> helpers
    for (const auto& r : w.robots)
      if (r.role() == tm_::NegoRole::kHelper) ++helpers[r.target()];
    for (const auto& h : helpers) ASSERT_LE(h.second, 1) << "target " << h.first << " at " << w.t;
  }
  ASSERT_TRUE(w.robots[0].accepted());
  ASSERT_TRUE(w.robots[4].accepted());
  EXPECT_NE(w.robots[0].partner(), w.robots[4].partner());
  // The nearest free robots: robot 1 (1 m from target 20) and robot 3 (1 m from target 21).
  EXPECT_EQ(w.robots[0].partner(), 1);
  EXPECT_EQ(w.robots[4].partner(), 3);
  // Release frees the helper; the other candidate timed out.
  w.send(w.robots[0].release(w.t));
  for (int k = 0; k < 50; ++k) w.step({4});
  EXPECT_EQ(w.robots[1].role(), tm_::NegoRole::kFree);
  EXPECT_EQ(w.robots[2].role(), tm_::NegoRole::kFree);
  EXPECT_TRUE(w.robots[1].takeDropped());
}

TEST(TeamHelpNego, ALostAwardeeIsReplaced) {
  NegoWorld w(3, 0.0);
  w.robots[0].initiate(30, 0.0, 0.0, 0.0, 1);
  for (int k = 0; k < 30 && !w.robots[0].accepted(); ++k) w.step({0});
  ASSERT_TRUE(w.robots[0].accepted());
  const int first = w.robots[0].partner();
  w.robots[0].lost(first, w.t);                                      // it failed
  w.robots[static_cast<std::size_t>(first)] = tm_::HelpNego(first);  // a dead robot says nothing
  w.pos[static_cast<std::size_t>(first)] = Vec2(1e6, 0);
  for (int k = 0; k < 60 && !w.robots[0].accepted(); ++k) w.step({0});
  ASSERT_TRUE(w.robots[0].accepted());
  EXPECT_NE(w.robots[0].partner(), first);
}

namespace {

tm_::TeamScenario field(int robots, std::uint32_t seed, tm_::TeamOptions& to) {
  tm_::ScenarioOptions so;
  so.seed = seed;
  to.robots = robots;
  to.seed = seed;
  return tm_::openField(so, to);
}

void expectComplete(const tm_::TeamResult& r) {
  EXPECT_EQ(r.targets_returned, r.targets_total) << r.summary();
  EXPECT_EQ(r.collisions_robot_robot, 0) << r.summary();
  EXPECT_EQ(r.collisions_obstacle, 0) << r.summary();
  EXPECT_EQ(r.status, tm_::TeamStatus::kCompleted) << r.summary();
}

}  // namespace

TEST(TeamSimulator, CompletesDeterministicallyWithAnAcyclicSwitchGraph) {
  tm_::TeamOptions to;
  const tm_::TeamScenario sc = field(4, 3, to);
  EXPECT_EQ(sc.sectors.size(), 100u);
  EXPECT_EQ(sc.targets.size(), 4u);
  const tm_::TeamResult a = tm_::runTeam(sc, to), b = tm_::runTeam(sc, to);
  expectComplete(a);
  EXPECT_GT(a.sectors_searched, a.sectors_total / 2);  // the run ends with the last target home
  EXPECT_LE(a.sectors_searched, a.sectors_total);
  EXPECT_EQ(a.steps, b.steps);
  EXPECT_EQ(a.heading_change_sum, b.heading_change_sum);
  EXPECT_GE(a.negotiations, 1);
  EXPECT_GT(a.mode_time[static_cast<int>(tm_::GenericMode::kTransportBObject)], 0.0);
  EXPECT_GT(a.min_separation, 2 * to.robot_radius);
  std::set<std::pair<Key, Key>> edges;
  for (const tm_::ModeSwitch& s : a.switches) {
    EXPECT_LT(s.from.key(), s.to.key());
    edges.insert({s.from.key(), s.to.key()});
  }
  EXPECT_TRUE(acyclic(edges));
}

TEST(TeamSimulator, ARobotFailingWhileBondedOrAsTheAwardedHelper) {
  tm_::TeamOptions to;
  const tm_::TeamScenario sc = field(4, 3, to);
  // Find a bonded robot and an awarded helper on the way, then fail each of them there.
  tm_::TeamSimulator probe(sc, to);
  int bonded = -1, helper = -1;
  double t_bonded = 0.0, t_helper = 0.0;
  while (!probe.done() && (bonded < 0 || helper < 0)) {
    probe.step();
    for (int i = 0; i < to.robots; ++i) {
      if (helper < 0 && probe.nego(i).role() == tm_::NegoRole::kHelper &&
          probe.mode(i) == tm_::GenericMode::kAssignmentReply)
        helper = i, t_helper = probe.time() + 0.5;
      if (bonded < 0 && probe.mode(i) == tm_::GenericMode::kTransportBObject)
        bonded = i, t_bonded = probe.time() + 2.0;
    }
  }
  ASSERT_GE(bonded, 0);
  ASSERT_GE(helper, 0);
  for (const auto& f : {std::make_pair(bonded, t_bonded), std::make_pair(helper, t_helper)}) {
    tm_::TeamOptions fo = to;
    fo.faults = {f};
    SCOPED_TRACE("robot " + std::to_string(f.first) + " fails at " + std::to_string(f.second));
    tm_::TeamSimulator sim(sc, fo);
    const tm_::TeamResult r = sim.run();
    expectComplete(r);
    EXPECT_FALSE(sim.alive(f.first));
  }
}

TEST(TeamSimulator, CompletesOverALossyDelayedChannelAndOnARealMap) {
  tm_::TeamOptions to;
  const tm_::TeamScenario sc = field(4, 5, to);
  to.drop = 0.5;
  to.delay = 0.2;
  const tm_::TeamResult r = tm_::runTeam(sc, to);
  expectComplete(r);
  EXPECT_GT(r.messages_dropped, r.messages_sent / 3);
  EXPECT_LT(r.messages_dropped, 2 * r.messages_sent / 3);
  tm_::TeamOptions mo;
  tm_::ScenarioOptions so;
  so.seed = 2;
  const tm_::TeamScenario map = tm_::onMap(
      harmonic_nav::loadMap(HARMONIC_NAV_SOURCE_DIR "/maps/turtlebot3_world/map.yaml").grid,
      "turtlebot3_world", so, mo);
  expectComplete(tm_::runTeam(map, mo));
  mo.nav.field_model = tm_::FieldModel::kHarmonic;  // the transport modes on the harmonic field
  expectComplete(tm_::runTeam(map, mo));
}

TEST(TeamSimulator, OptionsNameTheBadKey) {
  tm_::TeamOptions to;
  to.drop = 1.0;
  try {
    to.validate();
    FAIL() << "drop = 1 accepted";
  } catch (const harmonic_nav::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("key 'drop'"), std::string::npos) << e.what();
  }
  to = tm_::TeamOptions();
  to.faults = {{7, 1.0}};
  EXPECT_THROW(to.validate(), harmonic_nav::InputError);
}
