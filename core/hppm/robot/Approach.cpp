#include "hppm/robot/Approach.h"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace hppm::robot {

namespace {
constexpr double kSameDeg = 0.01;

std::string fmt(double v) {
    std::ostringstream o;
    o.setf(std::ios::fixed);
    o.precision(3);
    o << v;
    return o.str();
}

// The first verified plan: default aux rows (the scenario's own were chosen for its start and goal), then
// the scenario's own when it has some.
PlanResult planVerified(Scenario sc) {
    const std::optional<Mat> own = sc.planner.aux;
    sc.planner.aux.reset();
    PlanResult r = plan(sc);
    if (r.ok() || !own) return r;
    sc.planner.aux = own;
    PlanResult second = plan(sc);
    return second.ok() ? second : r;
}
}  // namespace

std::string approachObstacle(const RobotProfile& p, const Joints& at, int links) {
    int driven = 0;
    for (size_t i = 0; i < kAxes; ++i) {
        const AxisConfig& a = p.axes[i];
        if (a.link >= 0) {
            driven = std::max(driven, a.link + 1);
        } else if (std::abs(at[i] - a.fixedDeg) > kSameDeg) {
            return "axis " + std::to_string(i + 1) + " (" + a.name + ") is at " + fmt(at[i]) +
                   " deg, not at its fixed " + fmt(a.fixedDeg) +
                   " deg; it is outside the plane, so the planner cannot move it";
        }
    }
    if (links > driven) {
        return "the scenario's arm has " + std::to_string(links) + " links but the profile drives " +
               std::to_string(driven) + ", so the arm's pose in the plane is not known";
    }
    return {};
}

ApproachPlan planApproach(const Scenario& s, const RobotProfile& p, const Joints& at, const Vec& target,
                          const Joints& targetJoints, int speedPct) {
    ApproachPlan out;
    if (std::string why = approachObstacle(p, at, s.dof()); !why.empty()) {
        out.error = why;
        return out;
    }
    Scenario sc = s;
    sc.name = s.name + " (approach)";
    sc.start = jointsToLinkAngles(p, at, s.dof());
    sc.goal = target;
    sc.via.clear();
    sc.segments.clear();
    // Planned within the robot's joint limits (not planned freely and refused afterwards): the limit check
    // of preparePath below is the second line of defence.
    if (std::string why = applyProfileLimits(p, sc.arm); !why.empty()) {
        out.error = "the profile's joint limits do not fit the scenario's arm: " + why;
        return out;
    }
    const PlanResult r = planVerified(sc);
    if (!r.ok()) {
        out.error = "the planner found no verified approach: " + r.reason;
        return out;
    }
    PrepareResult pr = preparePath(p, r.path, speedPct);
    if (!pr.ok()) {
        out.error = "the approach is refused: " + pr.error;
        return out;
    }
    if (maxJointDelta(pr.path->waypoints.front(), at) > kSameDeg) {
        out.error = "the approach does not start at the arm's pose (" +
                    fmt(maxJointDelta(pr.path->waypoints.front(), at)) + " deg apart)";
        return out;
    }
    if (maxJointDelta(pr.path->waypoints.back(), targetJoints) > kSameDeg) {
        out.error = "the approach does not end at the path's waypoint (" +
                    fmt(maxJointDelta(pr.path->waypoints.back(), targetJoints)) + " deg apart)";
        return out;
    }
    out.rows = r.path;
    out.path = std::move(pr.path);
    out.minClearance = r.verify.minClearance.clearance;
    return out;
}

}  // namespace hppm::robot
