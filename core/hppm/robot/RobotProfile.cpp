#include "hppm/robot/RobotProfile.h"

#include <cmath>

namespace hppm::robot {

RobotProfile defaultProfile() {
    RobotProfile p;
    p.name = "CRS CataLyst-5 (A255-class defaults)";
    // Ranges and speeds are the A255 stand-in values of the reference; the planar links 0, 1, 2 drive the
    // shoulder, elbow and wrist pitch. Offsets are 0 because the arm's zero pose is not public.
    p.axes[0] = {"waist", -175, 175, 210, -1, 1, 0, 0};
    p.axes[1] = {"shoulder", 0, 110, 210, 0, 1, 0, 0};
    p.axes[2] = {"elbow", -130, 0, 210, 1, 1, 0, 0};
    p.axes[3] = {"wrist pitch", -110, 110, 675, 2, 1, 0, 0};
    p.axes[4] = {"tool roll", -182, 182, 1350, -1, 1, 0, 0};
    return p;
}

namespace {

bool finite(double v) {
    return std::isfinite(v);
}

std::string axisField(int i, const char* key) {
    return "axes[" + std::to_string(i) + "]." + key;
}

}  // namespace

std::optional<ProfileIssue> validateProfile(const RobotProfile& p) {
    for (int i = 0; i < kAxes; ++i) {
        const AxisConfig& a = p.axes[static_cast<size_t>(i)];
        if (!finite(a.minDeg) || !finite(a.maxDeg) || a.minDeg < -720 || a.maxDeg > 720) {
            return ProfileIssue{axisField(i, "min_deg"), "limits must be finite degrees within [-720, 720]"};
        }
        if (!(a.minDeg < a.maxDeg)) {
            return ProfileIssue{axisField(i, "max_deg"), "must be greater than min_deg"};
        }
        if (!finite(a.maxSpeedDegS) || !(a.maxSpeedDegS > 0) || a.maxSpeedDegS > 10000) {
            return ProfileIssue{axisField(i, "max_speed_deg_s"), "must be in (0, 10000] degrees per second"};
        }
        if (a.link < -1 || a.link > 255) {
            return ProfileIssue{axisField(i, "link"), "must be -1 (fixed) or a link index 0..255"};
        }
        if (a.sign != 1 && a.sign != -1) return ProfileIssue{axisField(i, "sign"), "must be 1 or -1"};
        if (!finite(a.offsetDeg) || std::abs(a.offsetDeg) > 360) {
            return ProfileIssue{axisField(i, "offset_deg"), "must be finite degrees within [-360, 360]"};
        }
        if (!finite(a.fixedDeg) || a.fixedDeg < a.minDeg || a.fixedDeg > a.maxDeg) {
            return ProfileIssue{axisField(i, "fixed_deg"), "must lie within the axis limits"};
        }
        for (int j = 0; j < i; ++j) {
            if (a.link >= 0 && p.axes[static_cast<size_t>(j)].link == a.link) {
                return ProfileIssue{
                    axisField(i, "link"),
                    "link " + std::to_string(a.link) + " already drives axis " + std::to_string(j + 1)};
            }
        }
    }
    if (!finite(p.mmPerUnit) || !(p.mmPerUnit > 0)) return ProfileIssue{"mm_per_unit", "must be > 0"};
    if (!finite(p.maxStepDeg) || !(p.maxStepDeg >= 0.01) || p.maxStepDeg > 90) {
        return ProfileIssue{"max_step_deg", "must be in [0.01, 90] degrees"};
    }
    if (!finite(p.straightTolDeg) || p.straightTolDeg < 0 || p.straightTolDeg > 1) {
        return ProfileIssue{"straight_tol_deg", "must be in [0, 1] degrees"};
    }
    if (p.speedCapPct < 1 || p.speedCapPct > 100) return ProfileIssue{"speed_cap_pct", "must be in 1..100"};
    if (p.defaultSpeedPct < 1 || p.defaultSpeedPct > p.speedCapPct) {
        return ProfileIssue{"default_speed_pct", "must be in 1..speed_cap_pct"};
    }
    if (!finite(p.moveOverheadS) || p.moveOverheadS < 0 || p.moveOverheadS > 10) {
        return ProfileIssue{"move_overhead_s", "must be in [0, 10] seconds"};
    }
    if (!finite(p.timeoutFactor) || p.timeoutFactor < 1 || p.timeoutFactor > 100) {
        return ProfileIssue{"timeout_factor", "must be in [1, 100]"};
    }
    if (!finite(p.timeoutMarginS) || p.timeoutMarginS < 0.1 || p.timeoutMarginS > 600) {
        return ProfileIssue{"timeout_margin_s", "must be in [0.1, 600] seconds"};
    }
    for (int i = 0; i < kAxes; ++i) {
        const AxisConfig& a = p.axes[static_cast<size_t>(i)];
        const auto idx = static_cast<size_t>(i);
        if (!finite(p.readyDeg[idx]) || p.readyDeg[idx] < a.minDeg || p.readyDeg[idx] > a.maxDeg) {
            return ProfileIssue{"ready_deg[" + std::to_string(i) + "]", "must lie within the axis limits"};
        }
        if (!finite(p.homeDeg[idx]) || p.homeDeg[idx] < a.minDeg || p.homeDeg[idx] > a.maxDeg) {
            return ProfileIssue{"home_deg[" + std::to_string(i) + "]", "must lie within the axis limits"};
        }
    }
    const SerialSettings& s = p.serial;
    if (s.baud != 9600 && s.baud != 19200 && s.baud != 38400 && s.baud != 57600 && s.baud != 115200) {
        return ProfileIssue{"serial.baud", "must be 9600, 19200, 38400, 57600 or 115200"};
    }
    if (s.dataBits != 7 && s.dataBits != 8) return ProfileIssue{"serial.data_bits", "must be 7 or 8"};
    if (s.parity != 'N' && s.parity != 'E' && s.parity != 'O') {
        return ProfileIssue{"serial.parity", "must be \"N\", \"E\" or \"O\""};
    }
    if (s.stopBits != 1 && s.stopBits != 2) return ProfileIssue{"serial.stop_bits", "must be 1 or 2"};
    if (s.flow != "none" && s.flow != "hardware" && s.flow != "software") {
        return ProfileIssue{"serial.flow", "must be \"none\", \"hardware\" or \"software\""};
    }
    return std::nullopt;
}

}  // namespace hppm::robot
