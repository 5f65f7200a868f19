#pragma once
// Auto-tuning: find the aux rows (the plane's detour direction d), the repulsion values and the number of
// singular points that make the homotopy from start reach the goal along a verified path.

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "hppm/method/Planner.h"
#include "hppm/tools/CSpace.h"
#include "hppm/tune/LinearProgram.h"
#include "hppm/tune/Raster.h"
#include "hppm/tune/TuneOptions.h"

namespace hppm::tune {

struct TuneProgress {
    std::string stage;
    int planesTried = 0;
    int planesConnected = 0;
    int candidatesTracked = 0;
    double seconds = 0;
    // The plane the stage refers to (filled with TuneOptions::reportPlanes; -1 / empty before the first).
    int plane = -1;             // its index among the planes tried
    Vec direction;              // its unit detour direction d (dim v)
    Vec planeStart, planeGoal;  // the start and goal of the segment (or piece of one) the plane belongs to
    bool connected = false;     // the flood fill joins start and goal in it
    std::shared_ptr<const PlaneRaster> raster;         // its (s, lambda) raster
    std::shared_ptr<const std::vector<char>> channel;  // free cells reached from the start (when connected)
    std::vector<std::pair<double, double>>
        targetPath;  // (s, lambda) of the LP's target path (when connected)
    /// The guide path (joint rows, start .. goal of the scenario) once found, and the via poses inserted so
    /// far (joint rows, in path order).
    std::shared_ptr<const std::vector<Vec>> guide;
    std::vector<Vec> vias;
    int cellsEvaluated = 0;  // raster cells whose collision state was computed (lazy screening)
};
using TuneProgressFn = std::function<void(const TuneProgress&)>;

/// Where a tuning run's time went, stage by stage of the pipeline (wall seconds; docs/autotune.md). The
/// calling thread's stages add up to about `total`. The candidates are tracked and verified on lanes beside
/// it
/// (`track`, `verify`: their own time, summed over candidates; `candidateWait`: the calling thread waiting
/// for their outcomes), and the guide path is planned on a thread of its own (`guide`; `guideWait`).
struct TuneStages {
    double check = 0;    // validation, the straight-line check, own settings, the joined plan at the end
    double screen = 0;   // screening planes (lazy two-ended flood fills)
    double fill = 0;     // a connected plane's free component and the LP's sample cells
    double channel = 0;  // walls, target path, sides
    double lpBuild = 0;  // the LP's rows (per-obstacle field evaluations)
    double lpSolve = 0;  // the LP solver
    double candidateWait = 0;  // waiting for candidates' outcomes
    double split = 0;          // splitting: choosing via poses, straight pieces' last resort
    double guideWait = 0;      // waiting for the guide path
    double track = 0;          // candidates' plans without their verification (set-up, tracking, crossings)
    double verify = 0;         // candidates' exact verification
    double guide = 0;          // the guide planner
    double total = 0;          // the whole run
    /// Where the wall time of the calling thread went besides its stages: the CPU time of the whole process
    /// during the run (every thread), the calling thread's own CPU time, and the time it was ready to run
    /// but waited for a core (Linux schedstat; 0 where unavailable). total - threadCpu - runQueue is the
    /// time it was blocked (waiting for a candidate or the guide).
    double cpu = 0, threadCpu = 0, runQueue = 0;
    int planes = 0, connected = 0, lps = 0, lpRows = 0, lpFailed = 0, candidates = 0, splits = 0;

    struct Row {
        const char* key;   // a short name ("lp_solve"), also the JSON key
        const char* name;  // what it is
        double seconds;
        int count;          // how many (planes, LPs, candidates, ...); -1 = none
        const char* unit;   // what count counts
        bool searchThread;  // part of the calling thread's time (the guide is not)
    };
    /// Every stage in pipeline order.
    std::vector<Row> rows() const;
    /// Adds another run's stages (a sum over runs: a suite, a bench).
    TuneStages& operator+=(const TuneStages& o);
    /// The stages as an aligned text table (stage, seconds, share of the total, count).
    std::string table() const;
};

struct TuneResult {
    bool ok = false;
    Scenario scenario;             // the tuned scenario (valid only when ok)
    PlanResult plan;               // its verified plan (when ok)
    std::vector<std::string> log;  // what was tried, one line each
    TuneProgress counts;
    std::string reason;       // why it failed, or a summary of the success
    int viasInserted = 0;     // via poses the tuner added (fewer is better)
    bool guideFound = false;  // a guide path was found
    double guideSeconds = 0;  // time spent finding it
    std::vector<Vec> guide;   // the guide path (start .. goal), empty when none
    TuneStages stages;        // where the time went
};

/// The aux rows for a chosen plane direction (defined in the core, next to defaultAux).
using hppm::auxForDirection;

/// Tunes every segment of a scenario (start -> goal, or start -> via... -> goal): for each, a guide path, the
/// planes it proposes, then random planes; a segment that no plane serves is split at a guide vertex and its
/// halves tuned in turn (TuneOptions::insertVias). A segment of a scenario with via poses that already plans
/// with its own settings keeps them (so does a scenario with keepWorkingSettings). The result's scenario has
/// the inserted via poses and, when it has more than one segment, per-segment settings (format version 2).
TuneResult autoTune(const Scenario& s, const TuneOptions& o, const StopFn& stop = {},
                    const TuneProgressFn& progress = {});

/// autoTune for a scenario with via poses (kept for callers of the old entry point).
TuneResult tuneSegments(const Scenario& s, const TuneOptions& o, const StopFn& stop = {},
                        const TuneProgressFn& progress = {});

/// A collision-free pose (exact check) half way along the free channel of some random plane through start and
/// goal. Empty when none was found.
std::optional<Vec> splitPose(const Scenario& s, const Vec& start, const Vec& goal, const TuneOptions& o,
                             const StopFn& stop = {});

/// autoTune with via insertion on (the default now; kept for callers of the old entry point).
TuneResult autoTuneSplit(const Scenario& s, const TuneOptions& o, const StopFn& stop = {},
                         const TuneProgressFn& progress = {});

}  // namespace hppm::tune
