#pragma once
// A RAPL-3 program (.r3) that replays a prepared path on a C500C controller: the path as a joint array in
// degrees, speed_set, online(ON), a loop of joint_to_motor + move, finish(). Plain C++.

#include <string>

#include "hppm/robot/JointPath.h"

namespace hppm::robot {

struct Rapl3Source {
    std::string scenario;  // scenario name and where it came from, for the header
    std::string profile;   // profile name and file ("built-in" for the default)
};

/// The program text (LF line ends). The header comment records source, profile and the checks passed.
std::string rapl3Program(const RobotProfile& p, const PreparedPath& path, const Rapl3Source& src);

}  // namespace hppm::robot
