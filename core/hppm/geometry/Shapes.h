#pragma once
// The table of shape operations: everything the validity seam's obstacle part (ObstacleConstraint) and the
// exact verifier do with one (link segment, obstacle) pair, each operation one `switch (o.shape)`. A new
// shape is one case in each function below (plus its tests): -Wswitch names every operation that lacks it,
// and no caller outside this file looks at the shape. Internal to hppm::geometry.
//
// The rule every operation serves: a pair is clear iff some certified lower bound of (distance - margin) is
// > 0 (PairBounds.h holds the bounds; ambiguous and touching count as collision).

#include <algorithm>
#include <cmath>
#include <limits>

#include "hppm/geometry/PairBounds.h"
#include "hppm/model/Obstacle.h"

namespace hppm::detail {

/// What an obstacle keeps, prepared once for a margin (ShapeOps::prepare).
struct ShapePrep {
    // The prefilter: a box holding the obstacle inflated by the margin, widened by a rounding slack; a
    // segment whose bounding box misses it is clear under the rule (for every shape).
    double lox = 0, hix = 0, loy = 0, hiy = 0;
    // Superellipse: the inscribed box (shrunk by the slack: a segment that meets it collides under the rule),
    // 1 / semi-axes of the shape shrunk by the slack, the circumscribed radius, its support table's index.
    double ilox = 0, ihix = 0, iloy = 0, ihiy = 0;
    double ia = 1, ib = 1;
    double outer = 0;
    int table = -1;  // -1: the shape needs no support table
};

/// A pair's verdict from the cheap tests that follow the prefilter.
enum class Quick { Clear, Blocked, Undecided };

/// A certified lower bound of distance - margin, the error bound of the distance there (upper - lower; inf
/// when only a cheap bound was computed), and how it was obtained (BoundKind: Above / Candidate / Exact).
struct PairValue {
    double value = 0;
    double error = 0;
    BoundKind kind = BoundKind::Exact;
    double upper = 0;  // Candidate: a certified upper bound of distance - margin at the same place
};

// Relative width of the prefilter's and the inscribed box's rounding slack: far above the rounding of any
// bound (about 1e-16 relative), far below any distance that matters.
constexpr double kShapeSlack = 1e-9;

// Does segment [a, b] meet the superellipse |x/a|^e + |y/b|^e <= 1 (relative coordinates scaled to
// u = x/a, v = y/b)? F(t) = u(t)^e + v(t)^e - 1 is a convex polynomial in t; its minimum on [0, 1] by
// safeguarded Newton on the monotone F'.
inline bool segmentHitsSuperellipse(double u0, double v0, double du, double dv, int e) {
    auto F = [&](double t) {
        return ImplicitObstacle::ipow(u0 + t * du, e) + ImplicitObstacle::ipow(v0 + t * dv, e) - 1.0;
    };
    auto dF = [&](double t, double& d2) {
        const double u = u0 + t * du, v = v0 + t * dv;
        const double ue2 = ImplicitObstacle::ipow(u, e - 2), ve2 = ImplicitObstacle::ipow(v, e - 2);
        d2 = e * (e - 1) * (du * du * ue2 + dv * dv * ve2);
        return e * (du * ue2 * u + dv * ve2 * v);
    };
    if (F(0.0) <= 0 || F(1.0) <= 0) return true;
    double d2 = 0;
    if (dF(0.0, d2) >= 0 || dF(1.0, d2) <= 0) return false;  // the minimum is at an end, both outside
    double lo = 0, hi = 1, t = 0.5;
    for (int it = 0; it < 60; ++it) {
        const double d1 = dF(t, d2);
        if (F(t) <= 0) return true;
        if (d1 > 0) {
            hi = t;
        } else {
            lo = t;
        }
        if (hi - lo < 1e-13) break;
        double tn = d2 > 0 ? t - d1 / d2 : 0.5 * (lo + hi);
        if (!(tn > lo && tn < hi)) tn = 0.5 * (lo + hi);
        if (std::abs(tn - t) < 1e-14) break;
        t = tn;
    }
    return F(t) <= 0;
}

// Distance from the box |x - c| <= h to the point of segment [a, b] nearest to c: cheap enough to rank many
// pairs.
inline double nearPointBoxDistance(const Vec2& a, const Vec2& b, const Vec2& c, const Vec2& h) {
    const Vec2 ab = b - a;
    const double len2 = ab.squaredNorm();
    const double t = std::clamp(len2 > 0 ? (c - a).dot(ab) / len2 : 0.0, 0.0, 1.0);
    const Vec2 p = a + t * ab;
    const double dx = std::max(std::abs(p.x() - c.x()) - h.x(), 0.0);
    const double dy = std::max(std::abs(p.y() - c.y()) - h.y(), 0.0);
    return std::sqrt(dx * dx + dy * dy);
}

inline bool meetsBox(double lox, double hix, double loy, double hiy, const Vec2& a, const Vec2& b) {
    double t0 = 0, t1 = 1;
    const double d[2] = {b.x() - a.x(), b.y() - a.y()};
    const double lo[2] = {lox - a.x(), loy - a.y()};
    const double hi[2] = {hix - a.x(), hiy - a.y()};
    for (int i = 0; i < 2; ++i) {
        if (d[i] == 0) {
            if (lo[i] > 0 || hi[i] < 0) return false;
        } else {
            double ta = lo[i] / d[i], tb = hi[i] / d[i];
            if (ta > tb) std::swap(ta, tb);
            t0 = std::max(t0, ta);
            t1 = std::min(t1, tb);
            if (t0 > t1) return false;
        }
    }
    return true;
}

/// The operations, one switch each. `table` arguments are callables returning the obstacle's SupportTable
/// (called only when a shape's bound needs it).
struct ShapeOps {
    /// Whether obstacle o needs a support table (its ShapePrep::table is then set by the caller).
    static bool needsTable(const Obstacle& o) {
        switch (o.shape) {
            case Shape::Circle:
                return false;
            case Shape::Superellipse:
                return true;
        }
        return false;
    }

    /// The prepared data of o for `margin` (>= 0); `table` is the index of its support table or -1.
    static ShapePrep prepare(const Obstacle& o, double margin, int table) {
        ShapePrep p;
        const Vec2 h = halfExtents(o);
        const double cx = o.center.x(), cy = o.center.y();
        const double slack = kShapeSlack * (1.0 + std::abs(cx) + std::abs(cy) + h.x() + h.y() + margin);
        p.lox = cx - h.x() - margin - slack;
        p.hix = cx + h.x() + margin + slack;
        p.loy = cy - h.y() - margin - slack;
        p.hiy = cy + h.y() + margin + slack;
        switch (o.shape) {
            case Shape::Circle:
                break;
            case Shape::Superellipse: {
                // The superellipse contains the box with half-extents h * 2^(-1/e) (its corners are on the
                // curve).
                const double k = std::pow(2.0, -1.0 / o.exponent) * (1.0 - kShapeSlack);
                p.ilox = cx - k * h.x();
                p.ihix = cx + k * h.x();
                p.iloy = cy - k * h.y();
                p.ihiy = cy + k * h.y();
                p.ia = 1.0 / (h.x() * (1.0 - kShapeSlack));
                p.ib = 1.0 / (h.y() * (1.0 - kShapeSlack));
                p.outer = std::hypot(h.x(), h.y());
                p.table = table;
                break;
            }
        }
        return p;
    }

    /// The support table of a shape that needs one.
    static void fillTable(const Obstacle& o, SupportTable& h) { fillSupport(o, h); }

    /// The cheap tests after the prefilter: Clear or Blocked when they decide the rule, else Undecided
    /// (blocked() decides). Circles are decided exactly here; a superellipse is Blocked when the segment
    /// meets it shrunk by the slack (every bound of its chain is then <= 0).
    static Quick quick(const Obstacle& o, const ShapePrep& p, const Vec2& a, const Vec2& b, double margin) {
        switch (o.shape) {
            case Shape::Circle:
                return circleClearance(o, a, b, margin) > 0 ? Quick::Clear : Quick::Blocked;
            case Shape::Superellipse: {
                if (meetsBox(p.ilox, p.ihix, p.iloy, p.ihiy, a, b)) return Quick::Blocked;
                const double u0 = (a.x() - o.center.x()) * p.ia, v0 = (a.y() - o.center.y()) * p.ib;
                return segmentHitsSuperellipse(u0, v0, (b.x() - a.x()) * p.ia, (b.y() - a.y()) * p.ib,
                                               o.exponent)
                           ? Quick::Blocked
                           : Quick::Undecided;
            }
        }
        return Quick::Undecided;
    }

    /// The rule for one pair: true iff no certified lower bound of distance - margin is > 0.
    template <class TableFn>
    static bool blocked(const Obstacle& o, const ShapePrep& p, TableFn&& table, const Vec2& a, const Vec2& b,
                        double margin) {
        switch (o.shape) {
            case Shape::Circle:
                return !(circleClearance(o, a, b, margin) > 0);
            case Shape::Superellipse:
                return !(superellipseBound(o, p.outer, table, a, b, margin, 0.0, 0.0).value > 0);
        }
        return true;
    }

    /// A cheap certified lower bound of distance - margin that orders the pairs of a minimum (exact for
    /// circles).
    static double rankLower(const Obstacle& o, const Vec2& a, const Vec2& b, double margin) {
        switch (o.shape) {
            case Shape::Circle:
                return circleClearance(o, a, b, margin);
            case Shape::Superellipse:
                return segmentBoxDistance(a, b, o.center, o.semiAxes) - margin;
        }
        return -std::numeric_limits<double>::infinity();
    }

    /// The value for a minimum: the exact certified lower bound with its error bound, or (kind Above) a
    /// cheap bound when that is already above `want`. `lower` is rankLower's value. The sign is the rule's.
    template <class TableFn>
    static PairValue minimumValue(const Obstacle& o, const ShapePrep& p, TableFn&& table, const Vec2& a,
                                  const Vec2& b, double margin, double lower, double want) {
        switch (o.shape) {
            case Shape::Circle:
                return {lower, std::max(lower + margin, 0.0) - (lower + margin), BoundKind::Exact};
            case Shape::Superellipse: {
                const SuperBound sb = exactBound(o, p.outer, table, a, b, margin, want);
                return {sb.value, sb.kind == BoundKind::Exact ? sb.error : kInfinity, sb.kind};
            }
        }
        return {lower, kInfinity, BoundKind::Above};
    }

    /// The verifier's value: exact when cheap (circles), else the chain stopped at the first bound above
    /// `want` (Above), a bound above `need` only (Candidate: resolve() later if the minimum needs it), or the
    /// exact bound (need <= want). The decision "> 0" does not depend on need and want.
    template <class TableFn>
    static PairValue verifierValue(const Obstacle& o, const ShapePrep& p, TableFn&& table, const Vec2& a,
                                   const Vec2& b, double margin, double need, double want) {
        switch (o.shape) {
            case Shape::Circle: {
                const double d = segDist(o.center, a, b) - o.radius;
                return {d - margin, std::max(d, 0.0) - d, BoundKind::Exact};
            }
            case Shape::Superellipse: {
                // Most pairs end at the chain's first bound: it is repeated here so that they need no call.
                const double bounds = boundsBoxDistance(a, b, o.center, o.semiAxes) - margin;
                if (bounds > want) return {bounds, kInfinity, BoundKind::Above};
                return superellipseValue(o, p, table, a, b, margin, need, want);
            }
        }
        return {-kInfinity, kInfinity, BoundKind::Exact};
    }

    /// An upper bound on the smallest clearance, cheap: true and `value` = a certified upper bound of
    /// distance - margin when the shape has one at that price (circles: the exact value); false and `value`
    /// = a key that ranks the pair for upper() (smaller = nearer).
    static bool cheapUpper(const Obstacle& o, const Vec2& a, const Vec2& b, double margin, double& value) {
        switch (o.shape) {
            case Shape::Circle:
                value = segDist(o.center, a, b) - o.radius - margin;
                return true;
            case Shape::Superellipse:
                value = nearPointBoxDistance(a, b, o.center, o.semiAxes);
                return false;
        }
        value = kInfinity;
        return false;
    }

    /// A certified upper bound of distance - margin (the distance to a point of the shape).
    template <class TableFn>
    static double upper(const Obstacle& o, TableFn&& table, const Vec2& a, const Vec2& b, double margin) {
        switch (o.shape) {
            case Shape::Circle:
                return std::max(segDist(o.center, a, b) - o.radius, 0.0) - margin;
            case Shape::Superellipse: {
                const Vec2 A = a - o.center, B = b - o.center;
                double lo;
                const SupportTable& h = table();
                return supportUpper(o, h, A, B, bestAxis(h, A, B, lo)) - margin;
            }
        }
        return kInfinity;
    }

    /// The exact certified lower bound at a Candidate place, its cheap bound `lower` folded in.
    static PairValue resolve(const Obstacle& o, const Vec2& a, const Vec2& b, double margin, double lower) {
        switch (o.shape) {
            case Shape::Circle: {
                const double d = segDist(o.center, a, b) - o.radius;
                return {d - margin, std::max(d, 0.0) - d, BoundKind::Exact};
            }
            case Shape::Superellipse: {
                const SuperBound sb = resolveBound(o, a, b, margin, lower);
                return {sb.value, sb.error, BoundKind::Exact};
            }
        }
        return {-kInfinity, kInfinity, BoundKind::Exact};
    }

private:
    static constexpr double kInfinity = std::numeric_limits<double>::infinity();

    // Out of line so that the circle's path stays small in the verifier's loop.
    template <class TableFn>
    [[gnu::noinline]] static PairValue superellipseValue(const Obstacle& o, const ShapePrep& p,
                                                         TableFn&& table, const Vec2& a, const Vec2& b,
                                                         double margin, double need, double want) {
        const SuperBound sb = superellipseBound(o, p.outer, table, a, b, margin, need, want);
        PairValue v{sb.value, sb.kind == BoundKind::Exact ? sb.error : kInfinity, sb.kind, 0.0};
        if (sb.kind == BoundKind::Candidate)
            v.upper = supportUpper(o, table(), a - o.center, b - o.center, sb.axis) - margin;
        return v;
    }
};

}  // namespace hppm::detail
