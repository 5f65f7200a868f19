#include "hppm/robot/Rapl3.h"

#include <cstdio>
#include <stdexcept>

namespace hppm::robot {

namespace {

std::string f(const char* format, double v) {
    char b[64];
    std::snprintf(b, sizeof b, format, v);
    return b;
}

/// Degrees with three decimals; never "-0.000".
std::string deg(double v) {
    const std::string s = f("%.3f", v);
    return s == "-0.000" ? "0.000" : s;
}

std::string num(size_t v) {
    return std::to_string(v);
}

std::string clean(std::string s) {
    for (char& c : s) {
        if (c == '\n' || c == '\r') c = ' ';
    }
    return s;
}

/// The export writes only what the sender would send: the same limit and speed checks as preparePath.
void checkSendable(const RobotProfile& p, const PreparedPath& path) {
    if (path.waypoints.empty()) throw std::invalid_argument("rapl3Program: the path has no waypoints");
    if (path.speedPct < 1 || path.speedPct > p.speedCapPct) {
        throw std::invalid_argument("rapl3Program: speed " + std::to_string(path.speedPct) +
                                    " % is outside 1.." + std::to_string(p.speedCapPct) +
                                    " % (the profile's speed cap)");
    }
    if (const auto v = checkLimits(p, path.waypoints))
        throw std::invalid_argument("rapl3Program: joint limit: " + v->text(p));
}

std::string header(const RobotProfile& p, const PreparedPath& path, const Rapl3Source& src) {
    const size_t n = path.waypoints.size();
    std::string axes;
    for (size_t i = 0; i < kAxes; ++i) axes += (i ? ", " : "") + p.axes[i].name;
    std::string o;
    o += ";; hppm-studio RAPL-3 export: replays a planned path on a CRS C500C controller\n";
    o += ";; source scenario: " + clean(src.scenario) + "\n";
    o += ";; robot profile:   " + clean(src.profile) + "\n";
    o += ";; checks: " + num(n) + " waypoints from " + std::to_string(path.sourceRows) +
         " path rows, every axis within its joint limits\n";
    o += ";;         max joint step " + f("%.3f", path.maxStepDeg) + " deg (profile " +
         f("%.3f", p.maxStepDeg) + "), decimation error " + f("%.4f", path.maxDeviationDeg) + " deg\n";
    o += ";; speed " + std::to_string(path.speedPct) + " % of maximum (cap " + std::to_string(p.speedCapPct) +
         " %), predicted " + f("%.1f", path.seconds) + " s\n";
    o += ";; joint order: " + axes + " (degrees): jt[0] .. jt[" + num(kAxes - 1) + "] are axes 1 .. " +
         num(kAxes) + "\n";
    o += ";; The arm must stand at waypoint 0 (within " + f("%.3f", kRapl3StartToleranceDeg) +
         " deg on every axis): the program\n";
    o += ";; checks it before moving and stops otherwise, because the move to the start is not planned.\n\n";
    o += ";; A move that fails: stop the motion and end the program.\n";
    o += "sub hppm_move_failed(int k, int status)\n";
    o += "    robot_abort()\n";
    o += "    printf(\"hppm: the move to waypoint {} failed ({}); robot stopped\\n\", k, status)\n";
    o += "    exit(1)\n";
    o += "end sub\n\n";
    o += ";; The arm is not at waypoint 0: nothing has moved.\n";
    o += "sub hppm_not_at_start(int axis, float now_deg, float start_deg)\n";
    o += "    printf(\"hppm: axis {} is at {} deg, the path starts at {} deg; move the arm to the start "
         "first\\n\", axis, now_deg, start_deg)\n";
    o += "    exit(1)\n";
    o += "end sub\n\n";
    return o;
}

/// Point of control, the precision location initialised from the arm's pose, and the start check.
std::string setUp(const PreparedPath& path) {
    std::string o;
    o += "main\n";
    o += "    ploc pos\n";
    o += "    float[8] jt\n";
    o += "    float d\n";
    o += "    int status\n\n";
    o += "    if ctl_get() < 0 then\n";
    o += "        printf(\"hppm: no point of control (is the teach pendant holding it?)\\n\")\n";
    o += "        exit(1)\n";
    o += "    end if\n";
    o += "    ;; Initialise the location's class, flags and machine type from the arm, and read its joints\n";
    o += "    ;; (all 8: the axes this path does not drive keep their values).\n";
    o += "    loc_class_set(pos, loc_precision)\n";
    o += "    here(pos)\n";
    o += "    motor_to_joint(pos, jt)\n";
    const Joints& w0 = path.waypoints.front();
    const std::string tol = f("%.3f", kRapl3StartToleranceDeg);
    for (size_t i = 0; i < kAxes; ++i) {
        const std::string v = deg(w0[i]);
        // d = jt - start, written without a double sign ("- -71.565").
        o += "    d = jt[" + num(i) + "] " + (v[0] == '-' ? "+ " + v.substr(1) : "- " + v) + "\n";
        o += "    if d > " + tol + " or d < -" + tol + " then\n";
        o += "        hppm_not_at_start(" + num(i + 1) + ", jt[" + num(i) + "], " + v + ")\n";
        o += "    end if\n";
    }
    o += "\n    speed_set(" + std::to_string(path.speedPct) + ")\n";
    o += "    online(ON)\n";
    return o;
}

/// One block per waypoint: the joints, joint_to_motor, move, and the failure check.
std::string moves(const PreparedPath& path) {
    const size_t n = path.waypoints.size();
    std::string o;
    double t = 0;
    for (size_t k = 0; k < n; ++k) {
        t += k < path.moveSeconds.size() ? path.moveSeconds[k] : 0.0;
        const int row = k < path.sourceRow.size() ? path.sourceRow[k] : -1;
        o += "\n    ;; waypoint " + num(k) + " of " + num(n) + ", " +
             (row >= 0 ? "path row " + std::to_string(row) : std::string("inserted")) + ", at " +
             f("%.2f", t) + " s\n";
        for (size_t i = 0; i < kAxes; ++i)
            o += "    jt[" + num(i) + "] = " + deg(path.waypoints[k][i]) + "\n";
        o += "    joint_to_motor(jt, pos)\n";
        o += "    status = move(pos)\n";
        o += "    if status < 0 then\n";
        o += "        hppm_move_failed(" + num(k) + ", status)\n";
        o += "    end if\n";
    }
    return o;
}

}  // namespace

std::string rapl3Program(const RobotProfile& p, const PreparedPath& path, const Rapl3Source& src) {
    checkSendable(p, path);
    std::string o = header(p, path, src) + setUp(path) + moves(path);
    o += "\n    finish()\n";
    o += "end main\n";
    return o;
}

}  // namespace hppm::robot
