#include "hppm/robot/Rapl3.h"

#include <cstdio>

namespace hppm::robot {

namespace {
std::string f(const char* format, double v) {
    char b[64];
    std::snprintf(b, sizeof b, format, v);
    return b;
}
std::string clean(std::string s) {
    for (char& c : s) {
        if (c == '\n' || c == '\r') c = ' ';
    }
    return s;
}
}  // namespace

std::string rapl3Program(const RobotProfile& p, const PreparedPath& path, const Rapl3Source& src) {
    const size_t n = path.waypoints.size();
    std::string axes;
    for (size_t i = 0; i < kAxes; ++i) axes += (i ? ", " : "") + p.axes[i].name;
    std::string o;
    o += ";; hppm-studio RAPL-3 export: replays a planned path on a CRS C500C controller\n";
    o += ";; source scenario: " + clean(src.scenario) + "\n";
    o += ";; robot profile:   " + clean(src.profile) + "\n";
    o += ";; checks: " + std::to_string(n) + " waypoints from " + std::to_string(path.sourceRows) +
         " path rows, every axis within its joint limits\n";
    o += ";;         max joint step " + f("%.3f", path.maxStepDeg) + " deg (profile " +
         f("%.3f", p.maxStepDeg) + "), decimation error " + f("%.4f", path.maxDeviationDeg) + " deg\n";
    o += ";; speed " + std::to_string(path.speedPct) + " % of maximum (cap " + std::to_string(p.speedCapPct) +
         " %), predicted " + f("%.1f", path.seconds) + " s\n";
    o += ";; joint order: " + axes + " (degrees)\n";
    o += ";; The arm must stand at waypoint 0 before this runs.\n\n";
    o += "main\n";
    o += "    int i\n";
    o += "    int k\n";
    o += "    float[" + std::to_string(kAxes) + "] jt\n";
    o += "    ploc target\n";
    o += "    float[" + std::to_string(n) + "][" + std::to_string(kAxes) + "] path = {\n";
    for (size_t k = 0; k < n; ++k) {
        o += "        {";
        for (size_t i = 0; i < kAxes; ++i) o += (i ? ", " : "") + f("%.3f", path.waypoints[k][i]);
        o += k + 1 < n ? "},\n" : "}\n";
    }
    o += "    }\n\n";
    o += "    speed_set(" + std::to_string(path.speedPct) + ")\n";
    o += "    online(ON)\n";
    o += "    for i = 0 to " + std::to_string(n - 1) + "\n";
    o += "        for k = 0 to " + std::to_string(kAxes - 1) + "\n";
    o += "            jt[k] = path[i][k]\n";
    o += "        end for\n";
    o += "        joint_to_motor(jt, target)\n";
    o += "        move(target)\n";
    o += "    end for\n";
    o += "    finish()\n";
    o += "end main\n";
    return o;
}

}  // namespace hppm::robot
