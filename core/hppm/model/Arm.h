#pragma once
// Planar arm model: a tree of rigid links whose configuration is given by absolute link angles.

#include <Eigen/Core>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace hppm {

using Vec = Eigen::VectorXd;
using Vec2 = Eigen::Vector2d;

/// A joint's range: the link's angle relative to its parent's (the first link's relative to +x), radians.
/// A pose is inside iff lo < relative angle < hi (open, like the obstacles' rule: at the bound is outside).
struct JointRange {
    double lo = 0;
    double hi = 0;
    bool operator==(const JointRange&) const = default;
};

struct Link {
    Link() = default;
    Link(std::string n, double len, int par, std::optional<JointRange> lim = std::nullopt)
        : name(std::move(n)), length(len), parent(par), limits(lim) {}

    std::string name;
    double length = 1.0;               // scenario units, > 0
    int parent = -1;                   // index of the link whose tip is this link's base; -1 = the arm's base
    std::optional<JointRange> limits;  // none = the joint turns freely
};

/// Immutable description of a planar arm. Angles w (dim size()) are absolute link angles in radians from +x,
/// in the order the links are listed (the unknowns w_1..w_v of the paper).
class Arm {
public:
    Arm() = default;
    /// Links must form a forest rooted at the base (validated by validateScenario); order() is topological.
    /// `selfCollision`: links that share no joint may not touch (the file's arm.self_collision).
    Arm(Vec2 base, std::vector<Link> links, bool selfCollision = false);
    /// The same arm (base, self-collision rule) with other links.
    Arm withLinks(std::vector<Link> links) const { return Arm(m_base, std::move(links), m_selfCollision); }

    int size() const { return static_cast<int>(m_links.size()); }
    const Vec2& base() const { return m_base; }
    const std::vector<Link>& links() const { return m_links; }
    const Link& link(int i) const { return m_links[static_cast<size_t>(i)]; }
    /// Link indices with every parent before its children.
    const std::vector<int>& order() const { return m_order; }
    /// Indices j such that link j's angle moves link t's base (strict ancestors of t), nearest first.
    const std::vector<int>& ancestors(int t) const { return m_ancestors[static_cast<size_t>(t)]; }
    /// Sum of all link lengths (an upper bound on the reach from the base).
    double totalLength() const;
    /// True when some link has joint limits.
    bool hasLimits() const;
    /// True when the links must keep clear of each other (SelfCollisionConstraint); off by default.
    bool selfCollision() const { return m_selfCollision; }
    /// Link i's angle relative to its parent's (the first link's: w[i] itself), radians. w dim size().
    double relativeAngle(const Vec& w, int i) const {
        const int p = m_links[static_cast<size_t>(i)].parent;
        return p < 0 ? w[i] : w[i] - w[p];
    }

    /// Base and tip of every link for configuration w (dim size()). Vectors are resized to size().
    void linkEnds(const Vec& w, std::vector<Vec2>& bases, std::vector<Vec2>& tips) const;

private:
    Vec2 m_base = Vec2::Zero();
    std::vector<Link> m_links;
    std::vector<int> m_order;
    std::vector<std::vector<int>> m_ancestors;
    bool m_selfCollision = false;
};

/// Absolute link angles from joint positions: atan2 of each link's vector (never arccos, which loses the
/// sign).
Vec anglesFromPoints(const std::vector<Vec2>& from, const std::vector<Vec2>& to);

}  // namespace hppm
