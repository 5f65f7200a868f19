#include "hppm/model/Ik.h"

#include <cmath>

namespace hppm {

std::vector<Vec2> linkTips(const Arm& arm, const Vec& w) {
    std::vector<Vec2> bases, tips;
    arm.linkEnds(w, bases, tips);
    return tips;
}

Vec dragTipIk(const Arm& arm, const Vec& w, int link, const Vec2& target, int iterations) {
    Vec q = w;
    if (link < 0 || link >= arm.size() || q.size() != arm.size()) return q;
    // The chain base .. link, nearest the tip first (CCD order). ancestors() is nearest first already.
    std::vector<int> chain{link};
    for (int a : arm.ancestors(link)) chain.push_back(a);
    std::vector<Vec2> bases, tips;
    for (int it = 0; it < iterations; ++it) {
        for (int j : chain) {
            arm.linkEnds(q, bases, tips);
            const Vec2 tip = tips[static_cast<size_t>(link)];
            if ((tip - target).norm() < 1e-9) return q;
            const Vec2 pivot = bases[static_cast<size_t>(j)];
            const Vec2 a = tip - pivot, b = target - pivot;
            if (a.norm() < 1e-12 || b.norm() < 1e-12) continue;
            const double rot = std::atan2(a.x() * b.y() - a.y() * b.x(), a.dot(b));
            // Absolute angles: rotating joint j rotates link j and every descendant of j by the same amount.
            for (int k = 0; k < arm.size(); ++k) {
                if (k == j) {
                    q[k] += rot;
                    continue;
                }
                for (int anc : arm.ancestors(k)) {
                    if (anc == j) {
                        q[k] += rot;
                        break;
                    }
                }
            }
        }
    }
    return q;
}

int endEffectorLink(const Arm& arm) {
    std::vector<int> children(static_cast<size_t>(arm.size()), 0);
    for (const Link& l : arm.links()) {
        if (l.parent >= 0) ++children[static_cast<size_t>(l.parent)];
    }
    for (int i = arm.size() - 1; i >= 0; --i) {
        if (children[static_cast<size_t>(i)] >= 2) return i;
    }
    for (int i = arm.size() - 1; i >= 0; --i) {
        if (children[static_cast<size_t>(i)] == 0) return i;
    }
    return arm.size() - 1;
}

bool isFinger(const Arm& arm, int link) {
    const int p = arm.link(link).parent;
    for (int k = 0; k < arm.size(); ++k) {
        if (k != link && arm.link(k).parent == p) return true;
    }
    return false;
}

}  // namespace hppm
