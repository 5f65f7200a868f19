#include "hppm/method/Planner.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <sstream>

#include "hppm/geometry/Validity.h"
#include "hppm/model/Shape.h"

namespace hppm {

std::vector<int> defaultPointsPerLink(const Arm& arm, const std::vector<Obstacle>& obstacles) {
    double dmin = std::numeric_limits<double>::infinity();
    for (const auto& o : obstacles) {
        dmin = std::min(dmin, featureSize(o));
    }
    std::vector<int> n;
    for (const auto& l : arm.links()) {
        if (!std::isfinite(dmin) || dmin <= 0) {
            n.push_back(5);
        } else {
            const double k = std::ceil(l.length / dmin - 1e-9);
            n.push_back(static_cast<int>(std::clamp(k, 1.0, static_cast<double>(Limits::kMaxPointsPerLink))));
        }
    }
    return n;
}

Mat effectiveAux(const Scenario& s) {
    return s.planner.aux ? *s.planner.aux : defaultAux(s.start, s.goal);
}

namespace {
const SegmentSettings* segmentSettings(const Scenario& s, int k) {
    if (k < 0 || static_cast<size_t>(k) >= s.segments.size()) return nullptr;
    return &s.segments[static_cast<size_t>(k)];
}
}  // namespace

Mat segmentAux(const Scenario& s, int k) {
    const SegmentSettings* g = segmentSettings(s, k);
    return g && g->aux ? *g->aux : effectiveAux(s);
}

std::vector<Obstacle> segmentObstacles(const Scenario& s, int k) {
    std::vector<Obstacle> obs = s.obstacles;
    const SegmentSettings* g = segmentSettings(s, k);
    if (g && g->repulsion.size() == obs.size()) {
        for (size_t j = 0; j < obs.size(); ++j) obs[j].repulsion = g->repulsion[j];
    }
    return obs;
}

const std::vector<int>& segmentPointsPerLink(const Scenario& s, int k) {
    const SegmentSettings* g = segmentSettings(s, k);
    return g && !g->pointsPerLink.empty() ? g->pointsPerLink : s.planner.pointsPerLink;
}

Scenario segmentScenario(const Scenario& s, int k) {
    const auto wp = s.waypoints();
    Scenario out = s;
    out.start = wp[static_cast<size_t>(k)];
    out.goal = wp[static_cast<size_t>(k) + 1];
    out.via.clear();
    out.segments.clear();
    out.obstacles = segmentObstacles(s, k);
    out.planner.aux = segmentAux(s, k);
    out.planner.pointsPerLink = segmentPointsPerLink(s, k);
    return out;
}

namespace {
// Waypoint i (start, via..., goal) as the scenario holds it.
const Vec& waypoint(const Scenario& s, int i) {
    if (i == 0) return s.start;
    if (static_cast<size_t>(i) <= s.via.size()) return s.via[static_cast<size_t>(i) - 1];
    return s.goal;
}
}  // namespace

Homotopy segmentHomotopy(const Scenario& s, int k) {
    // The model copies what it reads (its aux rows, the segment's start and goal, the arm's kinematics and
    // the obstacles): it outlives `s` safely.
    const SegmentSettings* g = segmentSettings(s, k);
    const std::vector<double> none;
    const std::vector<double>& repulsion =
        g && g->repulsion.size() == s.obstacles.size() ? g->repulsion : none;
    const std::vector<int>& points = segmentPointsPerLink(s, k);
    const Vec& from = waypoint(s, k);
    const Vec& to = waypoint(s, k + 1);
    const Mat* aux = g && g->aux ? &*g->aux : (s.planner.aux ? &*s.planner.aux : nullptr);
    return Homotopy(s.arm, s.obstacles, points, s.planner.safetyMargin,
                    aux ? *aux : defaultAux(s.start, s.goal), from, to, repulsion, s.planner.limitRepulsion);
}

namespace {

double secondsSince(std::chrono::steady_clock::time_point t0) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// The settings the run's tracker and verification read: the table's values of the scenario's planner with
// the overrides applied (applied() without copying the per-link values, which the homotopy takes from the
// scenario itself).
PlannerSettings runSettings(const PlannerSettings& p, const PlanOverrides& o) {
    PlannerSettings r;
    forEachSetting([&](const auto& row) { r.*row.member = p.*row.member; });
    applyOverrides(r, o);
    return r;
}

// The first issue that stops a run before it starts (the poses, then the run's settings: the scenario's
// with the overrides applied; the structure is checked before `val`, the scenario's validity seam, is
// built), or "".
std::string inputIssue(const Scenario& s, const Validity& val, const PlannerSettings& run) {
    if (auto issue = validatePoses(s, val)) return issue->text();
    if (auto issue = validate(run)) return issue->text();
    return {};
}

// Appends a segment's tracked points (row-major, stride v + 1) to the path. The first point of a later
// segment repeats the previous segment's last row and is dropped. step > 0: a motion whose largest angle
// change exceeds `step` is cut into equal joint-space-linear pieces (the same motion, so the verifier
// certifies the same thing), lambda interpolated alike; the adaptive radius's large spheres give the same
// row spacing as the fixed radius that way.
void appendRows(const std::vector<double>& flat, int v, int k, double step, PlanResult& res) {
    const auto stride = static_cast<size_t>(v) + 1;
    const size_t npts = flat.size() / stride;
    auto row = [&](size_t i) { return Eigen::Map<const Vec>(flat.data() + i * stride, v + 1); };
    // Pieces per motion (1 at a fixed radius), counted first so that the path grows once.
    auto pieces = [&](size_t i) {
        if (step <= 0) return 1;
        const double dw = (row(i).head(v) - row(i - 1).head(v)).lpNorm<Eigen::Infinity>();
        return std::max(1, static_cast<int>(std::ceil(dw / step - 1e-12)));
    };
    const bool skipFirst = k > 0 && !res.path.empty();
    size_t add = npts > 0 && !skipFirst ? 1 : 0;
    for (size_t i = 1; i < npts; ++i) add += static_cast<size_t>(pieces(i));
    res.path.reserve(res.path.size() + add);
    res.lambda.reserve(res.lambda.size() + add);
    res.segment.reserve(res.segment.size() + add);
    auto push = [&](const auto& x) {
        res.path.emplace_back(x.head(v));
        res.lambda.push_back(x[v]);
        res.segment.push_back(k);
    };
    if (npts > 0 && !skipFirst) push(row(0));
    Vec x(v + 1);
    for (size_t i = 1; i < npts; ++i) {
        const auto a = row(i - 1), b = row(i);
        const int n = pieces(i);
        for (int j = 1; j < n; ++j) {
            x = a + (static_cast<double>(j) / n) * (b - a);
            push(x);
        }
        push(b);
    }
}

// Tracks every segment into res (path, statuses, totals); stops at the first segment that fails.
void trackSegments(const Scenario& s, const PlannerSettings& settings, const StopFn& stop,
                   const ProgressFn& progress, PlanResult& res) {
    const int v = s.dof();
    const int nseg = s.segmentCount();
    // Adaptive spheres are cut back to the nominal radius's row spacing; fixed ones are that already.
    const double step = settings.adaptiveRadius ? settings.sphereRadius : 0.0;
    std::vector<double> flat;  // one buffer for every segment's points (stride v + 1)
    TrackWorkspace ws;         // one workspace and result for every segment (gone before the verification)
    TrackResult tr;
    for (int k = 0; k < nseg; ++k) {
        const Homotopy h = segmentHomotopy(s, k);
        trackInto(h, ws, settings, flat, tr, stop, progress, k);
        SegmentResult seg;
        seg.status = tr.status;
        seg.reason = tr.reason;
        seg.stats = tr.stats;
        seg.crossings = static_cast<int>(tr.crossings.size());
        seg.plane = h.plane();
        seg.firstRow = static_cast<int>(res.path.size());
        seg.lambdaMinReached = tr.lambdaMinReached;
        seg.belowZeroSteps = tr.belowZeroSteps;
        res.lambdaMinReached = std::min(res.lambdaMinReached, tr.lambdaMinReached);
        appendRows(flat, v, k, step, res);
        res.totals.steps += tr.stats.steps;
        res.totals.rejected += tr.stats.rejected;
        res.totals.guardRejections += tr.stats.guardRejections;
        res.totals.correctorIterations += tr.stats.correctorIterations;
        res.totals.hEvaluations += tr.stats.hEvaluations;
        res.totals.jacobianEvaluations += tr.stats.jacobianEvaluations;
        res.crossings += seg.crossings;
        res.segments.push_back(std::move(seg));
        if (tr.status != Status::ReachedGoal) {
            res.status = tr.status;
            std::ostringstream why;
            if (nseg > 1) why << "segment " << k + 1 << " of " << nseg << ": ";
            why << tr.reason;
            res.reason = why.str();
            break;
        }
    }
}

// The exact verification of the joined path, and the run's final status and reason.
void verifyAndConclude(const Scenario& s, const Validity& val, const PlanOverrides& o,
                       const PlannerSettings& settings, const StopFn& stop, PlanResult& res) {
    VerifyOptions vo;
    // The rows are at most the nominal radius apart in every mode (appendRows); a larger step is a gap.
    vo.maxJointStep = std::max(0.1, 2.0 * settings.sphereRadius);
    if (o.verifyBudget) vo.sweptCheckBudget = *o.verifyBudget;
    vo.stop = stop;  // the swept check can be long near touching obstacles: it honours the caller's stop too
    if (o.verifyFailed || res.status == Status::ReachedGoal)
        res.verify = val.verify(res.path, &s.start, &s.goal, vo);
    if (res.status != Status::ReachedGoal) return;
    if (res.verify.cancelled) {
        res.status = Status::Cancelled;
        res.reason = "cancelled by the caller while verifying the path";
    } else if (!res.verify.ok) {
        res.status = Status::Unsafe;
        res.reason =
            "the curve reached the goal but the exact verifier rejects the path: " + res.verify.reason;
    } else {
        std::ostringstream why;
        why << "reached the goal in " << res.totals.steps << " spheres, " << res.crossings
            << " lambda = 1 crossing(s)";
        if (res.lambdaMinReached < 0) why << ", down to lambda = " << res.lambdaMinReached;
        why << "; verified, min clearance " << res.verify.minClearance.clearance;
        res.reason = why.str();
    }
}

}  // namespace

PlanResult plan(const Scenario& s, const PlanOverrides& o, const StopFn& stop, const ProgressFn& progress) {
    const auto t0 = std::chrono::steady_clock::now();
    PlanResult res;
    const PlannerSettings settings = runSettings(s.planner, o);
    if (auto issue = validateStructure(s)) {
        res.status = Status::InvalidInput;
        res.reason = issue->text();
        res.seconds = secondsSince(t0);
        return res;
    }
    const Validity val = Validity::forScenario(s);  // the one validity seam of this run
    if (const std::string issue = inputIssue(s, val, settings); !issue.empty()) {
        res.status = Status::InvalidInput;
        res.reason = issue;
        res.seconds = secondsSince(t0);
        return res;
    }
    res.lambdaMin = settings.lambdaMin;
    res.status = Status::ReachedGoal;
    const auto tTrack = std::chrono::steady_clock::now();
    trackSegments(s, settings, stop, progress, res);
    res.trackSeconds = secondsSince(tTrack);
    const auto tVerify = std::chrono::steady_clock::now();
    verifyAndConclude(s, val, o, settings, stop, res);
    res.verifySeconds = secondsSince(tVerify);
    res.pathBytes = res.path.size() * (static_cast<size_t>(s.dof()) + 2) * sizeof(double);
    res.seconds = secondsSince(t0);
    return res;
}

}  // namespace hppm
