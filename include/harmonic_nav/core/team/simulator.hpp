// A seeded headless simulator of seed 002's search-and-carry-back team: Q disc robots with the
// project's kinematics (core/kinematics.hpp, holonomic, like core/swarm/), footprints and
// collision checks (sim/footprint.hpp), each running the four layers of the seed's Fig. 1:
// decision making (team/modes.hpp, the navigation functions of team/navigation.hpp), its KBase
// (team/kbase.hpp), the coordination devices ShareInfo (periodic broadcast of its pose and the
// KBase's new entries, the whole KBase every `full_every` broadcasts so that a lost message is
// repaired) and HelpNego (team/helpnego.hpp), and communication: a broadcast channel that drops
// each message with probability `drop` and delivers the rest `delay` seconds later.
//
// The world: a known map (the open field's border, or a map_server map: walls known to every
// robot), convex obstacles unknown until sensed (discs: the seed's superscribed circles), small
// and big targets, the goal, sectors of `sector_size` over the free space. A sector is searched
// when a robot comes within `sensing_radius` of its centre point; obstacles and targets are found
// within the sensing radius. A robot picks up a small target at `pickup_distance`; a big one is
// carried by two robots bonded to it (a rigid pair moved by the initiator's navigation function).
// Faults: robot k stops at time T for good (it drops what it carries; a bond breaks).
// Collisions (robot-obstacle, robot-robot) are counted on the true world. ROS-free.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "harmonic_nav/core/grid.hpp"
#include "harmonic_nav/core/team/helpnego.hpp"
#include "harmonic_nav/core/team/kbase.hpp"
#include "harmonic_nav/core/team/modes.hpp"
#include "harmonic_nav/core/team/navigation.hpp"

namespace harmonic_nav {
namespace team {

struct Sector {
  Vec2 point = Vec2::Zero();              ///< the free point the sweep is made from [m]
  double x0 = 0, y0 = 0, x1 = 0, y1 = 0;  ///< its square
};

struct WorldTarget {
  Vec2 position = Vec2::Zero();
  bool big = false;
};

/// The world a team works in.
struct TeamScenario {
  std::string name;
  OccupancyGrid map;                    ///< the known map (walls); hidden obstacles are not in it
  std::vector<ObstacleInfo> obstacles;  ///< hidden convex obstacles (discs)
  std::vector<WorldTarget> targets;
  std::vector<Sector> sectors;
  std::vector<Vec2> starts;  ///< one per robot
  Vec2 goal = Vec2::Zero();
};

struct ScenarioOptions {
  double width = 10.0, height = 10.0;                           ///< [m] the open field (M x N)
  double resolution = 0.05;                                     ///< [m] of the open field's grid
  int small = 3;                                                ///< small targets, >= 0
  int big = 1;                                                  ///< big targets, >= 0
  int obstacles = 4;                                            ///< hidden obstacles, >= 0
  double obstacle_radius_min = 0.2, obstacle_radius_max = 0.4;  ///< [m]
  double sector_size = 1.0;                                     ///< [m] one sensor sweep, > 0
  std::uint32_t seed = 1;
  /// Throws harmonic_nav::InputError naming the key and value.
  void validate() const;
};

struct TeamOptions {
  int robots = 4;                 ///< Q, 1..64
  double robot_radius = 0.1;      ///< [m]
  double target_radius = 0.05;    ///< [m]
  double max_speed = 0.3;         ///< [m/s] alpha of the control law
  double dt = 0.1;                ///< [s] control interval
  double sensing_radius = 0.8;    ///< [m]
  double goal_radius = 0.4;       ///< [m] a target within this of the goal is returned
  double pickup_distance = 0.17;  ///< [m] centre to target for a pick-up or a bond
  double share_period = 0.5;      ///< [s] ShareInfo broadcast period
  int full_every = 4;             ///< every n-th broadcast carries the whole KBase, >= 1
  double drop = 0.0;              ///< probability a message is lost, [0, 1)
  double delay = 0.0;             ///< [s] channel delay, >= 0
  double lost_after = 3.0;        ///< [s] a teammate silent this long is taken as failed
  double replan_period = 1.0;     ///< [s] grid path and sector choice refreshed this often
  double time_limit = 900.0;      ///< [s] simulated
  std::uint32_t seed = 1;         ///< the channel's drops
  std::vector<std::pair<int, double>> faults;  ///< robot k stops at time T [s]
  NavigationOptions nav;
  HelpNegoOptions nego;
  bool record = true;  ///< keep the trajectories
  double wallMargin(double resolution) const { return 0.03 + resolution; }
  double robotMargin() const { return max_speed * dt + 0.03; }
  /// [m] target centre to a bonded robot's centre, at most: room for a helper beside a failed
  /// partner that still stands at the target.
  double bondDistance() const { return pickup_distance + 0.06; }
  /// [m] the radius of a bonded pair about its target (nominal: both at pickup_distance).
  double pairRadius() const { return pickup_distance + robot_radius; }
  /// Throws harmonic_nav::InputError naming the key and value.
  void validate() const;
};

/// An open M x N field with border walls, hidden disc obstacles, targets, sectors; robots start
/// around the goal in a corner.
TeamScenario openField(const ScenarioOptions& so, const TeamOptions& to);
/// The same on a loaded map: sectors over the free space reachable from the goal, the goal at
/// the reachable cell of most clearance (or `goal` when given), obstacles and targets placed
/// with the clearance a bonded pair needs.
TeamScenario onMap(OccupancyGrid map, const std::string& name, const ScenarioOptions& so,
                   const TeamOptions& to, const Vec2* goal = nullptr);

enum class TeamStatus { kCompleted, kIncomplete, kCollision };
const char* toString(TeamStatus s);

/// One robot's mode switch, for the acyclicity check.
struct ModeSwitch {
  int robot = -1;
  SpecificMode from, to;
  double time = 0.0;
};

struct TeamResult {
  TeamStatus status = TeamStatus::kIncomplete;
  std::string reason;  ///< why not completed
  int robots = 0;
  int targets_total = 0, targets_returned = 0;
  int sectors_total = 0, sectors_searched = 0;
  double time = 0.0;  ///< [s] simulated: when the last target was returned, else the end
  int steps = 0;
  int collisions_robot_robot = 0, collisions_obstacle = 0;
  double min_separation = 0.0;      ///< [m] centre distance between two robots, smallest seen
  double heading_change_sum = 0.0;  ///< [rad] sum over robots and steps of |turn of the motion|
  int messages_sent = 0, messages_dropped = 0;
  std::array<double, kGenericModes> mode_time{};  ///< [s] robot-seconds in each generic mode
  int safety_stops = 0;  ///< steps where the safety filter changed the law's command
  int negotiations = 0;  ///< awards made
  int escapes = 0;       ///< stalls left along the grid path (local minima of phi)
  double wall_seconds = 0.0;
  std::vector<std::vector<Vec2>> trajectories;
  std::vector<ModeSwitch> switches;
  std::string summary() const;
};

class TeamSimulator {
 public:
  TeamSimulator(TeamScenario scenario, TeamOptions options);
  ~TeamSimulator();
  TeamSimulator(const TeamSimulator&) = delete;
  TeamSimulator& operator=(const TeamSimulator&) = delete;
  const TeamScenario& scenario() const { return scenario_; }
  double time() const;
  void step();
  bool done() const;
  TeamResult result() const;
  TeamResult run();
  /// The KBase of robot i (tests).
  const KBase& kbase(int i) const;
  GenericMode mode(int i) const;
  const HelpNego& nego(int i) const;
  bool alive(int i) const;

 private:
  struct Impl;
  TeamScenario scenario_;
  Impl* impl_;
};

TeamResult runTeam(const TeamScenario& scenario, const TeamOptions& options);

}  // namespace team
}  // namespace harmonic_nav
