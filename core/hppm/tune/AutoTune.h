#pragma once
// Auto-tuning: find the aux rows (the plane's detour direction d), the repulsion values and the number of
// singular points that make the homotopy from start reach the goal along a verified path.

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "hppm/Planner.h"
#include "hppm/tune/LinearProgram.h"

namespace hppm::tune {

struct TuneOptions {
    std::uint64_t seed = 1;
    double budgetSeconds = 30;      // wall-time budget for the whole search
    int maxPlanes = 100000;         // candidate directions to screen at most
    int gridS = 0, gridLambda = 0;  // plane raster (s x lambda cells); 0 = about 0.025 rad per cell
    double sRange = 0;  // s in [-sRange, sRange] (rad along the unit d); 0 = max(3, |start - goal|)
    double lambdaMin = -0.2, lambdaMax = 1.3;
    int lpSamples = 3000;                          // about this many free cells become LP rows
    std::vector<int> pointCandidates{2, 3, 4, 5};  // singular points per link, smallest first
    std::vector<bool> lockRepulsion;  // per obstacle: keep the scenario's P (empty = none locked)
    int maxTrackSteps = 8000;         // per candidate plan
    /// Report after every screened plane and attach the plane's raster, channel and target path to the
    /// progress (the studio's live plane view); off, progress is reported every 16 planes (the CLI line).
    bool reportPlanes = false;
    /// Cap on the LP's sign rows (0 = none). Without it a small raster (few links) gives every free cell a
    /// row, about 12000 for case 1, and the simplex then takes seconds per candidate.
    int lpMaxRows = 0;
    /// First plan with the scenario's own settings and return them when they already verify (scenarios
    /// with via poses always do this per segment). Off: the search runs regardless.
    bool keepWorkingSettings = false;
};

struct PlaneRaster;

struct TuneProgress {
    std::string stage;
    int planesTried = 0;
    int planesConnected = 0;
    int candidatesTracked = 0;
    double seconds = 0;
    // The plane the stage refers to (filled with TuneOptions::reportPlanes; -1 / empty before the first).
    int plane = -1;                                    // its index among the planes tried
    Vec direction;                                     // its unit detour direction d (dim v)
    bool connected = false;                            // the flood fill joins start and goal in it
    std::shared_ptr<const PlaneRaster> raster;         // its (s, lambda) raster
    std::shared_ptr<const std::vector<char>> channel;  // free cells reached from the start (when connected)
    std::vector<std::pair<double, double>>
        targetPath;  // (s, lambda) of the LP's target path (when connected)
};
using TuneProgressFn = std::function<void(const TuneProgress&)>;

struct TuneResult {
    bool ok = false;
    Scenario scenario;             // the tuned scenario (valid only when ok)
    PlanResult plan;               // its verified plan (when ok)
    std::vector<std::string> log;  // what was tried, one line each
    TuneProgress counts;
    std::string reason;  // why it failed, or a summary of the success
};

/// The aux rows for a chosen plane direction (defined in the core, next to defaultAux).
using hppm::auxForDirection;

/// The (s, lambda) raster of a candidate plane: blocked[k * gridS + i] is true when the configuration at
/// (s_i, lambda_k) is within the safety margin of an obstacle (exact geometry); owner = that obstacle.
struct PlaneRaster {
    int ns = 0, nl = 0;
    double s0 = 0, ds = 0, l0 = 0, dl = 0;
    std::vector<char> blocked;
    std::vector<int> owner;
    int startCell = -1, goalCell = -1;
    double s(int i) const { return s0 + ds * i; }
    double lambda(int k) const { return l0 + dl * k; }
};
PlaneRaster rasterizePlane(const Scenario& s, const Vec& start, const Vec& goal, const Vec& d,
                           const TuneOptions& o, const StopFn& stop);

/// Free cells connected to the start cell (4-neighbour flood fill); empty when the start cell is blocked.
std::vector<char> floodFill(const PlaneRaster& r);

/// A shortest 4-neighbour path of free cells from the start cell to the goal cell (cell indices, start
/// first); empty when the flood fill does not connect them.
std::vector<int> cellPath(const PlaneRaster& r);

/// Tunes a scenario with via poses segment by segment: each segment is searched on its own (as a scenario
/// start = waypoint k, goal = waypoint k + 1) and gets its own aux rows, repulsion values and points per link
/// in Scenario::segments (format version 2). A segment whose current settings already plan is kept.
TuneResult tuneSegments(const Scenario& s, const TuneOptions& o, const StopFn& stop = {},
                        const TuneProgressFn& progress = {});

/// Searches planes, aux rows, repulsion values and point counts; see docs/autotune.md. Scenarios with via
/// poses (or per-segment settings) go to tuneSegments.
TuneResult autoTune(const Scenario& s, const TuneOptions& o, const StopFn& stop = {},
                    const TuneProgressFn& progress = {});

/// A collision-free pose (exact check) half way along the free channel of some random plane through start and
/// goal: where to split a segment that no single plane's homotopy serves. Empty when none was found.
std::optional<Vec> splitPose(const Scenario& s, const Vec& start, const Vec& goal, const TuneOptions& o,
                             const StopFn& stop = {});

/// autoTune, and when a scenario without via poses cannot be tuned within half the budget: insert a via pose
/// (splitPose) and tune the two segments with what is left (the result then has one via pose more).
TuneResult autoTuneSplit(const Scenario& s, const TuneOptions& o, const StopFn& stop = {},
                         const TuneProgressFn& progress = {});

}  // namespace hppm::tune
