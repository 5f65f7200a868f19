// A connected plane's candidates: for each LP variant and point count, the LP's fit is tracked and verified
// and a graze repaired; and the screening of one direction that leads to them.

#include <algorithm>

#include "hppm/tune/Pipeline.h"

namespace hppm::tune::detail {

namespace {

// A candidate's plan: its verification may use 200 000 swept distance checks (Case 3-tuned needs 2 117;
// a path that nearly touches an obstacle can need billions, and is of no use anyway).
PlanOverrides candidateOverrides() {
    PlanOverrides po;
    po.verifyBudget = 200'000;
    po.verifyFailed = false;
    return po;
}

// A candidate whose curve reached the goal but grazes an obstacle: strengthen that pole, keeping its sign
// (flipping it loses the branch: the sign came from the side its cells lie on).
PlanResult repairGraze(Scenario& cand, PlanResult pr, double pmax, Run& run) {
    if (pr.status != Status::Unsafe || !pr.verify.firstCollision) return pr;
    const int j = pr.verify.firstCollision->obstacle;
    if (j < 0 || run.locked[static_cast<size_t>(j)]) return pr;
    auto& P = cand.obstacles[static_cast<size_t>(j)].repulsion;
    const double P0 = P;
    const double base = std::abs(P0) > 1e-3 * pmax ? P0 : (P0 < 0 ? -0.05 : 0.05) * std::max(pmax, 1e-9);
    for (double f : {1.6, 2.5, 4.0, 6.4}) {
        if (run.pieceExpired()) break;
        P = f * base;
        ++run.res.counts.candidatesTracked;
        ++run.res.stages.candidates;
        PlanResult tr = run.timedPlan(
            cand, candidateOverrides(), [&] { return run.pieceExpired(); }, run.res.stages.track);
        run.log("    " + cand.obstacles[static_cast<size_t>(j)].name + " P = " + fmt(P) + ": " +
                statusName(tr.status) + " (" + tr.reason + ")");
        if (tr.ok()) return tr;
        if (tr.status != Status::Unsafe) break;  // the branch is lost: stronger will not help
        pr = std::move(tr);
    }
    P = P0;
    return pr;
}

// Every candidate one connected plane offers: for each LP variant (the obstacles the LP sees as they are,
// then inflated by two cells, then a doubled margin) and each point count, the LP's fit is tracked and
// verified, and a graze repaired. The first verified candidate wins.
std::optional<std::pair<Scenario, PlanResult>> fitPlane(const Scenario& s, const PlaneRaster& r, const Vec& d,
                                                        int plane, Run& run) {
    struct Variant {
        int grow;
        double marginScale;
        const char* name;
    };
    // (A doubled LP margin was tried as a third variant: on Case 3 it never verified where these two failed,
    // and each of its LP solves costs 0.1-0.7 s.)
    const Variant variants[] = {{0, 1.0, "plain"}, {2, 1.0, "obstacles inflated"}};
    for (const Variant& var : variants) {
        if (run.pieceExpired()) break;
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
        for (int n : run.o.pointCandidates) {
            if (run.pieceExpired()) break;
            LpColumns cols;
            int samples = 0;
            LinearProgram lp;
            {
                StageTimer st(run.res.stages.lpBuild);
                lp = buildLp(s, r, d, f, n, var.marginScale, run, cols, samples);
            }
            lp.timeLimitSeconds = std::max(0.01, std::min(run.o.budgetSeconds, run.deadline) - run.elapsed());
            const double tl = run.elapsed();
            const LpSolution sol = run.solver->solve(lp);
            const double lpSeconds = run.elapsed() - tl;
            run.res.stages.lpSolve += lpSeconds;
            ++run.res.stages.lps;
            run.res.stages.lpRows += samples;
            const std::string tag =
                "  plane " + std::to_string(plane) + " (" + var.name + "), n = " + std::to_string(n);
            if (!sol.optimal) {
                ++run.res.stages.lpFailed;
                run.log(tag + ": LP failed (" + sol.message + ")");
                continue;
            }
            double pmax = 0;
            Scenario cand = candidateFrom(s, d, sol, cols, f, n, run, pmax);
            ++run.res.counts.candidatesTracked;
            ++run.res.stages.candidates;
            run.report("tracking a candidate");
            const double tp = run.elapsed();
            PlanResult pr = run.timedPlan(
                cand, candidateOverrides(), [&] { return run.pieceExpired(); }, run.res.stages.track);
            run.log(tag + ", " + std::to_string(samples) + " LP rows (" + fmt(lpSeconds) + " s), plan " +
                    fmt(run.elapsed() - tp) + " s, c = " + fmt(sol.x[static_cast<size_t>(cols.c)]) + ": " +
                    statusName(pr.status) + " (" + pr.reason + ")");
            pr = repairGraze(cand, std::move(pr), pmax, run);
            if (pr.ok()) {
                cand.planner.maxSteps = std::max(s.planner.maxSteps, pr.totals.steps * 2);
                return std::make_pair(std::move(cand), std::move(pr));
            }
        }
    }
    return std::nullopt;
}

}  // namespace

// Screens one direction and, when its plane connects start and goal, fills its raster and fits it.
std::optional<std::pair<Scenario, PlanResult>> tryDirection(const Scenario& s, const Vec& d, Run& run) {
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
    return fitPlane(s, r, d, plane, run);
}

}  // namespace hppm::tune::detail
