// The sends of `hppm serial-soak` (SendPlan.h): paths and fault schedules drawn from a seed.

#include "SendPlan.h"

#include <algorithm>
#include <set>

#include "hppm/io/ScenarioJson.h"
#include "hppm/method/Planner.h"
#include "hppm/robot/Protocol.h"

namespace hppm::cli::soak {

using namespace hppm::robot;

const char* faultName(Fault f) {
    switch (f) {
        case Fault::Hangup:
            return "hangup";
        case Fault::ErrorReply:
            return "error_reply";
        case Fault::Slow:
            return "slow_reply";
        case Fault::PowerOff:
            return "power_off";
    }
    return "?";
}

namespace {

// The built-in scenarios' plans (planned once, on first use).
const std::vector<std::vector<Vec>>& builtinPlans() {
    static const std::vector<std::vector<Vec>> plans = [] {
        std::vector<std::vector<Vec>> out;
        for (const char* name : {"case1", "case2", "case3"}) {
            const auto s = io::loadScenario(QString::fromLatin1(name));
            if (!s.ok()) continue;
            const PlanResult r = plan(*s.scenario);
            if (r.ok()) out.push_back(r.path);
        }
        return out;
    }();
    return plans;
}

PreparedPath finishPath(const RobotProfile& p, std::vector<Joints> wp, int speed) {
    PreparedPath path;
    path.speedPct = speed;
    path.sourceRows = static_cast<int>(wp.size());
    path.moveSeconds.assign(wp.size(), 0.0);
    for (size_t k = 0; k < wp.size(); ++k) {
        path.sourceRow.push_back(static_cast<int>(k));
        if (k == 0) continue;
        path.moveSeconds[k] = moveSeconds(p, wp[k - 1], wp[k], speed);
        path.seconds += path.moveSeconds[k];
        path.maxStepDeg = std::max(path.maxStepDeg, maxJointDelta(wp[k - 1], wp[k]));
    }
    path.waypoints = std::move(wp);
    return path;
}

// True when no two waypoints print alike and no move is shorter than the pose resolution: then the
// simulator's log identifies every waypoint, and a reached waypoint can be told from the one before it.
bool distinguishable(const std::vector<Joints>& wp) {
    std::set<std::string> seen;
    for (size_t k = 0; k < wp.size(); ++k) {
        if (!seen.insert(formatMa(wp[k])).second) return false;
        if (k > 0 && maxJointDelta(wp[k - 1], wp[k]) < 0.01) return false;
    }
    return true;
}

// A random walk inside the joint limits (1 deg clear of them), steps up to the profile's maxStepDeg.
std::vector<Joints> randomWaypoints(const RobotProfile& p, std::mt19937_64& rng) {
    std::uniform_real_distribution<double> u(0, 1);
    const int n = 2 + static_cast<int>(rng() % 119);  // 2 .. 120 waypoints
    const double scale = 0.05 + 0.95 * u(rng);        // how far each step goes, fraction of the max step
    std::vector<Joints> wp;
    Joints j{};
    for (size_t a = 0; a < kAxes; ++a) {
        const AxisConfig& ax = p.axes[a];
        j[a] = ax.minDeg + 1 + u(rng) * (ax.maxDeg - ax.minDeg - 2);
    }
    wp.push_back(j);
    while (static_cast<int>(wp.size()) < n) {
        Joints next = wp.back();
        for (size_t a = 0; a < kAxes; ++a) {
            const AxisConfig& ax = p.axes[a];
            double v = next[a] + (2 * u(rng) - 1) * scale * p.maxStepDeg;
            if (v > ax.maxDeg - 1) v = 2 * (ax.maxDeg - 1) - v;  // reflect off the limit
            if (v < ax.minDeg + 1) v = 2 * (ax.minDeg + 1) - v;
            next[a] = std::clamp(v, ax.minDeg + 1, ax.maxDeg - 1);
        }
        if (maxJointDelta(wp.back(), next) < 0.02) continue;
        wp.push_back(next);
    }
    return wp;
}

}  // namespace

SendPlan makePlan(const RobotProfile& p, std::mt19937_64& rng) {
    std::uniform_real_distribution<double> u(0, 1);
    SendPlan sp;
    const int speed = 1 + static_cast<int>(rng() % static_cast<unsigned>(p.speedCapPct));
    const auto& plans = builtinPlans();
    const bool builtin = !plans.empty() && u(rng) < 0.15;
    if (builtin) {
        const size_t which = rng() % plans.size();
        const PrepareResult pr = preparePath(p, plans[which], speed);
        if (pr.ok() && distinguishable(pr.path->waypoints)) {
            sp.path = *pr.path;
            sp.source = "case" + std::to_string(which + 1);
        }
    }
    if (sp.source.empty()) {
        std::vector<Joints> wp;
        do {
            wp = randomWaypoints(p, rng);
        } while (!distinguishable(wp));
        sp.path = finishPath(p, std::move(wp), speed);
        sp.source = "random";
    }
    sp.approach = u(rng) < 0.3;
    if (u(rng) < 0.2) sp.delayMs = 1 + static_cast<int>(rng() % 8);
    if (u(rng) < 0.4) sp.garbage = 0.002 + 0.1 * u(rng);
    const double r = u(rng);
    const int nFaults = r < 0.2 ? 0 : r < 0.55 ? 1 : r < 0.85 ? 2 : 3;
    for (int i = 0; i < nFaults; ++i) {
        sp.faults.push_back(kFaults[rng() % kFaults.size()]);
        sp.reconnectAfter.push_back(u(rng) < 0.5);
    }
    return sp;
}

}  // namespace hppm::cli::soak
