#include "hppm/model/Obstacle.h"

#include <algorithm>
#include <array>
#include <cmath>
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
    if (o.shape == Shape::Circle) {
        r.r2 = (o.radius + margin) * (o.radius + margin);
    } else {
        r.ia = 1.0 / (o.semiAxes.x() + margin);
        r.ib = 1.0 / (o.semiAxes.y() + margin);
        r.e = o.exponent;
    }
    return r;
}

double pointSegmentDistance(const Vec2& p, const Vec2& a, const Vec2& b) {
    const Vec2 ab = b - a;
    const double len2 = ab.squaredNorm();
    double t = len2 > 0 ? (p - a).dot(ab) / len2 : 0.0;
    t = std::clamp(t, 0.0, 1.0);
    return (a + t * ab - p).norm();
}

Vec2 halfExtents(const Obstacle& o) {
    if (o.shape == Shape::Circle) return Vec2(o.radius, o.radius);
    return o.semiAxes;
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

}  // namespace

SegmentDistance segmentDistance(const Obstacle& o, const Vec2& a, const Vec2& b) {
    SegmentDistance d;
    if (o.shape == Shape::Circle) {
        const double v = pointSegmentDistance(o.center, a, b) - o.radius;
        d.lower = v;
        d.upper = std::max(v, 0.0);
        d.intersects = v <= 0;
        return d;
    }
    const SuperellipseGeom g{o.semiAxes.x(), o.semiAxes.y(), static_cast<double>(o.exponent),
                             static_cast<double>(o.exponent) / (o.exponent - 1.0)};
    const Vec2 A = a - o.center, B = b - o.center;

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
