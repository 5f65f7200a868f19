#pragma once
// Certified clearance bounds of one link segment against one obstacle: the arithmetic that the collision
// rule (ObstacleConstraint, through Shapes.h) and the exact verifier (Verifier.cpp) share, so that both
// decide every pair with the very same floating-point operations. Internal to hppm::core.
//
// The rule: a pair is clear iff some certified lower bound of (distance - margin) is > 0. For a circle the
// bound is the exact distance. For a superellipse it is the largest of a chain of bounds, cheapest first
// (box of the segment, circumscribed circle, box, 16 then 64 separating axes, a refined axis, and finally
// the sampled-and-refined separating axis of segmentDistance); the chain stops as soon as one is above the
// threshold its caller needs, so the decision "> 0" does not depend on the threshold.

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>

#include "hppm/model/Numeric.h"
#include "hppm/model/Obstacle.h"
#include "hppm/model/SinCos.h"

namespace hppm::detail {

// pointSegmentDistance (Obstacle.h, inline): the innermost call.
inline double segDist(const Vec2& p, const Vec2& a, const Vec2& b) {
    return pointSegmentDistance(p, a, b);
}

/// A superellipse in the frame its bounds are computed in: centre c (the obstacle's centre when its axes are
/// the world's; 0 when the segment has been turned into the shape's own axes), semi-axes h, exponent e.
struct SuperGeom {
    Vec2 c;
    Vec2 h;
    int e;
};

/// Exact clearance (distance - margin) of segment [a, b] to a circle.
inline double circleClearance(const Obstacle& o, const Vec2& a, const Vec2& b, double margin) {
    const double d = segDist(o.center, a, b) - o.radius;
    return d - margin;
}

// Lower bound on the distance from segment [a, b] to the axis-aligned box |x - c| <= h (0 if they meet).
inline double segmentBoxDistance(const Vec2& a, const Vec2& b, const Vec2& c, const Vec2& h) {
    // Liang-Barsky clip: does the segment enter the box?
    Vec2 d = b - a;
    double t0 = 0, t1 = 1;
    bool hits = true;
    for (int i = 0; i < 2 && hits; ++i) {
        const double lo = c[i] - h[i] - a[i], hi = c[i] + h[i] - a[i];
        if (d[i] == 0) {
            if (lo > 0 || hi < 0) hits = false;
        } else {
            double ta = lo / d[i], tb = hi / d[i];
            if (ta > tb) std::swap(ta, tb);
            t0 = std::max(t0, ta);
            t1 = std::min(t1, tb);
            if (t0 > t1) hits = false;
        }
    }
    if (hits) return 0.0;
    auto pointBox = [&](const Vec2& p) {
        const double dx = std::max(std::abs(p.x() - c.x()) - h.x(), 0.0);
        const double dy = std::max(std::abs(p.y() - c.y()) - h.y(), 0.0);
        return std::sqrt(dx * dx + dy * dy);  // coordinates are bounded (Limits): no overflow, no hypot
    };
    double best = std::min(pointBox(a), pointBox(b));
    for (int sx = -1; sx <= 1; sx += 2) {
        for (int sy = -1; sy <= 1; sy += 2) {
            best = std::min(best, segDist(c + Vec2(sx * h.x(), sy * h.y()), a, b));
        }
    }
    return best;
}

// Distance between the bounding box of segment [a, b] and the box |x - c| <= h: a lower bound on the
// segment-box distance in a dozen operations (the segment lies in its bounding box).
inline double boundsBoxDistance(const Vec2& a, const Vec2& b, const Vec2& c, const Vec2& h) {
    const double dx =
        std::max({std::min(a.x(), b.x()) - (c.x() + h.x()), (c.x() - h.x()) - std::max(a.x(), b.x()), 0.0});
    const double dy =
        std::max({std::min(a.y(), b.y()) - (c.y() + h.y()), (c.y() - h.y()) - std::max(a.y(), b.y()), 0.0});
    return std::sqrt(dx * dx + dy * dy);
}

// Separating axes for superellipses: K unit normals n_k = (cos, sin)(2 pi k / K), built from the first
// quadrant by reflection so that the four mirror images of an axis share one support value of a shape that is
// symmetric about its own axes. For a segment [A, B] relative to the centre, max_k (min(n_k.A, n_k.B) - h_k)
// is a lower bound on the distance (h_k the support value along n_k).
constexpr int kAxes = 64;
constexpr int kQuarter = kAxes / 4;
struct Axes {
    std::array<double, kAxes> nx{}, ny{};
    std::array<double, kQuarter + 1> qx{}, qy{};  // the first quadrant's normals, both components >= 0
    std::array<int, kAxes> mirror{};              // the first-quadrant axis with the same |nx|, |ny|
};
inline const Axes& axes() {
    static const Axes a = [] {
        Axes r;
        for (int k = 0; k <= kQuarter; ++k) {
            const double th = 2 * std::numbers::pi * k / kAxes;
            r.qx[static_cast<size_t>(k)] = k == kQuarter ? 0.0 : std::cos(th);
            r.qy[static_cast<size_t>(k)] = k == 0 ? 0.0 : std::sin(th);
        }
        for (int k = 0; k < kAxes; ++k) {
            const int quadrant = k / kQuarter, o = k % kQuarter;
            const int base = quadrant % 2 == 0 ? o : kQuarter - o;
            const auto b = static_cast<size_t>(base);
            const double sx = quadrant == 1 || quadrant == 2 ? -1.0 : 1.0;
            const double sy = quadrant >= 2 ? -1.0 : 1.0;
            r.nx[static_cast<size_t>(k)] = sx * r.qx[b];
            r.ny[static_cast<size_t>(k)] = sy * r.qy[b];
            r.mirror[static_cast<size_t>(k)] = base;
        }
        return r;
    }();
    return a;
}

inline double superSupport(double a, double b, double q, double nx, double ny) {
    const double mx = std::abs(a * nx), my = std::abs(b * ny);
    const double m = std::max(mx, my);
    return m * std::pow(std::pow(mx / m, q) + std::pow(my / m, q), 1.0 / q);
}

/// Support values of superellipse g along every axis (of its own frame).
using SupportTable = std::array<double, kAxes>;
inline void fillSupport(const SuperGeom& g, SupportTable& h) {
    const double a = g.h.x(), b = g.h.y(), q = g.e / (g.e - 1.0);
    const Axes& ax = axes();
    std::array<double, kQuarter + 1> hq{};
    for (size_t k = 0; k <= static_cast<size_t>(kQuarter); ++k)
        hq[k] = superSupport(a, b, q, ax.qx[k], ax.qy[k]);
    for (size_t k = 0; k < static_cast<size_t>(kAxes); ++k) h[k] = hq[static_cast<size_t>(ax.mirror[k])];
}

inline double axisGap(const SupportTable& h, const Vec2& A, const Vec2& B, size_t k) {
    const Axes& ax = axes();
    return std::min(ax.nx[k] * A.x() + ax.ny[k] * A.y(), ax.nx[k] * B.x() + ax.ny[k] * B.y()) - h[k];
}

// The axis with the largest gap between segment [A, B] (relative to the centre) and the superellipse of
// table h; lo gets that gap (a lower bound on the distance).
inline size_t bestAxis(const SupportTable& h, const Vec2& A, const Vec2& B, double& lo) {
    size_t arg = 0;
    lo = -std::numeric_limits<double>::infinity();
    for (size_t k = 0; k < static_cast<size_t>(kAxes); ++k) {
        const double g = axisGap(h, A, B, k);
        if (g > lo) {
            lo = g;
            arg = k;
        }
    }
    return arg;
}

// The largest gap between segment [A, B] (relative to the centre) and superellipse g over the axes within
// one table step of `axis` (golden-section search; every axis's gap is a lower bound on the distance).
inline double refinedGap(const SuperGeom& g, const Vec2& A, const Vec2& B, size_t axis) {
    const double a = g.h.x(), b = g.h.y(), q = g.e / (g.e - 1.0);
    auto gap = [&](double th) {
        double s, c;
        sinCos(th, s, c);
        return std::min(c * A.x() + s * A.y(), c * B.x() + s * B.y()) - superSupport(a, b, q, c, s);
    };
    constexpr double kStep = 2 * std::numbers::pi / kAxes;
    const double centre = kStep * static_cast<double>(axis);
    const GoldenProbes gp = goldenSectionMax(gap, centre - kStep, centre + kStep, 24);
    return std::max(gp.f1, gp.f2);
}

// Distance from segment [A, B] (relative to the centre) to the support point of superellipse g along
// `axis`: a point of the shape, so an upper bound on the distance.
inline double supportUpper(const SuperGeom& g, const SupportTable& h, const Vec2& A, const Vec2& B,
                           size_t axis) {
    const Axes& ax = axes();
    const double q = g.e / (g.e - 1.0);
    const double mx = g.h.x() * ax.nx[axis], my = g.h.y() * ax.ny[axis];
    const Vec2 sp(g.h.x() * std::copysign(std::pow(std::abs(mx) / h[axis], q - 1), mx),
                  g.h.y() * std::copysign(std::pow(std::abs(my) / h[axis], q - 1), my));
    return segDist(sp, A, B);
}

/// The exact bound `cl` with a cheap certified bound `lo` folded in when that decides the rule (lo > 0); a
/// collision keeps its exact (most negative, most telling) value.
inline double fold(double cl, double lo) {
    return lo > 0 ? std::max(cl, lo) : cl;
}

/// What superellipseBound computed.
enum class BoundKind {
    Above,      // a cheap bound above `want`: clear, nothing more is needed
    Candidate,  // a cheap bound above `need` but not `want` (never when need == want)
    Exact,      // the exact certified lower bound (segmentDistance), the cheap ones folded in
};
struct SuperBound {
    double value = 0;  // a certified lower bound of distance - margin
    double error = 0;  // Exact: upper - lower bound of the distance
    BoundKind kind = BoundKind::Above;
    size_t axis = 0;  // Candidate: the best table axis (for supportUpper)
};

/// The superellipse chain for segment [a, b] against superellipse g (outer = hypot of its semi-axes; table()
/// returns its support table, called only when the axes are needed): stops at the first bound above `want`;
/// the exact bound is computed unless some bound is above `need` (need = inf: always, unless above want).
/// The pair is clear iff the returned value is > 0, for any need, want >= 0: a bound above 0 either ends the
/// chain or is folded into every value computed after it, so the decision does not depend on them.
template <class TableFn>
SuperBound superellipseBound(const SuperGeom& g, double outer, TableFn&& table, const Vec2& a, const Vec2& b,
                             double margin, double need, double want) {
    const double bounds = boundsBoxDistance(a, b, g.c, g.h) - margin;
    if (bounds > want) return {bounds, 0, BoundKind::Above, 0};
    const double circle = segDist(g.c, a, b) - outer - margin;
    if (circle > want) return {circle, 0, BoundKind::Above, 0};
    const double box = segmentBoxDistance(a, b, g.c, g.h) - margin;
    if (box > want) return {box, 0, BoundKind::Above, 0};
    const double cheap = std::max({bounds, circle, box});
    const Vec2 A = a - g.c, B = b - g.c;
    const SupportTable& h = table();
    // Every fourth axis first: the maximum over any set of axes is a lower bound, and usually this one
    // already decides.
    double lo = -std::numeric_limits<double>::infinity();
    for (size_t k = 0; k < static_cast<size_t>(kAxes); k += 4) lo = std::max(lo, axisGap(h, A, B, k));
    if (std::max(lo - margin, box) > want) return {std::max(lo - margin, box), 0, BoundKind::Above, 0};
    const size_t arg = bestAxis(h, A, B, lo);
    lo = std::max(lo - margin, cheap);
    if (lo > want) return {lo, 0, BoundKind::Above, 0};
    // Before an exact distance, a golden-section refinement of the best axis: near a superellipse's corner
    // the table can be 30 % below the distance, and this often settles it for a tenth of the cost.
    if (lo <= need) lo = std::max(lo, refinedGap(g, A, B, arg) - margin);
    if (lo > want) return {lo, 0, BoundKind::Above, 0};
    if (lo > need) return {lo, 0, BoundKind::Candidate, arg};
    const SegmentDistance d = superellipseSegmentDistance(g.h, g.e, A, B);
    const double cl = d.intersects ? std::min(d.lower, 0.0) - margin : d.lower - margin;
    return {fold(cl, lo), d.upper - d.lower, BoundKind::Exact, arg};
}

/// The exact certified lower bound of a candidate place (what superellipseBound with need = -inf returns):
/// `lower` is the candidate's cheap bound, folded in so that the decision does not depend on the path taken.
inline SuperBound resolveBound(const SuperGeom& g, const Vec2& a, const Vec2& b, double margin,
                               double lower) {
    const SegmentDistance d = superellipseSegmentDistance(g.h, g.e, a - g.c, b - g.c);
    const double cl = d.intersects ? std::min(d.lower, 0.0) - margin : d.lower - margin;
    return {fold(cl, lower), d.upper - d.lower, BoundKind::Exact, 0};
}

/// The value for a minimum (configurationClearance): the exact bound first, as the minimum needs it anyway;
/// Above (and the cheap bound) when a box or circle bound is already above `want`. Its sign is the rule's:
/// the separating-axis bounds of the chain could only lift it above 0 when it is within rounding of 0
/// (segmentDistance's lower bound is the maximum over the same 64 axes, each local maximum refined further
/// than refinedGap refines one, so the axis bounds exceed it by rounding at most), and they are folded in
/// exactly then: value > 0 iff some bound of superellipseBound's chain is > 0.
template <class TableFn>
SuperBound exactBound(const SuperGeom& g, double outer, TableFn&& table, const Vec2& a, const Vec2& b,
                      double margin, double want) {
    const double bounds = boundsBoxDistance(a, b, g.c, g.h) - margin;
    if (bounds > want) return {bounds, 0, BoundKind::Above, 0};
    const double circle = segDist(g.c, a, b) - outer - margin;
    if (circle > want) return {circle, 0, BoundKind::Above, 0};
    const double box = segmentBoxDistance(a, b, g.c, g.h) - margin;
    if (box > want) return {box, 0, BoundKind::Above, 0};
    const Vec2 A = a - g.c, B = b - g.c;
    const SegmentDistance d = superellipseSegmentDistance(g.h, g.e, A, B);
    const double cl = d.intersects ? std::min(d.lower, 0.0) - margin : d.lower - margin;
    const double value = fold(cl, std::max({bounds, circle, box}));
    // Rounding of the bounds is about 1e-16 of these magnitudes; 1e-9 of them is far outside it.
    const double tol =
        1e-9 * (1.0 + A.lpNorm<Eigen::Infinity>() + B.lpNorm<Eigen::Infinity>() + outer + margin);
    if (value > 0 || cl < -tol) return {value, d.upper - d.lower, BoundKind::Exact, 0};
    double lo;
    const size_t arg = bestAxis(table(), A, B, lo);
    const double axes = std::max(lo, refinedGap(g, A, B, arg)) - margin;
    return {fold(value, axes), d.upper - d.lower, BoundKind::Exact, arg};
}

}  // namespace hppm::detail
