#include "hppm/geometry/ObstacleConstraint.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace hppm {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
}  // namespace

ObstacleConstraint::ObstacleConstraint(const std::vector<Obstacle>& obstacles, double margin)
    : m_obstacles(obstacles), m_margin(std::isfinite(margin) ? std::max(margin, 0.0) : 0.0) {
    m_prep.reserve(obstacles.size());
    int tables = 0;
    for (const Obstacle& o : obstacles) {
        const int table = detail::ShapeOps::needsTable(o) ? tables++ : -1;
        m_prep.push_back(detail::ShapeOps::prepare(o, m_margin, table));
    }
    if (tables > 0) {
        m_tables = std::make_shared<TableCache>();
        m_tables->entries = std::make_unique<TableCache::Entry[]>(static_cast<std::size_t>(tables));
    }
}

const detail::SupportTable& ObstacleConstraint::table(int j) const {
    TableCache::Entry& e = m_tables->entries[static_cast<std::size_t>(prep(j).table)];
    if (!e.ready.load(std::memory_order_acquire)) {
        const std::lock_guard<std::mutex> lock(m_tables->fill);
        if (!e.ready.load(std::memory_order_relaxed)) {
            detail::ShapeOps::fillTable(m_obstacles[static_cast<std::size_t>(j)], e.h);
            e.ready.store(true, std::memory_order_release);
        }
    }
    return e.h;
}

// The rule for one pair that the prefilter and the quick tests did not decide.
bool ObstacleConstraint::pairBlocked(std::size_t j, const Vec2& a, const Vec2& b) const {
    const int jj = static_cast<int>(j);
    return detail::ShapeOps::blocked(
        m_obstacles[j], m_prep[j], [&]() -> const detail::SupportTable& { return table(jj); }, a, b,
        m_margin);
}

// Pass 1 runs in pair order: the prefilter clears most pairs and the quick tests decide most others (circles
// exactly, a superellipse that the segment meets for certain); the undecided pairs wait (their chain is the
// expensive part). Unordered, a certain hit ends the scan at once; ordered, the waiting pairs before it are
// decided first, in order. A full waiting list is decided on the spot, so it never overflows.
int ObstacleConstraint::scan(const Vec2* bases, const Vec2* tips, int links, bool ordered) const {
    constexpr int kWaitMax = 32;
    std::array<int, kWaitMax> wait;
    int nWait = 0;
    const int m = size();
    const detail::ShapePrep* prep = m_prep.data();
    auto flush = [&]() {
        for (int k = 0; k < nWait; ++k) {
            const int p = wait[static_cast<size_t>(k)];
            if (pairBlocked(static_cast<size_t>(p % m), bases[p / m], tips[p / m])) return p;
        }
        nWait = 0;
        return -1;
    };
    for (int t = 0; t < links; ++t) {
        const Vec2& a = bases[t];
        const Vec2& b = tips[t];
        const double minx = std::min(a.x(), b.x()), maxx = std::max(a.x(), b.x());
        const double miny = std::min(a.y(), b.y()), maxy = std::max(a.y(), b.y());
        for (int j = 0; j < m; ++j) {
            const detail::ShapePrep& q = prep[j];
            if (minx > q.hix || maxx < q.lox || miny > q.hiy || maxy < q.loy) continue;
            const detail::Quick v =
                detail::ShapeOps::quick(m_obstacles[static_cast<size_t>(j)], q, a, b, m_margin);
            if (v == detail::Quick::Clear) continue;
            if (v == detail::Quick::Blocked) {
                if (!ordered) return t * m + j;
                const int first = flush();
                return first >= 0 ? first : t * m + j;
            }
            if (nWait == kWaitMax) {
                if (const int first = flush(); first >= 0) return first;
            }
            wait[static_cast<size_t>(nWait++)] = t * m + j;
        }
    }
    return flush();
}

int ObstacleConstraint::segmentBlocking(const Vec2& a, const Vec2& b) const {
    const int p = scan(&a, &b, 1, true);
    return p < 0 ? -1 : p;
}

// Cheap lower bounds first (exact for circles), then the full bound in ascending order of the cheap one until
// the cheap one exceeds the best value: the same minimum, with the expensive chains only for the pairs that
// can attain it.
ClearanceAt ObstacleConstraint::clearance(const Vec2* bases, const Vec2* tips, int links) const {
    ClearanceAt best;
    best.clearance = kInf;
    const int m = size();
    if (m == 0 || links == 0) return best;
    struct Cand {
        double lower;
        int link, obstacle;
    };
    constexpr int kStackCands = 256;
    std::array<Cand, kStackCands> stackCands;
    std::vector<Cand> heapCands;
    const int n = links * m;
    Cand* cands = stackCands.data();
    if (n > kStackCands) {
        heapCands.resize(static_cast<size_t>(n));
        cands = heapCands.data();
    }
    for (int t = 0; t < links; ++t) {
        for (int j = 0; j < m; ++j) {
            cands[t * m + j] = {
                detail::ShapeOps::rankLower(m_obstacles[static_cast<size_t>(j)],
                                            m_prep[static_cast<size_t>(j)], bases[t], tips[t], m_margin),
                t, j};
        }
    }
    std::sort(cands, cands + n, [](const Cand& x, const Cand& y) {
        return x.lower < y.lower ||
               (x.lower == y.lower && (x.link < y.link || (x.link == y.link && x.obstacle < y.obstacle)));
    });
    for (int k = 0; k < n; ++k) {
        const Cand& c = cands[k];
        if (c.lower > best.clearance) break;
        const auto uj = static_cast<size_t>(c.obstacle);
        // The exact bound unless a cheap one is above the best so far (then it is not the minimum); its sign
        // is the rule's.
        const detail::PairValue v = detail::ShapeOps::minimumValue(
            m_obstacles[uj], m_prep[uj], [&]() -> const detail::SupportTable& { return table(c.obstacle); },
            bases[c.link], tips[c.link], m_margin, c.lower, best.clearance);
        if (v.value < best.clearance) {
            best.clearance = v.value;
            best.errorBound = v.error;
            best.link = c.link;
            best.obstacle = c.obstacle;
            best.kind = Constraint::Obstacle;
        }
    }
    return best;
}

}  // namespace hppm
