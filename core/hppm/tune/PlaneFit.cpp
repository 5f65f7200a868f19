// A connected plane's candidates: for each LP variant and point count, the LP's fit is tracked and verified
// and a graze repaired; and the screening of one direction that leads to them.

#include <algorithm>
#include <atomic>
#include <cmath>
#include <deque>
#include <future>
#include <thread>

#include "hppm/tune/Pipeline.h"

namespace hppm::tune::detail {

namespace {

// A candidate's plan: its verification may use `checks` swept distance checks.
PlanOverrides candidateOverrides(long long checks) {
    PlanOverrides po;
    po.verifyBudget = checks;
    po.verifyFailed = false;
    return po;
}

// A candidate's path is first verified within kQuickChecks swept distance checks: plenty for a path with
// any real clearance (Case 3-tuned needs 2 117), a small part of what one that nearly touches an obstacle
// can take (up to a second of CPU for the 200 000 that were every candidate's). A path the quick check
// cannot certify is repaired like a graze, at its nearest obstacle; only when that fails does the candidate
// get the full check. Either check is the exact verifier's: a candidate is verified only when it certifies.
constexpr long long kQuickChecks = 20'000, kFullChecks = 200'000;

// The obstacle a failed candidate's repair strengthens: the one its path collides with or, when the check
// ran out before it certified the path, the nearest it found (the path nearly touches it); -1 for none.
int repairTarget(const PlanResult& pr) {
    if (pr.status != Status::Unsafe) return -1;
    if (pr.verify.firstCollision) return pr.verify.firstCollision->obstacle;
    const ClearanceAt& near = pr.verify.minClearance;
    return pr.verify.budgetExhausted && near.kind == Constraint::Obstacle ? near.obstacle : -1;
}

// One candidate's outcome, kept apart from the run while it is tracked on a lane of its own: its log lines,
// counts and stage times join the run when its turn comes (in the candidates' order, so the log and the
// result do not depend on which lane finished first).
struct Outcome {
    Scenario cand;
    PlanResult plan;
    std::vector<std::string> log;
    int tracked = 0;
    double track = 0, verify = 0;
};

// Tracks and verifies one candidate and repairs a graze: a candidate whose curve reached the goal but grazes
// an obstacle (or nearly touches it: repairTarget) gets that pole strengthened, keeping its sign (flipping it
// loses the branch: the sign came from the side its cells lie on); when that fails and the quick check was
// what ran out, the candidate as it came gets the full check. Touches nothing of the run but what it reads;
// `stop` ends it.
Outcome trackCandidate(Scenario cand, double pmax, const std::string& tag, const std::vector<bool>& locked,
                       const StopFn& stop) {
    Outcome out;
    auto track = [&](const Scenario& c, long long checks) {
        ++out.tracked;
        const auto t = Clock::now();
        PlanResult pr = plan(c, candidateOverrides(checks), stop);
        out.verify += pr.verifySeconds;
        out.track +=
            std::max(0.0, std::chrono::duration<double>(Clock::now() - t).count() - pr.verifySeconds);
        return pr;
    };
    auto line = [](const PlanResult& pr) {
        return std::string(statusName(pr.status)) + " (" + pr.reason + ")";
    };
    out.plan = track(cand, kQuickChecks);
    out.log.push_back(tag + ", plan " + fmt(out.plan.trackSeconds + out.plan.verifySeconds) +
                      " s: " + line(out.plan));
    const bool quickRanOut = out.plan.status == Status::Unsafe && out.plan.verify.budgetExhausted &&
                             !out.plan.verify.firstCollision;
    const int j = repairTarget(out.plan);
    if (j >= 0 && !locked[static_cast<size_t>(j)]) {
        auto& P = cand.obstacles[static_cast<size_t>(j)].repulsion;
        const double P0 = P;
        const double base = std::abs(P0) > 1e-3 * pmax ? P0 : (P0 < 0 ? -0.05 : 0.05) * std::max(pmax, 1e-9);
        for (double f : {1.6, 2.5, 4.0, 6.4}) {
            if (stop && stop()) break;
            P = f * base;
            PlanResult tr = track(cand, kQuickChecks);
            out.log.push_back("    " + cand.obstacles[static_cast<size_t>(j)].name + " P = " + fmt(P) + ": " +
                              line(tr));
            const bool lost = !tr.ok() && tr.status != Status::Unsafe;  // stronger will not help
            out.plan = std::move(tr);
            if (out.plan.ok() || lost) break;
        }
        if (!out.plan.ok()) P = P0;
    }
    if (quickRanOut && !out.plan.ok() && !(stop && stop())) {
        out.plan = track(cand, kFullChecks);
        out.log.push_back("    the full check: " + line(out.plan));
    }
    out.cand = std::move(cand);
    return out;
}

// The candidates in flight: at most one per lane of the run's pool, taken in the order they were started.
// The first verified one in that order wins, and the later ones are stopped.
class Lanes {
public:
    Lanes(Run& run, double planeDeadline) : m_run(run), m_deadline(planeDeadline) {}
    ~Lanes() {
        m_stop = true;
        for (auto& f : m_flight) f.wait();
    }
    Lanes(const Lanes&) = delete;
    Lanes& operator=(const Lanes&) = delete;
    // Starts tracking a candidate (the caller checks full() first, or takes a result).
    void start(Scenario cand, double pmax, std::string tag) {
        const double limit = m_run.elapsed() + candidateShare(m_run.o);
        const Run* run = &m_run;
        const std::atomic<bool>* stop = &m_stop;
        const double deadline = std::min(limit, m_deadline);
        m_flight.push_back(m_run.lanes().submit([=, c = std::move(cand), t = std::move(tag)] {
            return trackCandidate(c, pmax, t, run->locked, [=] {
                return stop->load() || run->expired() || run->elapsed() > deadline;
            });
        }));
    }
    bool full() const { return static_cast<int>(m_flight.size()) >= m_run.laneCount(); }
    bool empty() const { return m_flight.empty(); }
    // Waits for the oldest candidate and joins its outcome to the run; its result when it verified.
    Hit takeOldest() {
        Outcome o;
        {
            StageTimer st(m_run.res.stages.candidateWait);
            o = m_flight.front().get();
        }
        m_flight.pop_front();
        m_run.res.counts.candidatesTracked += o.tracked;
        m_run.res.stages.candidates += o.tracked;
        m_run.res.stages.track += o.track;
        m_run.res.stages.verify += o.verify;
        for (auto& l : o.log) m_run.log(std::move(l));
        if (!o.plan.ok()) return std::nullopt;
        m_stop = true;  // the later ones lose
        return std::make_pair(std::move(o.cand), std::move(o.plan));
    }

private:
    static double candidateShare(const TuneOptions& o) {
        return std::max(0.05, o.candidateShare * o.budgetSeconds);
    }
    Run& m_run;
    double m_deadline;
    std::atomic<bool> m_stop{false};
    std::deque<std::future<Outcome>> m_flight;
};

// Every candidate one connected plane offers: for each LP variant (the obstacles the LP sees as they are,
// then inflated by two cells) and each point count, the LP's fit is tracked and verified, and a graze
// repaired. The LPs are solved on the calling thread, the candidates tracked on up to two lanes beside it;
// the first verified candidate in that order wins. The plane gets at most TuneOptions::planeShare of the
// budget, each LP at most lpShare, each candidate at most candidateShare.
Hit fitPlane(const Scenario& s, const PlaneRaster& r, const Vec& d, int plane, int firstPoints, Run& run) {
    struct Variant {
        int grow;
        double marginScale;
        const char* name;
    };
    // (A doubled LP margin was tried as a third variant: on Case 3 it never verified where these two failed.)
    const Variant variants[] = {{0, 1.0, "plain"}, {2, 1.0, "obstacles inflated"}};
    const double planeDeadline =
        std::min(run.deadline, run.elapsed() + std::max(0.1, run.o.planeShare * run.o.budgetSeconds));
    auto planeExpired = [&] { return run.pieceExpired() || run.elapsed() > planeDeadline; };
    Lanes lanes(run, planeDeadline);
    for (const Variant& var : variants) {
        if (planeExpired()) break;
        Fit f;
        {
            StageTimer st(run.res.stages.channel);
            const std::vector<char> walls = planeWalls(r, var.grow);
            if (!channelAndTarget(r, walls, f)) continue;
            sides(r, static_cast<int>(s.obstacles.size()), f);
        }
        if (run.o.reportPlanes) {  // the target path in plane coordinates, for the studio's view
            run.res.counts.channel = std::make_shared<const std::vector<char>>(f.reach);
            run.res.counts.targetPath.clear();
            for (const auto& [ci, ck] : f.poly)
                run.res.counts.targetPath.emplace_back(r.s(0) + r.ds * ci, r.l0 + r.dl * ck);
            run.report("target path found; fitting repulsion");
        }
        std::vector<int> points = run.o.pointCandidates;
        if (const auto it = std::find(points.begin(), points.end(), firstPoints); it != points.end())
            std::rotate(points.begin(), it, it + 1);  // the warm start's count first
        for (int n : points) {
            if (planeExpired()) break;
            const std::string tag =
                "  plane " + std::to_string(plane) + " (" + var.name + "), n = " + std::to_string(n);
            LpRows rows;
            {
                StageTimer st(run.res.stages.lpBuild);
                rows = sampleRows(s, r, d, f, n, var.marginScale, run);
            }
            const double lpLimit =
                std::max(0.005, std::min(run.o.lpShare * run.o.budgetSeconds, planeDeadline - run.elapsed()));
            const double tl = run.elapsed();
            const RepulsionFit fit = solveRepulsion(rows, f.vote, run.locked, *run.solver, lpLimit);
            const double lpSeconds = run.elapsed() - tl;
            run.res.stages.lpSolve += lpSeconds;
            ++run.res.stages.lps;
            run.res.stages.lpRows += rows.size();
            if (!fit.ok) {
                ++run.res.stages.lpFailed;
                run.log(tag + ": LP failed (" + fit.message + ", " + fmt(lpSeconds) + " s)");
                continue;
            }
            double pmax = 0;
            Scenario cand = candidateFrom(s, d, fit, f, n, run, pmax);
            run.report("tracking a candidate");
            lanes.start(std::move(cand), pmax,
                        tag + ", " + std::to_string(rows.size()) + " LP rows (" + fmt(lpSeconds) +
                            " s), c = " + fmt(fit.c));
            while (lanes.full()) {
                if (auto hit = lanes.takeOldest()) return hit;
            }
        }
    }
    while (!lanes.empty()) {
        if (auto hit = lanes.takeOldest()) return hit;
    }
    return std::nullopt;
}

}  // namespace

int Run::laneCount() const {
    const int hw = static_cast<int>(std::thread::hardware_concurrency());
    return std::max(1, o.threads > 0 ? o.threads : std::min(2, std::max(1, hw)));
}

LanePool& Run::lanes() {
    if (!pool) pool = std::make_unique<LanePool>(laneCount());
    return *pool;
}

// Screens one direction and, when its plane connects start and goal, fills its raster and fits it.
Hit trackAndRepair(Scenario cand, const std::string& tag, Run& run) {
    double pmax = 0;
    for (const auto& ob : cand.obstacles) pmax = std::max(pmax, std::abs(ob.repulsion));
    Lanes lanes(run, run.deadline);
    lanes.start(std::move(cand), pmax, tag);
    return lanes.takeOldest();
}

std::optional<std::pair<Scenario, PlanResult>> tryDirection(const Scenario& s, const Vec& d, Run& run,
                                                            int firstPoints) {
    const int plane = run.res.counts.planesTried++;
    PlaneRaster r;
    const double t0 = run.elapsed();
    ++run.res.stages.planes;
    bool connected = false;
    {
        StageTimer st(run.res.stages.screen);
        connected = screenPlane(s, s.start, s.goal, d, run.o, r, [&] { return run.pieceExpired(); });
    }
    int cells = 0;
    for (char k : r.known) cells += k;
    run.res.counts.cellsEvaluated += cells;
    run.log("plane " + std::to_string(plane) + (connected ? " connects" : " does not connect") + ": " +
            std::to_string(cells) + " of " + std::to_string(r.ns * r.nl) + " cells screened in " +
            fmt(run.elapsed() - t0) + " s");
    run.res.counts.plane = plane;
    run.res.counts.direction = d;
    run.res.counts.planeStart = s.start;
    run.res.counts.planeGoal = s.goal;
    run.res.counts.connected = connected;
    run.res.counts.channel.reset();
    run.res.counts.targetPath.clear();
    if (!connected) {
        if (run.o.reportPlanes) run.res.counts.raster = std::make_shared<const PlaneRaster>(r);
        if (run.o.reportPlanes || plane % 16 == 0) run.report("screening planes");
        return std::nullopt;
    }
    ++run.res.counts.planesConnected;
    ++run.res.stages.connected;
    const double tf = run.elapsed();
    {
        StageTimer st(run.res.stages.fill);
        if (!completeForFit(s, s.start, s.goal, d, run.o, r, [&] { return run.pieceExpired(); }))
            return std::nullopt;
    }
    int more = -cells;
    for (char k : r.known) more += k;
    run.res.counts.cellsEvaluated += more;
    run.log("  its channel and the LP's samples: " + std::to_string(more) + " more cells in " +
            fmt(run.elapsed() - tf) + " s");
    if (run.o.reportPlanes) run.res.counts.raster = std::make_shared<const PlaneRaster>(r);
    run.report("plane connects; fitting repulsion");
    Hit hit = fitPlane(s, r, d, plane, firstPoints, run);
    if (hit) hit->first.planner.maxSteps = std::max(s.planner.maxSteps, hit->second.totals.steps * 2);
    return hit;
}

}  // namespace hppm::tune::detail
