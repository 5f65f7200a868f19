#pragma once
// The obstacle part of the validity seam (hppm/geometry/Validity.h): the obstacles inflated by the safety
// margin, prepared once, and the rule "every link segment is clear of every obstacle" over link ends. It owns
// what it reads (its copy of the obstacles, the prepared data, the support tables); all per-call scratch is
// the caller's. Shapes enter only through the table of shape operations (hppm/geometry/Shapes.h).
//
// The rule: a pair (link, obstacle) is clear iff a certified lower bound of (distance - margin) is > 0.
// Circles use the exact distance; superellipses the chain of certified bounds of PairBounds.h, ending in
// segmentDistance's lower bound. Ambiguous counts as collision, and so does touching (distance == margin).

#include <array>
#include <atomic>
#include <memory>
#include <mutex>
#include <vector>

#include "hppm/geometry/Constraint.h"
#include "hppm/geometry/Shapes.h"
#include "hppm/model/Obstacle.h"

namespace hppm {

/// Immutable after construction and thread-safe: every const member may be called from any number of threads
/// at once. The support tables are built the first time a pair needs one (under a lock, once; copies share
/// them), so that building the part costs a few operations per obstacle.
class ObstacleConstraint {
public:
    ObstacleConstraint() = default;
    /// margin >= 0 inflates every obstacle; a negative or non-finite margin is taken as 0.
    ObstacleConstraint(const std::vector<Obstacle>& obstacles, double margin);

    const std::vector<Obstacle>& obstacles() const { return m_obstacles; }
    int size() const { return static_cast<int>(m_obstacles.size()); }
    double margin() const { return m_margin; }
    const detail::ShapePrep& prep(int j) const { return m_prep[static_cast<std::size_t>(j)]; }
    /// Obstacle j's support table (only for shapes that need one: ShapeOps::needsTable).
    const detail::SupportTable& table(int j) const;

    /// Pair index t * size() + j of a colliding pair over link ends (bases[t], tips[t], t < links), -1 if
    /// none. `ordered`: the first in link-major order (links in index order, obstacles within a link in
    /// obstacle order); otherwise any (the scan stops at the first certain hit).
    int scan(const Vec2* bases, const Vec2* tips, int links, bool ordered) const;
    /// The first obstacle (in obstacle order) that segment [a, b] collides with under the rule, -1 if none.
    int segmentBlocking(const Vec2& a, const Vec2& b) const;
    /// The smallest certified lower bound of distance - margin over all pairs (kind Obstacle, link, obstacle,
    /// error bound); clearance = +inf and kind None without obstacles. Its sign is scan's: > 0 iff no pair
    /// collides.
    ClearanceAt clearance(const Vec2* bases, const Vec2* tips, int links) const;

private:
    bool pairBlocked(std::size_t j, const Vec2& a, const Vec2& b) const;

    struct TableCache {
        struct Entry {
            std::atomic<bool> ready{false};
            detail::SupportTable h{};
        };
        std::unique_ptr<Entry[]> entries;
        std::mutex fill;
    };

    std::vector<Obstacle> m_obstacles;
    double m_margin = 0;
    std::vector<detail::ShapePrep> m_prep;
    std::shared_ptr<TableCache> m_tables;  // shared by copies: the tables are a function of the obstacles
};

}  // namespace hppm
