// The per-robot controller of seed 003's first chapter ("Adaptive Navigation Control for Swarms
// of Autonomous Mobile Robots"): maintenance, partition, unification and escape, all built on
// dynamic neighbour selection inside the sensing boundary SB = 2.5 d_u.
//
// The controller is a pure function of what one robot senses, in its own frame (neighbour
// positions and velocities within SB, a 360-degree range scan cut at SB, the goal if this robot
// senses it, its own odometry) and of its own memory (last travel direction, stall counter,
// escape timer, dead ends it has found, dead-reckoned by its odometry). Nothing global enters:
// no identifiers, no common frame, no messages, no leader. It returns a holonomic body twist
// (vx, vy; wz = 0) and the memory for the next call. Where the OCR of the seed is silent the
// choices are written down in docs/swarm.md. ROS-free.
#pragma once

#include <Eigen/Core>

#include <string>
#include <vector>

#include "harmonic_nav/core/kinematics.hpp"

namespace harmonic_nav {
namespace swarm {

using Vec2 = Eigen::Vector2d;

/// The controller's parameters (one set shared by every robot).
struct SwarmOptions {
  double spacing = 1.0;           ///< d_u [m], the desired distance between neighbours, > 0
  double sensing_factor = 2.5;    ///< SB = sensing_factor * d_u (the seed: 2.5), > 1
  double robot_radius = 0.15;     ///< [m] disc robots, > 0 and < spacing / 2
  double travel_speed = 0.5;      ///< [m/s] speed along the traveling direction T_i, > 0
  double max_speed = 1.0;         ///< [m/s] largest commanded speed, >= travel_speed
  double gain = 1.5;              ///< [1/s] maintenance gain toward the triangle point, > 0
  double virtual_factor = 1.0;    ///< d_v = virtual_factor * d_u (virtual point p_v), > 0
  double safety_margin = 0.05;    ///< [m] kept clear of obstacles and robots, >= 0
  double dt = 0.1;                ///< [s] control period (the safety bounds use it), > 0
  double goal_slow_factor = 2.0;  ///< a goal sensor slows within goal_slow_factor * d_u, > 0
  bool partition = true;          ///< favourite vectors f_j = w_j / d_j when the way is blocked
  bool escape = true;             ///< leave a dead end after being stalled stall_steps steps
  bool unification = true;        ///< link to robots of another group in A_U
  int stall_steps = 15;           ///< steps without motion (a wall within SB) = trapped, >= 1
  double stall_speed = 0.1;       ///< [m/s] below this (smoothed odometry) a robot is stalled, > 0
  double escape_time = 6.0;       ///< [s] time spent leaving a dead end, > 0
  double dead_end_angle = 0.87;   ///< [rad] half-angle of the cone a near dead end bars, (0, pi)
  double dead_end_radius = 0.8;   ///< a dead-end mark bars a disc of this * SB, > 0
  double dead_end_range_factor = 4;  ///< dead ends are remembered within this * SB, >= 1
  double lost_time = 20.0;           ///< [s] idle this long without the goal: set off, > 0
  int max_dead_ends = 16;            ///< dead ends remembered, >= 1
  double search_distance = 4.0;  ///< lost and this * SB along its course: a wall turns it back, > 0
  double search_offset = 2.0;    ///< the line back is this * SB to the side of the last one, > 0
  double stray_time = 10.0;      ///< [s] lost, at rest, no wall within SB this long: strays, >= 0
  double stray_duration = 10.0;  ///< [s] a stray keeps its own course, no triangle pull, > 0

  double sensingBoundary() const { return sensing_factor * spacing; }
  double virtualDistance() const { return virtual_factor * spacing; }
  /// Throws harmonic_nav::InputError naming the key and its value.
  void validate() const;
};

/// One neighbour as robot i senses it (own frame).
struct SensedNeighbour {
  Vec2 position = Vec2::Zero();  ///< [m] relative to the robot, |position| <= SB
  Vec2 velocity = Vec2::Zero();  ///< [m/s] the neighbour's motion, expressed in the robot's frame
};

/// Everything robot i senses at one control step, in its own frame.
struct Perception {
  std::vector<SensedNeighbour> neighbours;
  /// Range scan over the full circle: beam k points at angle -pi + k * 2 pi / ranges.size();
  /// +inf (or anything > SB) where nothing is within SB. At least 8 beams.
  std::vector<double> ranges;
  bool goal_sensed = false;
  Vec2 goal = Vec2::Zero();      ///< goal position relative to the robot (goal_sensed only)
  Vec2 odometry = Vec2::Zero();  ///< the robot's own velocity over the last step [m/s]

  static double beamAngle(std::size_t k, std::size_t n);
};

/// What the controller did (for pictures, tests and the ROS markers).
enum class Mode { kHold, kMaintain, kPartition, kUnify, kEscape, kAtGoal };
const char* toString(Mode m);

/// The robot's own memory between steps (own frame; dead-reckoned with its odometry).
struct RobotMemory {
  Vec2 travel = Vec2::Zero();             ///< last non-zero traveling direction (unit) or 0
  Vec2 heading = Vec2::Zero();            ///< slow average of T_i in the open, before any dead end
  bool course_fixed = false;              ///< heading frozen at the first obstacle met
  Vec2 course = Vec2::Zero();             ///< a point of the course line (own frame, dead-reckoned)
  double idle = 0.0;                      ///< [s] without the goal and without moving neighbours
  Vec2 smoothed_velocity = Vec2::Zero();  ///< exponential average of the odometry
  int stalled = 0;                        ///< consecutive stalled steps with a wall within SB
  double escape_left = 0.0;               ///< [s] > 0 while escaping
  double escape_elapsed = 0.0;            ///< [s] since the escape began
  double last_mark = 0.0;                 ///< [s] escape_elapsed at the last dead-end mark
  Vec2 escape_dir = Vec2::Zero();         ///< unit direction out of the dead end
  std::vector<Vec2> dead_ends;            ///< positions of dead ends found (own frame)
  int traps = 0;                          ///< how often this robot found itself trapped
  double progress = 0.0;                  ///< [m] made along the course while lost
  Vec2 home = Vec2::Zero();               ///< where the robot started (dead-reckoned)
  Vec2 sweep_side = Vec2::Zero();         ///< the search's side (unit, across the heading) or 0
  int sweeps = 0;                         ///< how often the search has turned the robot back
  double at_rest = 0.0;     ///< [s] lost, without headway, no goal and no wall within SB
  double stray_left = 0.0;  ///< [s] > 0 while it leaves a resting group along its own course
  int strays = 0;           ///< how often it has left a resting group
};

struct ControlOutput {
  Twist2D twist;       ///< body twist (vx, vy); wz = 0
  RobotMemory memory;  ///< for the next call
  Mode mode = Mode::kHold;
  Vec2 travel = Vec2::Zero();  ///< T_i used this step (unit) or 0
  Vec2 target = Vec2::Zero();  ///< the maintenance point p_t (own frame)
  int n1 = -1;               ///< index of r_n1 in perception.neighbours (-1: virtual point / none)
  int n2 = -1;               ///< index of r_n2 (-1: none)
  bool blocked = false;      ///< an obstacle (or a known dead end) blocks T_i
  bool trapped_now = false;  ///< this step found the robot trapped (escape begins)
};

/// One control step of one robot. Pure: the same inputs give the same output.
ControlOutput control(const SwarmOptions& options, const Perception& sensed,
                      const RobotMemory& memory);

/// The point at distance d from both a and b on the side of `toward` (the local triangle of
/// the maintenance function); when |a - b| > 2 d, the point at d from a toward `toward`.
Vec2 trianglePoint(const Vec2& a, const Vec2& b, double d, const Vec2& toward);

}  // namespace swarm
}  // namespace harmonic_nav
