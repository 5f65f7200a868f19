#include "hppm/model/Obstacle.h"

// A table of shape operations (hppm/model/Shape.h): a switch that misses a shape is an error, default or not.
#pragma GCC diagnostic error "-Wswitch-enum"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>

#include "hppm/model/Numeric.h"
#include "hppm/model/SinCos.h"

namespace hppm {

ImplicitObstacle ImplicitObstacle::from(const Obstacle& o, double margin) {
    ImplicitObstacle r;
    r.shape = o.shape;
    r.cx = o.center.x();
    r.cy = o.center.y();
    r.P = o.repulsion;
    switch (o.shape) {
        case Shape::Circle:
            r.r2 = (o.radius + margin) * (o.radius + margin);
            break;
        case Shape::Superellipse:
            r.ia = 1.0 / (o.semiAxes.x() + margin);
            r.ib = 1.0 / (o.semiAxes.y() + margin);
            r.e = o.exponent;
            if (o.angle != 0) sinCos(o.angle, r.sn, r.cs);
            break;
        case Shape::Wall: {
            const Vec2 a = o.vertices.size() > 0 ? o.vertices[0] : Vec2::Zero();
            const Vec2 b = o.vertices.size() > 1 ? o.vertices[1] : a;
            const double R = 0.5 * o.thickness + margin;
            r.cx = a.x();
            r.cy = a.y();
            r.dx = b.x() - a.x();
            r.dy = b.y() - a.y();
            const double l2 = r.dx * r.dx + r.dy * r.dy;
            r.il2 = l2 > 0 ? 1.0 / l2 : 0.0;
            r.r2 = R * R;
            break;
        }
        case Shape::Polygon: {
            const std::vector<Vec2> v = counterClockwise(o.vertices);
            const size_t n = v.size();
            Vec2 centroid = Vec2::Zero();
            for (const Vec2& p : v) centroid += p;
            if (n > 0) centroid /= static_cast<double>(n);
            double circum = 0;
            for (const Vec2& p : v) circum = std::max(circum, (p - centroid).norm());
            r.cx = centroid.x();
            r.cy = centroid.y();
            r.m = margin;
            r.rho = circum + margin;
            r.edges.reserve(n);
            for (size_t i = 0; i < n; ++i) {
                const Vec2 p = v[i], q = v[(i + 1) % n];
                const double len = (q - p).norm();
                if (!(len > 0)) continue;  // validation rejects coincident vertices
                const Vec2 e = (q - p) / len;
                const Vec2 nn(e.y(), -e.x());  // outward for a counter-clockwise polygon
                r.edges.push_back({p.x(), p.y(), e.x(), e.y(), nn.x(), nn.y(), nn.dot(p), len});
            }
            break;
        }
    }
    return r;
}

// s = max over edges of the signed distance to the edge's line (exact inside a convex polygon); outside, the
// nearest point of the polygon lies on that edge (the edge of largest s is adjacent to the nearest feature),
// so the exact distance is the one to that edge's segment.
double ImplicitObstacle::polygonValueGrad(double x, double y, double& gx, double& gy) const {
    if (edges.empty()) {
        gx = gy = 0;
        return 1;
    }
    const PolygonEdge* best = edges.data();
    double s = best->nx * x + best->ny * y - best->c;
    for (size_t i = 1; i < edges.size(); ++i) {
        const PolygonEdge& g = edges[i];
        const double si = g.nx * x + g.ny * y - g.c;
        if (si > s) {
            s = si;
            best = &g;
        }
    }
    const double t = best->ex * (x - best->vx) + best->ey * (y - best->vy);
    const double ex = std::min(t, 0.0) + std::max(t - best->len, 0.0);
    const double d = ex == 0 ? s : std::copysign(std::sqrt(s * s + ex * ex), s);
    const double dm = d - m;
    // grad s = (s n + ex e) / d (outside: (p - q) / |p - q|; inside and on edges: n).
    const double k = 2 * (dm + rho);
    if (ex == 0 || d == 0) {
        gx = k * best->nx;
        gy = k * best->ny;
    } else {
        const double id = 1.0 / d;
        gx = k * (s * best->nx + ex * best->ex) * id;
        gy = k * (s * best->ny + ex * best->ey) * id;
    }
    return dm * (dm + 2 * rho);
}

double signedArea2(const std::vector<Vec2>& v) {
    double s = 0;
    for (size_t i = 0, n = v.size(); i < n; ++i) {
        const Vec2& p = v[i];
        const Vec2& q = v[(i + 1) % n];
        s += p.x() * q.y() - p.y() * q.x();
    }
    return s;
}

std::vector<Vec2> counterClockwise(const std::vector<Vec2>& vertices) {
    std::vector<Vec2> v = vertices;
    if (signedArea2(v) < 0) std::reverse(v.begin(), v.end());
    return v;
}

namespace {

// Superellipse |x/a|^e + |y/b|^e <= 1 centred at the origin. Its support function is the dual (q) norm of
// (a nx, b ny) with 1/e + 1/q = 1.
struct SuperellipseGeom {
    double a, b, e, q;
    double support(double nx, double ny) const {
        const double mx = std::abs(a * nx), my = std::abs(b * ny);
        const double m = std::max(mx, my);
        if (m == 0) return 0;
        const double x = mx / m, y = my / m;
        if (e == 4) {
            // q = 4/3 (the paper's exponent): t^(4/3) = t cbrt(t) and s^(3/4) = sqrt(s) sqrt(sqrt(s)), a few
            // times cheaper than pow, which was half of the verifier's time in exact superellipse distances.
            const double sum = x * std::cbrt(x) + y * std::cbrt(y), root = std::sqrt(sum);
            return m * (root * std::sqrt(root));
        }
        return m * std::pow(std::pow(x, q) + std::pow(y, q), 1.0 / q);
    }
    Vec2 supportPoint(double nx, double ny) const {
        const double mx = a * nx, my = b * ny;
        const double h = support(nx, ny);
        if (h == 0) return Vec2::Zero();
        // u_i = sign(m_i) |m_i / h|^(q-1) maximises m.u over the unit e-ball.
        const double ux = std::copysign(std::pow(std::abs(mx) / h, q - 1), mx);
        const double uy = std::copysign(std::pow(std::abs(my) / h, q - 1), my);
        return Vec2(a * ux, b * uy);
    }
    double implicit(const Vec2& p) const {
        return std::pow(std::abs(p.x()) / a, e) + std::pow(std::abs(p.y()) / b, e) - 1.0;
    }
};

// Gap along direction theta between segment [A, B] and the shape (both relative to the shape's centre).
double gap(const SuperellipseGeom& g, const Vec2& A, const Vec2& B, double theta) {
    double ny, nx;
    sinCos(theta, ny, nx);
    return std::min(nx * A.x() + ny * A.y(), nx * B.x() + ny * B.y()) - g.support(nx, ny);
}

SegmentDistance exact(double v) {
    SegmentDistance d;
    d.lower = v;
    d.upper = std::max(v, 0.0);
    d.intersects = v <= 0;
    return d;
}

}  // namespace

SegmentDistance segmentDistance(const Obstacle& o, const Vec2& a, const Vec2& b) {
    switch (o.shape) {
        case Shape::Circle:
            return exact(pointSegmentDistance(o.center, a, b) - o.radius);
        case Shape::Superellipse: {
            if (o.angle == 0)
                return superellipseSegmentDistance(o.semiAxes, o.exponent, a - o.center, b - o.center);
            // Its own axes: the distance is invariant under the rotation.
            double s, c;
            sinCos(o.angle, s, c);
            const auto local = [&](const Vec2& p) {
                const Vec2 r = p - o.center;
                return Vec2(c * r.x() + s * r.y(), c * r.y() - s * r.x());
            };
            return superellipseSegmentDistance(o.semiAxes, o.exponent, local(a), local(b));
        }
        case Shape::Wall: {
            if (o.vertices.size() != 2) return exact(-std::numeric_limits<double>::infinity());
            return exact(segmentSegmentDistance(a, b, o.vertices[0], o.vertices[1]) - 0.5 * o.thickness);
        }
        case Shape::Polygon:
            return exact(segmentPolygonDistance(a, b, o.vertices, signedArea2(o.vertices) < 0 ? -1.0 : 1.0));
    }
    return exact(-std::numeric_limits<double>::infinity());
}

SegmentDistance superellipseSegmentDistance(const Vec2& semiAxes, int exponent, const Vec2& A,
                                            const Vec2& B) {
    SegmentDistance d;
    const SuperellipseGeom g{semiAxes.x(), semiAxes.y(), static_cast<double>(exponent),
                             static_cast<double>(exponent) / (exponent - 1.0)};

    // The distance is the largest separation over all axes (convex sets). The gap is continuous but not
    // unimodal in the angle: sample, then refine the best samples by golden-section search.
    constexpr int kSamples = 64;
    constexpr double kTwoPi = 2 * std::numbers::pi;
    std::array<double, kSamples> vals{};
    for (int i = 0; i < kSamples; ++i) vals[static_cast<size_t>(i)] = gap(g, A, B, kTwoPi * i / kSamples);
    double bestVal = -1e300, bestTheta = 0;
    for (int i = 0; i < kSamples; ++i) {
        const double v = vals[static_cast<size_t>(i)];
        const double prev = vals[static_cast<size_t>((i + kSamples - 1) % kSamples)];
        const double next = vals[static_cast<size_t>((i + 1) % kSamples)];
        if (v < prev || v < next) continue;  // refine local maxima only
        // 36 steps shrink the bracket (2 samples wide, 0.2 rad) to 6e-9 rad; the gap is smooth at its
        // maximum, so what is left is below 1e-16.
        const auto [x1, f1, x2, f2] =
            goldenSectionMax([&](double th) { return gap(g, A, B, th); }, kTwoPi * (i - 1) / kSamples,
                             kTwoPi * (i + 1) / kSamples, 36);
        const double th = f1 > f2 ? x1 : x2;
        const double v2 = std::max({f1, f2, v});
        if (v2 > bestVal) {
            bestVal = v2;
            bestTheta = v2 == v ? kTwoPi * i / kSamples : th;
        }
    }
    const Vec2 sp = g.supportPoint(std::cos(bestTheta), std::sin(bestTheta));
    d.lower = bestVal;
    d.upper = pointSegmentDistance(sp, A, B);

    if (d.lower <= 0) {
        // No separating axis found: decide intersection exactly. The implicit function is convex, so its
        // restriction to the segment is convex in t; golden-section search finds its minimum.
        auto F = [&](double t) { return g.implicit(A + t * (B - A)); };
        // Minimise F as the maximum of -F, stopping once a probe is inside (F <= 0).
        const GoldenProbes gp = goldenSectionMax([&](double t) { return -F(t); }, 0.0, 1.0, 80,
                                                 [](double g1, double g2) { return std::max(g1, g2) < 0; });
        const double f1 = -gp.f1, f2 = -gp.f2;
        const double fmin = std::min({f1, f2, F(0.0), F(1.0)});
        d.intersects = fmin <= 0;
        if (d.intersects) {
            d.upper = 0;
        } else {
            d.lower = std::max(d.lower, 0.0);  // disjoint is certified by the convex minimum
        }
    }
    return d;
}

}  // namespace hppm
