#include "hppm/tune/AutoTune.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <limits>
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

ThreadTimes threadTimes() {
    ThreadTimes t;
    auto seconds = [](clockid_t id) {
        timespec ts{};
        return clock_gettime(id, &ts) == 0 ? static_cast<double>(ts.tv_sec) + 1e-9 * ts.tv_nsec : 0.0;
    };
    t.processCpu = seconds(CLOCK_PROCESS_CPUTIME_ID);
    t.threadCpu = seconds(CLOCK_THREAD_CPUTIME_ID);
    // Linux: "time on a cpu, time waiting on a run queue, timeslices", in nanoseconds.
    if (std::FILE* f = std::fopen("/proc/thread-self/schedstat", "r")) {
        unsigned long long run = 0, wait = 0;
        if (std::fscanf(f, "%llu %llu", &run, &wait) == 2) t.runQueue = 1e-9 * static_cast<double>(wait);
        std::fclose(f);
    }
    return t;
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

// One segment: the guide path is planned on a second thread while the default plane and the first few random
// planes (TuneOptions::planesBeforeGuide) are tried; then the random planes tried beside the guide that come
// before its planes (raceGuide: by the guide's work, not by time), the guide's planes, the random ones after
// them and via poses (tunePiece).
bool tuneSegment(const Scenario& seg, std::uint64_t seed, Run& run, std::vector<Piece>& out) {
    auto done = [&](Hit& hit) {
        out.push_back(Piece{std::move(hit->first), std::move(hit->second)});
        return true;
    };
    GuideJob guide(seg, seed, run);
    RandomPlanes randoms(seg, seed);
    if (auto hit = searchPlanes(seg, {}, seed, 1 + run.o.planesBeforeGuide, run, randoms)) {
        guide.cancel();
        return done(hit);
    }
    const bool secondChance = run.o.useGuide && run.o.guideSeconds <= 0;
    std::vector<Vec> g;
    if (auto hit = raceGuide(seg, guide, randoms, run,
                             secondChance ? run.o.secondGuideAfter : std::numeric_limits<int>::max(), g))
        return done(hit);
    if (run.pieceExpired()) return false;
    if (g.empty() && secondChance) {
        // A second chance for the guide with a longer limit (min(6 s, budget / 4)), planned beside the next
        // random planes (secondGuideAfter of them, in order); its planes come after those.
        GuideJob longer(seg, seed, run, std::min(6.0, run.o.budgetSeconds / 4));
        if (auto hit = searchPlanes(seg, {}, seed, run.o.secondGuideAfter, run, randoms, false)) {
            longer.cancel();
            return done(hit);
        }
        if (auto hit = raceGuide(seg, longer, randoms, run, std::numeric_limits<int>::max(), g))
            return done(hit);
        if (run.pieceExpired()) return false;
    }
    return tunePiece(seg, g, seed ^ 0x9E3779B97F4A7C15ULL, run, out, &randoms, true);
}

// The plane direction of aux rows: the unit vector spanning the null space of the first v - 1 rows.
std::optional<Vec> auxDirection(const Mat& aux, const Vec& start, const Vec& goal) {
    const auto v = aux.rows();
    if (v < 2 || aux.cols() != v || (start - goal).norm() == 0) return std::nullopt;
    const Eigen::HouseholderQR<Mat> qr(aux.topRows(v - 1).transpose());
    const Vec d = qr.householderQ() * Vec::Unit(v, v - 1);
    return orthogonalUnit(d, (start - goal).normalized());
}

// The incremental re-tune: the last good settings as they are (a graze repaired), then their plane re-fitted
// with their point count first. Nothing when neither verifies (the usual search follows).
std::optional<Piece> warmStart(const Scenario& seg, const TuneHint& h, Run& run) {
    const auto v = static_cast<Eigen::Index>(seg.dof());
    if (h.aux.rows() != v || h.repulsion.size() != seg.obstacles.size() ||
        h.pointsPerLink.size() != static_cast<size_t>(v))
        return std::nullopt;
    Scenario warm = seg;
    warm.planner.aux = h.aux;
    warm.planner.pointsPerLink = h.pointsPerLink;
    for (size_t j = 0; j < warm.obstacles.size(); ++j) {
        if (!run.locked[j]) warm.obstacles[j].repulsion = h.repulsion[j];
    }
    warm.planner.maxSteps = std::max(warm.planner.maxSteps, run.o.maxTrackSteps);
    if (auto hit = trackAndRepair(warm, "warm start: the last good settings", run)) {
        hit->first.planner.maxSteps = std::max(seg.planner.maxSteps, hit->second.totals.steps * 2);
        return Piece{std::move(hit->first), std::move(hit->second)};
    }
    const auto d = auxDirection(h.aux, seg.start, seg.goal);
    if (!d || run.pieceExpired()) return std::nullopt;
    run.log("warm start: re-fitting the last good plane");
    const int n = *std::max_element(h.pointsPerLink.begin(), h.pointsPerLink.end());
    if (auto hit = tryDirection(seg, *d, run, n)) return Piece{std::move(hit->first), std::move(hit->second)};
    return std::nullopt;
}

// Logs whether the straight joint-space line start -> goal is free: it tells how hard the problem is.
void logStraightLine(const Scenario& s, Run& run) {
    const Vec delta = s.start - s.goal;
    std::vector<Vec> line;
    const int n = std::max(2, static_cast<int>(std::ceil(delta.lpNorm<Eigen::Infinity>() / 0.02)) + 1);
    for (int i = 0; i < n; ++i)
        line.push_back(s.start + (s.goal - s.start) * (static_cast<double>(i) / (n - 1)));
    VerifyOptions vo;
    vo.stop = [&] { return run.expired(); };
    const VerifyResult vr = Validity::forScenario(s).verify(line, &s.start, &s.goal, vo);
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
    const ThreadTimes now = threadTimes();
    run.res.stages.cpu = now.processCpu - run.times0.processCpu;
    run.res.stages.threadCpu = now.threadCpu - run.times0.threadCpu;
    run.res.stages.runQueue = now.runQueue - run.times0.runQueue;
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
        if (!ok && !zeroLength && nseg == 1 && o.hint && !run.expired()) {
            if (auto warm = warmStart(seg, *o.hint, run)) {
                pieces.push_back(std::move(*warm));
                ok = true;
            }
        }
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
    // The joined plan certifies what is returned; the budget holds (B + 0.4 s at most) even for it.
    PlanResult pr = run.timedPlan(
        tuned, {}, [&] { return run.cancelled() || run.elapsed() > o.budgetSeconds + 0.4; },
        run.res.stages.check);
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
        {"candidate_wait", "waiting for candidates (tracked on lanes)", candidateWait, candidates,
         "candidates", true},
        {"split", "splitting (via poses)", split, splits, "vias", true},
        {"guide_wait", "waiting for the guide path", guideWait, -1, "", true},
        {"track", "  lanes: tracking candidates", track, candidates, "candidates", false},
        {"verify", "  lanes: verifying candidates", verify, -1, "", false},
        {"guide", "  guide planner (its own thread)", guide, -1, "", false},
        {"cpu", "  CPU time of the process (every thread)", cpu, -1, "", false},
        {"thread_cpu", "  CPU time of the calling thread", threadCpu, -1, "", false},
        {"run_queue", "  calling thread ready, waiting for a core", runQueue, -1, "", false},
    };
}

TuneStages& TuneStages::operator+=(const TuneStages& o) {
    check += o.check, screen += o.screen, fill += o.fill, channel += o.channel;
    lpBuild += o.lpBuild, lpSolve += o.lpSolve, candidateWait += o.candidateWait, split += o.split;
    guideWait += o.guideWait, track += o.track, verify += o.verify, guide += o.guide, total += o.total;
    cpu += o.cpu, threadCpu += o.threadCpu, runQueue += o.runQueue;
    planes += o.planes, connected += o.connected, lps += o.lps, lpRows += o.lpRows;
    lpFailed += o.lpFailed, candidates += o.candidates, splits += o.splits;
    return *this;
}

std::string TuneStages::table() const {
    std::ostringstream t;
    char line[160];
    auto put = [&](const char* name, double sec, const std::string& count) {
        std::snprintf(line, sizeof line, "%-48s %9.4f %6.1f%%  %s\n", name, sec,
                      total > 0 ? 100.0 * sec / total : 0.0, count.c_str());
        t << line;
    };
    std::snprintf(line, sizeof line, "%-48s %9s %7s  %s\n", "stage (calling thread)", "s", "share", "count");
    t << line;
    double sum = 0;
    bool lanes = false;
    for (const Row& r : rows()) {
        if (!r.searchThread && !lanes) {  // the calling thread's rest, then the other threads' own time
            lanes = true;
            put("other (the calling thread's bookkeeping)", std::max(0.0, total - sum), "");
            std::snprintf(line, sizeof line, "%-48s %9.4f\n", "total", total);
            t << line << "beside it (own time, summed):\n";
        }
        if (r.searchThread) sum += r.seconds;
        put(r.name, r.seconds, r.count >= 0 ? std::to_string(r.count) + " " + r.unit : "");
    }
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
