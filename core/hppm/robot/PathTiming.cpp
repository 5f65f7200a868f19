#include "hppm/robot/PathTiming.h"

#include <algorithm>

namespace hppm::robot {

namespace {

bool timeable(const RobotProfile& p, const std::vector<Vec>& rows, int speedPct) {
    if (validateProfile(p) || speedPct < 1 || speedPct > p.speedCapPct || rows.empty()) return false;
    int needLinks = 0;
    for (const AxisConfig& a : p.axes) needLinks = std::max(needLinks, a.link + 1);
    return std::all_of(rows.begin(), rows.end(),
                       [needLinks](const Vec& r) { return r.size() >= needLinks && r.allFinite(); });
}

/// Rows lo < r < hi were dropped by the decimation: they lie on the sent moves between the kept rows lo and
/// hi, so each gets the time of its share of the joint distance from lo to hi.
void fillDropped(const std::vector<Joints>& mapped, size_t lo, size_t hi, std::vector<double>& t) {
    double total = 0;
    for (size_t r = lo + 1; r <= hi; ++r) total += maxJointDelta(mapped[r - 1], mapped[r]);
    double along = 0;
    for (size_t r = lo + 1; r < hi; ++r) {
        along += maxJointDelta(mapped[r - 1], mapped[r]);
        const double share =
            total > 0 ? along / total : static_cast<double>(r - lo) / static_cast<double>(hi - lo);
        t[r] = t[lo] + share * (t[hi] - t[lo]);
    }
}

}  // namespace

std::vector<double> pathRowTimes(const RobotProfile& p, const std::vector<Vec>& rows, int speedPct) {
    if (!timeable(p, rows, speedPct)) return {};
    const std::vector<Joints> mapped = mapPath(p, rows);
    std::vector<int> source;
    const std::vector<Joints> sent = resamplePath(mapped, p.maxStepDeg, p.straightTolDeg, &source);
    std::vector<double> t(rows.size(), 0.0);
    double clock = 0;
    size_t lastKept = 0;
    for (size_t k = 0; k < sent.size(); ++k) {
        if (k > 0) clock += moveSeconds(p, sent[k - 1], sent[k], speedPct);
        if (source[k] < 0) continue;  // a waypoint the resampling inserted: no row of its own
        const auto row = static_cast<size_t>(source[k]);
        t[row] = clock;
        if (row > lastKept + 1) fillDropped(mapped, lastKept, row, t);
        lastKept = row;
    }
    return t;
}

}  // namespace hppm::robot
