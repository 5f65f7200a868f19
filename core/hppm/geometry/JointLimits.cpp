#include "hppm/geometry/JointLimits.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace hppm {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
}  // namespace

JointLimitConstraint::JointLimitConstraint(const Arm& arm) {
    if (!arm.hasLimits()) return;  // nothing to hold (and nothing to allocate)
    m_order = arm.order();
    m_parent.reserve(static_cast<size_t>(arm.size()));
    for (int t = 0; t < arm.size(); ++t) {
        const Link& l = arm.link(t);
        m_parent.push_back(l.parent);
        if (l.limits) m_joints.push_back({t, l.parent, l.limits->lo, l.limits->hi, l.length});
    }
}

Violation JointLimitConstraint::firstViolation(const double* w) const {
    for (const Joint& j : m_joints) {
        const double r = j.parent < 0 ? w[j.link] : w[j.link] - w[j.parent];
        if (r > j.lo && r < j.hi) continue;
        // NaN and r <= lo report the minimum; r >= hi the maximum.
        return {r >= j.hi ? Constraint::JointMax : Constraint::JointMin, j.link, -1, -1};
    }
    return {};
}

ClearanceAt JointLimitConstraint::clearance(const double* w) const {
    ClearanceAt best;
    best.clearance = kInf;
    for (const Joint& j : m_joints) {
        const double r = j.parent < 0 ? w[j.link] : w[j.link] - w[j.parent];
        const double toLo = (r - j.lo) * j.length, toHi = (j.hi - r) * j.length;
        const bool atMin = !(toLo >= toHi);  // NaN counts as the minimum
        const double c = std::isnan(r) ? -kInf : (atMin ? toLo : toHi);
        if (c < best.clearance) {
            best.clearance = c;
            best.link = j.link;
            best.kind = atMin ? Constraint::JointMin : Constraint::JointMax;
        }
    }
    return best;
}

void JointLimitConstraint::impliedBounds(int links, std::vector<double>& lo, std::vector<double>& hi) const {
    const auto n = static_cast<size_t>(links);
    if (m_joints.empty()) {
        lo.assign(n, -kInf);
        hi.assign(n, kInf);
        return;
    }
    std::vector<double> rlo(n, -kInf), rhi(n, kInf);
    for (const Joint& j : m_joints) {
        rlo[static_cast<size_t>(j.link)] = j.lo;
        rhi[static_cast<size_t>(j.link)] = j.hi;
    }
    lo.assign(n, -kInf);
    hi.assign(n, kInf);
    for (int t : m_order) {
        const auto ut = static_cast<size_t>(t);
        const int p = m_parent[ut];
        lo[ut] = p < 0 ? rlo[ut] : lo[static_cast<size_t>(p)] + rlo[ut];
        hi[ut] = p < 0 ? rhi[ut] : hi[static_cast<size_t>(p)] + rhi[ut];
    }
}

}  // namespace hppm
