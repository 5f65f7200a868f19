#include "hppm/geometry/SelfCollision.h"

#include <algorithm>
#include <cmath>
#include <iterator>
#include <limits>

namespace hppm {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Link t and its strict ancestors, sorted.
std::vector<int> chainOf(const Arm& arm, int t) {
    std::vector<int> c = arm.ancestors(t);
    c.push_back(t);
    std::sort(c.begin(), c.end());
    return c;
}

}  // namespace

SelfCollisionConstraint::SelfCollisionConstraint(const Arm& arm, double margin)
    : m_margin(std::isfinite(margin) && margin > 0 ? margin : 0.0) {
    if (!arm.selfCollision()) return;
    const int v = arm.size();
    for (int t = 0; t < v; ++t) m_len.push_back(arm.link(t).length);
    for (int i = 0; i < v; ++i) {
        for (int j = i + 1; j < v; ++j) {
            const int pi = arm.link(i).parent, pj = arm.link(j).parent;
            if (pi == j || pj == i || pi == pj) continue;  // they meet at a joint (or both at the base)
            const std::vector<int> ci = chainOf(arm, i), cj = chainOf(arm, j);
            std::vector<int> ai = arm.ancestors(i), aj = arm.ancestors(j), all, shared, moving;
            std::sort(ai.begin(), ai.end());
            std::sort(aj.begin(), aj.end());
            std::set_union(ci.begin(), ci.end(), cj.begin(), cj.end(), std::back_inserter(all));
            std::set_intersection(ai.begin(), ai.end(), aj.begin(), aj.end(), std::back_inserter(shared));
            std::set_difference(all.begin(), all.end(), shared.begin(), shared.end(),
                                std::back_inserter(moving));
            m_pairs.push_back({i, j, std::move(moving)});
        }
    }
}

double SelfCollisionConstraint::pairClearance(int p, const Vec2* bases, const Vec2* tips) const {
    const Pair& q = m_pairs[static_cast<size_t>(p)];
    return segmentSegmentDistance(bases[q.i], tips[q.i], bases[q.j], tips[q.j]) - m_margin;
}

int SelfCollisionConstraint::scan(const Vec2* bases, const Vec2* tips) const {
    for (int p = 0; p < static_cast<int>(m_pairs.size()); ++p)
        if (!(pairClearance(p, bases, tips) > 0)) return p;
    return -1;
}

ClearanceAt SelfCollisionConstraint::clearance(const Vec2* bases, const Vec2* tips) const {
    ClearanceAt best;
    best.clearance = kInf;
    for (int p = 0; p < static_cast<int>(m_pairs.size()); ++p) {
        double c = pairClearance(p, bases, tips);
        if (std::isnan(c)) c = -kInf;
        if (c < best.clearance || best.kind == Constraint::None) {
            best.clearance = c;
            best.link = m_pairs[static_cast<size_t>(p)].i;
            best.otherLink = m_pairs[static_cast<size_t>(p)].j;
            best.kind = Constraint::Links;
        }
    }
    return best;
}

double SelfCollisionConstraint::pairRate(int p, const Vec& a, const Vec& b) const {
    double r = 0;
    for (int k : m_pairs[static_cast<size_t>(p)].moving)
        r += m_len[static_cast<size_t>(k)] * std::abs(b[k] - a[k]);
    return r;
}

}  // namespace hppm
