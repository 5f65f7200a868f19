#pragma once
// Obstacles: the implicit functions that create the singularities (paper eqs. 21-23) and the exact geometry
// that the verifier uses. The two are deliberately separate: the field only protects the singular points.
//
// Every shape-dependent operation is one `switch (o.shape)` over Shape with no default (-Wswitch-enum makes a
// missing case a compile error), one table per layer: hppm/model/Shape.h (extents, size, outline, checks,
// edits and editor handles), the implicit function below and the field kernels (hppm/method/Field.cpp),
// the certified distance bounds (hppm/geometry/Shapes.h), the file format (hppm/io/ScenarioJson.cpp).
// docs/shapes.md lists them.

#include <algorithm>
#include <cstddef>
#include <limits>
#include <string>
#include <vector>

#include "hppm/model/Arm.h"

namespace hppm {

enum class Shape {
    Circle,        // |p - c| <= r
    Superellipse,  // |x'/a|^e + |y'/b|^e <= 1 in its own axes, turned by `angle` (a box: a high exponent)
    Wall,          // the points within thickness / 2 of the segment between its two ends (a capsule)
    Polygon,       // a convex polygon (its vertices in order, either orientation)
};

struct Obstacle {
    std::string name;
    Shape shape = Shape::Circle;
    Vec2 center = Vec2::Zero();      // circle, superellipse
    double radius = 1.0;             // circle only, > 0
    Vec2 semiAxes = Vec2(1.0, 1.0);  // superellipse only: a, b > 0
    int exponent = 4;                // superellipse only: even, >= 2 (the paper's 2*eta = 4)
    double repulsion = 0.0;          // the signed P of eq. (23)
    // After repulsion, so that aggregate initialisers of circles and superellipses keep their meaning.
    double angle = 0.0;          // superellipse only: its axes turned counter-clockwise (radians)
    double thickness = 0.0;      // wall only: the full width, >= 0 (0: a segment, as in OMPL's benchmarks)
    std::vector<Vec2> vertices;  // wall: its two ends; polygon: >= 3 vertices of a convex polygon
};

/// One edge of a convex polygon prepared for the field: start v, unit tangent e, unit outward normal n,
/// c = n.v, its length.
struct PolygonEdge {
    double vx, vy, ex, ey, nx, ny, c, len;
};

/// The implicit function of an obstacle inflated by `margin`, prepared for fast evaluation:
/// circle        C(p) = |p - c|^2 - (r + m)^2;
/// superellipse  R(p) = (x'/(a+m))^e + (y'/(b+m))^e - 1, (x', y') = p - c in its axes;
/// wall          C(p) = d(p)^2 - (t/2 + m)^2, d the distance to the segment;
/// polygon       C(p) = (s(p) - m)(s(p) - m + 2 rho), s the exact signed distance to the polygon, rho = its
///               circumradius about the vertex centroid + m (so that a regular polygon's C is close to its
///               circumcircle's). docs/shapes.md has the properties (zero set exact, C^1 outside).
/// Negative inside, zero on the boundary, positive outside (a wall of zero width and margin is >= 0: its
/// zero set is the segment).
struct ImplicitObstacle {
    Shape shape = Shape::Circle;
    double cx = 0, cy = 0;  // circle, superellipse: the centre; wall: its first end
    double r2 = 1;          // circle: (r + m)^2; wall: (t/2 + m)^2
    double ia = 1, ib = 1;  // superellipse: 1/(a + m), 1/(b + m)
    double cs = 1, sn = 0;  // superellipse: cos and sin of its angle
    int e = 4;
    double P = 0;
    double dx = 0, dy = 0, il2 = 0;  // wall: second end - first end, 1 / its squared length
    double m = 0, rho = 1;           // polygon: the margin and the scale rho
    std::vector<PolygonEdge> edges;  // polygon: counter-clockwise

    static ImplicitObstacle from(const Obstacle& o, double margin);

    /// A superellipse whose axes are turned (cs, sn not exactly 1, 0).
    bool rotated() const { return cs != 1.0 || sn != 0.0; }

    /// Value at (x, y).
    double value(double x, double y) const {
        double gx, gy;
        switch (shape) {
            case Shape::Circle: {
                const double ux = x - cx, uy = y - cy;
                return ux * ux + uy * uy - r2;
            }
            case Shape::Superellipse: {
                const double ux = x - cx, uy = y - cy;
                if (!rotated()) return ipow(ux * ia, e) + ipow(uy * ib, e) - 1.0;
                return ipow((cs * ux + sn * uy) * ia, e) + ipow((cs * uy - sn * ux) * ib, e) - 1.0;
            }
            case Shape::Wall:
                return wallValueGrad(x, y, gx, gy);
            case Shape::Polygon:
                return polygonValueGrad(x, y, gx, gy);
        }
        return 0;
    }
    /// Value at (x, y) and its gradient (gx, gy).
    double valueGrad(double x, double y, double& gx, double& gy) const {
        switch (shape) {
            case Shape::Circle: {
                const double ux = x - cx, uy = y - cy;
                gx = 2 * ux;
                gy = 2 * uy;
                return ux * ux + uy * uy - r2;
            }
            case Shape::Superellipse: {
                const double ux = x - cx, uy = y - cy;
                if (!rotated()) {
                    const double u = ux * ia, v = uy * ib;
                    const double ue1 = ipow(u, e - 1), ve1 = ipow(v, e - 1);
                    gx = e * ue1 * ia;
                    gy = e * ve1 * ib;
                    return ue1 * u + ve1 * v - 1.0;
                }
                const double u = (cs * ux + sn * uy) * ia, v = (cs * uy - sn * ux) * ib;
                const double gu = e * ipow(u, e - 1) * ia, gv = e * ipow(v, e - 1) * ib;
                gx = cs * gu - sn * gv;
                gy = sn * gu + cs * gv;
                return ipow(u, e) + ipow(v, e) - 1.0;
            }
            case Shape::Wall:
                return wallValueGrad(x, y, gx, gy);
            case Shape::Polygon:
                return polygonValueGrad(x, y, gx, gy);
        }
        gx = gy = 0;
        return 0;
    }
    /// The wall's C and gradient 2 (p - q), q the nearest point of the segment.
    double wallValueGrad(double x, double y, double& gx, double& gy) const {
        const double ux = x - cx, uy = y - cy;
        double t = (ux * dx + uy * dy) * il2;
        t = t < 0 ? 0.0 : (t > 1 ? 1.0 : t);
        const double qx = ux - t * dx, qy = uy - t * dy;
        gx = 2 * qx;
        gy = 2 * qy;
        return qx * qx + qy * qy - r2;
    }
    /// The polygon's C and gradient (Obstacle.cpp).
    double polygonValueGrad(double x, double y, double& gx, double& gy) const;

    static double ipow(double x, int n) {
        double r = 1;
        for (int i = 0; i < n; ++i) r *= x;
        return r;
    }
};

/// Euclidean distance between a segment [a, b] and an obstacle (not inflated).
/// `lower` is a certified lower bound (<= 0 when they intersect); `upper` a certified upper bound
/// (0 when they intersect). For circles, walls and polygons both are exact; for superellipses `lower` comes
/// from the best separating axis found and `upper` from the matching support point, so upper - lower is the
/// error bound.
struct SegmentDistance {
    double lower = 0;
    double upper = 0;
    bool intersects = false;
};
SegmentDistance segmentDistance(const Obstacle& o, const Vec2& a, const Vec2& b);

/// Distance from point p to segment [a, b].
inline double pointSegmentDistance(const Vec2& p, const Vec2& a, const Vec2& b) {
    const Vec2 ab = b - a;
    const double len2 = ab.squaredNorm();
    double t = len2 > 0 ? (p - a).dot(ab) / len2 : 0.0;
    t = std::clamp(t, 0.0, 1.0);
    return (a + t * ab - p).norm();
}

/// Distance between segments [a, b] and [c, d] (exact; 0 when they cross).
inline double segmentSegmentDistance(const Vec2& a, const Vec2& b, const Vec2& c, const Vec2& d) {
    auto cross = [](const Vec2& u, const Vec2& v) { return u.x() * v.y() - u.y() * v.x(); };
    const double o1 = cross(b - a, c - a), o2 = cross(b - a, d - a);
    const double o3 = cross(d - c, a - c), o4 = cross(d - c, b - c);
    // A proper crossing; in touching and collinear cases an end is within rounding of the other segment.
    if (((o1 > 0 && o2 < 0) || (o1 < 0 && o2 > 0)) && ((o3 > 0 && o4 < 0) || (o3 < 0 && o4 > 0))) return 0.0;
    const double ab = std::min(pointSegmentDistance(a, c, d), pointSegmentDistance(b, c, d));
    return std::min(ab, std::min(pointSegmentDistance(c, a, b), pointSegmentDistance(d, a, b)));
}

/// The distance from segment [a, b] to the convex polygon `poly` (exact, 0 when they meet); `orientation` is
/// +1 when its vertices run counter-clockwise, -1 when clockwise.
inline double segmentPolygonDistance(const Vec2& a, const Vec2& b, const std::vector<Vec2>& poly,
                                     double orientation) {
    const std::size_t n = poly.size();
    auto inside = [&](const Vec2& p) {
        for (std::size_t i = 0; i < n; ++i) {
            const Vec2 e = poly[i + 1 == n ? 0 : i + 1] - poly[i], r = p - poly[i];
            if (orientation * (e.x() * r.y() - e.y() * r.x()) < 0) return false;
        }
        return n >= 3;
    };
    if (inside(a) || inside(b)) return 0.0;
    double best = std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < n; ++i)
        best = std::min(best, segmentSegmentDistance(a, b, poly[i], poly[i + 1 == n ? 0 : i + 1]));
    return best;
}

/// segmentDistance for the superellipse |x/a|^e + |y/b|^e <= 1 at the origin of its own axes, the segment
/// [A, B] given in those axes.
SegmentDistance superellipseSegmentDistance(const Vec2& semiAxes, int exponent, const Vec2& A, const Vec2& B);

/// Vertices of a polygon in counter-clockwise order (reversed when they are clockwise).
std::vector<Vec2> counterClockwise(const std::vector<Vec2>& vertices);

/// Twice the signed area of a polygon (> 0: counter-clockwise).
double signedArea2(const std::vector<Vec2>& vertices);

}  // namespace hppm
