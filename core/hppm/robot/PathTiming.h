#pragma once
// The robot's own time along a planned path: when the arm, sent the path by the Sender at a given speed,
// passes each path row. The studio plays the path in this time at 1x and plots against it. Plain C++.

#include <vector>

#include "hppm/robot/JointPath.h"

namespace hppm::robot {

/// Seconds from row 0 at each row of `rows` (absolute link angles, radians), as the sender moves the arm at
/// `speedPct`: the rows are mapped and resampled as preparePath does, each sent move takes moveSeconds()
/// (slowest axis at that speed + the profile's settle overhead), a row the decimation dropped gets the time
/// of its place (by joint distance) on the moves that pass it. The joint limits are not checked, so a path
/// the robot may not run still has a time. When preparePath(p, rows, speedPct) succeeds, the last entry is
/// its `seconds` and the entry of every sent row is that waypoint's predicted time. Empty when the profile
/// cannot time the rows: an invalid profile, a speed outside 1..speed cap, an empty path, a row with fewer
/// link angles than the profile drives, or one that is not finite.
std::vector<double> pathRowTimes(const RobotProfile& p, const std::vector<Vec>& rows, int speedPct);

}  // namespace hppm::robot
