#pragma once
// A RAPL-3 program (.r3) that replays a prepared path on a C500C controller, written in the forms public
// RAPL-3 programs for that controller use (the CRS F3 servers of crs-c500c-utils): a `float[8]` joint array
// for joint_to_motor/motor_to_joint, a `ploc` set up with loc_class_set(.., loc_precision) and here() before
// use, ctl_get() for the point of control before any motion, robot_abort() to stop. The waypoints are
// written as one element assignment per axis and a joint_to_motor + move per waypoint (no array literal: a
// nested `{{..}}` initialiser is not known to compile). Plain C++.

#include <string>

#include "hppm/robot/JointPath.h"

namespace hppm::robot {

struct Rapl3Source {
    std::string scenario;  // scenario name and where it came from, for the header
    std::string profile;   // profile name and file ("built-in" for the default)
};

/// How far (degrees, any axis) the arm may stand from waypoint 0 when the program starts; farther, the
/// program stops before moving (the move to the start is not planned). The sender's tolerance.
constexpr double kRapl3StartToleranceDeg = kAtWaypointDeg;

/// The program text (LF line ends). The header comment records source, profile and the checks passed.
/// The program takes the point of control, reads the arm's pose, stops unless the arm is at waypoint 0,
/// then queues (online(ON)) one move per waypoint at the path's speed and waits (finish()); a move that
/// fails aborts the motion. `path` must come from preparePath(p, ...): a waypoint outside the profile's
/// joint limits, a speed outside 1..speed cap or an empty path throws std::invalid_argument (nothing that
/// the checks refused is ever written as a move).
std::string rapl3Program(const RobotProfile& p, const PreparedPath& path, const Rapl3Source& src);

}  // namespace hppm::robot
