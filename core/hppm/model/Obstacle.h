#pragma once
// Obstacles: the implicit functions that create the singularities (paper eqs. 21-22) and the exact geometry
// that the verifier uses. The two are deliberately separate: the field only protects the singular points.

#include <string>

#include "hppm/model/Arm.h"

namespace hppm {

enum class Shape { Circle, Superellipse };

struct Obstacle {
    std::string name;
    Shape shape = Shape::Circle;
    Vec2 center = Vec2::Zero();
    double radius = 1.0;             // circle only, > 0
    Vec2 semiAxes = Vec2(1.0, 1.0);  // superellipse only: a, b > 0
    int exponent = 4;                // superellipse only: even, >= 2 (the paper's 2*eta = 4)
    double repulsion = 0.0;          // the signed P of eq. (23)
};

/// The implicit function of an obstacle inflated by `margin`, prepared for fast evaluation:
/// circle  C(p) = |p - c|^2 - (r + m)^2;  superellipse  R(p) = ((x-xc)/(a+m))^e + ((y-yc)/(b+m))^e - 1.
/// Negative inside, zero on the boundary, positive outside.
struct ImplicitObstacle {
    Shape shape = Shape::Circle;
    double cx = 0, cy = 0;
    double r2 = 1;          // circle: (r + m)^2
    double ia = 1, ib = 1;  // superellipse: 1/(a + m), 1/(b + m)
    int e = 4;
    double P = 0;

    static ImplicitObstacle from(const Obstacle& o, double margin);

    /// Value at (x, y).
    double value(double x, double y) const {
        const double dx = x - cx, dy = y - cy;
        if (shape == Shape::Circle) return dx * dx + dy * dy - r2;
        return ipow(dx * ia, e) + ipow(dy * ib, e) - 1.0;
    }
    /// Value at (x, y) and its gradient (gx, gy).
    double valueGrad(double x, double y, double& gx, double& gy) const {
        const double dx = x - cx, dy = y - cy;
        if (shape == Shape::Circle) {
            gx = 2 * dx;
            gy = 2 * dy;
            return dx * dx + dy * dy - r2;
        }
        const double u = dx * ia, v = dy * ib;
        const double ue1 = ipow(u, e - 1), ve1 = ipow(v, e - 1);
        gx = e * ue1 * ia;
        gy = e * ve1 * ib;
        return ue1 * u + ve1 * v - 1.0;
    }
    static double ipow(double x, int n) {
        double r = 1;
        for (int i = 0; i < n; ++i) r *= x;
        return r;
    }
};

/// Euclidean distance between a segment [a, b] and an obstacle (not inflated).
/// `lower` is a certified lower bound (<= 0 when they intersect); `upper` a certified upper bound
/// (0 when they intersect). For circles both are exact; for superellipses `lower` comes from the best
/// separating axis found and `upper` from the matching support point, so upper - lower is the error bound.
struct SegmentDistance {
    double lower = 0;
    double upper = 0;
    bool intersects = false;
};
SegmentDistance segmentDistance(const Obstacle& o, const Vec2& a, const Vec2& b);

/// Distance from point p to segment [a, b].
double pointSegmentDistance(const Vec2& p, const Vec2& a, const Vec2& b);

/// Axis-aligned bounding box half-extents of the obstacle (not inflated).
Vec2 halfExtents(const Obstacle& o);

}  // namespace hppm
