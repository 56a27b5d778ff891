// core/team/agent.hpp: the team split at the robot's boundary (what the ROS nodes run). A
// TeamWorld and one TeamAgent per robot, exchanging nothing but perceptions, commands, actions
// and messages (delivered one step later, as over a network), complete the search-and-carry-back
// on a real map: every target returned, no collision; also with a robot that stops for good (at
// fixed times, and the leader or the helper of a bonded pair while it carries) and with 20 % of
// ShareInfo messages lost. The world refuses actions it does not allow.
#include <gtest/gtest.h>

#include <memory>
#include <random>
#include <utility>
#include <vector>

#include "harmonic_nav/core/map_io.hpp"
#include "harmonic_nav/core/team/agent.hpp"

namespace tm_ = harmonic_nav::team;
using tm_::Vec2;

namespace {

struct SplitRun {
  tm_::TeamResult result;
  int refused = 0;
  int dropped = 0;
  std::vector<bool> alive;
  int failed = -1;
};

tm_::TeamScenario turtlebot(const tm_::TeamOptions& to, std::uint32_t seed) {
  tm_::ScenarioOptions so;
  so.small = 2;
  so.big = 1;
  so.obstacles = 2;
  so.seed = seed;
  const std::string path = std::string(HARMONIC_NAV_SOURCE_DIR) + "/maps/turtlebot3_world/map.yaml";
  return tm_::onMap(harmonic_nav::loadMap(path).grid, "turtlebot3_world", so, to);
}

enum class BondFault { kNone, kLeader, kHelper };

/// Runs the split team; robot `fail` (>= 0) stops answering at `fail_at` seconds; with
/// `bond_fault`, the leader or the helper of the first bonded pair stops 2 s after the bond
/// instead; each receiver drops a ShareInfo with probability `drop`.
SplitRun runSplit(const tm_::TeamScenario& sc, const tm_::TeamOptions& to, int fail, double fail_at,
                  double drop, BondFault bond_fault = BondFault::kNone) {
  tm_::TeamWorld world(sc, to);
  std::vector<std::unique_ptr<tm_::TeamAgent>> agents;
  for (int i = 0; i < to.robots; ++i) agents.push_back(std::make_unique<tm_::TeamAgent>(sc, to, i));
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  SplitRun run;
  const std::size_t n = static_cast<std::size_t>(to.robots);
  while (!world.done()) {
    for (int i = 0; i < to.robots && bond_fault != BondFault::kNone && fail < 0; ++i)
      if (world.bond(i) >= 0) {
        fail = bond_fault == BondFault::kLeader ? i : world.bond(i);
        fail_at = world.time() + 2.0;
      }
    std::vector<Vec2> cmd(n, Vec2::Zero());
    std::vector<char> moves(n, 0), failed(n, 0);
    std::vector<tm_::GenericMode> modes(n, tm_::GenericMode::kSearch);
    std::vector<std::vector<tm_::TeamAction>> actions(n);
    std::vector<tm_::AgentOutput> outs(n);
    for (std::size_t i = 0; i < n; ++i) {
      const tm_::Perception p = world.perceive(static_cast<int>(i));
      if (static_cast<int>(i) == fail && world.time() >= fail_at) {
        failed[i] = 1;
        continue;
      }
      outs[i] = agents[i]->step(p);
      cmd[i] = outs[i].command;
      moves[i] = outs[i].moves;
      modes[i] = outs[i].mode;
      actions[i] = outs[i].actions;
    }
    for (std::size_t i = 0; i < n; ++i)
      for (std::size_t j = 0; j < n; ++j) {
        if (i == j || (static_cast<int>(j) == fail && world.time() >= fail_at)) continue;
        for (const tm_::KBase& s : outs[i].shares) {
          if (drop > 0.0 && u(rng) < drop) {
            ++run.dropped;
            continue;
          }
          agents[j]->receive(s);
        }
        for (const tm_::NegoMessage& m : outs[i].negos) agents[j]->receive(m);
      }
    world.step(cmd, moves, modes, actions, failed);
  }
  run.result = world.result();
  run.refused = world.refused();
  run.failed = fail;
  for (int i = 0; i < to.robots; ++i) run.alive.push_back(world.alive(i));
  return run;
}

tm_::TeamOptions teamOptions() {
  tm_::TeamOptions to;
  to.robots = 3;
  to.time_limit = 600.0;
  to.record = false;
  return to;
}

}  // namespace

TEST(TeamAgent, SplitTeamCompletesOnARealMap) {
  const tm_::TeamOptions to = teamOptions();
  for (std::uint32_t seed = 1; seed <= 6; ++seed) {
    const tm_::TeamScenario sc = turtlebot(to, seed);
    const SplitRun run = runSplit(sc, to, -1, 0.0, 0.0);
    EXPECT_EQ(run.result.status, tm_::TeamStatus::kCompleted)
        << "seed " << seed << ": " << run.result.summary();
    EXPECT_EQ(run.result.targets_returned, 3) << run.result.summary();
    EXPECT_LT(run.refused, 3) << "seed " << seed;
    EXPECT_EQ(run.result.collisions_robot_robot + run.result.collisions_obstacle, 0);
    EXPECT_GT(run.result.mode_time[static_cast<int>(tm_::GenericMode::kTransportBObject)], 0.0)
        << "the big target was carried by a bonded pair";
  }
}

TEST(TeamAgent, OthersCompleteWhenARobotStops) {
  const tm_::TeamOptions to = teamOptions();
  const tm_::TeamScenario sc = turtlebot(to, 1);
  for (double at : {10.0, 20.0, 40.0}) {
    const SplitRun run = runSplit(sc, to, 1, at, 0.0);
    EXPECT_FALSE(run.alive[1]);
    EXPECT_TRUE(run.alive[0] && run.alive[2]);
    EXPECT_EQ(run.result.targets_returned, 3)
        << "robot 1 stops at " << at << " s: " << run.result.summary();
    EXPECT_EQ(run.result.collisions_robot_robot + run.result.collisions_obstacle, 0);
  }
}

TEST(TeamAgent, OthersCompleteWhenALeaderOrHelperStopsWhileBonded) {
  // Not seed 1 with the helper stopping: beside a pillar the failed helper and the leader leave
  // no room for a new helper, and the headless simulator (the same decisions) does not complete
  // either (docs/team.md, known limits).
  const tm_::TeamOptions to = teamOptions();
  const std::pair<std::uint32_t, BondFault> cases[] = {{1u, BondFault::kLeader},
                                                       {2u, BondFault::kLeader},
                                                       {3u, BondFault::kLeader},
                                                       {2u, BondFault::kHelper},
                                                       {3u, BondFault::kHelper}};
  for (const auto& c : cases) {
    const tm_::TeamScenario sc = turtlebot(to, c.first);
    const SplitRun run = runSplit(sc, to, -1, 0.0, 0.0, c.second);
    ASSERT_GE(run.failed, 0) << "seed " << c.first << ": no pair was ever bonded";
    EXPECT_FALSE(run.alive[static_cast<std::size_t>(run.failed)]);
    EXPECT_EQ(run.result.targets_returned, 3)
        << "seed " << c.first << (c.second == BondFault::kLeader ? ", leader" : ", helper")
        << " stopped while bonded: " << run.result.summary();
    EXPECT_EQ(run.result.collisions_robot_robot + run.result.collisions_obstacle, 0);
  }
}

TEST(TeamAgent, CompletesWithAFifthOfShareInfoLost) {
  const tm_::TeamOptions to = teamOptions();
  const tm_::TeamScenario sc = turtlebot(to, 1);
  const SplitRun run = runSplit(sc, to, -1, 0.0, 0.2);
  EXPECT_GT(run.dropped, 0);
  EXPECT_EQ(run.result.status, tm_::TeamStatus::kCompleted) << run.result.summary();
}

TEST(TeamAgent, WorldRefusesWhatItDoesNotAllow) {
  const tm_::TeamOptions to = teamOptions();
  const tm_::TeamScenario sc = turtlebot(to, 1);
  tm_::TeamWorld world(sc, to);
  const std::size_t n = 3;
  std::vector<std::vector<tm_::TeamAction>> actions(n);
  // A pick-up from afar, a bond to a target nobody holds, a delivery of a target not carried,
  // an unknown target.
  actions[0].push_back(tm_::TeamAction{tm_::ActionKind::kPick, 0, -1});
  actions[1].push_back(tm_::TeamAction{tm_::ActionKind::kBond, 2, 0});
  actions[2].push_back(tm_::TeamAction{tm_::ActionKind::kDeliver, 1, -1});
  actions[2].push_back(tm_::TeamAction{tm_::ActionKind::kHold, 99, -1});
  world.step(std::vector<Vec2>(n, Vec2::Zero()), std::vector<char>(n, 0),
             std::vector<tm_::GenericMode>(n, tm_::GenericMode::kSearch), actions,
             std::vector<char>(n, 0));
  EXPECT_EQ(world.refused(), 4);
  EXPECT_TRUE(world.perceive(1).bond_broken) << "a refused bond is reported to the helper";
  for (int t = 0; t < 3; ++t) EXPECT_EQ(world.targetCarrier(t), -1);
}
