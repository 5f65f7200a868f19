#pragma once
// The one collision rule of HPPM Studio. Scenario validation (through configurationClearance, this checker's
// clearance), the verifier's configuration checks (which run the same pair arithmetic,
// hppm/geometry/PairBounds.h, inside its swept check), the C-space mask and the workspace view's colouring
// decide "this pose collides" here, so they agree on every pose (tst_collision); the auto-tuner and the OMPL
// baseline are to follow.
//
// The rule: a pose is valid iff, for every link segment and every obstacle, a certified lower bound of
// (distance - margin) is > 0. Circles use the exact distance. Superellipses use the verifier's chain of
// certified bounds (hppm/geometry/PairBounds.h), ending in segmentDistance's lower bound; a pose whose bound
// is not above 0 is a collision even when the true distance might be just above the margin (ambiguous counts
// as collision: conservative, like the verifier). Touching (distance == margin) is a collision.

#include <array>
#include <vector>

#include "hppm/geometry/Verifier.h"
#include "hppm/model/Obstacle.h"
#include "hppm/model/Scenario.h"

namespace hppm {

/// A colliding (link, obstacle) pair; both -1 when the pose is valid.
struct CollisionPair {
    int link = -1;
    int obstacle = -1;
    bool valid() const { return link < 0; }
};

/// Immutable after construction and thread-safe: every const member may be called from any number of
/// threads at once (there are no mutable members; per-call scratch lives on the stack or in thread_local
/// buffers). Holds its own copies of the arm and the obstacles.
class CollisionChecker {
public:
    /// margin >= 0 inflates every obstacle (the scenario's safety margin); a negative margin is taken as 0.
    CollisionChecker(const Arm& arm, const std::vector<Obstacle>& obstacles, double margin);
    static CollisionChecker forScenario(const Scenario& s);

    const Arm& arm() const { return m_arm; }
    const std::vector<Obstacle>& obstacles() const { return m_obstacles; }
    double margin() const { return m_margin; }

    /// THE rule: true iff every link/obstacle pair's certified lower bound of distance - margin is > 0.
    /// w has dim arm().size() (absolute link angles; another size throws std::invalid_argument, as do the
    /// other pose queries). Cheap box tests decide most pairs.
    bool isValid(const Vec& w) const;
    /// The same for link ends already computed (Arm::linkEnds of this arm: one base and tip per link).
    bool isValid(const std::vector<Vec2>& bases, const std::vector<Vec2>& tips) const;
    /// The obstacle of the first colliding pair, -1 when w is valid (same rule as isValid). Pairs are taken
    /// link by link in link order, obstacles in obstacle order within a link (the auto-tuner's raster owner).
    int blockingObstacle(const Vec& w) const { return firstCollision(w).obstacle; }
    /// The first colliding pair in that order ({-1, -1} when valid).
    CollisionPair firstCollision(const Vec& w) const;
    /// The same for link ends already computed (Arm::linkEnds of this arm: one base and tip per link).
    CollisionPair firstCollision(const std::vector<Vec2>& bases, const std::vector<Vec2>& tips) const;
    /// The first obstacle (in obstacle order) that segment [a, b] collides with under the rule, -1 if none:
    /// the per-link test (a pose is valid iff this is -1 for every link).
    int segmentBlockingObstacle(const Vec2& a, const Vec2& b) const;

    /// The smallest certified lower bound of distance - margin over all pairs, with the pair and the error
    /// bound (upper - lower of that pair's distance); clearance = +inf and link = -1 without obstacles.
    /// isValid(w) == (clearance(w).clearance > 0) for every w.
    ClearanceAt clearance(const Vec& w) const;

    /// The exact swept check of the joint-space-linear motion a -> b (both ends included): true iff the
    /// verifier certifies it collision free (verifyPath on the two rows without a step limit). A motion the
    /// verifier cannot certify within its budget counts as a collision.
    bool motionValid(const Vec& a, const Vec& b) const;

private:
    // Per obstacle: the prefilter box (inflated by the margin, widened by a rounding slack so that a pair it
    // rejects is clear under the rule), and for superellipses the inscribed box (shrunk by a slack: a segment
    // that meets it collides under the rule) and the separating-axis support table.
    struct Prep {
        double lox, hix, loy, hiy;      // prefilter box
        double ilox, ihix, iloy, ihiy;  // superellipse: inscribed box
        double ia = 1, ib = 1;          // superellipse: 1 / semi-axes of the shape shrunk by the slack
        double outer = 0;               // superellipse: radius of the circumscribed circle
        int table = -1;                 // superellipse: index into m_tables
    };
    int scan(const Vec2* bases, const Vec2* tips, bool ordered) const;
    bool pairBlocked(std::size_t j, const Vec2& a, const Vec2& b) const;
    bool certainHit(std::size_t j, const Vec2& a, const Vec2& b) const;
    bool meetsInscribedBox(std::size_t j, const Vec2& a, const Vec2& b) const;
    void computeEnds(const Vec& w, Vec2* bases, Vec2* tips) const;
    void checkDim(const Vec& w) const;
    void checkEnds(const std::vector<Vec2>& bases, const std::vector<Vec2>& tips) const;

    Arm m_arm;
    std::vector<Obstacle> m_obstacles;
    double m_margin = 0;
    std::vector<int> m_order, m_parent;
    std::vector<double> m_len;
    std::vector<Prep> m_prep;
    std::vector<std::array<double, 64>> m_tables;
};

}  // namespace hppm
