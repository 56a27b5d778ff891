// The swarm simulator (core/swarm/simulator.hpp) with the controller: maintenance converges to
// the spacing, no collisions, partition splits the swarm at an obstacle, escape gets a robot
// out of a dead end, determinism by seed, no common frame (headings and translations).
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "harmonic_nav/core/error.hpp"
#include "harmonic_nav/core/geometry.hpp"
#include "harmonic_nav/core/swarm/simulator.hpp"

namespace hn = harmonic_nav;
namespace sw = harmonic_nav::swarm;

namespace {

/// An arena of w x h metres (0.1 m cells) with a wall of 0.5 m around it.
hn::OccupancyGrid arena(double w, double h) {
  hn::GridInfo info;
  info.width = static_cast<int>(std::lround(w / 0.1));
  info.height = static_cast<int>(std::lround(h / 0.1));
  info.resolution = 0.1;
  hn::OccupancyGrid g(info, hn::occupancy::kFree);
  for (int y = 0; y < info.height; ++y)
    for (int x = 0; x < info.width; ++x)
      if (x < 5 || y < 5 || x >= info.width - 5 || y >= info.height - 5)
        g(x, y) = hn::occupancy::kOccupied;
  return g;
}
void fillBox(hn::OccupancyGrid& g, double x0, double y0, double x1, double y1) {
  for (int y = 0; y < g.info().height; ++y)
    for (int x = 0; x < g.info().width; ++x) {
      const double cx = (x + 0.5) * 0.1, cy = (y + 0.5) * 0.1;
      if (cx >= x0 && cx <= x1 && cy >= y0 && cy <= y1) g(x, y) = hn::occupancy::kOccupied;
    }
}

double dist(const hn::Pose2D& a, const hn::Pose2D& b) {
  return std::hypot(a.x - b.x, a.y - b.y);
}

}  // namespace

TEST(SwarmScenarios, MapsAndNamesAreTheSeedsEnvironments) {
  const sw::Scenario a = sw::scenarioFig11(), b = sw::scenarioFig13();
  EXPECT_EQ(a.name, "fig11");
  EXPECT_EQ(b.name, "fig13");
  ASSERT_EQ(a.dead_ends.size(), 1u);
  ASSERT_EQ(b.dead_ends.size(), 1u);
  EXPECT_EQ(a.obstacle_segments.size(), 3u + 12u);  // a triangle and a cup of three boxes
  // Start and goal are free, a point inside the triangle is not.
  hn::Cell c;
  ASSERT_TRUE(a.map.info().worldToCell(a.start.x(), a.start.y(), c));
  EXPECT_EQ(a.map(c.x, c.y), hn::occupancy::kFree);
  ASSERT_TRUE(a.map.info().worldToCell(21.0, 8.5, c));
  EXPECT_EQ(a.map(c.x, c.y), hn::occupancy::kOccupied);
  EXPECT_THROW(sw::scenarioByName("fig12"), hn::InputError);
}

TEST(SwarmScenarios, Fig11PassagewayDepthIsAVariantOfTheLayout) {
  // The default is 7 m deep: the closed end at x = 24 (inside its walls), its box [17, 24].
  const sw::Scenario deep = sw::scenarioFig11(), shallow = sw::scenarioFig11(2.0);
  ASSERT_EQ(deep.dead_ends.size(), 1u);
  ASSERT_EQ(shallow.dead_ends.size(), 1u);
  EXPECT_DOUBLE_EQ(deep.dead_ends[0].x1, 24.0);
  EXPECT_DOUBLE_EQ(shallow.dead_ends[0].x1, 19.0);
  // A point 1 m inside the closed end of the shallow one is free in the default (inside it).
  hn::Cell c;
  ASSERT_TRUE(deep.map.info().worldToCell(19.2, 15.5, c));
  EXPECT_EQ(deep.map(c.x, c.y), hn::occupancy::kFree);
  EXPECT_EQ(shallow.map(c.x, c.y), hn::occupancy::kOccupied);
  try {
    sw::scenarioFig11(0.0);
    FAIL() << "no error for depth 0";
  } catch (const hn::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("passage_depth"), std::string::npos) << e.what();
  }
  EXPECT_THROW(sw::scenarioFig11(25.0), hn::InputError);
}

TEST(SwarmSim, MaintenanceConvergesThreeRobotsToTheSpacing) {
  sw::SimOptions so;
  so.robots = 3;
  sw::Simulator sim(
      sw::scenarioFromMap(arena(20, 20), "open", sw::Vec2(10, 10), sw::Vec2(18.5, 18.5)), so);
  // No goal sensor, far from the goal: maintenance alone. Start far from the triangle of sides d_u.
  sim.setRobots({{9.0, 9.0, 0.3}, {10.7, 9.3, -2.0}, {9.6, 10.5, 1.1}}, {false, false, false});
  for (int k = 0; k < 150; ++k) sim.step();  // 15 s, within lost_time (20 s) of rest
  const auto& r = sim.robots();
  for (std::size_t i = 0; i < 3; ++i)
    for (std::size_t j = i + 1; j < 3; ++j)
      EXPECT_NEAR(dist(r[i].pose, r[j].pose), so.robot.spacing, 0.05) << i << "-" << j;
}

TEST(SwarmSim, NoCollisionsOnTheSeedsCourse) {
  sw::SimOptions so;
  so.time_limit = 80.0;
  so.record = false;
  for (const char* name : {"fig11", "fig13"}) {
    const sw::SimResult r = sw::runSwarm(sw::scenarioByName(name), so);
    EXPECT_EQ(r.collisions, 0) << name << ": " << r.summary();
    EXPECT_GE(r.min_separation, 2.0 * so.robot.robot_radius) << r.summary();
  }
}

TEST(SwarmSim, PartitionSplitsTheSwarmAtAFork) {
  // A box ahead with a way on either side; a goal sensor on each side of its axis. With
  // partition each takes the passageway on its own side (f_j = w_j / d_j): the swarm splits.
  hn::OccupancyGrid g = arena(24, 14);
  fillBox(g, 10.0, 5.5, 12.0, 8.5);
  auto ends = [&](bool partition) {
    sw::SimOptions so;
    so.robots = 2;
    so.time_limit = 14.0;
    so.robot.partition = partition;
    so.robot.unification = false;
    sw::Simulator sim(sw::scenarioFromMap(g, "fork", sw::Vec2(6, 7), sw::Vec2(22, 7)), so);
    sim.setRobots({{7.0, 7.45, 0.0}, {7.0, 6.55, 2.0}}, {true, true});
    const sw::SimResult r = sim.run();
    int above = 0, below = 0;
    for (const auto& t : r.trajectories) {
      bool a = false, b = false;
      for (const auto& p : t)
        if (p.x() > 10.5 && p.x() < 11.5) a = a || p.y() > 8.5, b = b || p.y() < 5.5;
      above += a;
      below += b;
    }
    EXPECT_EQ(r.collisions, 0);
    return std::make_pair(above, below);
  };
  const auto on = ends(true);
  EXPECT_EQ(on.first, 1);
  EXPECT_EQ(on.second, 1);
  // Without it they press against the box's face (the goal straight behind it) and pass late.
  const auto off = ends(false);
  EXPECT_LT(off.first + off.second, 2);
}

TEST(SwarmSim, PartitionSplitsTheSwarmOnFig13) {
  sw::SimOptions so;
  so.time_limit = 45.0;
  so.record = false;
  const sw::SimResult on = sw::runSwarm(sw::scenarioFig13(), so);
  EXPECT_GE(on.groups_max, 2) << on.summary();
  EXPECT_EQ(on.collisions, 0);
}

TEST(SwarmSim, EscapeGetsARobotOutOfADeadEnd) {
  // A cup open to the left, [8, 14] x [4, 8] inside; the goal beyond its closed end.
  hn::OccupancyGrid g = arena(20, 12);
  fillBox(g, 8.0, 3.6, 14.4, 4.0);
  fillBox(g, 8.0, 8.0, 14.4, 8.4);
  fillBox(g, 14.0, 3.6, 14.4, 8.4);
  auto run = [&](bool escape) {
    sw::SimOptions so;
    so.robots = 1;
    so.goal_radius = 1.5;  // the goal sensor stops d_u from the goal
    so.time_limit = 120.0;
    so.robot.escape = escape;
    sw::Simulator sim(sw::scenarioFromMap(g, "cup", sw::Vec2(11, 6), sw::Vec2(18, 6)), so);
    sim.setRobots({{11.0, 6.0, 0.4}}, {true});
    return sim.run();
  };
  const sw::SimResult off = run(false);
  EXPECT_EQ(off.reached, 0) << off.summary();
  ASSERT_FALSE(off.trajectories[0].empty());
  EXPECT_GT(off.trajectories[0].back().x(), 8.0);  // still in the cup
  EXPECT_EQ(off.traps, 0);
  const sw::SimResult on = run(true);
  EXPECT_EQ(on.reached, 1) << on.summary();
  EXPECT_GE(on.traps, 1);
  EXPECT_EQ(on.collisions, 0);
}

TEST(SwarmSim, DeterministicBySeed) {
  sw::SimOptions so;
  so.robots = 10;
  so.time_limit = 25.0;
  const sw::SimResult a = sw::runSwarm(sw::scenarioFig11(), so);
  const sw::SimResult b = sw::runSwarm(sw::scenarioFig11(), so);
  ASSERT_EQ(a.trajectories.size(), b.trajectories.size());
  for (std::size_t i = 0; i < a.trajectories.size(); ++i)
    EXPECT_EQ(a.trajectories[i], b.trajectories[i]);
  so.seed = 2;
  const sw::SimResult c = sw::runSwarm(sw::scenarioFig11(), so);
  EXPECT_NE(a.trajectories[0], c.trajectories[0]);
}

TEST(SwarmSim, NoCommonFrameHeadingsAndTranslationDoNotMatter) {
  sw::SimOptions so;
  so.robots = 8;
  const sw::Scenario sc = sw::scenarioFig11();
  sw::Simulator a(sc, so);
  // Turn every robot by a different multiple of the beam spacing: the same world behaviour.
  std::vector<hn::Pose2D> poses;
  std::vector<bool> senses;
  for (std::size_t i = 0; i < a.robots().size(); ++i) {
    hn::Pose2D p = a.robots()[i].pose;
    p.yaw = hn::wrapAngle(p.yaw + static_cast<double>(7 * i + 3) * 2.0 * hn::kPi / so.beams);
    poses.push_back(p);
    senses.push_back(a.robots()[i].senses_goal);
  }
  sw::Simulator b(sc, so);
  b.setRobots(poses, senses);
  // The same course moved by (4, -2) m.
  sw::Scenario moved = sc;
  hn::GridInfo info = moved.map.info();
  info.origin.x += 4.0;
  info.origin.y -= 2.0;
  moved.map =
      hn::OccupancyGrid(info, std::vector<std::int8_t>(sc.map.data().begin(), sc.map.data().end()));
  moved.start += sw::Vec2(4.0, -2.0);
  moved.goal += sw::Vec2(4.0, -2.0);
  sw::Simulator c(moved, so);
  for (int k = 0; k < 60; ++k) a.step(), b.step(), c.step();
  int moved_far = 0;
  for (std::size_t i = 0; i < a.robots().size(); ++i) {
    const hn::Pose2D &pa = a.robots()[i].pose, &pb = b.robots()[i].pose, &pc = c.robots()[i].pose;
    EXPECT_NEAR(pa.x, pb.x, 1e-6) << i;
    EXPECT_NEAR(pa.y, pb.y, 1e-6) << i;
    EXPECT_NEAR(pa.x + 4.0, pc.x, 1e-6) << i;
    EXPECT_NEAR(pa.y - 2.0, pc.y, 1e-6) << i;
    moved_far += std::hypot(pa.x - sc.start.x(), pa.y - sc.start.y()) > 2.0;
  }
  EXPECT_GT(moved_far, 0);
}

TEST(SwarmSim, OptionsAndRoomAreChecked) {
  sw::SimOptions so;
  so.robots = 0;
  EXPECT_THROW(sw::Simulator(sw::scenarioFig11(), so), hn::InputError);
  so = sw::SimOptions();
  so.goal_sensing = 0.0;
  EXPECT_THROW(sw::Simulator(sw::scenarioFig11(), so), hn::InputError);
  so = sw::SimOptions();
  so.robots = 50;  // no room for 50 in a 3 m box
  EXPECT_THROW(
      sw::Simulator(sw::scenarioFromMap(arena(4, 4), "box", sw::Vec2(2, 2), sw::Vec2(3, 3)), so),
      hn::InputError);
}

// Followers that escape a dead end after the goal sensors have gone on find their own way: on
// fig11 (seed 7) some of them are trapped at least once, none of them senses the goal from
// afar, and still every robot reaches the goal region without a collision.
TEST(SwarmSim, FollowersThatEscapeADeadEndStillReachTheGoal) {
  sw::SimOptions so;
  so.seed = 7;
  so.record = false;
  sw::Simulator sim(sw::scenarioFig11(), so);
  const sw::SimResult r = sim.run();
  int escaped_followers = 0;
  for (const sw::RobotState& rb : sim.robots())
    if (!rb.senses_goal && rb.memory.traps > 0) ++escaped_followers;
  EXPECT_GE(escaped_followers, 1);
  EXPECT_EQ(r.reached, r.robots) << r.summary();
  EXPECT_EQ(r.collisions, 0);
  EXPECT_EQ(r.status, sw::SimStatus::kReached);
}
