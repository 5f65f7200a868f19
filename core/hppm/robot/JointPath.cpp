#include "hppm/robot/JointPath.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

namespace hppm::robot {

namespace {

constexpr double kDeg = 180.0 / std::numbers::pi;

double wrap180(double d) {
    double r = std::fmod(d, 360.0);
    if (r > 180) r -= 360;
    if (r <= -180) r += 360;
    return r;
}

double relativeDeg(const Vec& w, int link) {
    const double prev = link > 0 ? w[link - 1] : 0.0;
    return (w[link] - prev) * kDeg;
}

std::string fmt3(double v) {
    char b[64];
    std::snprintf(b, sizeof b, "%.3f", v);
    return b;
}

}  // namespace

Joints mapToJoints(const RobotProfile& p, const Vec& w) {
    Joints j{};
    for (size_t i = 0; i < kAxes; ++i) {
        const AxisConfig& a = p.axes[i];
        if (a.link < 0 || a.link >= w.size()) {
            j[i] = a.fixedDeg;
        } else {
            j[i] = a.sign * (wrap180(relativeDeg(w, a.link)) - a.offsetDeg);
        }
    }
    return j;
}

std::vector<Joints> mapPath(const RobotProfile& p, const std::vector<Vec>& rows) {
    std::vector<Joints> out;
    out.reserve(rows.size());
    std::array<double, kAxes> prevRel{};
    for (size_t r = 0; r < rows.size(); ++r) {
        Joints j{};
        for (size_t i = 0; i < kAxes; ++i) {
            const AxisConfig& a = p.axes[i];
            if (a.link < 0 || a.link >= rows[r].size()) {
                j[i] = a.fixedDeg;
                continue;
            }
            double rel = wrap180(relativeDeg(rows[r], a.link));
            // Unwrap: the branch nearest the previous row keeps a continuous path continuous.
            if (r > 0) rel = prevRel[i] + wrap180(rel - prevRel[i]);
            prevRel[i] = rel;
            j[i] = a.sign * (rel - a.offsetDeg);
        }
        out.push_back(j);
    }
    return out;
}

Vec jointsToLinkAngles(const RobotProfile& p, const Joints& j, int links) {
    Vec rel = Vec::Zero(std::max(links, 0));
    for (size_t i = 0; i < kAxes; ++i) {
        const AxisConfig& a = p.axes[i];
        if (a.link >= 0 && a.link < links) rel[a.link] = (j[i] / a.sign + a.offsetDeg) / kDeg;
    }
    Vec w = Vec::Zero(rel.size());
    double acc = 0;
    for (int k = 0; k < rel.size(); ++k) {
        acc += rel[k];
        w[k] = acc;
    }
    return w;
}

std::string applyProfileLimits(const RobotProfile& p, Arm& arm) {
    std::vector<Link> links = arm.links();
    constexpr double kShrink = 1e-9;  // radians: far above the rounding of the mapping (1e-13 deg)
    for (size_t i = 0; i < kAxes; ++i) {
        const AxisConfig& a = p.axes[i];
        if (a.link < 0 || a.link >= arm.size()) continue;
        const std::string axis = "axis " + std::to_string(i + 1) + " (" + a.name + ")";
        const auto k = static_cast<size_t>(a.link);
        if (links[k].parent != a.link - 1) {
            return axis + " drives link " + links[k].name +
                   ", whose angle the profile reads relative to the previous link, but its parent is " +
                   (links[k].parent < 0 ? std::string("the base")
                                        : links[static_cast<size_t>(links[k].parent)].name);
        }
        // joint = sign (rel - offset)  <=>  rel = offset + joint / sign.
        double lo = a.offsetDeg + (a.sign > 0 ? a.minDeg : -a.maxDeg);
        double hi = a.offsetDeg + (a.sign > 0 ? a.maxDeg : -a.minDeg);
        lo = std::max(lo, -180.0);
        hi = std::min(hi, 180.0);
        lo = lo / kDeg + kShrink;
        hi = hi / kDeg - kShrink;
        if (!(lo < hi)) {
            return axis + ": its range [" + fmt3(a.minDeg) + ", " + fmt3(a.maxDeg) +
                   "] deg leaves no angle of link " + links[k].name + " within (-180, 180] deg";
        }
        links[k].limits = JointRange{lo, hi};
    }
    arm = arm.withLinks(std::move(links));
    return {};
}

std::string LimitViolation::text(const RobotProfile& p) const {
    const AxisConfig& a = p.axes[static_cast<size_t>(std::clamp(axis - 1, 0, kAxes - 1))];
    return "waypoint " + std::to_string(waypoint) + ": axis " + std::to_string(axis) + " (" + a.name +
           ") = " + fmt3(value) + " deg is " + (aboveMax ? "above its maximum " : "below its minimum ") +
           fmt3(limit) + " deg";
}

std::optional<LimitViolation> checkLimits(const RobotProfile& p, const std::vector<Joints>& path) {
    for (size_t k = 0; k < path.size(); ++k) {
        for (size_t i = 0; i < kAxes; ++i) {
            const double v = path[k][i];
            const AxisConfig& a = p.axes[i];
            if (!std::isfinite(v) || v > a.maxDeg) {
                return LimitViolation{static_cast<int>(k), static_cast<int>(i) + 1, v, a.maxDeg, true};
            }
            if (v < a.minDeg)
                return LimitViolation{static_cast<int>(k), static_cast<int>(i) + 1, v, a.minDeg, false};
        }
    }
    return std::nullopt;
}

double maxJointDelta(const Joints& from, const Joints& to) {
    double m = 0;
    for (size_t i = 0; i < kAxes; ++i) m = std::max(m, std::abs(to[i] - from[i]));
    return m;
}

double moveSeconds(const RobotProfile& p, const Joints& from, const Joints& to, int speedPct) {
    const double f = std::clamp(speedPct, 1, 100) / 100.0;
    double t = 0;
    for (size_t i = 0; i < kAxes; ++i)
        t = std::max(t, std::abs(to[i] - from[i]) / (p.axes[i].maxSpeedDegS * f));
    return t + p.moveOverheadS;
}

namespace {

// Max-norm distance of q from the joint-space segment a-b (parameter clamped to [0, 1]).
double segmentDeviation(const Joints& a, const Joints& b, const Joints& q) {
    double num = 0, den = 0;
    for (size_t i = 0; i < kAxes; ++i) {
        num += (q[i] - a[i]) * (b[i] - a[i]);
        den += (b[i] - a[i]) * (b[i] - a[i]);
    }
    const double t = den > 0 ? std::clamp(num / den, 0.0, 1.0) : 0.0;
    double m = 0;
    for (size_t i = 0; i < kAxes; ++i) m = std::max(m, std::abs(q[i] - (a[i] + t * (b[i] - a[i]))));
    return m;
}

}  // namespace

std::vector<Joints> resamplePath(const std::vector<Joints>& in, double maxStepDeg, double tolDeg,
                                 std::vector<int>* source) {
    std::vector<Joints> out;
    std::vector<int> src;
    if (in.empty()) {
        if (source) source->clear();
        return out;
    }
    // Decimation: greedy longest straight run from each kept anchor.
    std::vector<size_t> kept{0};
    size_t anchor = 0;
    while (anchor + 1 < in.size()) {
        size_t best = anchor + 1;
        for (size_t j = anchor + 2; j < in.size(); ++j) {
            if (maxJointDelta(in[anchor], in[j]) > maxStepDeg) break;
            bool straight = true;
            for (size_t q = anchor + 1; q < j && straight; ++q) {
                straight = segmentDeviation(in[anchor], in[j], in[q]) <= tolDeg;
            }
            if (!straight) break;
            best = j;
        }
        kept.push_back(best);
        anchor = best;
    }
    // Resampling: split any kept span longer than the step, linearly in joint space (the move the robot
    // makes).
    out.push_back(in[0]);
    src.push_back(0);
    for (size_t k = 1; k < kept.size(); ++k) {
        const Joints& a = in[kept[k - 1]];
        const Joints& b = in[kept[k]];
        const int n = std::max(1, static_cast<int>(std::ceil(maxJointDelta(a, b) / maxStepDeg - 1e-9)));
        for (int s = 1; s < n; ++s) {
            Joints m{};
            const double t = static_cast<double>(s) / n;
            for (size_t i = 0; i < kAxes; ++i) m[i] = a[i] + t * (b[i] - a[i]);
            out.push_back(m);
            src.push_back(-1);
        }
        out.push_back(b);
        src.push_back(static_cast<int>(kept[k]));
    }
    if (source) *source = std::move(src);
    return out;
}

int PreparedPath::timeoutMs(const RobotProfile& p, int k) const {
    const double t =
        k >= 0 && k < static_cast<int>(moveSeconds.size()) ? moveSeconds[static_cast<size_t>(k)] : 0;
    return static_cast<int>(std::ceil((p.timeoutFactor * t + p.timeoutMarginS) * 1000));
}

StartCheck checkTransferStart(const PreparedPath& p, int from, const Joints& at) {
    StartCheck c;
    if (p.waypoints.empty()) return c;
    c.waypoint = std::clamp(from - 1, 0, static_cast<int>(p.waypoints.size()) - 1);
    c.offDeg = maxJointDelta(at, p.waypoints[static_cast<size_t>(c.waypoint)]);
    c.toleranceDeg = from <= 0 ? kAtWaypointDeg : p.maxStepDeg + kAtWaypointDeg;
    return c;
}

double PreparedPath::remainingSeconds(int k) const {
    double r = 0;
    for (size_t i = static_cast<size_t>(std::max(k + 1, 0)); i < moveSeconds.size(); ++i) r += moveSeconds[i];
    return r;
}

PrepareResult preparePath(const RobotProfile& p, const std::vector<Vec>& rows, int speedPct) {
    PrepareResult res;
    if (const auto issue = validateProfile(p)) {
        res.error = "profile: " + issue->text();
        return res;
    }
    if (speedPct < 1 || speedPct > p.speedCapPct) {
        res.error = "speed " + std::to_string(speedPct) + " % is outside 1.." +
                    std::to_string(p.speedCapPct) + " % (the profile's speed cap)";
        return res;
    }
    if (rows.empty()) {
        res.error = "the path is empty";
        return res;
    }
    int needLinks = 0;
    for (const AxisConfig& a : p.axes) needLinks = std::max(needLinks, a.link + 1);
    for (size_t r = 0; r < rows.size(); ++r) {
        if (rows[r].size() < needLinks) {
            res.error = "path row " + std::to_string(r) + " has " + std::to_string(rows[r].size()) +
                        " link angles; the profile maps " + std::to_string(needLinks);
            return res;
        }
        if (!rows[r].allFinite()) {
            res.error = "path row " + std::to_string(r) + " is not finite";
            return res;
        }
    }
    const std::vector<Joints> mapped = mapPath(p, rows);
    if (const auto v = checkLimits(p, mapped)) {
        res.violation = v;
        res.error = "joint limit: " + v->text(p);
        return res;
    }
    PreparedPath out;
    out.sourceRows = static_cast<int>(rows.size());
    out.speedPct = speedPct;
    out.waypoints = resamplePath(mapped, p.maxStepDeg, p.straightTolDeg, &out.sourceRow);
    // The sent polyline must stay within the limits too (it does for box limits, but check what is sent).
    if (const auto v = checkLimits(p, out.waypoints)) {
        res.violation = v;
        res.error = "joint limit after resampling: " + v->text(p);
        return res;
    }
    out.moveSeconds.assign(out.waypoints.size(), 0.0);
    for (size_t k = 1; k < out.waypoints.size(); ++k) {
        out.moveSeconds[k] = moveSeconds(p, out.waypoints[k - 1], out.waypoints[k], speedPct);
        out.seconds += out.moveSeconds[k];
        out.maxStepDeg = std::max(out.maxStepDeg, maxJointDelta(out.waypoints[k - 1], out.waypoints[k]));
    }
    // How far any planned row is from the polyline that is sent (the decimation error), for the report:
    // row r lies between the kept rows lo <= r <= hi, and the sent polyline is straight between them.
    std::vector<int> keptRows;
    for (const int s : out.sourceRow) {
        if (s >= 0) keptRows.push_back(s);
    }
    for (size_t k = 1; k < keptRows.size(); ++k) {
        const auto lo = static_cast<size_t>(keptRows[k - 1]), hi = static_cast<size_t>(keptRows[k]);
        for (size_t r = lo + 1; r < hi; ++r) {
            out.maxDeviationDeg =
                std::max(out.maxDeviationDeg, segmentDeviation(mapped[lo], mapped[hi], mapped[r]));
        }
    }
    res.path = std::move(out);
    return res;
}

}  // namespace hppm::robot
