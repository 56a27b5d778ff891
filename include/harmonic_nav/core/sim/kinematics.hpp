// The simulator's names for the base layer's kinematics (core/kinematics.hpp) and geometry
// (core/geometry.hpp): sim::Twist2D, sim::limitTwist, sim::wrapAngle ... are the same entities.
// ROS-free: the sim_base node converts geometry_msgs/Twist into Twist2D and back.
#pragma once

#include "harmonic_nav/core/geometry.hpp"
#include "harmonic_nav/core/kinematics.hpp"

namespace harmonic_nav {
namespace sim {

using harmonic_nav::clampVelocity;
using harmonic_nav::compose;
using harmonic_nav::DriveModel;
using harmonic_nav::driveModelFromString;
using harmonic_nav::integrate;
using harmonic_nav::inverse;
using harmonic_nav::KinematicsOptions;
using harmonic_nav::limitTwist;
using harmonic_nav::toString;
using harmonic_nav::Twist2D;
using harmonic_nav::wrapAngle;

}  // namespace sim
}  // namespace harmonic_nav
