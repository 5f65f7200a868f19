#pragma once
// The whole planning run for a scenario: one homotopy per segment (start -> via... -> goal), tracked, joined
// and certified by the exact verifier.

#include <optional>
#include <string>
#include <vector>

#include "hppm/geometry/Verifier.h"
#include "hppm/method/Tracker.h"

namespace hppm {

struct SegmentResult {
    Status status = Status::CorrectorFailed;
    std::string reason;
    TrackStats stats;
    int crossings = 0;
    int firstRow = 0;             // index in PlanResult::path of this segment's first row
    double lambdaMinReached = 0;  // the lowest lambda of the segment's curve (<= 0)
    int belowZeroSteps = 0;       // its points below lambda = 0
    HomotopyPlane plane;
};

struct PlanResult {
    Status status = Status::InvalidInput;
    std::string reason;
    std::vector<Vec> path;       // joint rows (dim v); first = start, last = goal on success
    std::vector<double> lambda;  // homotopy parameter of each row (per segment, 0 .. 1)
    std::vector<int> segment;    // segment index of each row
    std::vector<SegmentResult> segments;
    VerifyResult verify;
    TrackStats totals;
    int crossings = 0;
    double lambdaMinReached = 0;  // the lowest lambda of any segment's curve (<= 0)
    double lambdaMin = 0;         // the band the run allowed (planner.lambda_min or its override)
    double seconds = 0;           // wall time of the run
    double trackSeconds = 0;      // wall time of the tracking (all segments, joining included), s
    double verifySeconds = 0;     // wall time of the exact verification, s
    std::size_t pathBytes = 0;    // memory of the output path
    bool ok() const { return status == Status::ReachedGoal; }
};

/// What one run changes: the planner settings one run may override (SettingOverrides: the table's Run rows,
/// hppm/model/PlannerSettings.h; unset = the scenario's value; applied() makes the run's settings), and how
/// the run is verified.
struct PlanOverrides : SettingOverrides {
    /// VerifyOptions::sweptCheckBudget for this run's verification (the tuner caps it: a candidate whose
    /// path nearly touches an obstacle is of no use, and certifying it can take most of a budget).
    std::optional<long long> verifyBudget;
    /// False: a run whose tracking failed is not verified (its verify result stays empty). The tuner only
    /// needs the verdict on paths that reached the goal; a failed branch can be long and near-touching.
    bool verifyFailed = true;
};

/// The paper's fixed-radius mode for one run (`--paper`, the studio's Plan > Paper mode): spheres of the
/// scenario's planner.sphere_radius (0.02 in the paper), no adaptive radius. Cases 1 and 2 reach their goals
/// in 146 and 325 spheres there. Everything else (tracker, corrector, guard) stays the scenario's.
inline void setPaperMode(PlanOverrides& o) {
    o.adaptiveRadius = false;
}

/// The paper's rule for the number of singular points: ceil(L / d_min) per link, with d_min the smallest
/// obstacle diameter (circles 2r, superellipses 2 min(a, b)); at least 1. 5 per link without obstacles.
/// The file reader fills planner.points_per_link with it when the file leaves it out.
std::vector<int> defaultPointsPerLink(const Arm& arm, const std::vector<Obstacle>& obstacles);

/// The aux matrix the planner uses for a scenario (its own or the default for its start and goal).
Mat effectiveAux(const Scenario& s);

/// The aux matrix segment k (0-based) uses: its own (Scenario::segments) or effectiveAux(s).
Mat segmentAux(const Scenario& s, int k);

/// The obstacles as segment k sees them: each P replaced by the segment's own when it has one.
std::vector<Obstacle> segmentObstacles(const Scenario& s, int k);

/// The singular points per link of segment k: its own or planner.pointsPerLink.
const std::vector<int>& segmentPointsPerLink(const Scenario& s, int k);

/// Segment k as a scenario of its own: start = waypoint k, goal = waypoint k + 1, no via poses, and the
/// segment's aux rows (always explicit), repulsion values and points per link as scenario-wide values.
Scenario segmentScenario(const Scenario& s, int k);

/// Builds the homotopy system of segment k (0-based) of a scenario, with that segment's settings.
Homotopy segmentHomotopy(const Scenario& s, int k);

/// Validates, plans every segment, verifies the joined path. Never throws for bad input: an invalid
/// scenario ends with Status::InvalidInput and the issue in `reason`.
PlanResult plan(const Scenario& s, const PlanOverrides& o = {}, const StopFn& stop = {},
                const ProgressFn& progress = {});

}  // namespace hppm
