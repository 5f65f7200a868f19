#include "hppm/Verifier.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <sstream>

namespace hppm {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Lower bound on the distance from segment [a, b] to the axis-aligned box |x - c| <= h (0 if they meet).
double segmentBoxDistance(const Vec2& a, const Vec2& b, const Vec2& c, const Vec2& h) {
    // Liang-Barsky clip: does the segment enter the box?
    Vec2 d = b - a;
    double t0 = 0, t1 = 1;
    bool hits = true;
    for (int i = 0; i < 2 && hits; ++i) {
        const double lo = c[i] - h[i] - a[i], hi = c[i] + h[i] - a[i];
        if (d[i] == 0) {
            if (lo > 0 || hi < 0) hits = false;
        } else {
            double ta = lo / d[i], tb = hi / d[i];
            if (ta > tb) std::swap(ta, tb);
            t0 = std::max(t0, ta);
            t1 = std::min(t1, tb);
            if (t0 > t1) hits = false;
        }
    }
    if (hits) return 0.0;
    auto pointBox = [&](const Vec2& p) {
        const double dx = std::max(std::abs(p.x() - c.x()) - h.x(), 0.0);
        const double dy = std::max(std::abs(p.y() - c.y()) - h.y(), 0.0);
        return std::sqrt(dx * dx + dy * dy);  // coordinates are bounded (Limits): no overflow, no hypot
    };
    double best = std::min(pointBox(a), pointBox(b));
    for (int sx = -1; sx <= 1; sx += 2) {
        for (int sy = -1; sy <= 1; sy += 2) {
            best = std::min(best, pointSegmentDistance(c + Vec2(sx * h.x(), sy * h.y()), a, b));
        }
    }
    return best;
}

struct PairValue {
    double clearance;  // certified lower bound of distance - margin
    double error;      // upper - lower of the distance (0 when only the fast bound was used)
};

// Precomputed geometry of a superellipse for cheap certified bounds (no pow at check time): support values
// h_k along K fixed unit normals n_k, and the boundary points that attain them. For a segment [A, B]
// (relative to the centre): max_k (min(n_k.A, n_k.B) - h_k) is a lower bound on the distance (separating
// axes), min_k dist(p_k, [A, B]) an upper bound (p_k are points of the shape).
constexpr int kAxes = 64;
struct SupportTable {
    std::array<double, kAxes> nx{}, ny{}, h{};
    std::array<Vec2, kAxes> p{};
    double outer = 0;  // radius of the circumscribed circle (the box's corner): the cheapest lower bound
};
SupportTable supportTable(const Obstacle& o) {
    SupportTable t;
    const double a = o.semiAxes.x(), b = o.semiAxes.y(), e = o.exponent, q = e / (e - 1.0);
    t.outer = std::hypot(a, b);
    for (int k = 0; k < kAxes; ++k) {
        const double th = 2 * std::numbers::pi * k / kAxes;
        const double nx = std::cos(th), ny = std::sin(th);
        const double mx = a * nx, my = b * ny;
        const double m = std::max(std::abs(mx), std::abs(my));
        const double h = m * std::pow(std::pow(std::abs(mx) / m, q) + std::pow(std::abs(my) / m, q), 1.0 / q);
        const auto ku = static_cast<size_t>(k);
        t.nx[ku] = nx;
        t.ny[ku] = ny;
        t.h[ku] = h;
        t.p[ku] = Vec2(a * std::copysign(std::pow(std::abs(mx) / h, q - 1), mx),
                       b * std::copysign(std::pow(std::abs(my) / h, q - 1), my));
    }
    return t;
}
double tableLower(const SupportTable& t, const Vec2& A, const Vec2& B) {
    double best = -kInf;
    for (size_t k = 0; k < static_cast<size_t>(kAxes); ++k) {
        const double g =
            std::min(t.nx[k] * A.x() + t.ny[k] * A.y(), t.nx[k] * B.x() + t.ny[k] * B.y()) - t.h[k];
        best = std::max(best, g);
    }
    return best;
}
double tableUpper(const SupportTable& t, const Vec2& A, const Vec2& B) {
    double best = kInf;
    for (const Vec2& p : t.p) best = std::min(best, pointSegmentDistance(p, A, B));
    return best;
}

// Cheap certified bounds on distance - margin of segment [a, b] to obstacle o (exact for circles).
struct Bounds {
    double lower, upper;
};
Bounds cheapBounds(const Obstacle& o, const SupportTable* t, const Vec2& a, const Vec2& b, double margin) {
    if (o.shape == Shape::Circle || !t) {
        const double d = pointSegmentDistance(o.center, a, b) - o.radius - margin;
        return {d, std::max(d, -margin)};
    }
    const Vec2 A = a - o.center, B = b - o.center;
    const double lo = std::max(segmentBoxDistance(a, b, o.center, o.semiAxes), tableLower(*t, A, B));
    return {lo - margin, tableUpper(*t, A, B) - margin};
}

// Clearance of segment [a, b] to obstacle o. The exact (tight) computation runs only when the cheap bounds
// are not already above `need`: first the box, then the precomputed separating axes.
PairValue pairClearance(const Obstacle& o, const Vec2& a, const Vec2& b, double margin, double need,
                        long long& checks, const SupportTable* table = nullptr) {
    ++checks;
    if (o.shape == Shape::Superellipse) {
        if (table) {
            const double circle = pointSegmentDistance(o.center, a, b) - table->outer - margin;
            if (circle > need) return {circle, kInf};
        }
        const double fast = segmentBoxDistance(a, b, o.center, o.semiAxes) - margin;
        if (fast > need) return {fast, kInf};
        if (table) {
            const double lo = std::max(fast, tableLower(*table, a - o.center, b - o.center) - margin);
            if (lo > need) return {lo, kInf};
        }
    }
    const SegmentDistance d = segmentDistance(o, a, b);
    return {d.intersects ? std::min(d.lower, 0.0) - margin : d.lower - margin, d.upper - d.lower};
}

}  // namespace

ClearanceAt configurationClearance(const Arm& arm, const std::vector<Obstacle>& obstacles, const Vec& w,
                                   double margin) {
    std::vector<Vec2> bases, tips;
    arm.linkEnds(w, bases, tips);
    ClearanceAt best;
    best.clearance = kInf;
    const int m = static_cast<int>(obstacles.size());
    // Cheap lower bounds first (exact for circles, the box for superellipses), then exact distances in
    // ascending order of the bound until the bound exceeds the best exact value: the same minimum, with an
    // exact superellipse distance only for the pairs that can attain it.
    struct Cand {
        double lower;
        int link, obstacle;
    };
    std::vector<Cand> cands;
    cands.reserve(static_cast<size_t>(arm.size() * m));
    for (int t = 0; t < arm.size(); ++t) {
        for (int j = 0; j < m; ++j) {
            const Obstacle& o = obstacles[static_cast<size_t>(j)];
            const Vec2& a = bases[static_cast<size_t>(t)];
            const Vec2& b = tips[static_cast<size_t>(t)];
            const double lo = o.shape == Shape::Circle ? pointSegmentDistance(o.center, a, b) - o.radius
                                                       : segmentBoxDistance(a, b, o.center, o.semiAxes);
            cands.push_back({lo - margin, t, j});
        }
    }
    std::sort(cands.begin(), cands.end(), [](const Cand& x, const Cand& y) {
        return x.lower < y.lower ||
               (x.lower == y.lower && (x.link < y.link || (x.link == y.link && x.obstacle < y.obstacle)));
    });
    long long checks = 0;
    for (const Cand& c : cands) {
        if (c.lower > best.clearance) break;
        const auto pv =
            pairClearance(obstacles[static_cast<size_t>(c.obstacle)], bases[static_cast<size_t>(c.link)],
                          tips[static_cast<size_t>(c.link)], margin, best.clearance, checks);
        if (pv.clearance < best.clearance) {
            best.clearance = pv.clearance;
            best.errorBound = pv.error;
            best.link = c.link;
            best.obstacle = c.obstacle;
        }
    }
    return best;
}

std::string describe(const Arm& arm, const std::vector<Obstacle>& obstacles, const ClearanceAt& c) {
    std::ostringstream s;
    if (c.row >= 0) {
        s << "row " << c.row;
        if (c.tau > 0) s << " (+" << c.tau << " towards row " << c.row + 1 << ")";
        s << ", ";
    }
    s << "link " << (c.link >= 0 ? arm.link(c.link).name : std::string("?")) << ", obstacle "
      << (c.obstacle >= 0 ? obstacles[static_cast<size_t>(c.obstacle)].name : std::string("?"));
    return s.str();
}

VerifyResult verifyPath(const Arm& arm, const std::vector<Obstacle>& obstacles, const std::vector<Vec>& rows,
                        const Vec* start, const Vec* goal, const VerifyOptions& opt) {
    VerifyResult r;
    const int v = arm.size();
    const int m = static_cast<int>(obstacles.size());
    r.minClearance.clearance = kInf;
    if (rows.empty()) {
        r.reason = "the path has no rows";
        return r;
    }
    for (size_t i = 0; i < rows.size(); ++i) {
        if (rows[i].size() != v || !rows[i].allFinite()) {
            r.reason = "row " + std::to_string(i) + " is not " + std::to_string(v) + " finite angles";
            return r;
        }
    }
    r.startsAtStart = !start || (rows.front() - *start).lpNorm<Eigen::Infinity>() <= opt.endpointTolerance;
    r.endsAtGoal = !goal || (rows.back() - *goal).lpNorm<Eigen::Infinity>() <= opt.endpointTolerance;

    r.gapFree = true;
    for (size_t i = 0; i + 1 < rows.size(); ++i) {
        const double s = (rows[i + 1] - rows[i]).lpNorm<Eigen::Infinity>();
        if (s > r.maxJointStep) {
            r.maxJointStep = s;
            r.maxJointStepRow = static_cast<int>(i);
        }
    }
    r.gapFree = r.maxJointStep <= opt.maxJointStep;

    const int P = v * m;
    std::vector<Vec2> bases, tips;
    std::vector<SupportTable> tables(static_cast<size_t>(m));
    for (int j = 0; j < m; ++j) {
        if (obstacles[static_cast<size_t>(j)].shape == Shape::Superellipse) {
            tables[static_cast<size_t>(j)] = supportTable(obstacles[static_cast<size_t>(j)]);
        }
    }
    auto tableOf = [&](int j) {
        return obstacles[static_cast<size_t>(j)].shape == Shape::Superellipse
                   ? &tables[static_cast<size_t>(j)]
                   : nullptr;
    };
    // An upper bound U on the minimum clearance, from cheap bounds: a pair whose lower bound exceeds U cannot
    // be the minimum, so it needs an exact distance only when a swept-motion bound asks for more than its
    // cheap lower bound gives. U comes from the 32 (row, pair)s with the smallest cheap lower bounds, kept in
    // a fixed-size max-heap (no memory that grows with the path).
    double U = kInf;
    // Circles have a cheap exact distance: the pre-pass pays only when there is a superellipse.
    const bool anySuperellipse = std::any_of(
        obstacles.begin(), obstacles.end(), [](const Obstacle& o) { return o.shape == Shape::Superellipse; });
    if (m > 0 && anySuperellipse) {
        struct Cand {
            double lower;
            int row, pair;
        };
        constexpr size_t kKeep = 32;
        std::array<Cand, kKeep> heap{};
        size_t held = 0;
        auto less = [](const Cand& x, const Cand& y) { return x.lower < y.lower; };
        // Any subset gives a valid U; rows are sampled so that the pre-pass stays at ~4096 pair bounds.
        const size_t stride = std::max<size_t>(1, rows.size() * static_cast<size_t>(P) / 4096);
        for (size_t i = 0; i < rows.size(); i += stride) {
            arm.linkEnds(rows[i], bases, tips);
            for (int p = 0; p < P; ++p) {
                const int t = p / m, j = p % m;
                const Obstacle& o = obstacles[static_cast<size_t>(j)];
                const Vec2& a = bases[static_cast<size_t>(t)];
                const Vec2& b = tips[static_cast<size_t>(t)];
                const double lo = o.shape == Shape::Circle ? pointSegmentDistance(o.center, a, b) - o.radius
                                                           : segmentBoxDistance(a, b, o.center, o.semiAxes);
                const Cand c{lo, static_cast<int>(i), p};
                if (held < kKeep) {
                    heap[held++] = c;
                    std::push_heap(heap.begin(), heap.begin() + static_cast<std::ptrdiff_t>(held), less);
                } else if (lo < heap[0].lower) {
                    std::pop_heap(heap.begin(), heap.end(), less);
                    heap[kKeep - 1] = c;
                    std::push_heap(heap.begin(), heap.end(), less);
                }
            }
        }
        for (size_t c = 0; c < held; ++c) {
            arm.linkEnds(rows[static_cast<size_t>(heap[c].row)], bases, tips);
            const int t = heap[c].pair / m, j = heap[c].pair % m;
            U = std::min(
                U, cheapBounds(obstacles[static_cast<size_t>(j)], tableOf(j), bases[static_cast<size_t>(t)],
                               tips[static_cast<size_t>(t)], opt.margin)
                       .upper);
        }
    }
    auto record = [&](int pair, double cl, double err, int row, double tau) {
        if (cl < r.minClearance.clearance) {
            r.minClearance = {cl, err, row, tau, pair / std::max(m, 1), pair % std::max(m, 1)};
        }
        if (cl <= 0 && !r.firstCollision)
            r.firstCollision = ClearanceAt{cl, err, row, tau, pair / m, pair % m};
    };
    // Clearance of `pair` at the configuration whose link ends are in bases/tips; `need` is the swept bound
    // it must beat (an exact distance runs only when the cheap bounds do not already beat it).
    auto evalPair = [&](int p, double need, int row, double tau) {
        const int t = p / m, j = p % m;
        const double want = std::max(need, std::min(U, r.minClearance.clearance));
        const auto pv =
            pairClearance(obstacles[static_cast<size_t>(j)], bases[static_cast<size_t>(t)],
                          tips[static_cast<size_t>(t)], opt.margin, want, r.distanceChecks, tableOf(j));
        record(p, pv.clearance, pv.error, row, tau);
        return pv.clearance;
    };

    if (m == 0) {
        r.collisionFree = true;
    } else {
        // Swept bound of every link for the motion row i -> i + 1: a point of link t moves at most
        // D_t = sum over t and its ancestors of L_j |dw_j| (chord <= arc), linearly in the motion parameter.
        // One pass in topological order: D_t = L_t |dw_t| + D_parent.
        const auto nv = static_cast<size_t>(v);
        const auto nP = static_cast<size_t>(P);
        auto sweepOf = [&](size_t i, std::vector<double>& D) {
            if (i + 1 >= rows.size()) {
                std::fill(D.begin(), D.end(), 0.0);
                return;
            }
            for (int t : arm.order()) {
                const Link& L = arm.link(t);
                const double own = L.length * std::abs(rows[i + 1][t] - rows[i][t]);
                D[static_cast<size_t>(t)] = own + (L.parent < 0 ? 0.0 : D[static_cast<size_t>(L.parent)]);
            }
        };
        // Rows and motions in one pass over the path with rolling buffers: the clearances of rows i and
        // i + 1 and the swept bounds of motions i - 1, i and i + 1. Memory does not grow with the path.
        std::vector<double> sweepPrev(nv, 0.0), sweepCur(nv), sweepNext(nv), clA(nP), clB(nP);
        // Row i + 1 from row i: a pair's clearance can drop by at most the swept bound of the motion, so
        // `previous - D_t` is a certified lower bound at row i + 1. When that already beats both what the
        // motions on either side need and min(U, current minimum) (so the pair cannot be the minimum), it is
        // used as is and the pair is not evaluated; the row's link ends are computed only if some pair is.
        auto evalRow = [&](size_t i, const std::vector<double>& before, const std::vector<double>& after,
                           const std::vector<double>* previous, std::vector<double>& out) {
            bool ends = false;
            for (int p = 0; p < P; ++p) {
                const auto t = static_cast<size_t>(p / m);
                const double need = 0.5 * std::max(before[t], after[t]);
                if (previous) {
                    const double derived = (*previous)[static_cast<size_t>(p)] - before[t];
                    if (derived > need && derived > std::min(U, r.minClearance.clearance)) {
                        out[static_cast<size_t>(p)] = derived;
                        continue;
                    }
                }
                if (!ends) {
                    arm.linkEnds(rows[i], bases, tips);
                    ends = true;
                }
                out[static_cast<size_t>(p)] = evalPair(p, need, static_cast<int>(i), 0.0);
            }
        };
        // Motions: bisect until every pair's clearance at both ends beats the swept bound of its half. The
        // pending pairs of every interval on the stack live in one arena, in stack order (top at the end), so
        // the bisection reuses its memory from motion to motion.
        struct Pending {
            int pair;
            double ca, cb;  // clearance at both ends of the interval
        };
        struct Interval {
            double ta, tb;
            size_t begin, count;  // its pairs: arena[begin, begin + count)
        };
        std::vector<Pending> arena, left, right;
        std::vector<Interval> stack;
        Vec w(v);
        long long nextStopCheck = 0;
        auto motion = [&](size_t i, const std::vector<double>& D) {
            arena.clear();
            for (int p = 0; p < P; ++p) {
                const double Dp = D[static_cast<size_t>(p / m)];
                const double ca = clA[static_cast<size_t>(p)], cb = clB[static_cast<size_t>(p)];
                if (!(ca > 0.5 * Dp && cb > 0.5 * Dp)) arena.push_back({p, ca, cb});
            }
            if (arena.empty()) return;
            stack.clear();
            stack.push_back({0.0, 1.0, 0, arena.size()});
            while (!stack.empty() && !r.firstCollision && !r.cancelled) {
                if (opt.stop && r.distanceChecks >= nextStopCheck) {
                    nextStopCheck = r.distanceChecks + 4096;
                    if (opt.stop()) {
                        r.cancelled = true;
                        break;
                    }
                }
                const Interval iv = stack.back();
                stack.pop_back();
                const double tm = 0.5 * (iv.ta + iv.tb);
                const double half = 0.5 * (iv.tb - iv.ta);
                w = rows[i] + tm * (rows[i + 1] - rows[i]);
                arm.linkEnds(w, bases, tips);
                left.clear();
                right.clear();
                for (size_t k = iv.begin; k < iv.begin + iv.count; ++k) {
                    const Pending& q = arena[k];
                    const double bound = 0.5 * half * D[static_cast<size_t>(q.pair / m)];
                    const double mid = evalPair(q.pair, bound, static_cast<int>(i), tm);
                    if (r.firstCollision) break;
                    if (bound < opt.resolution) continue;  // resolved to the resolution: clear
                    if (!(q.ca > bound && mid > bound)) left.push_back({q.pair, q.ca, mid});
                    if (!(mid > bound && q.cb > bound)) right.push_back({q.pair, mid, q.cb});
                }
                if (r.firstCollision) break;
                // The popped interval was the top of the arena: its children take its place.
                arena.resize(iv.begin);
                if (!left.empty()) {
                    stack.push_back({iv.ta, tm, arena.size(), left.size()});
                    arena.insert(arena.end(), left.begin(), left.end());
                }
                if (!right.empty()) {
                    stack.push_back({tm, iv.tb, arena.size(), right.size()});
                    arena.insert(arena.end(), right.begin(), right.end());
                }
            }
        };
        sweepOf(0, sweepCur);
        evalRow(0, sweepPrev, sweepCur, nullptr, clA);
        for (size_t i = 0; i + 1 < rows.size(); ++i) {
            sweepOf(i + 1, sweepNext);
            evalRow(i + 1, sweepCur, sweepNext, &clA, clB);
            if (!r.firstCollision && !r.cancelled) motion(i, sweepCur);
            std::swap(clA, clB);
            std::swap(sweepPrev, sweepCur);
            std::swap(sweepCur, sweepNext);
        }
        r.collisionFree = !r.firstCollision && !r.cancelled;
    }

    r.ok = r.collisionFree && r.gapFree && r.startsAtStart && r.endsAtGoal;
    std::ostringstream why;
    if (r.cancelled) {
        why << "verification cancelled by the caller after " << r.distanceChecks << " distance checks";
    } else if (!r.collisionFree) {
        why << "collision at " << describe(arm, obstacles, *r.firstCollision) << " (clearance "
            << r.firstCollision->clearance << ")";
    } else if (!r.gapFree) {
        why << "gap after row " << r.maxJointStepRow << ": a joint moves " << r.maxJointStep << " rad (limit "
            << opt.maxJointStep << ")";
    } else if (!r.startsAtStart) {
        why << "the first row is not the start pose";
    } else if (!r.endsAtGoal) {
        why << "the last row is not the goal pose";
    }
    r.reason = why.str();
    return r;
}

}  // namespace hppm
