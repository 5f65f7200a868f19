#pragma once
// The auto-tuner's options (hppm::tune::autoTune, AutoTune.h): budget, seed, raster, LP, guide and splitting.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "hppm/model/Scenario.h"

namespace hppm::tune {

/// A warm start for the incremental re-tune (the studio, after an edit broke a tuned plan): the last settings
/// that planned the scene. The tuner first plans with them and repairs a graze, then re-fits their plane (the
/// plane of their aux rows, their point count first), and only then searches as usual.
struct TuneHint {
    Mat aux;                         // v x v
    std::vector<double> repulsion;   // per obstacle
    std::vector<int> pointsPerLink;  // per link
};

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
    double guideSeconds = 0;  // the guide planner's time limit; 0 = min(1 s, an eighth of the budget)
    /// Random planes tried after the default aux rows' plane while the guide path is planned on a second
    /// thread, before the guide's planes (a count, not a time, so that the result depends on the seed only).
    /// More random planes are tried while the guide is still at work, but their outcomes count only after the
    /// guide's planes.
    int planesBeforeGuide = 4;
    /// When the guide finds nothing within its limit, it gets a second chance with min(6 s, budget / 4),
    /// planned while this many more random planes are tried (in order, before the second guide's planes).
    int secondGuideAfter = 64;
    /// The guide's work, in polls of its stop flag (OMPL's RRTConnect polls once per iteration), that one
    /// random plane tried beside it is worth: random plane k (counted from the first tried beside the guide)
    /// comes before the guide's planes iff the guide has not found its path within
    /// guidePollsPerPlane x (k + 1) polls. A clock of work, not time: the order depends on the seed only,
    /// and a random plane that verifies while the guide is still at work does not wait for its time limit.
    int guidePollsPerPlane = 10;
    std::string guidePlanner = "RRTConnect";  // an OMPL planner name (sampling::baselinePlanners())
    /// When no plane of a segment serves, split it at the guide path's vertex farthest from the segment's
    /// best plane and tune the halves, recursively (the result has via poses and format version 2).
    bool insertVias = true;
    int maxVias = 24;                 // via poses the splitting may insert at most
    int guidePerturbations = 6;       // perturbed copies of the guide plane tried before random planes
    int randomPlanesBeforeSplit = 4;  // random planes a splittable segment tries before it is split
    int threads =
        0;  // rasterizePlane's threads and the candidates tracked at once; 0 = every core (at most 2)
    /// Shares of the budget that bound each stage, so that no single plane, candidate or LP can eat the run:
    /// a connected plane's candidates together, one candidate's plan (graze repairs included), one LP solve.
    double planeShare = 0.25, candidateShare = 0.1, lpShare = 0.05;
    /// The last good settings (incremental re-tune); used for a scenario without via poses.
    std::optional<TuneHint> hint;
};

}  // namespace hppm::tune
