#pragma once
// The joint-limit part of the validity seam (hppm/geometry/Validity.h): every link with limits
// (Link::limits) keeps its angle relative to its parent's strictly inside (lo, hi). The relative angles are
// linear in the absolute ones (r_k = w_k - w_parent), so the set of valid poses is convex: a
// joint-space-linear motion whose two ends are inside is inside all along (the certified motion check needs
// nothing else).

#include <vector>

#include "hppm/geometry/Constraint.h"
#include "hppm/model/Arm.h"

namespace hppm {

/// Immutable after construction and thread-safe (nothing is written by a query).
class JointLimitConstraint {
public:
    JointLimitConstraint() = default;
    explicit JointLimitConstraint(const Arm& arm);

    /// One limited joint: link `link` with parent `parent` (-1: the base, relative to +x) and its range.
    struct Joint {
        int link = -1;
        int parent = -1;
        double lo = 0, hi = 0;
        double length = 1;  // the link's length: a joint's clearance is its slack times this
    };
    const std::vector<Joint>& joints() const { return m_joints; }
    bool empty() const { return m_joints.empty(); }

    /// True iff every limited joint is strictly inside its range at w (dim of the arm).
    bool contains(const double* w) const {
        for (const Joint& j : m_joints) {
            const double r = j.parent < 0 ? w[j.link] : w[j.link] - w[j.parent];
            if (!(r > j.lo && r < j.hi)) return false;
        }
        return true;
    }
    /// The first joint outside its range (link order), kind None when w is inside.
    Violation firstViolation(const double* w) const;
    /// The smallest slack min(r - lo, hi - r) times the link's length, kind JointMin / JointMax and the
    /// joint's link; +inf and kind None without limits. > 0 iff contains(w).
    ClearanceAt clearance(const double* w) const;
    /// Bounds on each absolute angle that the limits imply (w_k = sum of the relative angles up the chain):
    /// -inf / +inf for an angle whose chain has a free joint. Dim of the arm each.
    void impliedBounds(int links, std::vector<double>& lo, std::vector<double>& hi) const;

private:
    std::vector<Joint> m_joints;  // link order
    std::vector<int> m_parent;    // every link's parent (impliedBounds walks the chains)
    std::vector<int> m_order;     // topological
};

}  // namespace hppm
