#pragma once
// From a planned path (absolute link angles) to the joint waypoints that are sent: mapping, limit check,
// resampling to a maximum joint step, decimation of straight runs, predicted duration. Plain C++.

#include <optional>
#include <string>
#include <vector>

#include "hppm/model/Arm.h"
#include "hppm/robot/RobotProfile.h"

namespace hppm::robot {

/// Joint degrees of one configuration: axis i = sign_i * (rel_i - offset_i), rel_i = w[link] - w[link-1]
/// (w[-1] = 0) in degrees wrapped to (-180, 180]; fixed axes take fixed_deg. `w` radians (dim > max link).
Joints mapToJoints(const RobotProfile& p, const Vec& w);

/// The same for a whole path, but each relative angle is unwrapped to the branch nearest the previous row,
/// so a continuous path stays continuous across +-180 degrees.
std::vector<Joints> mapPath(const RobotProfile& p, const std::vector<Vec>& rows);

/// Absolute link angles (radians, dim `links`) from joint degrees: the inverse of mapToJoints for the
/// planar axes (used by "teach"). Links no axis drives keep their angle relative to the previous link at 0.
Vec jointsToLinkAngles(const RobotProfile& p, const Joints& j, int links);

/// Puts the profile's joint limits on the arm's links, so that a path planned within them is never refused
/// for a limit when it is sent: for every axis that drives link k, the range of the link's angle relative to
/// link k - 1 (which must be its parent) that maps into [min_deg, max_deg] through the axis's sign and
/// offset, intersected with (-180, 180] deg (where mapToJoints reads it unwrapped) and shrunk by 1e-9 rad
/// against rounding, in radians. Links no axis drives keep their own limits. Returns "" or why it cannot (an
/// axis drives a link whose parent is not the previous link, or its range is empty), naming the axis.
std::string applyProfileLimits(const RobotProfile& p, Arm& arm);

struct LimitViolation {
    int waypoint = -1;  // index of the offending row (0-based)
    int axis = -1;      // 1-based axis number
    double value = 0;   // degrees
    double limit = 0;   // the limit it passes, degrees
    bool aboveMax = false;
    std::string text(const RobotProfile& p) const;
};

/// First waypoint/axis outside the profile's joint limits, if any.
std::optional<LimitViolation> checkLimits(const RobotProfile& p, const std::vector<Joints>& path);

/// Predicted time of one joint-interpolated move at `speedPct` percent: slowest axis + the profile's
/// settle overhead, seconds.
double moveSeconds(const RobotProfile& p, const Joints& from, const Joints& to, int speedPct);

/// Largest |to[i] - from[i]| over the axes, degrees.
double maxJointDelta(const Joints& from, const Joints& to);

/// Drops waypoints that lie within `tolDeg` (max norm) of the straight joint-space line between kept
/// neighbours, never letting a kept span exceed `maxStepDeg`; then inserts evenly spaced waypoints so that
/// no step exceeds `maxStepDeg`. `source` receives, per output waypoint, the input index (-1 = inserted).
std::vector<Joints> resamplePath(const std::vector<Joints>& in, double maxStepDeg, double tolDeg,
                                 std::vector<int>* source = nullptr);

/// What will be sent, after every check passed.
struct PreparedPath {
    std::vector<Joints> waypoints;    // degrees; first = start pose, last = goal pose
    std::vector<int> sourceRow;       // path row of each waypoint, -1 = inserted by resampling
    std::vector<double> moveSeconds;  // predicted time of the move to waypoint k (k = 0: 0)
    int sourceRows = 0;               // rows of the planned path
    int speedPct = 0;                 // percent
    double seconds = 0;               // predicted total, seconds (from waypoint 0 to the end)
    double maxStepDeg = 0;            // largest joint change between consecutive waypoints, degrees
    double maxDeviationDeg = 0;       // largest distance of a dropped row from the sent polyline, degrees
    /// Timeout for the move to waypoint k, milliseconds.
    int timeoutMs(const RobotProfile& p, int k) const;
    /// Predicted time still to go after waypoint k was acknowledged, seconds.
    double remainingSeconds(int k) const;
};

/// How far (degrees, any axis) the arm may stand from a waypoint and still count as standing at it: the
/// robot reports three decimals of a target it parsed with three.
constexpr double kAtWaypointDeg = 0.05;

/// Is the arm where a transfer of a path from waypoint `from` must start? At the path's start (from = 0:
/// within kAtWaypointDeg of waypoint 0), or, resuming after waypoint from - 1, anywhere on the move that was
/// not acknowledged (within maxStepDeg + kAtWaypointDeg of waypoint from - 1). The one rule of the sender,
/// the studio's transfer workflow and its "Move to start".
struct StartCheck {
    int waypoint = 0;         // the waypoint the arm is measured against: max(from - 1, 0)
    double offDeg = 0;        // the arm's largest joint distance from it, degrees
    double toleranceDeg = 0;  // how far it may be
    bool atStart() const { return offDeg <= toleranceDeg; }
};
StartCheck checkTransferStart(const PreparedPath& p, int from, const Joints& at);

struct PrepareResult {
    std::optional<PreparedPath> path;
    std::optional<LimitViolation> violation;  // set when refused for a joint limit
    std::string error;                        // why it was refused (empty when path is set)
    bool ok() const { return path.has_value(); }
};

/// Maps, checks limits and speed (1..speed cap), resamples and predicts. Refuses, naming waypoint and axis,
/// anything outside the profile.
PrepareResult preparePath(const RobotProfile& p, const std::vector<Vec>& rows, int speedPct);

}  // namespace hppm::robot
