#pragma once
// The planned approach: the move from wherever the arm stands (its pose read from `w`) to the pose a
// transfer starts from (the path's start, or the resume waypoint), planned with the same planner as the
// path and certified by the same exact verifier, then mapped and checked like any path that is sent.
// Plain C++ (no Qt): the panel runs it on a worker thread.

#include <optional>
#include <string>
#include <vector>

#include "hppm/method/Planner.h"
#include "hppm/model/Scenario.h"
#include "hppm/robot/JointPath.h"

namespace hppm::robot {

struct ApproachPlan {
    std::vector<Vec> rows;             // absolute link angles, radians: rows[0] = the arm's pose
    std::optional<PreparedPath> path;  // what would be sent (limits and speed checked)
    double minClearance = 0;           // the verifier's smallest clearance along the approach
    std::string error;                 // why there is no approach (empty when path is set)
    bool ok() const { return path.has_value(); }
};

/// Why the approach cannot be planned at all from `at` (empty when it can): an axis outside the plane
/// (waist, tool roll) that is not at its fixed value, or a scenario arm with links the profile does not
/// drive (their pose is unknown).
std::string approachObstacle(const RobotProfile& p, const Joints& at, int links);

/// Plans `at` -> `target` on a copy of `s` (start = the arm's pose as link angles, goal = `target`, no via
/// poses, no per-segment settings) within the profile's joint limits (applyProfileLimits). The default aux
/// rows are tried first, then the scenario's own. The plan must reach the goal and pass the verifier; the
/// path is then prepared at `speedPct`, and must start at `at` and end at `targetJoints` (both within 0.01
/// deg).
ApproachPlan planApproach(const Scenario& s, const RobotProfile& p, const Joints& at, const Vec& target,
                          const Joints& targetJoints, int speedPct);

}  // namespace hppm::robot
