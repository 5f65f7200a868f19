#pragma once
// A planning problem as the user states it: arm, poses, obstacles and planner settings. Plain value type.

#include <Eigen/Core>
#include <algorithm>
#include <optional>
#include <string>
#include <vector>

#include "hppm/model/Arm.h"
#include "hppm/model/Obstacle.h"

namespace hppm {

using Mat = Eigen::MatrixXd;

enum class Corrector { Broyden, Newton };

struct PlannerSettings {
    /// v x v coefficients a_{k,j} of the auxiliary lines (eq. 24); a0 is derived per segment so that
    /// l_k(goal) = 0. Absent: defaultAux() generates them.
    std::optional<Mat> aux;
    /// Singular points per link (dim v), each >= 1.
    std::vector<int> pointsPerLink;
    double sphereRadius = 0.02;  // hypersphere radius r_s in (w, lambda) space
    double safetyMargin = 0.0;   // inflates every obstacle (the paper's safeguard radius), scenario units
    /// The signed P of the singular terms on the joint-limit hyperplanes (P / (r - lo) + P / (hi - r) per
    /// limited link), which keep the curve inside the limits as the obstacles' poles keep it outside them.
    /// Used only when some link has limits. The default is small, so the curve turns only close to a limit
    /// (0.1, 0.01 and 0.001 turn the tests' curves the same way; the sign picks the way along the limit).
    static constexpr double kDefaultLimitRepulsion = 0.01;
    double limitRepulsion = kDefaultLimitRepulsion;
    int maxSteps = 20000;  // accepted spheres per segment before giving up
    Corrector corrector = Corrector::Broyden;
    /// Grow/shrink the radius from sphereRadius (bounded, guarded; the path is then cut back to rows
    /// sphereRadius apart). The default, chosen on the soak and the suites (docs/scenario-format.md);
    /// false = the paper's fixed radius (`--paper`, setPaperMode).
    bool adaptiveRadius = true;
    bool stepGuard = true;       // reject steps that carry a singular point across an obstacle boundary
    bool firstCrossing = false;  // the paper's stop rule: stop at the first lambda = 1 crossing
    int maxCrossings = 12;       // lambda = 1 crossings at other roots before giving up (other_root)
    bool planeTracker = true;    // track g(s, lambda) = 0 in the homotopy plane (same curve, 2 unknowns);
                                 // false = the full system [H; S] with `corrector` (the paper's tracker)
    /// The band below lambda = 0 the curve may pass through: tracking goes on while lambda >= lambdaMin
    /// (finite, in [-10, 0]; 0 = stop the first time lambda < 0).
    double lambdaMin = kDefaultLambdaMin;
    static constexpr double kDefaultLambdaMin = -0.2;  // chosen by measurement (docs/scenario-format.md)

    // The tracker's tunables. Not in the scenario file (always these defaults when read); code and tests
    // may change them for a run.
    double goalTolerance = 1e-6;  // max |w - goal| (inf-norm) for a lambda = 1 root to count as the goal
    /// Corrector convergence at the fixed radius (the paper's mode): inf-norm of the Newton/Broyden step.
    double tolerance = 1e-11;
    /// Corrector convergence with the adaptive radius. Its points are chord ends that are cut into rows and
    /// certified by the exact verifier, so they need not be exact to 1e-11: 1e-7 keeps the success count of
    /// the soak (seeds 1-900) and the suites and saves a fifth to a quarter of the corrector iterations
    /// (docs/scenario-format.md, "The corrector's tolerance").
    double adaptiveTolerance = 1e-7;
    /// The corrector's tolerance on a sphere of radius r: `tolerance` at the fixed radius; with the adaptive
    /// radius `adaptiveTolerance`, but at most r / 1000 (a halved sphere keeps its point well inside it).
    double correctorTolerance(double r) const {
        return adaptiveRadius ? std::min(adaptiveTolerance, 1e-3 * r) : tolerance;
    }
    int maxCorrectorIterations = 40;
    double divergenceBound = 1e3;  // |w|, |lambda| beyond this = diverged
    int progressEvery = 32;        // steps between progress callbacks and stop checks
    /// Spheres the branch may take below lambda = 0 (every excursion together) before it counts as
    /// wandering in the band and stops (returned_below_zero); 0 = no limit. Chosen by measurement: the dips
    /// that go on to a verified goal in 1300 soak scenes took 2 to 129 spheres below zero, while branches
    /// that wander there take thousands (docs/scenario-format.md, "The band below lambda = 0").
    int bandSteps = 150;
    /// Below this radius a failing step is a corrector failure (follows sphereRadius).
    double minRadius() const { return std::min(1e-6, sphereRadius * 1e-3); }
    /// The adaptive radius's upper bound (follows sphereRadius).
    double maxRadius() const { return std::max(10 * sphereRadius, 0.2); }
};

/// Settings of one segment (start -> via 1, via k -> via k + 1, ..., last via -> goal) that replace the
/// scenario-wide values for that segment only (scenario format version 2). Empty members = the scenario's.
struct SegmentSettings {
    std::optional<Mat> aux;          // v x v aux rows of this segment (a0 from the segment's goal)
    std::vector<double> repulsion;   // one signed P per obstacle, in obstacle order (empty = obstacles[j])
    std::vector<int> pointsPerLink;  // one count per link (empty = planner.pointsPerLink)
    bool empty() const { return !aux && repulsion.empty() && pointsPerLink.empty(); }
};

struct Scenario {
    std::string name;
    std::string description;
    Arm arm;
    Vec start;             // absolute link angles, radians (dim v)
    Vec goal;              // absolute link angles, radians (dim v)
    std::vector<Vec> via;  // intermediate goals, visited in order
    std::vector<Obstacle> obstacles;
    PlannerSettings planner;
    /// Per-segment overrides: empty, or exactly one entry per segment (via.size() + 1).
    std::vector<SegmentSettings> segments;

    int dof() const { return arm.size(); }
    int segmentCount() const { return static_cast<int>(via.size()) + 1; }
    /// True when some segment overrides a scenario-wide value (the JSON is then written as version 2).
    bool hasSegmentSettings() const;
    /// start, via..., goal: the poses the path visits in order.
    std::vector<Vec> waypoints() const;
};

/// A problem with a scenario: `field` is the JSON path of the offending value, e.g. "arm.links[2].length".
struct ScenarioIssue {
    std::string field;
    std::string message;
    std::string text() const { return field.empty() ? message : field + ": " + message; }
};

/// Hard caps on sizes, so that absurd input fails fast instead of exhausting memory.
struct Limits {
    static constexpr int kMaxLinks = 256;
    static constexpr int kMaxObstacles = 1024;
    static constexpr int kMaxPointsPerLink = 200;
    static constexpr int kMaxVia = 256;
    static constexpr int kMaxSteps = 10'000'000;
    static constexpr int kMaxExponent = 64;
    static constexpr int kMaxPolygonVertices = 64;
    static constexpr double kMaxCoordinate = 1e6;
};

/// Drops per-segment settings that no longer fit after an edit (an obstacle, link or via pose added or
/// removed): all entries when their count is not via.size() + 1, else each value of the wrong size.
/// Returns true when something was dropped.
bool reconcileSegments(Scenario& s);

/// Structural checks only (no collision test): what an editor needs before it can draw the scenario.
/// validateScenario (hppm/geometry/Validity.h) adds the collision test of the poses.
std::optional<ScenarioIssue> validateStructure(const Scenario& s);

}  // namespace hppm
