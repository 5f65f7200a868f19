#include "hppm/model/Arm.h"

#include <cmath>

#include "hppm/model/SinCos.h"

namespace hppm {

Arm::Arm(Vec2 base, std::vector<Link> links, bool selfCollision)
    : m_base(base), m_links(std::move(links)), m_selfCollision(selfCollision) {
    const int n = size();
    m_ancestors.assign(static_cast<size_t>(n), {});
    // Topological order by repeated passes; validated input is a forest, so this terminates in n passes.
    std::vector<char> placed(static_cast<size_t>(n), 0);
    m_order.clear();
    for (int pass = 0; pass < n && static_cast<int>(m_order.size()) < n; ++pass) {
        for (int i = 0; i < n; ++i) {
            const int p = m_links[static_cast<size_t>(i)].parent;
            if (!placed[static_cast<size_t>(i)] && (p < 0 || placed[static_cast<size_t>(p)])) {
                placed[static_cast<size_t>(i)] = 1;
                m_order.push_back(i);
            }
        }
    }
    for (int i = 0; i < n; ++i) {
        int p = m_links[static_cast<size_t>(i)].parent;
        int guard = 0;
        while (p >= 0 && guard++ < n) {
            m_ancestors[static_cast<size_t>(i)].push_back(p);
            p = m_links[static_cast<size_t>(p)].parent;
        }
    }
}

double Arm::totalLength() const {
    double s = 0;
    for (const auto& l : m_links) s += l.length;
    return s;
}

bool Arm::hasLimits() const {
    for (const auto& l : m_links)
        if (l.limits) return true;
    return false;
}

void Arm::linkEnds(const Vec& w, std::vector<Vec2>& bases, std::vector<Vec2>& tips) const {
    const size_t n = m_links.size();
    bases.resize(n);
    tips.resize(n);
    for (int i : m_order) {
        const auto& l = m_links[static_cast<size_t>(i)];
        const Vec2 b = l.parent < 0 ? m_base : tips[static_cast<size_t>(l.parent)];
        bases[static_cast<size_t>(i)] = b;
        double s, c;
        sinCos(w[i], s, c);
        tips[static_cast<size_t>(i)] = b + l.length * Vec2(c, s);
    }
}

Vec anglesFromPoints(const std::vector<Vec2>& from, const std::vector<Vec2>& to) {
    Vec w(static_cast<Eigen::Index>(from.size()));
    for (size_t i = 0; i < from.size(); ++i) {
        const Vec2 d = to[i] - from[i];
        w[static_cast<Eigen::Index>(i)] = std::atan2(d.y(), d.x());
    }
    return w;
}

}  // namespace hppm
