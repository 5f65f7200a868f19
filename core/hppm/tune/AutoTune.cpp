#include "hppm/tune/AutoTune.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "hppm/geometry/Validity.h"
#include "hppm/geometry/Verifier.h"
#include "hppm/tune/GuideJob.h"
#include "hppm/tune/Pipeline.h"

namespace hppm::tune {

namespace detail {

std::string fmt(double x) {
    std::ostringstream s;
    s << x;
    return s.str();
}

}  // namespace detail

namespace {

using namespace detail;

SegmentSettings settingsOf(const Scenario& t) {
    SegmentSettings g;
    g.aux = t.planner.aux ? *t.planner.aux : effectiveAux(t);
    for (const auto& ob : t.obstacles) g.repulsion.push_back(ob.repulsion);
    g.pointsPerLink = t.planner.pointsPerLink;
    return g;
}

// One segment: the default plane and a few random planes while the guide path is planned beside them; then
// the planes the guide proposes, random ones, and via poses (tunePiece).
bool tuneSegment(const Scenario& seg, std::uint64_t seed, Run& run, std::vector<Piece>& out) {
    GuideJob guide(seg, seed, run);
    if (auto hit = searchPlanes(seg, {}, seed, run.o.planesBeforeGuide, run)) {
        guide.cancel();
        out.push_back(Piece{std::move(hit->first), std::move(hit->second)});
        return true;
    }
    if (run.pieceExpired()) return false;
    const std::vector<Vec> g = guide.get();
    return tunePiece(seg, g, seed ^ 0x9E3779B97F4A7C15ULL, run, out);
}

// Logs whether the straight joint-space line start -> goal is free: it tells how hard the problem is.
void logStraightLine(const Scenario& s, Run& run) {
    const Vec delta = s.start - s.goal;
    std::vector<Vec> line;
    const int n = std::max(2, static_cast<int>(std::ceil(delta.lpNorm<Eigen::Infinity>() / 0.02)) + 1);
    for (int i = 0; i < n; ++i)
        line.push_back(s.start + (s.goal - s.start) * (static_cast<double>(i) / (n - 1)));
    const VerifyResult vr = Validity::forScenario(s).verify(line, &s.start, &s.goal, VerifyOptions{});
    run.log(vr.collisionFree ? "the straight joint-space line is collision-free"
                             : (vr.firstCollision ? "the straight joint-space line collides: "
                                                  : "the straight joint-space line is not certified: ") +
                                   vr.reason);
}

// A segment that already plans to a verified path with its own settings keeps them.
std::optional<Piece> ownSettings(const Scenario& seg, Run& run) {
    Scenario probe = seg;
    probe.planner.maxSteps = std::min(probe.planner.maxSteps, run.o.maxTrackSteps);
    PlanResult pr = run.timedPlan(
        probe, {}, [&] { return run.expired(); }, run.res.stages.check);
    run.log(pr.ok() ? "plans with its current settings (" + pr.reason + ")"
                    : "its current settings fail (" + std::string(statusName(pr.status)) + "); tuning it");
    if (!pr.ok()) return std::nullopt;
    return Piece{seg, std::move(pr)};
}

// The tuned scenario from its pieces: one piece = the scenario's own settings (format version 1 stays
// version 1); more = the piece boundaries as via poses with per-segment settings (version 2), the
// scenario-wide values set to the first segment's.
Scenario assemble(const Scenario& s, const std::vector<Piece>& pieces) {
    Scenario t = s;
    for (const Piece& p : pieces) t.planner.maxSteps = std::max(t.planner.maxSteps, p.tuned.planner.maxSteps);
    const Scenario& first = pieces.front().tuned;
    t.planner.aux = first.planner.aux ? *first.planner.aux : effectiveAux(first);
    t.planner.pointsPerLink = first.planner.pointsPerLink;
    for (size_t j = 0; j < t.obstacles.size(); ++j) t.obstacles[j].repulsion = first.obstacles[j].repulsion;
    t.segments.clear();
    if (pieces.size() == 1 && s.segmentCount() == 1) return t;
    t.via.clear();
    for (size_t i = 0; i + 1 < pieces.size(); ++i) t.via.push_back(pieces[i].tuned.goal);
    for (const Piece& p : pieces) t.segments.push_back(settingsOf(p.tuned));
    return t;
}

TuneResult finish(Run& run, bool ok, const std::string& why) {
    std::ostringstream s;
    s << (ok ? "" : (run.cancelled() ? "cancelled" : "no verified setting found"))
      << (ok ? "tuned in " : " after ") << run.elapsed() << " s: " << run.res.counts.planesTried
      << " planes screened, " << run.res.counts.planesConnected << " connected, "
      << run.res.counts.candidatesTracked << " candidates tracked, " << run.res.viasInserted
      << " via poses inserted";
    if (!why.empty()) s << "; " << why;
    run.res.ok = ok;
    run.res.reason = s.str();
    run.res.stages.total = run.elapsed();
    run.report(ok ? "done" : "failed");
    return std::move(run.res);
}

}  // namespace

TuneResult autoTune(const Scenario& s, const TuneOptions& o, const StopFn& stop,
                    const TuneProgressFn& progress) {
    Run run(o, stop, progress, static_cast<int>(s.obstacles.size()));
    if (auto issue = validateScenario(s)) {
        run.res.reason = "the scenario does not validate: " + issue->text();
        return std::move(run.res);
    }
    if (s.dof() < 2) {
        run.res.reason = "needs at least 2 links";
        return std::move(run.res);
    }
    {
        StageTimer st(run.res.stages.check);
        logStraightLine(s, run);
    }
    const int nseg = s.segmentCount();
    std::vector<Piece> pieces;
    for (int k = 0; k < nseg; ++k) {
        const std::string tag =
            nseg > 1 ? "segment " + std::to_string(k + 1) + " of " + std::to_string(nseg) : "";
        const size_t firstLog = run.res.log.size();
        // Each segment gets an equal share of what is left of the budget.
        run.deadline = run.elapsed() + std::max(0.0, (o.budgetSeconds - run.elapsed()) / (nseg - k));
        const Scenario seg = segmentScenario(s, k);
        const bool zeroLength = (seg.start - seg.goal).norm() == 0;
        std::optional<Piece> own;
        if (nseg > 1 || o.keepWorkingSettings || zeroLength) own = ownSettings(seg, run);
        bool ok = own.has_value();
        if (own) pieces.push_back(std::move(*own));
        if (!ok && !zeroLength && !run.expired()) {
            ok = tuneSegment(seg, o.seed + static_cast<std::uint64_t>(k), run, pieces);
        }
        if (!tag.empty()) {
            for (size_t i = firstLog; i < run.res.log.size(); ++i)
                run.res.log[i] = tag + ": " + run.res.log[i];
        }
        if (!ok) return finish(run, false, tag.empty() ? "" : "for " + tag);
    }
    run.deadline = kInf;
    Scenario tuned = assemble(s, pieces);
    PlanResult pr = run.timedPlan(
        tuned, {}, [&] { return run.cancelled(); }, run.res.stages.check);
    if (!pr.ok()) return finish(run, false, "every segment tuned, but the joined plan fails: " + pr.reason);
    std::ostringstream why;
    why << pr.totals.steps << " spheres, min clearance " << pr.verify.minClearance.clearance;
    run.res.scenario = std::move(tuned);
    run.res.plan = std::move(pr);
    return finish(run, true, why.str());
}

std::vector<TuneStages::Row> TuneStages::rows() const {
    return {
        {"check", "checks (validation, straight line, joined plan)", check, -1, "", true},
        {"screen", "screening planes", screen, planes, "planes", true},
        {"fill", "a connected plane's cells for the fit", fill, connected, "planes", true},
        {"channel", "channel, target path, sides", channel, -1, "", true},
        {"lp_build", "LP rows", lpBuild, lpRows, "rows", true},
        {"lp_solve", "LP solver", lpSolve, lps, "LPs", true},
        {"track", "tracking candidates", track, candidates, "candidates", true},
        {"verify", "verifying candidates", verify, -1, "", true},
        {"split", "splitting (via poses)", split, splits, "vias", true},
        {"guide_wait", "waiting for the guide path", guideWait, -1, "", true},
        {"guide", "guide planner (second thread)", guide, -1, "", false},
    };
}

std::string TuneStages::table() const {
    std::ostringstream t;
    char line[160];
    std::snprintf(line, sizeof line, "%-48s %9s %7s  %s\n", "stage", "s", "share", "count");
    t << line;
    double sum = 0;
    for (const Row& r : rows()) {
        if (r.searchThread) sum += r.seconds;
        const std::string count = r.count >= 0 ? std::to_string(r.count) + " " + r.unit : "";
        std::snprintf(line, sizeof line, "%-48s %9.4f %6.1f%%  %s\n", r.name, r.seconds,
                      total > 0 ? 100.0 * r.seconds / total : 0.0, count.c_str());
        t << line;
    }
    std::snprintf(line, sizeof line, "%-48s %9.4f %6.1f%%\n", "other (the search's own bookkeeping)",
                  std::max(0.0, total - sum), total > 0 ? 100.0 * std::max(0.0, total - sum) / total : 0.0);
    t << line;
    std::snprintf(line, sizeof line, "%-48s %9.4f\n", "total", total);
    t << line;
    return t.str();
}

TuneResult tuneSegments(const Scenario& s, const TuneOptions& o, const StopFn& stop,
                        const TuneProgressFn& progress) {
    return autoTune(s, o, stop, progress);
}

TuneResult autoTuneSplit(const Scenario& s, const TuneOptions& o, const StopFn& stop,
                         const TuneProgressFn& progress) {
    TuneOptions so = o;
    so.insertVias = true;
    return autoTune(s, so, stop, progress);
}

}  // namespace hppm::tune
