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
