#pragma once
// The singularity field of eq. (23) written out plainly, for tests that must not trust the kernel
// (hppm/method/Field.h, which nothing here uses):
//
//   W(w) = sum over obstacles j, links t and singular points k = 1..n_t of P_j / C_j(p_{t,k}),
//   p_{t,k} = b_t + (k / n_t) L_t (cos w_t, sin w_t),
//
// with b_t the tip of link t's parent (the arm's base for a root link): the points are chained through the
// link tree, and gripper fingers share their parent's tip. C_j is the obstacle's implicit function: a
// circle's (x - xc)^2 + (y - yc)^2 - r^2, a superellipse's R = (x - xc)^(2 eta) / alpha + (y - yc)^(2 eta) /
// beta - 1 (case-studies.md: the form that fits the paper's tables, eta = 2 there). The safety margin
// inflates r, and the semi-axes a = alpha^(1 / 2 eta), b = beta^(1 / 2 eta).

#include <algorithm>
#include <cmath>
#include <vector>

#include "hppm/model/Scenario.h"

namespace hppm::test {

struct PlainObstacle {
    bool circle = true;
    double xc = 0, yc = 0;
    double r = 0;                // circle
    double alpha = 1, beta = 1;  // superellipse
    int twoEta = 4;              // superellipse: the exponent 2 eta
    double P = 0;
    double C(double x, double y) const {
        if (circle) return (x - xc) * (x - xc) + (y - yc) * (y - yc) - r * r;
        return std::pow(x - xc, twoEta) / alpha + std::pow(y - yc, twoEta) / beta - 1.0;
    }
    /// The sum of the magnitudes of C's terms (what its rounding error is relative to).
    double magnitude(double x, double y) const {
        if (circle) return (x - xc) * (x - xc) + (y - yc) * (y - yc) + r * r;
        return std::pow(x - xc, twoEta) / alpha + std::pow(y - yc, twoEta) / beta + 1.0;
    }
};

struct PlainArm {
    double x0 = 0, y0 = 0;
    std::vector<double> length;  // per link
    std::vector<int> parent;     // per link: the link whose tip is its base, -1 = the arm's base
    std::vector<int> points;     // singular points per link
};

/// The scenario's arm and points per link (segment 0's), read field by field.
inline PlainArm plainArm(const Scenario& s) {
    PlainArm a;
    a.x0 = s.arm.base().x();
    a.y0 = s.arm.base().y();
    for (int t = 0; t < s.dof(); ++t) {
        a.length.push_back(s.arm.link(t).length);
        a.parent.push_back(s.arm.link(t).parent);
        a.points.push_back(s.planner.pointsPerLink[static_cast<size_t>(t)]);
    }
    return a;
}

/// True when the plain formulas here cover every obstacle of s: circles and unturned superellipses (the
/// paper's shapes). Walls, polygons and turned superellipses are checked against their own plain rules in
/// tst_shapes.
inline bool plainShapesOnly(const Scenario& s) {
    return std::all_of(s.obstacles.begin(), s.obstacles.end(), [](const Obstacle& o) {
        return o.shape == Shape::Circle || (o.shape == Shape::Superellipse && o.angle == 0);
    });
}

/// The scenario's obstacles, inflated by `margin`; a superellipse's alpha, beta from its semi-axes.
inline std::vector<PlainObstacle> plainObstacles(const Scenario& s, double margin) {
    std::vector<PlainObstacle> out;
    for (const Obstacle& o : s.obstacles) {
        PlainObstacle p;
        p.circle = o.shape == Shape::Circle;
        p.xc = o.center.x();
        p.yc = o.center.y();
        p.P = o.repulsion;
        if (p.circle) {
            p.r = o.radius + margin;
        } else {
            p.twoEta = o.exponent;
            p.alpha = std::pow(o.semiAxes.x() + margin, o.exponent);
            p.beta = std::pow(o.semiAxes.y() + margin, o.exponent);
        }
        out.push_back(p);
    }
    return out;
}

/// The tip of link t at angles w, walking down from the base (no order of the links is assumed).
inline void plainTip(const PlainArm& a, const Vec& w, int t, double& x, double& y) {
    double bx = a.x0, by = a.y0;
    if (a.parent[static_cast<size_t>(t)] >= 0) plainTip(a, w, a.parent[static_cast<size_t>(t)], bx, by);
    x = bx + a.length[static_cast<size_t>(t)] * std::cos(w[t]);
    y = by + a.length[static_cast<size_t>(t)] * std::sin(w[t]);
}

/// Every singular point, links in order, k = 1..n_t on each.
inline std::vector<Vec2> plainPoints(const PlainArm& a, const Vec& w) {
    std::vector<Vec2> pts;
    for (int t = 0; t < static_cast<int>(a.length.size()); ++t) {
        double bx = a.x0, by = a.y0;
        if (a.parent[static_cast<size_t>(t)] >= 0) plainTip(a, w, a.parent[static_cast<size_t>(t)], bx, by);
        const int n = a.points[static_cast<size_t>(t)];
        for (int k = 1; k <= n; ++k) {
            const double q = static_cast<double>(k) / n * a.length[static_cast<size_t>(t)];
            pts.emplace_back(bx + q * std::cos(w[t]), by + q * std::sin(w[t]));
        }
    }
    return pts;
}

/// W(w) of eq. (23). `scale` (optional) receives the size of W's rounding error: sum over the terms of
/// |P| (|C| + S) / C^2, with S the sum of the magnitudes C is computed from (a term's relative error is that
/// of C, which is about one ulp of S, amplified by 1 / |C| near the boundary). A correct kernel differs from
/// this sum by a small multiple of 1e-16 * scale.
inline double plainField(const PlainArm& a, const std::vector<PlainObstacle>& obs, const Vec& w,
                         double* scale = nullptr) {
    double W = 0, err = 0;
    for (const PlainObstacle& o : obs) {
        for (const Vec2& p : plainPoints(a, w)) {
            const double c = o.C(p.x(), p.y());
            W += o.P / c;
            err += std::abs(o.P) * (std::abs(c) + o.magnitude(p.x(), p.y())) / (c * c);
        }
    }
    if (scale) *scale = err;
    return W;
}

/// The joint-limit terms of the field (docs/scenario-format.md#joint-limits): for every link with limits,
/// P_lim (1 / (r - lo) + 1 / (hi - r)), r its angle relative to its parent's (the first link's to +x).
/// `scale` (if given) gets their rounding scale added.
inline double plainLimitField(const Scenario& s, const Vec& w, double* scale = nullptr) {
    const double P = s.planner.limitRepulsion;
    double W = 0;
    for (int k = 0; k < s.dof(); ++k) {
        const Link& l = s.arm.link(k);
        if (!l.limits) continue;
        const double r = w[k] - (l.parent < 0 ? 0.0 : w[l.parent]);
        const double a = r - l.limits->lo, b = l.limits->hi - r;
        W += P / a + P / b;
        if (scale)
            *scale += std::abs(P) * (std::abs(r) + std::abs(l.limits->lo)) / (a * a) +
                      std::abs(P) * (std::abs(r) + std::abs(l.limits->hi)) / (b * b);
    }
    return W;
}

/// C_j(p_i) of every pair, point-major: values[i * obstacles + j].
inline std::vector<double> plainPairValues(const PlainArm& a, const std::vector<PlainObstacle>& obs,
                                           const Vec& w) {
    std::vector<double> v;
    for (const Vec2& p : plainPoints(a, w)) {
        for (const PlainObstacle& o : obs) v.push_back(o.C(p.x(), p.y()));
    }
    return v;
}

}  // namespace hppm::test
