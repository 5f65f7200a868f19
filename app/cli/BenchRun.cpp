#include "BenchRun.h"

#include <algorithm>
#include <cmath>
#include <ctime>

#include "hppm/geometry/Validity.h"
#include "hppm/method/Planner.h"
#include "hppm/sampling/Sampling.h"

namespace hppm::cli::benchcmd {

double since(Clock::time_point t0) {
    return std::chrono::duration<double>(Clock::now() - t0).count();
}
namespace {

// Process CPU time: on a shared machine wall time includes preemption by other processes; CPU time does not.
double cpuNow() {
    timespec ts{};
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
    return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

}  // namespace

Stats stats(std::vector<double> v) {
    if (v.empty()) return {std::nan(""), std::nan(""), std::nan("")};
    std::sort(v.begin(), v.end());
    const size_t n = v.size();
    const double med = n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
    return {med, v.front(), v.back()};
}

namespace {

double pathLength(const std::vector<Vec>& rows) {
    double L = 0;
    for (size_t i = 0; i + 1 < rows.size(); ++i) L += (rows[i + 1] - rows[i]).norm();
    return L;
}

VerifyOptions verifyOptions(double step) {
    VerifyOptions vo;
    vo.maxJointStep = step * (1 + 1e-9);
    return vo;
}

}  // namespace

bool isHppm(const std::string& p) {
    return p.rfind("hppm", 0) == 0;
}

// hppm-tune: a new scene's first verified path, as a user meets it (the scene's own settings with the
// default planner, then hppm tune when they fail). Like an OMPL run it starts cold: no warm-up.
bool isCold(const std::string& p) {
    return !isHppm(p) || p == kTunePlanner;
}

namespace {

// The path measures every planner's run reports, from its rows and their verification.
void setPath(Run& run, const Scenario& s, const std::vector<Vec>& rows, const VerifyResult& vr) {
    run.rows = rows.size();
    run.pathBytes = rows.size() * static_cast<size_t>(s.dof()) * sizeof(double);
    run.pathLength = pathLength(rows);
    run.maxJointStep = vr.maxJointStep;
}

}  // namespace

// The HPPM planners. `step` is the max joint step the comparison is held to (the sphere radius).
Run runHppm(const Scenario& s, const std::string& planner, double step) {
    PlanOverrides o;
    o.sphereRadius = step;
    o.tracking = Tracking::FullBroyden;
    o.adaptiveRadius = false;
    if (planner == "hppm-newton") o.tracking = Tracking::FullNewton;
    if (planner == "hppm-plane") o.tracking = Tracking::Plane;
    if (planner == "hppm-fast") {
        o.adaptiveRadius = true;
        o.stepGuard = true;
        o.tracking = Tracking::Plane;
    }
    Run run;
    bench::allocStart();
    const double c0 = cpuNow();
    const auto t0 = Clock::now();
    // hppm-fast's large spheres are cut back to rows `step` apart inside plan(), and that path is verified.
    const PlanResult r = plan(s, o);
    run.totalSeconds = since(t0);
    run.cpuSeconds = cpuNow() - c0;
    run.heap = bench::allocStop();
    run.retainedBytes = run.heap.live;
    const bool verified = r.ok();
    const VerifyResult& vr = r.verify;
    const std::vector<Vec>& rows = r.path;
    run.verified = verified;
    run.status = verified ? "verified" : statusName(r.status);
    run.planSeconds = r.trackSeconds;
    run.verifySeconds = r.verifySeconds;
    run.steps = r.totals.steps;
    run.correctorIterations = r.totals.correctorIterations;
    run.hEvaluations = r.totals.hEvaluations;
    run.jacobianEvaluations = r.totals.jacobianEvaluations;
    setPath(run, s, rows, vr);
    run.minClearance = vr.minClearance.clearance;
    run.reason = verified ? std::string() : r.reason;
    // The tracker's working memory: its workspace and whatever a run on it allocates, on the first segment
    // once more. Not counted: the model (the Homotopy, const and shareable between threads) and the output
    // (points and result), which a first run sizes before counting starts.
    {
        const PlannerSettings settings = applied(s.planner, o);
        const Homotopy h = segmentHomotopy(s, 0);
        std::vector<double> flat;
        TrackResult tr;
        {
            TrackWorkspace sizing(h, settings);
            trackInto(h, sizing, settings, flat, tr);
        }
        bench::allocStart();
        {
            TrackWorkspace ws(h, settings);
            trackInto(h, ws, settings, flat, tr);
        }
        run.trackerWorkingBytes = bench::allocStop().peak;
    }
    return run;
}

// hppm-tune with tuner seed `seed` (each run its own, as each OMPL run has its own): autoTune with
// keepWorkingSettings, so the scene's own settings are planned first within the same budget.
Run runTune(const Scenario& scene, double step, double budget, std::uint64_t seed) {
    Scenario s = scene;
    s.planner.sphereRadius = step;
    tune::TuneOptions to;
    to.seed = seed;
    to.budgetSeconds = budget;
    to.lpMaxRows = 3000;  // as hppm tune-suite
    to.keepWorkingSettings = true;
    Run run;
    bench::allocStart();
    const double c0 = cpuNow();
    const auto t0 = Clock::now();
    const tune::TuneResult tr = tune::autoTune(s, to);
    run.totalSeconds = since(t0);
    run.cpuSeconds = cpuNow() - c0;
    run.heap = bench::allocStop();
    run.retainedBytes = run.heap.live;
    run.verified = tr.ok && tr.plan.ok();
    run.status = run.verified ? "verified" : "not_tuned";
    run.planSeconds = run.totalSeconds - tr.plan.verifySeconds;
    run.verifySeconds = tr.plan.verifySeconds;
    run.steps = tr.plan.totals.steps;
    if (run.verified) {
        setPath(run, s, tr.plan.path, tr.plan.verify);
        run.minClearance = tr.plan.verify.minClearance.clearance;
    }
    run.seed = static_cast<unsigned long>(seed);
    run.reason = run.verified ? std::string() : tr.reason;
    run.stages = tr.stages;
    return run;
}

Run runOmpl(const Scenario& s, const std::string& planner, double step, double timeLimit) {
    Run run;
    sampling::BaselineOptions bo;
    bo.timeLimit = timeLimit;
    bo.maxJointStep = step;
    bench::allocStart();
    const double c0 = cpuNow();
    const auto t0 = Clock::now();
    const sampling::BaselineResult b = sampling::planBaseline(s, planner, bo);
    VerifyResult vr;
    double verifySeconds = 0;
    if (b.solved) {
        const auto tv = Clock::now();
        vr = Validity::forScenario(s).verify(b.path, &s.start, &s.goal, verifyOptions(step));
        verifySeconds = since(tv);
    }
    run.totalSeconds = since(t0);
    run.cpuSeconds = cpuNow() - c0;
    run.heap = bench::allocStop();
    run.retainedBytes = run.heap.live;
    run.verified = b.solved && vr.ok;
    run.status = run.verified ? "verified" : (b.solved ? "unsafe" : "not_solved");
    run.planSeconds = b.solveSeconds + b.simplifySeconds;
    run.verifySeconds = verifySeconds;
    run.steps = b.rawStates;
    run.validityChecks = b.validityChecks;
    run.motionChecks = b.motionChecks;
    setPath(run, s, b.path, vr);
    if (b.solved) run.minClearance = vr.minClearance.clearance;
    run.seed = b.seed;
    run.reason = b.solved ? (vr.ok ? std::string() : vr.reason) : b.reason;
    return run;
}
}  // namespace hppm::cli::benchcmd
