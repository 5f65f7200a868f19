#pragma once
// Internal to hppm::tune: the auto-tuner's pipeline, one stage per file, in the order a segment meets them.
//
//   Raster.cpp       screen a plane (lazy two-ended flood fill), fill what its fit needs
//   Channel.cpp      the channel and its target path, the sides of the plane, the obstacles' signs
//   RepulsionLp.cpp  the LP in (c, P) and the candidate scenario of its solution
//   PlaneFit.cpp     a connected plane's candidates: LP, tracking, verification, graze repair
//   PlaneSearch.cpp  the planes a segment tries: the guide's, perturbations of it, random ones
//   GuideJob.cpp     the guide path, planned on a second thread
//   Split.cpp        via poses where no plane serves, and the last resort of a straight piece
//   AutoTune.cpp     segments, the straight-line check, the assembled result
//
// Every stage reads and writes one Run: the clock and budget, the counts, the log and the locks.

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <limits>
#include <memory>
#include <optional>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "hppm/tune/AutoTune.h"
#include "hppm/tune/LanePool.h"

namespace hppm::tune::detail {

constexpr double kInf = std::numeric_limits<double>::infinity();

using Clock = std::chrono::steady_clock;

std::string fmt(double x);

// The CPU clocks of the process and the calling thread, and the time the calling thread waited for a core
// (seconds since they started; AutoTune.cpp).
struct ThreadTimes {
    double processCpu = 0, threadCpu = 0, runQueue = 0;
};
ThreadTimes threadTimes();

// One tuning run's shared state: the clock and budget, the counts and the log, the LP solver, the locks.
struct Run {
    const TuneOptions& o;
    const StopFn& stop;
    const TuneProgressFn& progress;
    Clock::time_point t0 = Clock::now();
    ThreadTimes times0 = threadTimes();
    TuneResult res;
    std::unique_ptr<LpSolver> solver = makeClpSolver();
    std::vector<bool> locked;
    double deadline = kInf;          // the current piece's own limit (seconds since t0)
    std::unique_ptr<LanePool> pool;  // the candidates' threads, made with the run's first candidate

    Run(const TuneOptions& opt, const StopFn& st, const TuneProgressFn& pr, int obstacles)
        : o(opt), stop(st), progress(pr), locked(opt.lockRepulsion) {
        locked.resize(static_cast<size_t>(obstacles), false);
    }
    double elapsed() const { return std::chrono::duration<double>(Clock::now() - t0).count(); }
    bool cancelled() const { return stop && stop(); }
    bool expired() const { return cancelled() || elapsed() > o.budgetSeconds; }
    bool pieceExpired() const { return expired() || elapsed() > deadline; }
    void report(const std::string& stage) {
        res.counts.stage = stage;
        res.counts.seconds = elapsed();
        if (progress) progress(res.counts);
    }
    void log(const std::string& l) { res.log.push_back(l); }
    /// Candidates tracked at once: TuneOptions::threads, 0 = every core (at most 2).
    int laneCount() const;
    /// The run's lane pool (made on first use, laneCount() threads, joined when the run ends).
    LanePool& lanes();
    /// plan() on the calling thread, its time added to one stage (the checks, a straight piece).
    PlanResult timedPlan(const Scenario& s, const PlanOverrides& po, const StopFn& st, double& stage) {
        const auto t = Clock::now();
        PlanResult pr = plan(s, po, st);
        stage += std::chrono::duration<double>(Clock::now() - t).count();
        return pr;
    }
};

// Adds the wall time of its scope to one stage.
class StageTimer {
public:
    explicit StageTimer(double& stage) : m_stage(stage) {}
    ~StageTimer() { m_stage += seconds(); }
    StageTimer(const StageTimer&) = delete;
    StageTimer& operator=(const StageTimer&) = delete;
    double seconds() const { return std::chrono::duration<double>(Clock::now() - m_t0).count(); }

private:
    double& m_stage;
    Clock::time_point m_t0 = Clock::now();
};

// ---- Raster.cpp: the raster helpers the later stages share.

// 4-neighbour breadth-first search over an ns x nl grid from the seed cells through passable cells:
// the number of steps to each cell, -1 where it was not reached.
std::vector<int> bfs(int ns, int nl, const std::vector<int>& seeds, const std::vector<char>& passable);

// The cells a homotopy path may use: lambda >= 0, and not the line s = 0 above the goal (the curve must
// cross lambda = 1 at the goal, not pass it by on that line).
bool outsideBand(const PlaneRaster& r, int c);

// The LP samples every stride-th cell in both directions, about lpSamples rows (at most lpMaxRows).
int lpStride(const PlaneRaster& r, const TuneOptions& o);

// What the fit of a connected plane needs, evaluated lazily: the start's whole free component (and its
// walls) and the LP's sample lattice. Other cells stay unknown; the fit treats them as walls (they lie beyond
// the component's known wall, so the channel inside is the same). False when stopped.
bool completeForFit(const Scenario& s, const Vec& start, const Vec& goal, const Vec& d, const TuneOptions& o,
                    PlaneRaster& r, const StopFn& stop);

// ---- Channel.cpp: what the LP is fitted to.

// A target path through the channel that splits the plane into a left and a right side, each cell's
// distance from it, and the sign each obstacle's P should have.
struct Fit {
    std::vector<char> reach;                      // free cells joined to the start
    std::vector<std::pair<double, double>> poly;  // target path, cell coordinates
    std::vector<char> barrier, left;              // its cells; the side left of it
    std::vector<int> dBar;                        // cells from the barrier (or the edge)
    std::vector<int> vote;                        // per obstacle: < 0 wants P < 0, > 0 wants P > 0
};

// The walls of a plane for the LP's target path: blocked cells (grown by `grow` cells: the obstacles the LP
// sees, inflated) and the cells outside the band a homotopy path may use.
std::vector<char> planeWalls(const PlaneRaster& r, int grow);

// Channel and target: a wall-avoiding path from the start cell to the goal cell, lightly smoothed, extended
// down from the start and up from the goal. False (empty poly) when the walls cut them apart.
bool channelAndTarget(const PlaneRaster& r, const std::vector<char>& walls, Fit& f);

// Sides: flood from the left edge without crossing the target path; the rest is the right side. Each
// obstacle's sign follows the side its blocked cells lie on (g > 0 on the right: a pole there wants P > 0).
void sides(const PlaneRaster& r, int obstacles, Fit& f);

// ---- RepulsionLp.cpp: the linear program and the candidate it describes.

// The LP's sample rows of one plane and point count: at each sampled free cell i, sigma_i g_i >= lo_i is
// wanted, with g(s, lambda) = c s + sum_j P_j psi_j(s, lambda) linear in (c, P); a slack of cost weight_i
// pays for a miss. sigma = -1 left of the target path, +1 right of it.
struct LpRows {
    int m = 0;                   // obstacles
    std::vector<double> cs;      // sigma_i s_i: the coefficient of c
    std::vector<double> psi;     // sigma_i psi_ij, row-major (size() x m); a locked obstacle's is in lo
    std::vector<double> lo;      // the wanted margin, less the locked obstacles' fixed part
    std::vector<double> weight;  // the slack's cost: 1 in the channel, 0.2 outside
    int size() const { return static_cast<int>(cs.size()); }
};

// The rows at the LP's sample lattice of free cells (lpStride), each with its field values.
LpRows sampleRows(const Scenario& s, const PlaneRaster& r, const Vec& d, const Fit& f, int n,
                  double marginScale, const Run& run);

// The LP's columns in its primal form: c, then P+ and P- per unlocked obstacle (bounded by its vote), then
// one slack per row.
struct LpColumns {
    int c = -1;
    std::vector<int> pp, pm;
};

// The LP in its primal form: minimise sum_i weight_i xi_i + mu sum_j |P_j| subject to
// cs_i c + sum_j psi_ij P_j + xi_i >= lo_i, xi >= 0, c >= 1e-6, and each P_j's sign as its vote allows.
LinearProgram primalLp(const LpRows& rows, const std::vector<int>& vote, const std::vector<bool>& locked,
                       LpColumns& cols);
// Its dual: one row per unknown (c, each unlocked P_j), one bounded column per sample; the same optimum.
LinearProgram dualLp(const LpRows& rows, const std::vector<int>& vote, const std::vector<bool>& locked);

enum class LpForm { Primal, Dual };

// The LP's solution: c and every P (0 for the locked ones, whose P the scenario keeps).
struct RepulsionFit {
    bool ok = false;
    double c = 0;
    std::vector<double> P;
    double objective = 0;
    std::string message;  // why the solver failed
};
RepulsionFit solveRepulsion(const LpRows& rows, const std::vector<int>& vote, const std::vector<bool>& locked,
                            LpSolver& solver, double timeLimitSeconds, LpForm form = LpForm::Dual);

// The scenario the LP's solution describes: aux rows for d with its c, every unlocked P (each keeps a real,
// if weak, pole), n points per link. pmax = the largest |P| of the solution.
Scenario candidateFrom(const Scenario& s, const Vec& d, const RepulsionFit& fit, const Fit& f, int n,
                       const Run& run, double& pmax);

// ---- PlaneFit.cpp: one plane's candidates.

using Hit = std::optional<std::pair<Scenario, PlanResult>>;  // a tuned scenario and its verified plan

// Screens one direction and, when its plane connects start and goal, fills its raster and fits it: for each
// LP variant and point count (firstPoints first, when it is one of them) a candidate is tracked, verified and
// a graze repaired. The first verified wins.
Hit tryDirection(const Scenario& s, const Vec& d, Run& run, int firstPoints = 0);

// Tracks and verifies one candidate as it is, and repairs a graze (the pole that collides made stronger).
Hit trackAndRepair(Scenario cand, const std::string& tag, Run& run);

// ---- PlaneSearch.cpp: the planes of a segment.

// A unit direction orthogonal to the unit e.
std::optional<Vec> orthogonalUnit(Vec d, const Vec& e);

// The random planes of a segment in their seeded order. Planes may be tried ahead of their turn (while the
// guide path is planned): their outcomes wait until the search reaches them, so the result does not depend on
// how many were tried ahead.
class RandomPlanes {
public:
    RandomPlanes(const Scenario& s, std::uint64_t seed);
    const Vec& direction(int k);  // the k-th random direction (unit, orthogonal to start - goal)
    // Tries the first plane not yet tried and keeps its outcome; true when it verifies.
    bool tryAhead(const Scenario& s, Run& run);
    // The next plane in order: its kept outcome, or a try now.
    Hit tryNext(const Scenario& s, Run& run);
    // The first plane at or after `next` whose kept outcome verifies, -1 when none.
    int keptHit() const;
    int next = 0;  // the next plane in order

private:
    Vec m_e;
    std::mt19937_64 m_rng;
    int m_dof;
    std::vector<Vec> m_dirs;
    std::vector<std::optional<Hit>> m_ahead;  // m_ahead[k]: the outcome of plane k when tried ahead
};

// Searches one segment's planes until one verifies, the piece's own limit passes or (maxPlanes >= 0) that
// many planes were screened: the guide's plane and perturbations of it (seeded by `seed`), the default aux
// rows' plane (withDefault), then the random planes in their order.
Hit searchPlanes(const Scenario& s, const std::vector<Vec>& guide, std::uint64_t seed, int maxPlanes,
                 Run& run, RandomPlanes& randoms, bool withDefault = true);

// ---- Split.cpp: via poses.

// A piece of a segment: start -> goal with the settings that plan it to a verified path.
struct Piece {
    Scenario tuned;  // the piece as a scenario of its own (no via poses), with its tuned settings
    PlanResult plan;
};

// Tunes seg (start -> goal) along its guide path: its planes first; when none serves and the guide has an
// interior vertex, split there (the vertex farthest from the best plane) and tune both halves.
// `randoms` (may be null: the piece's own) are its random planes; the default plane is tried unless
// `defaultTried`.
bool tunePiece(const Scenario& seg, const std::vector<Vec>& guide, std::uint64_t seed, Run& run,
               std::vector<Piece>& out, RandomPlanes* randoms = nullptr, bool defaultTried = false);

}  // namespace hppm::tune::detail
