#pragma once
// The robot a planar path is sent to: axes, joint limits, speeds, how planar links drive axes, serial
// settings. Plain value type (no Qt), so the mapping and the simulator can use it anywhere.

#include <array>
#include <optional>
#include <string>

namespace hppm::robot {

/// Number of axes of a CataLyst-5 (waist, shoulder, elbow, wrist pitch, tool roll).
constexpr int kAxes = 5;
/// Joint angles of all axes, degrees, axis 1 first.
using Joints = std::array<double, kAxes>;

struct AxisConfig {
    std::string name;
    double minDeg = -180;       // joint limit, degrees
    double maxDeg = 180;        // joint limit, degrees
    double maxSpeedDegS = 100;  // speed at 100 %, degrees per second
    int link = -1;              // planar link (0-based) whose relative angle drives this axis; -1 = fixed
    double sign = 1;            // +1 or -1: joint = sign * (relative link angle - offset)
    double offsetDeg = 0;       // zero offset o_i, degrees
    double fixedDeg = 0;        // value of an axis outside the plane (link == -1), degrees
};

struct SerialSettings {
    int baud = 57600;
    int dataBits = 8;
    char parity = 'N';          // 'N', 'E' or 'O'
    int stopBits = 1;           // 1 or 2
    std::string flow = "none";  // "none", "hardware" or "software"
};

struct RobotProfile {
    std::string name;
    std::array<AxisConfig, kAxes> axes;
    double mmPerUnit = 100;        // scenario units -> millimetres
    double maxStepDeg = 2.0;       // resampling: largest joint change between two sent waypoints, degrees
    double straightTolDeg = 0.01;  // decimation: drop waypoints within this distance of the joint-space line
    int speedCapPct = 50;          // never send a speed above this, percent of maximum
    int defaultSpeedPct = 20;      // percent
    double moveOverheadS = 0.05;   // settle time added to every predicted move, seconds
    double timeoutFactor = 1.5;    // per-command timeout = factor * predicted + margin
    double timeoutMarginS = 2.0;   // seconds
    Joints readyDeg{0, 90, -90, 0, 0};
    Joints homeDeg{0, 90, -90, 0, 0};
    SerialSettings serial;
};

/// The built-in CataLyst-5 profile (A255-class values from the reference; offsets 0, signs +1).
RobotProfile defaultProfile();

/// A problem with a profile: `field` is the JSON path of the offending value, e.g. "axes[2].max_deg".
struct ProfileIssue {
    std::string field;
    std::string message;
    std::string text() const { return field.empty() ? message : field + ": " + message; }
};

/// Checks ranges, finiteness and consistency; returns the first issue found.
std::optional<ProfileIssue> validateProfile(const RobotProfile& p);

}  // namespace hppm::robot
