#pragma once
// The table of shape operations: everything the validity seam's obstacle part (ObstacleConstraint) and the
// exact verifier do with one (link segment, obstacle) pair, each operation one `switch (o.shape)`. A new
// shape is one case in each function below (plus its tests): -Wswitch-enum makes every operation that lacks
// it a compile error, and no caller outside this file looks at the shape. Internal to hppm::geometry.
//
// The rule every operation serves: a pair is clear iff some certified lower bound of (distance - margin) is
// > 0 (PairBounds.h holds the bounds; ambiguous and touching count as collision). Circles, walls and polygons
// have exact distances (every operation returns the exact value); a superellipse has the chain of bounds of
// PairBounds.h, computed in its own axes when it is turned (the distance does not change under rotation).

#include <algorithm>
#include <cmath>
#include <limits>

#include "hppm/geometry/PairBounds.h"
#include "hppm/model/Obstacle.h"
#include "hppm/model/Shape.h"
#include "hppm/model/SinCos.h"

// A switch of this table that misses a shape is an error, default or not (only here: other code keeps
// -Wswitch).
#pragma GCC diagnostic push
#pragma GCC diagnostic error "-Wswitch-enum"

namespace hppm::detail {

/// What an obstacle keeps, prepared once for a margin (ShapeOps::prepare).
struct ShapePrep {
    // The prefilter: a box holding the obstacle inflated by the margin, widened by a rounding slack; a
    // segment whose bounding box misses it is clear under the rule (for every shape).
    double lox = 0, hix = 0, loy = 0, hiy = 0;
    // Superellipse: the inscribed box (shrunk by the slack: a segment that meets it collides under the rule;
    // in its own axes), 1 / semi-axes of the shape shrunk by the slack, the circumscribed radius, its support
    // table's index, and the cosine and sine of its angle (turned: not the world's axes).
    double ilox = 0, ihix = 0, iloy = 0, ihiy = 0;
    double ia = 1, ib = 1;
    double outer = 0;
    int table = -1;  // -1: the shape needs no support table
    double cs = 1, sn = 0;
    bool turned = false;
    // Wall: half its width. Polygon: +1 when its vertices run counter-clockwise, -1 when clockwise.
    double half = 0;
    double orientation = 1;
};

/// A superellipse's segment in the frame of its bounds (PairBounds.h SuperGeom): the world's when its axes
/// are the world's (the centre is then the obstacle's, so that the arithmetic is the unturned shape's), else
/// its own axes with the centre at 0.
struct SuperLocal {
    SuperGeom g;
    Vec2 a, b;
};
inline SuperLocal superLocal(const Obstacle& o, const ShapePrep& p, const Vec2& a, const Vec2& b) {
    if (!p.turned) return {{o.center, o.semiAxes, o.exponent}, a, b};
    auto own = [&](const Vec2& q) {
        const Vec2 r = q - o.center;
        return Vec2(p.cs * r.x() + p.sn * r.y(), p.cs * r.y() - p.sn * r.x());
    };
    return {{Vec2::Zero(), o.semiAxes, o.exponent}, own(a), own(b)};
}

/// Exact distance - margin of segment [a, b] to a wall (its width folded in) or a polygon.
inline double wallClearance(const Obstacle& o, const ShapePrep& p, const Vec2& a, const Vec2& b,
                            double margin) {
    return segmentSegmentDistance(a, b, o.vertices[0], o.vertices[1]) - p.half - margin;
}
inline double polygonClearance(const Obstacle& o, const ShapePrep& p, const Vec2& a, const Vec2& b,
                               double margin) {
    return segmentPolygonDistance(a, b, o.vertices, p.orientation) - margin;
}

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
            case Shape::Wall:
            case Shape::Polygon:
                return false;
            case Shape::Superellipse:
                return true;
        }
        return false;
    }

    /// The prepared data of o for `margin` (>= 0); `table` is the index of its support table or -1.
    static ShapePrep prepare(const Obstacle& o, double margin, int table) {
        ShapePrep p;
        const Box2 box = extents(o);
        const Vec2 h = 0.5 * (box.hi - box.lo), c = 0.5 * (box.hi + box.lo);
        const double slack = kShapeSlack * (1.0 + std::abs(c.x()) + std::abs(c.y()) + h.x() + h.y() + margin);
        p.lox = box.lo.x() - margin - slack;
        p.hix = box.hi.x() + margin + slack;
        p.loy = box.lo.y() - margin - slack;
        p.hiy = box.hi.y() + margin + slack;
        switch (o.shape) {
            case Shape::Circle:
                break;
            case Shape::Superellipse: {
                // The superellipse contains the box with half-extents h * 2^(-1/e) (its corners are on the
                // curve), in its own axes.
                const Vec2 s = o.semiAxes;
                p.turned = o.angle != 0;
                if (p.turned) sinCos(o.angle, p.sn, p.cs);
                const Vec2 ic = p.turned ? Vec2::Zero() : o.center;
                const double k = std::pow(2.0, -1.0 / o.exponent) * (1.0 - kShapeSlack);
                p.ilox = ic.x() - k * s.x();
                p.ihix = ic.x() + k * s.x();
                p.iloy = ic.y() - k * s.y();
                p.ihiy = ic.y() + k * s.y();
                p.ia = 1.0 / (s.x() * (1.0 - kShapeSlack));
                p.ib = 1.0 / (s.y() * (1.0 - kShapeSlack));
                p.outer = std::hypot(s.x(), s.y());
                p.table = table;
                break;
            }
            case Shape::Wall:
                p.half = 0.5 * o.thickness;
                break;
            case Shape::Polygon:
                p.orientation = signedArea2(o.vertices) < 0 ? -1.0 : 1.0;
                break;
        }
        return p;
    }

    /// The support table of a shape that needs one (in its own axes).
    static void fillTable(const Obstacle& o, SupportTable& h) {
        fillSupport({Vec2::Zero(), o.semiAxes, o.exponent}, h);
    }

    /// The cheap tests after the prefilter: Clear or Blocked when they decide the rule, else Undecided
    /// (blocked() decides). Circles, walls and polygons are decided exactly here; a superellipse is Blocked
    /// when the segment meets it shrunk by the slack (every bound of its chain is then <= 0).
    static Quick quick(const Obstacle& o, const ShapePrep& p, const Vec2& a, const Vec2& b, double margin) {
        switch (o.shape) {
            case Shape::Circle:
                return circleClearance(o, a, b, margin) > 0 ? Quick::Clear : Quick::Blocked;
            case Shape::Superellipse: {
                const SuperLocal l = superLocal(o, p, a, b);
                if (meetsBox(p.ilox, p.ihix, p.iloy, p.ihiy, l.a, l.b)) return Quick::Blocked;
                const double u0 = (l.a.x() - l.g.c.x()) * p.ia, v0 = (l.a.y() - l.g.c.y()) * p.ib;
                return segmentHitsSuperellipse(u0, v0, (l.b.x() - l.a.x()) * p.ia, (l.b.y() - l.a.y()) * p.ib,
                                               o.exponent)
                           ? Quick::Blocked
                           : Quick::Undecided;
            }
            case Shape::Wall:
                return wallClearance(o, p, a, b, margin) > 0 ? Quick::Clear : Quick::Blocked;
            case Shape::Polygon:
                return polygonClearance(o, p, a, b, margin) > 0 ? Quick::Clear : Quick::Blocked;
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
            case Shape::Superellipse: {
                const SuperLocal l = superLocal(o, p, a, b);
                return !(superellipseBound(l.g, p.outer, table, l.a, l.b, margin, 0.0, 0.0).value > 0);
            }
            case Shape::Wall:
                return !(wallClearance(o, p, a, b, margin) > 0);
            case Shape::Polygon:
                return !(polygonClearance(o, p, a, b, margin) > 0);
        }
        return true;
    }

    /// A cheap certified lower bound of distance - margin that orders the pairs of a minimum (exact for
    /// circles, walls and polygons).
    static double rankLower(const Obstacle& o, const ShapePrep& p, const Vec2& a, const Vec2& b,
                            double margin) {
        switch (o.shape) {
            case Shape::Circle:
                return circleClearance(o, a, b, margin);
            case Shape::Superellipse: {
                const SuperLocal l = superLocal(o, p, a, b);
                return segmentBoxDistance(l.a, l.b, l.g.c, l.g.h) - margin;
            }
            case Shape::Wall:
                return wallClearance(o, p, a, b, margin);
            case Shape::Polygon:
                return polygonClearance(o, p, a, b, margin);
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
            case Shape::Wall:
                return exactValue(lower, margin);
            case Shape::Superellipse: {
                const SuperLocal l = superLocal(o, p, a, b);
                const SuperBound sb = exactBound(l.g, p.outer, table, l.a, l.b, margin, want);
                return {sb.value, sb.kind == BoundKind::Exact ? sb.error : kInfinity, sb.kind};
            }
            case Shape::Polygon:
                return {lower, 0.0, BoundKind::Exact};
        }
        return {lower, kInfinity, BoundKind::Above};
    }

    /// The verifier's value: exact when cheap (circles, walls, polygons), else the chain stopped at the first
    /// bound above `want` (Above), a bound above `need` only (Candidate: resolve() later if the minimum needs
    /// it), or the exact bound (need <= want). The decision "> 0" does not depend on need and want.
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
                if (!p.turned) {
                    const double bounds = boundsBoxDistance(a, b, o.center, o.semiAxes) - margin;
                    if (bounds > want) return {bounds, kInfinity, BoundKind::Above};
                }
                return superellipseValue(o, p, table, a, b, margin, need, want);
            }
            case Shape::Wall:
                return exactValue(wallClearance(o, p, a, b, margin), margin);
            case Shape::Polygon:
                return {polygonClearance(o, p, a, b, margin), 0.0, BoundKind::Exact};
        }
        return {-kInfinity, kInfinity, BoundKind::Exact};
    }

    /// An upper bound on the smallest clearance, cheap: true and `value` = a certified upper bound of
    /// distance - margin when the shape has one at that price (circles, walls, polygons: the exact value);
    /// false and `value` = a key that ranks the pair for upper() (smaller = nearer).
    static bool cheapUpper(const Obstacle& o, const ShapePrep& p, const Vec2& a, const Vec2& b, double margin,
                           double& value) {
        switch (o.shape) {
            case Shape::Circle:
                value = segDist(o.center, a, b) - o.radius - margin;
                return true;
            case Shape::Superellipse: {
                const SuperLocal l = superLocal(o, p, a, b);
                value = nearPointBoxDistance(l.a, l.b, l.g.c, l.g.h);
                return false;
            }
            case Shape::Wall:
                value = std::max(wallClearance(o, p, a, b, 0.0), 0.0) - margin;
                return true;
            case Shape::Polygon:
                value = polygonClearance(o, p, a, b, margin);
                return true;
        }
        value = kInfinity;
        return false;
    }

    /// A certified upper bound of distance - margin (the distance to a point of the shape).
    template <class TableFn>
    static double upper(const Obstacle& o, const ShapePrep& p, TableFn&& table, const Vec2& a, const Vec2& b,
                        double margin) {
        switch (o.shape) {
            case Shape::Circle:
                return std::max(segDist(o.center, a, b) - o.radius, 0.0) - margin;
            case Shape::Superellipse: {
                const SuperLocal l = superLocal(o, p, a, b);
                const Vec2 A = l.a - l.g.c, B = l.b - l.g.c;
                double lo;
                const SupportTable& h = table();
                return supportUpper(l.g, h, A, B, bestAxis(h, A, B, lo)) - margin;
            }
            case Shape::Wall:
                return std::max(wallClearance(o, p, a, b, 0.0), 0.0) - margin;
            case Shape::Polygon:
                return polygonClearance(o, p, a, b, margin);
        }
        return kInfinity;
    }

    /// The exact certified lower bound at a Candidate place, its cheap bound `lower` folded in.
    static PairValue resolve(const Obstacle& o, const ShapePrep& p, const Vec2& a, const Vec2& b,
                             double margin, double lower) {
        switch (o.shape) {
            case Shape::Circle: {
                const double d = segDist(o.center, a, b) - o.radius;
                return {d - margin, std::max(d, 0.0) - d, BoundKind::Exact};
            }
            case Shape::Superellipse: {
                const SuperLocal l = superLocal(o, p, a, b);
                const SuperBound sb = resolveBound(l.g, l.a, l.b, margin, lower);
                return {sb.value, sb.error, BoundKind::Exact};
            }
            case Shape::Wall:
                return exactValue(wallClearance(o, p, a, b, margin), margin);
            case Shape::Polygon:
                return {polygonClearance(o, p, a, b, margin), 0.0, BoundKind::Exact};
        }
        return {-kInfinity, kInfinity, BoundKind::Exact};
    }

private:
    static constexpr double kInfinity = std::numeric_limits<double>::infinity();

    // An exact clearance cl = d - margin whose distance d may be negative (a circle's or a wall's, inside):
    // the distance's upper bound is max(d, 0), so the error is max(d, 0) - d.
    static PairValue exactValue(double cl, double margin) {
        return {cl, std::max(cl + margin, 0.0) - (cl + margin), BoundKind::Exact};
    }

    // Out of line so that the circle's path stays small in the verifier's loop.
    template <class TableFn>
    [[gnu::noinline]] static PairValue superellipseValue(const Obstacle& o, const ShapePrep& p,
                                                         TableFn&& table, const Vec2& a, const Vec2& b,
                                                         double margin, double need, double want) {
        const SuperLocal l = superLocal(o, p, a, b);
        const SuperBound sb = superellipseBound(l.g, p.outer, table, l.a, l.b, margin, need, want);
        PairValue v{sb.value, sb.kind == BoundKind::Exact ? sb.error : kInfinity, sb.kind, 0.0};
        if (sb.kind == BoundKind::Candidate)
            v.upper = supportUpper(l.g, table(), l.a - l.g.c, l.b - l.g.c, sb.axis) - margin;
        return v;
    }
};

}  // namespace hppm::detail

#pragma GCC diagnostic pop
