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
    /// Guide paths: a sampling planner's (OMPL RRTConnect, exact motion checks) collision-free path proposes
    /// the first planes (the plane that best holds it, then perturbations of it) and, when no plane of a
    /// segment serves, the via poses (insertVias). Without OMPL in the build the search is the random one.
    bool useGuide = true;
    double guideSeconds = 0;  // the guide planner's time limit; 0 = min(6 s, a quarter of the budget)
    /// Planes (the default aux rows' plane, then random ones) searched while the guide path is planned on a
    /// second thread; then the guide's planes. A count, not a time, so that the result depends on the seed
    /// only.
    int planesBeforeGuide = 32;
    std::string guidePlanner = "RRTConnect";  // an OMPL planner name (sampling::baselinePlanners())
    /// When no plane of a segment serves, split it at the guide path's vertex farthest from the segment's
    /// best plane and tune the halves, recursively (the result has via poses and format version 2).
    bool insertVias = true;
    int maxVias = 24;                 // via poses the splitting may insert at most
    int guidePerturbations = 6;       // perturbed copies of the guide plane tried before random planes
    int randomPlanesBeforeSplit = 4;  // random planes a splittable segment tries before it is split
    int threads = 0;                  // rasterizePlane's threads; 0 = every core
};

struct PlaneRaster;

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

/// The (s, lambda) raster of a candidate plane: blocked[k * gridS + i] is true when the configuration at
/// (s_i, lambda_k) is within the safety margin of an obstacle (exact geometry); owner = that obstacle.
struct PlaneRaster {
    int ns = 0, nl = 0;
    double s0 = 0, ds = 0, l0 = 0, dl = 0;
    std::vector<char> blocked;
    std::vector<int> owner;
    /// Lazy screening evaluates only the cells its flood fills reach: known[c] = 0 for the others (whose
    /// blocked value is then 0, unknown). Empty = every cell known.
    std::vector<char> known;
    int startCell = -1, goalCell = -1;
    double s(int i) const { return s0 + ds * i; }
    double lambda(int k) const { return l0 + dl * k; }
};
/// The plane of a raster as a C-space slice, w = start + s d + lambda (goal - start), and its cells as the
/// nodes of a C-space grid: the tuner's raster and CSpace's mask of the same plane are one raster (same
/// poses, same collision rule).
CSpaceSlice planeSlice(const Vec& start, const Vec& goal, const Vec& d);
GridSpec planeSpec(const PlaneRaster& r);

/// The whole raster (every cell), its mask computed by CSpace's computeGrid on planeSlice / planeSpec.
PlaneRaster rasterizePlane(const Scenario& s, const Vec& start, const Vec& goal, const Vec& d,
                           const TuneOptions& o, const StopFn& stop);

/// Free cells connected to the start cell (4-neighbour flood fill); empty when the start cell is blocked.
std::vector<char> floodFill(const PlaneRaster& r);

/// A shortest 4-neighbour path of free cells from the start cell to the goal cell (cell indices, start
/// first); empty when the flood fill does not connect them.
std::vector<int> cellPath(const PlaneRaster& r);

/// Screens a plane lazily: flood fills from the start cell and from the goal cell at once, through free cells
/// with lambda >= 0 that do not cross the line s = 0 above the goal, computing a cell's collision state only
/// when a fill reaches it. Returns whether the fills meet; `r` holds the cells evaluated (r.known).
bool screenPlane(const Scenario& s, const Vec& start, const Vec& goal, const Vec& d, const TuneOptions& o,
                 PlaneRaster& r, const StopFn& stop);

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
