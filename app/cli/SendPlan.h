// The sends of `hppm serial-soak`: what one send carries (a path, a fault schedule, line noise) and how it
// is drawn from a seed. Split from SerialSoak.cpp, which runs and checks the sends.
#pragma once

#include <array>
#include <random>
#include <string>
#include <vector>

#include "hppm/robot/JointPath.h"
#include "hppm/robot/RobotProfile.h"

namespace hppm::cli::soak {

// Faults that stop a transfer (one armed per attempt) and their names in the output.
enum class Fault { Hangup, ErrorReply, Slow, PowerOff };
inline constexpr std::array kFaults{Fault::Hangup, Fault::ErrorReply, Fault::Slow, Fault::PowerOff};
const char* faultName(Fault f);

struct SendPlan {
    robot::PreparedPath path;
    std::string source;  // "random" or the built-in's name
    bool approach = false;
    int delayMs = 0;
    double garbage = 0;
    std::vector<Fault> faults;
    std::vector<bool> reconnectAfter;  // after a timeout stop: cut and reopen the line, or resume on it
};

// One send drawn from rng: a built-in scenario's plan (15 %) or a random walk within the profile's limits,
// at a random speed up to the cap, with 0-3 faults, sometimes an approach move, output latency and noise.
SendPlan makePlan(const robot::RobotProfile& p, std::mt19937_64& rng);

}  // namespace hppm::cli::soak
