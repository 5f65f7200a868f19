#pragma once
// The self-collision part of the validity seam (hppm/geometry/Validity.h), on when the arm says so
// (Arm::selfCollision, the file's arm.self_collision): every two links that share no joint — neither is the
// other's parent and they do not start at one point (two links on the base, or a gripper's fingers on one
// parent) — keep their segments more than the margin apart. It is the rule of OMPL's planar kinematic-chain
// benchmark (its chain may not cross itself; links that meet at a joint are not tested against each other),
// with the margin the obstacles have. A finger is tested against every link it shares no joint with.

#include <vector>

#include "hppm/geometry/Constraint.h"
#include "hppm/model/Arm.h"
#include "hppm/model/Obstacle.h"  // segmentSegmentDistance: the exact distance of two segments (the walls' too)

namespace hppm {

/// Immutable after construction and thread-safe (nothing is written by a query).
class SelfCollisionConstraint {
public:
    SelfCollisionConstraint() = default;
    /// The pairs of `arm` when arm.selfCollision(), none otherwise; `margin` as the obstacles' (a negative or
    /// non-finite one is taken as 0).
    SelfCollisionConstraint(const Arm& arm, double margin);

    /// A pair of links that may not come within the margin, i < j, and what bounds how fast their distance
    /// changes along a joint-space-linear motion: the links whose angle moves one segment relative to the
    /// other (both chains, less the strict ancestors they share, which carry both segments alike).
    struct Pair {
        int i = -1, j = -1;
        std::vector<int> moving;
    };
    const std::vector<Pair>& pairs() const { return m_pairs; }
    bool empty() const { return m_pairs.empty(); }
    double margin() const { return m_margin; }

    /// Link ends as Arm::linkEnds gives them (dim of the arm each). The first pair within the margin (pair
    /// order: by i, then by j), -1 when none.
    int scan(const Vec2* bases, const Vec2* tips) const;
    /// Distance - margin of the closest pair (the first of equals), kind Links, link < otherLink; +inf and
    /// kind None without pairs. > 0 iff scan() < 0.
    ClearanceAt clearance(const Vec2* bases, const Vec2* tips) const;
    /// Pair p's distance - margin.
    double pairClearance(int p, const Vec2* bases, const Vec2* tips) const;
    /// A Lipschitz bound of pair p's distance along the motion a -> b (dim of the arm each) in the motion
    /// parameter tau in [0, 1]: the sum over its moving links of length * |b_k - a_k| (a point of a link
    /// moves at most that fast relative to a point of the other).
    double pairRate(int p, const Vec& a, const Vec& b) const;

private:
    std::vector<Pair> m_pairs;
    std::vector<double> m_len;
    double m_margin = 0;
};

}  // namespace hppm
