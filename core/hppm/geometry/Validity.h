#pragma once
// The one validity seam of HPPM Studio (in the spirit of OMPL's SpaceInformation with its
// StateValidityChecker and MotionValidator): one immutable object per scenario revision, built from
// constraint parts — the joint limits of the arm's links (JointLimitConstraint), the obstacles with the
// safety margin (ObstacleConstraint) and, when the arm asks for it, its links against each other
// (SelfCollisionConstraint) — that answers
// "is this pose valid", "how much clearance does it have and what binds", and "is this joint-space-linear
// motion valid" for every part of the program: scenario validation, the planner's verification, the C-space
// masks, the auto-tuner's raster, the OMPL baselines and guide paths, the studio's colouring and the robot
// approach. They all ask it, so they all agree (tst_collision).
//
// Ownership (like Pinocchio's Model / Data): the object owns what it reads (its copies of the arm and of the
// constraint parts' data); per-call scratch lives on the caller's stack or in the caller's workspace, never
// in the object, so every const member may be called from any number of threads at once.

#include <optional>
#include <string>
#include <vector>

#include "hppm/geometry/Constraint.h"
#include "hppm/geometry/JointLimits.h"
#include "hppm/geometry/ObstacleConstraint.h"
#include "hppm/geometry/SelfCollision.h"
#include "hppm/geometry/Verifier.h"
#include "hppm/model/Scenario.h"

namespace hppm {

/// A box of absolute link angles (dim v each), radians.
struct AngleBox {
    Vec lo, hi;
};

class Validity {
public:
    Validity() = default;
    /// The arm (with its links' joint limits) and its obstacles inflated by `margin` (>= 0; a negative or
    /// non-finite margin is taken as 0).
    Validity(const Arm& arm, const std::vector<Obstacle>& obstacles, double margin);
    /// The scenario's constraints: its arm (and its limits), obstacles and planner.safetyMargin.
    static Validity forScenario(const Scenario& s);

    const Arm& arm() const { return m_arm; }
    int dim() const { return m_arm.size(); }
    /// The joint-limit part.
    const JointLimitConstraint& limits() const { return m_limits; }
    /// The obstacle part.
    const ObstacleConstraint& obstacleConstraint() const { return m_obstacles; }
    /// The self-collision part (empty unless the arm's selfCollision()).
    const SelfCollisionConstraint& selfCollision() const { return m_self; }
    const std::vector<Obstacle>& obstacles() const { return m_obstacles.obstacles(); }
    double margin() const { return m_obstacles.margin(); }

    /// True iff w satisfies every constraint. w has dim() absolute link angles (another size throws
    /// std::invalid_argument, as do the other pose queries).
    bool isValid(const Vec& w) const;
    /// The same with the link ends of w already computed (Arm::linkEnds of this arm: dim() each).
    bool isValid(const Vec& w, const Vec2* bases, const Vec2* tips) const;
    /// The first violated constraint in a fixed order (kind None when w is valid): joints in link order, then
    /// obstacle pairs link by link in link order, obstacles in obstacle order within a link, then the
    /// self-collision pairs (i, then j).
    Violation firstViolation(const Vec& w) const;
    /// The same with the link ends already computed.
    Violation firstViolation(const Vec& w, const Vec2* bases, const Vec2* tips) const;
    /// The obstacle of the first violation, -1 when w is valid or no obstacle is violated.
    int blockingObstacle(const Vec& w) const;
    /// The first obstacle (obstacle order) that segment [a, b] collides with, -1 if none: the per-link test.
    int segmentBlockingObstacle(const Vec2& a, const Vec2& b) const {
        return m_obstacles.segmentBlocking(a, b);
    }
    /// Per link (dim() flags): 1 when the link takes part in a violated constraint at w (a view's colouring;
    /// every flag is 0 iff w is valid).
    std::vector<char> violatingLinks(const Vec& w) const;

    /// The smallest certified clearance over every constraint and what binds there (kind None and +inf
    /// without constraints). isValid(w) == (clearance(w).clearance > 0) for every w.
    ClearanceAt clearance(const Vec& w) const;

    /// The exact check of the joint-space-linear motion a -> b, both ends included: true iff verify({a, b})
    /// certifies it (no step limit). A motion the verifier cannot certify within its budget is invalid.
    bool motionValid(const Vec& a, const Vec& b) const;
    /// The exact verifier (hppm/geometry/Verifier.h) on a path of rows under these constraints.
    VerifyResult verify(const std::vector<Vec>& rows, const Vec* start, const Vec* goal,
                        const VerifyOptions& options) const;
    /// The box a sampling planner searches for a path through `waypoints` (each dim()): every angle within
    /// pi of the range its waypoints span, and within the bounds the joint limits imply (a chain of limited
    /// joints bounds each absolute angle by the sums of their ranges).
    AngleBox searchBox(const std::vector<Vec>& waypoints) const;

    /// Human-readable place and constraint: "row 12 (+0.5 towards row 13), link L2, obstacle C1".
    std::string describe(const ClearanceAt& c) const;

private:
    void checkDim(const Vec& w) const;
    template <class Fn>
    auto withEnds(const Vec& w, Fn&& fn) const;

    Arm m_arm;
    std::vector<int> m_order, m_parent;
    std::vector<double> m_len;
    JointLimitConstraint m_limits;
    ObstacleConstraint m_obstacles;
    SelfCollisionConstraint m_self;
};

/// Checks everything the planner relies on: sizes, finiteness, signs, tree structure, a non-singular aux
/// matrix, and that start, via and goal poses are valid (Validity::forScenario). Returns the first issue.
std::optional<ScenarioIssue> validateScenario(const Scenario& s);
/// The same with the scenario's validity object already built.
std::optional<ScenarioIssue> validateScenario(const Scenario& s, const Validity& v);
/// Only the poses' part: the first start, via or goal pose that v rejects (the structure already checked).
std::optional<ScenarioIssue> validatePoses(const Scenario& s, const Validity& v);

}  // namespace hppm
