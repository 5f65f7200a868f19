#include "hppm/geometry/CollisionChecker.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "hppm/geometry/PairBounds.h"
#include "hppm/model/SinCos.h"

namespace hppm {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Relative width of the prefilter's and the inscribed box's rounding slack: far above the rounding of any
// bound (about 1e-16 relative), far below any distance that matters.
constexpr double kSlack = 1e-9;

// Does segment [a, b] meet the superellipse |x/a|^e + |y/b|^e <= 1 (relative coordinates scaled to
// u = x/a, v = y/b)? F(t) = u(t)^e + v(t)^e - 1 is a convex polynomial in t; find its minimum on [0, 1] by
// safeguarded Newton on the monotone F'. (The C-space mask's former exact test.)
bool segmentHitsSuperellipse(double u0, double v0, double du, double dv, int e) {
    auto F = [&](double t) {
        return ImplicitObstacle::ipow(u0 + t * du, e) + ImplicitObstacle::ipow(v0 + t * dv, e) - 1.0;
    };
    auto dF = [&](double t, double& d2) {
        const double u = u0 + t * du, v = v0 + t * dv;
        const double ue2 = ImplicitObstacle::ipow(u, e - 2), ve2 = ImplicitObstacle::ipow(v, e - 2);
        d2 = e * (e - 1) * (du * du * ue2 + dv * dv * ve2);
        return e * (du * ue2 * u + dv * ve2 * v);
    };
    if (F(0.0) <= 0 || F(1.0) <= 0) return true;
    double d2 = 0;
    if (dF(0.0, d2) >= 0 || dF(1.0, d2) <= 0) return false;  // the minimum is at an end, both outside
    double lo = 0, hi = 1, t = 0.5;
    for (int it = 0; it < 60; ++it) {
        const double d1 = dF(t, d2);
        if (F(t) <= 0) return true;
        if (d1 > 0) {
            hi = t;
        } else {
            lo = t;
        }
        if (hi - lo < 1e-13) break;
        double tn = d2 > 0 ? t - d1 / d2 : 0.5 * (lo + hi);
        if (!(tn > lo && tn < hi)) tn = 0.5 * (lo + hi);
        if (std::abs(tn - t) < 1e-14) break;
        t = tn;
    }
    return F(t) <= 0;
}

// Links up to this count keep their ends on the stack; longer arms use a thread_local buffer.
constexpr int kStackLinks = 64;

// The smallest certified lower bound of distance - margin over all pairs of link ends (bases, tips) and
// obstacles. Cheap lower bounds first (exact for circles, the box for superellipses), then the full bound in
// ascending order of the cheap one until the cheap one exceeds the best value: the same minimum, with the
// expensive superellipse chain only for the pairs that can attain it. `table(j)` gives obstacle j's support
// table (superellipses only).
template <class TableFn>
ClearanceAt minClearance(const Vec2* bases, const Vec2* tips, int v, const std::vector<Obstacle>& obstacles,
                         double margin, TableFn&& table) {
    ClearanceAt best;
    best.clearance = kInf;
    const int m = static_cast<int>(obstacles.size());
    struct Cand {
        double lower;
        int link, obstacle;
    };
    std::vector<Cand> cands;
    cands.reserve(static_cast<size_t>(v * m));
    for (int t = 0; t < v; ++t) {
        for (int j = 0; j < m; ++j) {
            const Obstacle& o = obstacles[static_cast<size_t>(j)];
            const Vec2& a = bases[t];
            const Vec2& b = tips[t];
            const double lo = o.shape == Shape::Circle
                                  ? detail::circleClearance(o, a, b, margin)
                                  : detail::segmentBoxDistance(a, b, o.center, o.semiAxes) - margin;
            cands.push_back({lo, t, j});
        }
    }
    std::sort(cands.begin(), cands.end(), [](const Cand& x, const Cand& y) {
        return x.lower < y.lower ||
               (x.lower == y.lower && (x.link < y.link || (x.link == y.link && x.obstacle < y.obstacle)));
    });
    for (const Cand& c : cands) {
        if (c.lower > best.clearance) break;
        const Obstacle& o = obstacles[static_cast<size_t>(c.obstacle)];
        const Vec2& a = bases[c.link];
        const Vec2& b = tips[c.link];
        double value, error;
        if (o.shape == Shape::Circle) {
            value = c.lower;
            error = std::max(value + margin, 0.0) - (value + margin);
        } else {
            // The exact bound unless a cheap one is above the best so far (then it is not the minimum); its
            // sign is the rule's (isValid(w) == clearance(w) > 0).
            const double outer = std::hypot(o.semiAxes.x(), o.semiAxes.y());
            const detail::SuperBound sb = detail::exactBound(
                o, outer, [&]() -> const detail::SupportTable& { return table(c.obstacle); }, a, b, margin,
                best.clearance);
            value = sb.value;
            error = sb.kind == detail::BoundKind::Exact ? sb.error : kInf;
        }
        if (value < best.clearance) {
            best.clearance = value;
            best.errorBound = error;
            best.link = c.link;
            best.obstacle = c.obstacle;
        }
    }
    return best;
}

}  // namespace

CollisionChecker::CollisionChecker(const Arm& arm, const std::vector<Obstacle>& obstacles, double margin)
    : m_arm(arm), m_obstacles(obstacles), m_margin(std::isfinite(margin) ? std::max(margin, 0.0) : 0.0) {
    const auto v = static_cast<size_t>(arm.size());
    m_order = arm.order();
    m_parent.resize(v);
    m_len.resize(v);
    for (int t = 0; t < arm.size(); ++t) {
        m_parent[static_cast<size_t>(t)] = arm.link(t).parent;
        m_len[static_cast<size_t>(t)] = arm.link(t).length;
    }
    m_prep.reserve(obstacles.size());
    for (const Obstacle& o : obstacles) {
        Prep p{};
        const Vec2 h = halfExtents(o);
        const double cx = o.center.x(), cy = o.center.y();
        const double slack = kSlack * (1.0 + std::abs(cx) + std::abs(cy) + h.x() + h.y() + m_margin);
        p.lox = cx - h.x() - m_margin - slack;
        p.hix = cx + h.x() + m_margin + slack;
        p.loy = cy - h.y() - m_margin - slack;
        p.hiy = cy + h.y() + m_margin + slack;
        if (o.shape == Shape::Superellipse) {
            // The superellipse contains the box with half-extents h * 2^(-1/e) (its corners are on the
            // curve).
            const double k = std::pow(2.0, -1.0 / o.exponent) * (1.0 - kSlack);
            p.ilox = cx - k * h.x();
            p.ihix = cx + k * h.x();
            p.iloy = cy - k * h.y();
            p.ihiy = cy + k * h.y();
            p.ia = 1.0 / (h.x() * (1.0 - kSlack));
            p.ib = 1.0 / (h.y() * (1.0 - kSlack));
            p.outer = std::hypot(h.x(), h.y());
            p.table = static_cast<int>(m_tables.size());
            m_tables.emplace_back();
            detail::fillSupport(o, m_tables.back());
        }
        m_prep.push_back(p);
    }
}

void CollisionChecker::checkDim(const Vec& w) const {
    if (w.size() != m_arm.size()) {
        throw std::invalid_argument("CollisionChecker: pose has " + std::to_string(w.size()) +
                                    " angles, the arm " + std::to_string(m_arm.size()) + " links");
    }
}

void CollisionChecker::checkEnds(const std::vector<Vec2>& bases, const std::vector<Vec2>& tips) const {
    const auto v = static_cast<size_t>(m_arm.size());
    if (bases.size() != v || tips.size() != v) {
        throw std::invalid_argument("CollisionChecker: " + std::to_string(bases.size()) + " bases and " +
                                    std::to_string(tips.size()) + " tips for " + std::to_string(v) +
                                    " links");
    }
}

CollisionChecker CollisionChecker::forScenario(const Scenario& s) {
    return CollisionChecker(s.arm, s.obstacles, s.planner.safetyMargin);
}

// Link ends with the arithmetic of Arm::linkEnds (and of the verifier's rows), into caller buffers.
void CollisionChecker::computeEnds(const Vec& w, Vec2* bases, Vec2* tips) const {
    checkDim(w);
    const double* wd = w.data();
    for (int t : m_order) {
        const auto ut = static_cast<size_t>(t);
        const int p = m_parent[ut];
        const Vec2 b = p < 0 ? m_arm.base() : tips[p];
        bases[t] = b;
        double s, c;
        sinCos(wd[t], s, c);
        tips[t] = b + m_len[ut] * Vec2(c, s);
    }
}

// Pair (segment, superellipse j) collides for certain: the segment meets the superellipse shrunk by the
// slack (first its inscribed box, a few comparisons, then the exact implicit test). Every point of the shrunk
// shape is at least slack x support inside every separating axis, so every bound of the chain is <= 0.
bool CollisionChecker::certainHit(std::size_t j, const Vec2& a, const Vec2& b) const {
    if (meetsInscribedBox(j, a, b)) return true;
    const Prep& p = m_prep[j];
    const Obstacle& o = m_obstacles[j];
    const double u0 = (a.x() - o.center.x()) * p.ia, v0 = (a.y() - o.center.y()) * p.ib;
    return segmentHitsSuperellipse(u0, v0, (b.x() - a.x()) * p.ia, (b.y() - a.y()) * p.ib, o.exponent);
}

bool CollisionChecker::meetsInscribedBox(std::size_t j, const Vec2& a, const Vec2& b) const {
    const Prep& p = m_prep[j];
    double t0 = 0, t1 = 1;
    const double d[2] = {b.x() - a.x(), b.y() - a.y()};
    const double lo[2] = {p.ilox - a.x(), p.iloy - a.y()};
    const double hi[2] = {p.ihix - a.x(), p.ihiy - a.y()};
    for (int i = 0; i < 2; ++i) {
        if (d[i] == 0) {
            if (lo[i] > 0 || hi[i] < 0) return false;
        } else {
            double ta = lo[i] / d[i], tb = hi[i] / d[i];
            if (ta > tb) std::swap(ta, tb);
            t0 = std::max(t0, ta);
            t1 = std::min(t1, tb);
            if (t0 > t1) return false;
        }
    }
    return true;
}

// The rule for one pair that the prefilter did not clear.
bool CollisionChecker::pairBlocked(std::size_t j, const Vec2& a, const Vec2& b) const {
    const Obstacle& o = m_obstacles[j];
    if (o.shape == Shape::Circle) return !(detail::circleClearance(o, a, b, m_margin) > 0);
    const Prep& p = m_prep[j];
    const detail::SupportTable& h = m_tables[static_cast<size_t>(p.table)];
    const detail::SuperBound sb = detail::superellipseBound(
        o, p.outer, [&]() -> const detail::SupportTable& { return h; }, a, b, m_margin, 0.0, 0.0);
    return !(sb.value > 0);
}

// Pair index (t * m + j) of the first colliding pair, -1 if none. Pass 1 runs in pair order: the prefilter
// clears most pairs, circles are decided exactly, a superellipse that the segment meets (certainHit) is a
// certain hit; the other superellipse pairs wait (their chain is the expensive part). Unordered, a certain
// hit ends the scan at once; ordered, the waiting pairs before it are decided first, in order. A full
// waiting list is decided on the spot, so it never overflows.
int CollisionChecker::scan(const Vec2* bases, const Vec2* tips, bool ordered) const {
    constexpr int kWaitMax = 32;
    std::array<int, kWaitMax> wait;
    int nWait = 0;
    const int v = m_arm.size();
    const int m = static_cast<int>(m_obstacles.size());
    const Prep* prep = m_prep.data();
    auto flush = [&]() {
        for (int k = 0; k < nWait; ++k) {
            const int p = wait[static_cast<size_t>(k)];
            if (pairBlocked(static_cast<size_t>(p % m), bases[p / m], tips[p / m])) return p;
        }
        nWait = 0;
        return -1;
    };
    for (int t = 0; t < v; ++t) {
        const Vec2& a = bases[t];
        const Vec2& b = tips[t];
        const double minx = std::min(a.x(), b.x()), maxx = std::max(a.x(), b.x());
        const double miny = std::min(a.y(), b.y()), maxy = std::max(a.y(), b.y());
        for (int j = 0; j < m; ++j) {
            const Prep& q = prep[j];
            if (minx > q.hix || maxx < q.lox || miny > q.hiy || maxy < q.loy) continue;
            const auto uj = static_cast<size_t>(j);
            const bool circle = q.table < 0;
            if (circle ? pairBlocked(uj, a, b) : certainHit(uj, a, b)) {
                if (!ordered) return t * m + j;
                const int first = flush();
                return first >= 0 ? first : t * m + j;
            }
            if (circle) continue;
            if (nWait == kWaitMax) {
                if (const int first = flush(); first >= 0) return first;
            }
            wait[static_cast<size_t>(nWait++)] = t * m + j;
        }
    }
    return flush();
}

CollisionPair CollisionChecker::firstCollision(const std::vector<Vec2>& bases,
                                               const std::vector<Vec2>& tips) const {
    checkEnds(bases, tips);
    const int p = scan(bases.data(), tips.data(), true);
    if (p < 0) return {};
    const int m = static_cast<int>(m_obstacles.size());
    return {p / m, p % m};
}

CollisionPair CollisionChecker::firstCollision(const Vec& w) const {
    const int v = m_arm.size();
    const int m = static_cast<int>(m_obstacles.size());
    int p;
    if (v <= kStackLinks) {
        std::array<Vec2, kStackLinks> bases, tips;
        computeEnds(w, bases.data(), tips.data());
        p = scan(bases.data(), tips.data(), true);
    } else {
        thread_local std::vector<Vec2> bases, tips;
        bases.resize(static_cast<size_t>(v));
        tips.resize(static_cast<size_t>(v));
        computeEnds(w, bases.data(), tips.data());
        p = scan(bases.data(), tips.data(), true);
    }
    if (p < 0) return {};
    return {p / m, p % m};
}

bool CollisionChecker::isValid(const Vec& w) const {
    const int v = m_arm.size();
    if (v <= kStackLinks) {
        std::array<Vec2, kStackLinks> bases, tips;
        computeEnds(w, bases.data(), tips.data());
        return scan(bases.data(), tips.data(), false) < 0;
    }
    thread_local std::vector<Vec2> bases, tips;
    bases.resize(static_cast<size_t>(v));
    tips.resize(static_cast<size_t>(v));
    computeEnds(w, bases.data(), tips.data());
    return scan(bases.data(), tips.data(), false) < 0;
}

bool CollisionChecker::isValid(const std::vector<Vec2>& bases, const std::vector<Vec2>& tips) const {
    checkEnds(bases, tips);
    return scan(bases.data(), tips.data(), false) < 0;
}

int CollisionChecker::segmentBlockingObstacle(const Vec2& a, const Vec2& b) const {
    const int m = static_cast<int>(m_obstacles.size());
    for (int j = 0; j < m; ++j) {
        const Prep& q = m_prep[static_cast<size_t>(j)];
        if (std::min(a.x(), b.x()) > q.hix || std::max(a.x(), b.x()) < q.lox ||
            std::min(a.y(), b.y()) > q.hiy || std::max(a.y(), b.y()) < q.loy) {
            continue;
        }
        if (pairBlocked(static_cast<size_t>(j), a, b)) return j;
    }
    return -1;
}

ClearanceAt CollisionChecker::clearance(const Vec& w) const {
    checkDim(w);
    std::vector<Vec2> bases, tips;
    m_arm.linkEnds(w, bases, tips);
    return minClearance(bases.data(), tips.data(), m_arm.size(), m_obstacles, m_margin,
                        [&](int j) -> const detail::SupportTable& {
                            return m_tables[static_cast<size_t>(m_prep[static_cast<size_t>(j)].table)];
                        });
}

bool CollisionChecker::motionValid(const Vec& a, const Vec& b) const {
    VerifyOptions opt;
    opt.margin = m_margin;
    opt.maxJointStep = kInf;
    const VerifyResult r = verifyPath(m_arm, m_obstacles, {a, b}, nullptr, nullptr, opt);
    return r.collisionFree;
}

// The free function of Verifier.h: the checker's clearance without building a checker (a support table only
// for a superellipse pair whose exact bound is within rounding of 0, which is rare).
ClearanceAt configurationClearance(const Arm& arm, const std::vector<Obstacle>& obstacles, const Vec& w,
                                   double margin) {
    std::vector<Vec2> bases, tips;
    arm.linkEnds(w, bases, tips);
    std::vector<std::pair<int, detail::SupportTable>> tables;
    const double m = std::isfinite(margin) ? std::max(margin, 0.0) : 0.0;
    return minClearance(bases.data(), tips.data(), arm.size(), obstacles, m,
                        [&](int j) -> const detail::SupportTable& {
                            for (const auto& [k, h] : tables)
                                if (k == j) return h;
                            tables.emplace_back(j, detail::SupportTable{});
                            detail::fillSupport(obstacles[static_cast<size_t>(j)], tables.back().second);
                            return tables.back().second;
                        });
}

}  // namespace hppm
