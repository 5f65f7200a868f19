#pragma once
// The exact verifier: independent of the singular points, it certifies that every link segment stays clear
// of every (inflated) obstacle along the whole joint-space-linear motion between consecutive path rows.

#include <functional>
#include <string>
#include <vector>

#include "hppm/geometry/Constraint.h"
#include "hppm/model/Scenario.h"

namespace hppm {

class Validity;

struct VerifyOptions {
    /// Required clearance of the bare-obstacle overload below (scenario units); a Validity carries its own
    /// margin and ignores this.
    double margin = 0.0;
    /// A larger change of any angle between consecutive rows is a gap, radians. A motion with a gap (or a
    /// non-finite step) is not swept-checked at all: its bisection could take forever (a 1e300 rad step).
    double maxJointStep = 0.1;
    double endpointTolerance = 1e-6;  // first row vs start and last row vs goal, inf-norm, radians
    double resolution = 1e-9;         // swept-motion bisection stops when the motion bound is below this
    /// Distance checks the swept-motion bisection may use in one verification; 0 = automatic:
    /// max(2^24, 1024 x motions x link-obstacle pairs). A link rotating about a joint that touches an
    /// obstacle keeps its clearance near 0 along the whole motion, and each such motion can need 1e8 checks;
    /// past the budget the check ends not certified (budgetExhausted), never ok.
    long long sweptCheckBudget = 0;
    /// Polled during the swept-motion check (every few thousand distance checks); returning true stops the
    /// verification with ok = false and `cancelled` set. Near-touching motions can need millions of checks.
    std::function<bool()> stop;
};

struct VerifyResult {
    bool ok = false;  // collision free, no gap, starts at start and ends at goal
    /// Every row and every motion certified clear. False when a collision was found (firstCollision set) and
    /// also when some motion was not checked: a gap (uncheckedMotions), the budget (budgetExhausted), or a
    /// cancel.
    bool collisionFree = false;
    bool gapFree = false;  // every joint step finite and at most options.maxJointStep
    bool startsAtStart = false;
    bool endsAtGoal = false;
    ClearanceAt minClearance;  // over all rows and checked sub-steps
    std::optional<ClearanceAt> firstCollision;
    double maxJointStep = 0;  // radians, between consecutive rows
    int maxJointStepRow = -1;
    int uncheckedMotions = 0;    // motions with a gap or a non-finite swept bound, not swept-checked (their
                                 // rows are still checked): collisionFree is false
    int firstUncheckedRow = -1;  // the row the first of them starts from
    long long distanceChecks = 0;
    /// The swept check used up its budget in the motion after budgetRow: that motion and the later ones are
    /// not certified (their rows are still checked).
    bool budgetExhausted = false;
    int budgetRow = -1;
    bool cancelled = false;  // options.stop ended the check early (nothing certified)
    std::string reason;      // empty when ok
};

/// Checks configuration rows (each dim v, absolute link angles) against every constraint of `validity` (the
/// seam, hppm/geometry/Validity.h: what a scenario's path is verified with). start/goal may be null to skip
/// the endpoint checks.
VerifyResult verifyPath(const Validity& validity, const std::vector<Vec>& rows, const Vec* start,
                        const Vec* goal, const VerifyOptions& options);

/// The same against a bare obstacle list inflated by options.margin, nothing else (tests and tools that have
/// no scenario; it builds the Validity of the arm and those obstacles).
VerifyResult verifyPath(const Arm& arm, const std::vector<Obstacle>& obstacles, const std::vector<Vec>& rows,
                        const Vec* start, const Vec* goal, const VerifyOptions& options);

/// Obstacle clearance of one configuration against a bare obstacle list: the smallest (distance - margin)
/// over links and obstacles (the obstacle part of the seam; generators that place obstacles one by one).
ClearanceAt configurationClearance(const Arm& arm, const std::vector<Obstacle>& obstacles, const Vec& w,
                                   double margin);

/// Human-readable place against a bare obstacle list: "row 12 (+0.5 towards row 13), link L2, obstacle C1"
/// (Validity::describe names every kind of constraint).
std::string describe(const Arm& arm, const std::vector<Obstacle>& obstacles, const ClearanceAt& c);

}  // namespace hppm
