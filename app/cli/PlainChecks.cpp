#include "PlainChecks.h"

#include <algorithm>
#include <cmath>

namespace hppm::cli {

namespace {

double cross(const Vec2& a, const Vec2& b) {
    return a.x() * b.y() - a.y() * b.x();
}

// Distance from p to the segment a-b.
double pointSegment(const Vec2& p, const Vec2& a, const Vec2& b) {
    const Vec2 d = b - a;
    const double len2 = d.squaredNorm();
    const double t = len2 > 0 ? std::clamp((p - a).dot(d) / len2, 0.0, 1.0) : 0.0;
    return (p - (a + t * d)).norm();
}

// Distance between the segments a0-a1 and b0-b1: 0 when they cross, else the nearest end to the other one.
double segmentDistance(const Vec2& a0, const Vec2& a1, const Vec2& b0, const Vec2& b1) {
    const double d1 = cross(a1 - a0, b0 - a0), d2 = cross(a1 - a0, b1 - a0);
    const double d3 = cross(b1 - b0, a0 - b0), d4 = cross(b1 - b0, a1 - b0);
    if (((d1 > 0 && d2 < 0) || (d1 < 0 && d2 > 0)) && ((d3 > 0 && d4 < 0) || (d3 < 0 && d4 > 0))) return 0;
    return std::min({pointSegment(a0, b0, b1), pointSegment(a1, b0, b1), pointSegment(b0, a0, a1),
                     pointSegment(b1, a0, a1)});
}

// Link ends at absolute angles w: link k starts at its parent's tip (the base for a root link).
void ends(const Arm& arm, const Vec& w, std::vector<Vec2>& base, std::vector<Vec2>& tip) {
    const auto n = static_cast<size_t>(arm.size());
    base.assign(n, arm.base());
    tip.assign(n, arm.base());
    for (int k = 0; k < arm.size(); ++k) {
        const Link& l = arm.link(k);
        const auto u = static_cast<size_t>(k);
        base[u] = l.parent < 0 ? arm.base() : tip[static_cast<size_t>(l.parent)];
        tip[u] = base[u] + l.length * Vec2(std::cos(w[k]), std::sin(w[k]));
    }
}

bool shareAJoint(const Arm& arm, int i, int j) {
    const int pi = arm.link(i).parent, pj = arm.link(j).parent;
    return pi == j || pj == i || pi == pj;
}

bool linksCross(const Scenario& s, const Vec& w, std::vector<Vec2>& base, std::vector<Vec2>& tip) {
    ends(s.arm, w, base, tip);
    for (int i = 0; i < s.dof(); ++i) {
        for (int j = i + 1; j < s.dof(); ++j) {
            if (shareAJoint(s.arm, i, j)) continue;
            const auto a = static_cast<size_t>(i), b = static_cast<size_t>(j);
            if (segmentDistance(base[a], tip[a], base[b], tip[b]) <= s.planner.safetyMargin) return true;
        }
    }
    return false;
}

}  // namespace

int rowsOutsideLimits(const Scenario& s, const std::vector<Vec>& rows) {
    int n = 0;
    for (const Vec& w : rows) {
        for (int k = 0; k < s.dof(); ++k) {
            const Link& l = s.arm.link(k);
            if (!l.limits) continue;
            const double r = w[k] - (l.parent < 0 ? 0.0 : w[l.parent]);
            if (!(r > l.limits->lo && r < l.limits->hi)) {
                ++n;
                break;
            }
        }
    }
    return n;
}

int placesWhereLinksCross(const Scenario& s, const std::vector<Vec>& rows, int samples) {
    if (!s.arm.selfCollision()) return 0;
    std::vector<Vec2> base, tip;
    int n = 0;
    for (size_t i = 0; i < rows.size(); ++i) {
        n += linksCross(s, rows[i], base, tip);
        if (i + 1 == rows.size()) break;
        for (int k = 1; k <= samples; ++k) {
            const double t = static_cast<double>(k) / (samples + 1);
            n += linksCross(s, rows[i] + t * (rows[i + 1] - rows[i]), base, tip);
        }
    }
    return n;
}

}  // namespace hppm::cli
