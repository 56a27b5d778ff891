// The robot team's messages (include/harmonic_nav/ros/team_messages.hpp): a KBase sent as a
// ShareInfo and read back is the same KBase (every field, exact: the receivers' join compares
// values), whatever it holds; a HelpNego message and a perception survive the trip; merging the
// messages a team sent, in any order, gives the same KBase as merging the KBases themselves.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <vector>

#include <ros/ros.h>

#include "harmonic_nav/ros/team_messages.hpp"

using namespace harmonic_nav_ros;
namespace tm_ = harmonic_nav::team;

namespace {

tm_::KBase randomKBase(std::mt19937& rng) {
  std::uniform_int_distribution<int> id(0, 30), phase(0, 3), robot(-1, 5);
  std::uniform_real_distribution<double> xy(-20.0, 20.0);
  std::uniform_int_distribution<std::int64_t> stamp(0, 1LL << 40);
  tm_::KBase kb;
  for (int k = 0; k < 8; ++k) {
    kb.searched.insert(id(rng));
    const int o = id(rng), t = id(rng);
    kb.obstacles[o] = tm_::ObstacleInfo{tm_::Vec2(0.1 * o, -0.3 * o), 0.2 + 0.01 * o};
    kb.targets[t] = tm_::TargetInfo{tm_::Vec2(0.7 * t, 0.1 * t), t % 2 == 0};
    tm_::TargetState s;
    s.phase = static_cast<tm_::TargetPhase>(phase(rng));
    s.robot = robot(rng), s.helper = robot(rng), s.position = tm_::Vec2(xy(rng), xy(rng));
    s.stamp = stamp(rng), s.writer = robot(rng);
    kb.states[t] = s;
    tm_::PoseEntry p;
    p.stamp = stamp(rng), p.position = tm_::Vec2(xy(rng), xy(rng)), p.mode = phase(rng);
    kb.teammates[robot(rng) + 1] = p;
  }
  return kb;
}

}  // namespace

TEST(TeamMessages, ShareInfoCarriesTheKBaseExactly) {
  std::mt19937 rng(3);
  for (int k = 0; k < 50; ++k) {
    const tm_::KBase kb = randomKBase(rng);
    const harmonic_nav::ShareInfo m = toMsg(4, kb);
    EXPECT_EQ(m.from, 4);
    EXPECT_TRUE(fromMsg(m) == kb) << "message " << k;
  }
  EXPECT_TRUE(fromMsg(toMsg(0, tm_::KBase())).empty());
}

TEST(TeamMessages, MergingMessagesInAnyOrderEqualsMergingTheKBases) {
  std::mt19937 rng(5);
  std::vector<tm_::KBase> sent;
  for (int k = 0; k < 12; ++k) sent.push_back(randomKBase(rng));
  tm_::KBase direct;
  for (const tm_::KBase& kb : sent) direct.merge(kb);
  for (int order = 0; order < 10; ++order) {
    std::shuffle(sent.begin(), sent.end(), rng);
    tm_::KBase via;
    for (const tm_::KBase& kb : sent) via.merge(fromMsg(toMsg(1, kb)));
    EXPECT_TRUE(via == direct) << "order " << order;
  }
}

TEST(TeamMessages, HelpNegoAndPerceptionSurviveTheTrip) {
  for (int k = 0; k <= static_cast<int>(tm_::NegoKind::kRelease); ++k) {
    tm_::NegoMessage n;
    n.kind = static_cast<tm_::NegoKind>(k);
    n.from = 2, n.to = k % 2 ? 1 : -1, n.target = 7, n.initiator = 2;
    n.priority = 123456789012LL, n.cost = 1.25, n.x = -3.5, n.y = 0.1;
    const tm_::NegoMessage b = fromMsg(toMsg(n));
    EXPECT_EQ(b.kind, n.kind);
    EXPECT_EQ(b.from, n.from);
    EXPECT_EQ(b.to, n.to);
    EXPECT_EQ(b.target, n.target);
    EXPECT_EQ(b.initiator, n.initiator);
    EXPECT_EQ(b.priority, n.priority);
    EXPECT_EQ(b.cost, n.cost);
    EXPECT_EQ(b.x, n.x);
    EXPECT_EQ(b.y, n.y);
  }
  tm_::Perception p;
  p.step = 42, p.alive = true, p.position = tm_::Vec2(1.5, -2.25), p.velocity = tm_::Vec2(0.1, 0);
  p.obstacles.emplace_back(3, tm_::ObstacleInfo{tm_::Vec2(2, 2), 0.3});
  tm_::SensedTarget t;
  t.id = 1, t.found = tm_::Vec2(4, 4), t.position = tm_::Vec2(4.5, 4), t.big = true;
  t.carrier = 0, t.holder = -1, t.helper = 2, t.returned = false;
  p.targets.push_back(t);
  p.robots.push_back(
      tm_::SensedRobot{2, tm_::Vec2(4.6, 4.1), true, tm_::GenericMode::kTransportBObject});
  p.bonded_target = 1, p.bonded_helper = 2, p.delivered = true, p.bond_broken = false;
  const tm_::Perception b = fromMsg(toMsg(p, ros::Time(7.0)));
  EXPECT_EQ(b.step, 42);
  EXPECT_EQ(b.position, p.position);
  EXPECT_EQ(b.velocity, p.velocity);
  ASSERT_EQ(b.obstacles.size(), 1u);
  EXPECT_EQ(b.obstacles[0].first, 3);
  EXPECT_TRUE(b.obstacles[0].second == p.obstacles[0].second);
  ASSERT_EQ(b.targets.size(), 1u);
  EXPECT_EQ(b.targets[0].found, t.found);
  EXPECT_EQ(b.targets[0].position, t.position);
  EXPECT_TRUE(b.targets[0].big);
  EXPECT_EQ(b.targets[0].carrier, 0);
  EXPECT_EQ(b.targets[0].helper, 2);
  ASSERT_EQ(b.robots.size(), 1u);
  EXPECT_EQ(b.robots[0].mode, tm_::GenericMode::kTransportBObject);
  EXPECT_EQ(b.bonded_target, 1);
  EXPECT_EQ(b.bonded_helper, 2);
  EXPECT_TRUE(b.delivered);
  EXPECT_FALSE(b.bond_broken);
  // A mode number out of range (from a newer sender) is clamped, not cast blindly.
  EXPECT_EQ(modeFromMsg(200), tm_::GenericMode::kTransportBObject);
}

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::Time::init();
  return RUN_ALL_TESTS();
}
