#include "hppm/geometry/Verifier.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>

#include "hppm/geometry/PairBounds.h"
#include "hppm/geometry/Shapes.h"
#include "hppm/geometry/Validity.h"
#include "hppm/geometry/VerifierPasses.h"
#include "hppm/model/SinCos.h"

namespace hppm {

namespace {

using detail::segDist;
using detail::SupportTable;
using verify::limitRows;
using verify::reason;
using verify::selfCollisionPass;
using verify::sweptBudget;

constexpr double kInf = std::numeric_limits<double>::infinity();

// The verification of one path. The state lives here so that the row, motion and candidate steps share it;
// everything is sized by links x obstacles, never by the path length.
//
// What it computes is what the straightforward check computes: every pair's clearance at every row, a
// bisection of every motion until both ends of every piece beat the piece's swept bound (on exact values),
// and the minimum over all the places evaluated. It only avoids the work that cannot change that answer:
// a pair whose clearance is provably above both the bound it is compared with and an upper bound on the
// minimum is not evaluated exactly (or at all), and exact superellipse distances that only the minimum
// could need wait until the end, when the minimum is known.
class PathVerifier {
public:
    PathVerifier(const Validity& val, const std::vector<Vec>& rows, const VerifyOptions& opt, VerifyResult& r)
        : m_arm(val.arm()),
          m_part(val.obstacleConstraint()),
          m_obs(val.obstacles()),
          m_margin(val.margin()),
          m_rows(rows),
          m_opt(opt),
          m_r(r) {}

    void run();

private:
    struct Low {
        int pair;
        double value;  // exact (or decision-equivalent) clearance at the row, at most the row's need
    };
    struct Pending {
        int pair;
        double ca, cb;  // clearance at both ends of the interval (inf: above every bound it will meet)
    };
    struct Interval {
        double ta, tb;
        size_t begin, count;  // its pairs: m_arena[begin, begin + count)
    };
    // A superellipse place whose cheap lower bound sufficed for the certification but not to rule it out as
    // the minimum: its exact distance is computed at the end, and only if it can still be the minimum.
    struct Candidate {
        double lower;
        double tau;
        int row;
        int pair;
    };

    void pass();
    void seed();
    double sweep(size_t i, std::vector<double>& D) const;
    void endsUpTo(int pos, const Vec& wa, const Vec* wb, double tau, std::vector<Vec2>& bases,
                  std::vector<Vec2>& tips, int& done) const;
    const SupportTable& table(int j) const { return m_part.table(j); }
    double evalPair(int p, const Vec2& a, const Vec2& b, double need, int row, double tau);
    void record(int pair, double cl, double err, int row, double tau);
    void addCandidate(const Candidate& c);
    void resolve(const Candidate& c);
    void evalRow(size_t i, const std::vector<double>& before, const std::vector<double>& after,
                 std::vector<Low>& low);
    void motion(size_t i, const std::vector<double>& D);
    bool stopRequested();
    // An upper bound on the minimum clearance: a pair that is provably above it cannot be the minimum.
    double best() const { return std::min({m_r.minClearance.clearance, m_minUpper, m_seed}); }

    const Arm& m_arm;
    const ObstacleConstraint& m_part;  // the seam's obstacle part: shapes, prepared data, support tables
    const std::vector<Obstacle>& m_obs;
    const double m_margin;
    const std::vector<Vec>& m_rows;
    const VerifyOptions& m_opt;
    VerifyResult& m_r;

    int m_v = 0, m_m = 0;
    std::vector<int> m_order, m_pos, m_parent;
    std::vector<double> m_len;
    std::vector<Vec2> m_bases, m_tips, m_scratchBases, m_scratchTips;
    // Row skipping: a pair evaluated at row r0 with clearance c is at least c - (S_t(i) - S_t(r0)) at row i,
    // S_t the running sum of link t's swept bounds. It needs no evaluation while that stays above
    // thr_t = max(m_halfD_t, best()): it then cannot trigger a bisection (m_halfD_t is at least half of every
    // swept bound of the link met so far; a larger one re-arms the link) nor be the minimum.
    // key = c + S_t(r0) - thr_t - slack; the pair is skipped while S_t < key.
    std::vector<double> m_key, m_S, m_minKey, m_halfD;
    std::vector<double> m_D, m_Dnext, m_none;  // swept bounds of motions i and i + 1; zeros
    double m_slackRel = 0;
    std::vector<Low> m_lowA, m_lowB;
    std::vector<Pending> m_arena, m_left, m_right;
    std::vector<Interval> m_stack;
    std::vector<Candidate> m_cands;  // a max-heap on `lower`, at most kMaxCandidates
    double m_dropped = kInf;         // smallest bound of a candidate dropped because the heap was full
    bool m_resolveOverflow = false;  // second pass: settle an overflowing candidate at once instead
    double m_minUpper = kInf;        // smallest upper bound at a candidate place (the minimum is not above)
    double m_seed = kInf;            // from sampled rows (and in a second pass the first pass's minimum)
    long long m_nextStopCheck = 0;
    long long m_budget = 0;      // distance checks the bisection of one pass may use
    long long m_bisections = 0;  // used so far in this pass
    static constexpr size_t kMaxCandidates = 64;
    static constexpr size_t kSeedRows = 16;
};

// Swept bounds of motion row i -> i + 1: a point of link t moves at most D_t = sum over t and its ancestors
// of L_j |dw_j| (chord <= arc), linearly in the motion parameter. Returns the largest |dw_j|.
double PathVerifier::sweep(size_t i, std::vector<double>& D) const {
    if (i + 1 >= m_rows.size()) {
        std::fill(D.begin(), D.end(), 0.0);
        return 0.0;
    }
    const double* a = m_rows[i].data();
    const double* b = m_rows[i + 1].data();
    const int* parent = m_parent.data();
    const double* len = m_len.data();
    double* d = D.data();
    double step = 0;
    for (int t : m_order) {
        const double dw = std::abs(b[t] - a[t]);
        step = std::max(step, dw);
        d[t] = len[t] * dw + (parent[t] < 0 ? 0.0 : d[parent[t]]);
    }
    return step;
}

// Link ends for the links at topological positions (done, pos], at configuration wa (wb null) or
// wa + tau (wb - wa).
void PathVerifier::endsUpTo(int pos, const Vec& wa, const Vec* wb, double tau, std::vector<Vec2>& bases,
                            std::vector<Vec2>& tips, int& done) const {
    for (int k = done + 1; k <= pos; ++k) {
        const int t = m_order[static_cast<size_t>(k)];
        const auto ut = static_cast<size_t>(t);
        const double w = wb ? wa[t] + tau * ((*wb)[t] - wa[t]) : wa[t];
        double s, c;
        sinCos(w, s, c);
        const Vec2 base = m_parent[ut] < 0 ? m_arm.base() : tips[static_cast<size_t>(m_parent[ut])];
        bases[ut] = base;
        tips[ut] = base + m_len[ut] * Vec2(c, s);
    }
    done = std::max(done, pos);
}

void PathVerifier::record(int pair, double cl, double err, int row, double tau) {
    if (cl < m_r.minClearance.clearance)
        m_r.minClearance = {cl, err, row, tau, pair / m_m, pair % m_m, -1, Constraint::Obstacle};
    if (cl <= 0 && !m_r.firstCollision)
        m_r.firstCollision = ClearanceAt{cl, err, row, tau, pair / m_m, pair % m_m, -1, Constraint::Obstacle};
}

// Clearance of pair p at the configuration whose link t has ends a, b; `need` is the bound that the swept
// check compares it with. The shape's verifier value (hppm/geometry/Shapes.h): exact when that is cheap
// (circles); otherwise a cheap certified lower bound when that already beats both `need` and best() (so that
// neither the certification nor the reported minimum can depend on the exact value); when it beats only
// `need`, the place becomes a candidate for an exact distance at the end; else the exact bound now. The
// chain is the collision rule's (PairBounds.h), so a row collides here iff the seam says so.
double PathVerifier::evalPair(int p, const Vec2& a, const Vec2& b, double need, int row, double tau) {
    ++m_r.distanceChecks;
    const int j = p % m_m;
    const auto uj = static_cast<size_t>(j);
    const detail::PairValue v = detail::ShapeOps::verifierValue(
        m_obs[uj], m_part.prep(j), [&]() -> const SupportTable& { return table(j); }, a, b, m_margin, need,
        std::max(need, best()));
    if (v.kind == detail::BoundKind::Exact) {
        record(p, v.value, v.error, row, tau);
    } else if (v.kind == detail::BoundKind::Candidate) {
        m_minUpper = std::min(m_minUpper, v.upper);
        addCandidate({v.value, tau, row, p});
    }
    return v.value;
}

// An upper bound on the minimum before the pass: exact clearances of circles and support-point distances of
// the nearest superellipse pairs at a few evenly spaced rows (every row is a place of the check, so each of
// these bounds the minimum from above). A good bound from the start lets the pass skip most of its work.
void PathVerifier::seed() {
    const size_t n = m_rows.size();
    const size_t samples = std::min(n, kSeedRows);
    struct Near {
        double lower;
        size_t row;
        int pair;
    };
    constexpr size_t kNear = 8;
    std::array<Near, kNear> near{};
    size_t held = 0;
    auto less = [](const Near& x, const Near& y) { return x.lower < y.lower; };
    for (size_t k = 0; k < samples; ++k) {
        const size_t i = samples == 1 ? 0 : k * (n - 1) / (samples - 1);
        int done = -1;
        endsUpTo(m_v - 1, m_rows[i], nullptr, 0.0, m_scratchBases, m_scratchTips, done);
        for (int t = 0; t < m_v; ++t) {
            const Vec2& a = m_scratchBases[static_cast<size_t>(t)];
            const Vec2& b = m_scratchTips[static_cast<size_t>(t)];
            for (int j = 0; j < m_m; ++j) {
                double value;
                if (detail::ShapeOps::cheapUpper(m_obs[static_cast<size_t>(j)], m_part.prep(j), a, b,
                                                 m_margin, value)) {
                    m_seed = std::min(m_seed, value);
                    continue;
                }
                const Near c{value, i, t * m_m + j};
                if (held < kNear) {
                    near[held++] = c;
                    std::push_heap(near.begin(), near.begin() + static_cast<std::ptrdiff_t>(held), less);
                } else if (c.lower < near[0].lower) {
                    std::pop_heap(near.begin(), near.end(), less);
                    near[kNear - 1] = c;
                    std::push_heap(near.begin(), near.end(), less);
                }
            }
        }
    }
    for (size_t k = 0; k < held; ++k) {
        const int t = near[k].pair / m_m, j = near[k].pair % m_m;
        const auto ut = static_cast<size_t>(t);
        int done = -1;
        endsUpTo(m_pos[ut], m_rows[near[k].row], nullptr, 0.0, m_scratchBases, m_scratchTips, done);
        m_seed = std::min(m_seed, detail::ShapeOps::upper(
                                      m_obs[static_cast<size_t>(j)], m_part.prep(j),
                                      [&]() -> const SupportTable& { return table(j); }, m_scratchBases[ut],
                                      m_scratchTips[ut], m_margin));
    }
}

void PathVerifier::addCandidate(const Candidate& c) {
    auto less = [](const Candidate& x, const Candidate& y) { return x.lower < y.lower; };
    if (m_cands.size() == kMaxCandidates && m_cands.front().lower > best()) {
        // Drop what can no longer be the minimum.
        const double b = best();
        std::erase_if(m_cands, [b](const Candidate& x) { return x.lower > b; });
        std::make_heap(m_cands.begin(), m_cands.end(), less);
    }
    if (m_cands.size() < kMaxCandidates) {
        m_cands.push_back(c);
        std::push_heap(m_cands.begin(), m_cands.end(), less);
        return;
    }
    // Full: keep the smallest bounds. The first pass only remembers the smallest bound it dropped (if the
    // minimum ends up above it, a second pass with the minimum known finds the candidates again); the second
    // settles the largest at once.
    Candidate out = c;
    if (c.lower < m_cands.front().lower) {
        std::pop_heap(m_cands.begin(), m_cands.end(), less);
        out = m_cands.back();
        m_cands.back() = c;
        std::push_heap(m_cands.begin(), m_cands.end(), less);
    }
    if (m_resolveOverflow) {
        resolve(out);
    } else {
        m_dropped = std::min(m_dropped, out.lower);
    }
}

// The exact distance at a candidate place (its configuration rebuilt exactly as it was evaluated).
void PathVerifier::resolve(const Candidate& c) {
    const int t = c.pair / m_m, j = c.pair % m_m;
    const auto row = static_cast<size_t>(c.row);
    const auto ut = static_cast<size_t>(t);
    int done = -1;
    endsUpTo(m_pos[ut], m_rows[row], c.tau > 0 ? &m_rows[row + 1] : nullptr, c.tau, m_scratchBases,
             m_scratchTips, done);
    // The candidate's cheap bound is folded in, as the chain does (the rule's value does not depend on when
    // the exact bound is computed).
    const detail::PairValue v =
        detail::ShapeOps::resolve(m_obs[static_cast<size_t>(j)], m_part.prep(j), m_scratchBases[ut],
                                  m_scratchTips[ut], m_margin, c.lower);
    record(c.pair, v.value, v.error, c.row, c.tau);
}

bool PathVerifier::stopRequested() {
    if (!m_opt.stop || m_r.distanceChecks < m_nextStopCheck) return m_r.cancelled;
    m_nextStopCheck = m_r.distanceChecks + 4096;
    if (m_opt.stop()) m_r.cancelled = true;
    return m_r.cancelled;
}

// Row i: the pairs whose derived bound no longer suffices are evaluated; `low` gets those at most the row's
// need (half the larger swept bound of the motions on either side), in pair order.
void PathVerifier::evalRow(size_t i, const std::vector<double>& before, const std::vector<double>& after,
                           std::vector<Low>& low) {
    low.clear();
    int done = -1;
    for (int t = 0; t < m_v; ++t) {
        const auto ut = static_cast<size_t>(t);
        const double S = m_S[ut];
        if (S < m_minKey[ut]) continue;
        const double need = 0.5 * std::max(before[ut], after[ut]);
        double minKey = kInf;
        for (int j = 0; j < m_m; ++j) {
            const int p = t * m_m + j;
            const auto up = static_cast<size_t>(p);
            if (S < m_key[up]) {
                minKey = std::min(minKey, m_key[up]);
                continue;
            }
            if (done < m_pos[ut]) endsUpTo(m_pos[ut], m_rows[i], nullptr, 0.0, m_bases, m_tips, done);
            const double c = evalPair(p, m_bases[ut], m_tips[ut], need, static_cast<int>(i), 0.0);
            if (c <= need) low.push_back({p, c});
            // S is at most the key while the pair is skipped: the rounding of the later additions to S is
            // below m_slackRel * (|key| + 1).
            const double key = S + (c - std::max(m_halfD[ut], best()));
            m_key[up] = key - m_slackRel * (std::abs(key) + 1.0);
            minKey = std::min(minKey, m_key[up]);
        }
        m_minKey[ut] = minKey;
    }
}

// Motion row i -> i + 1: bisect until every pair's clearance at both ends beats the swept bound of its half.
// Only pairs listed low at either row can need it (every other clearance is above half the swept bound).
// The pending pairs of every interval on the stack live in one arena, in stack order (top at the end).
void PathVerifier::motion(size_t i, const std::vector<double>& D) {
    m_arena.clear();
    auto a = m_lowA.begin(), b = m_lowB.begin();
    while (a != m_lowA.end() || b != m_lowB.end()) {
        int p;
        double ca = kInf, cb = kInf;
        if (b == m_lowB.end() || (a != m_lowA.end() && a->pair < b->pair)) {
            p = a->pair;
            ca = (a++)->value;
        } else if (a == m_lowA.end() || b->pair < a->pair) {
            p = b->pair;
            cb = (b++)->value;
        } else {
            p = a->pair;
            ca = (a++)->value;
            cb = (b++)->value;
        }
        const double half = 0.5 * D[static_cast<size_t>(p / m_m)];
        if (!(ca > half && cb > half)) m_arena.push_back({p, ca, cb});
    }
    if (m_arena.empty()) return;
    const Vec& wa = m_rows[i];
    const Vec& wb = m_rows[i + 1];
    m_stack.clear();
    m_stack.push_back({0.0, 1.0, 0, m_arena.size()});
    while (!m_stack.empty() && !m_r.firstCollision) {
        if (stopRequested()) break;
        if (m_bisections >= m_budget) {
            m_r.budgetExhausted = true;
            m_r.budgetRow = static_cast<int>(i);
            break;
        }
        const Interval iv = m_stack.back();
        m_stack.pop_back();
        const double tm = 0.5 * (iv.ta + iv.tb);
        const double half = 0.5 * (iv.tb - iv.ta);
        int upTo = -1;  // only the links of pending pairs and their ancestors
        for (size_t k = iv.begin; k < iv.begin + iv.count; ++k)
            upTo = std::max(upTo, m_pos[static_cast<size_t>(m_arena[k].pair / m_m)]);
        int done = -1;
        endsUpTo(upTo, wa, &wb, tm, m_bases, m_tips, done);
        m_left.clear();
        m_right.clear();
        for (size_t k = iv.begin; k < iv.begin + iv.count; ++k) {
            const Pending& q = m_arena[k];
            const auto t = static_cast<size_t>(q.pair / m_m);
            const double bound = 0.5 * half * D[t];
            const double mid = evalPair(q.pair, m_bases[t], m_tips[t], bound, static_cast<int>(i), tm);
            ++m_bisections;
            if (m_r.firstCollision) break;
            if (bound < m_opt.resolution) continue;  // resolved to the resolution: clear
            if (!(q.ca > bound && mid > bound)) m_left.push_back({q.pair, q.ca, mid});
            if (!(mid > bound && q.cb > bound)) m_right.push_back({q.pair, mid, q.cb});
        }
        if (m_r.firstCollision) break;
        // The popped interval was the top of the arena: its children take its place.
        m_arena.resize(iv.begin);
        if (!m_left.empty()) {
            m_stack.push_back({iv.ta, tm, m_arena.size(), m_left.size()});
            m_arena.insert(m_arena.end(), m_left.begin(), m_left.end());
        }
        if (!m_right.empty()) {
            m_stack.push_back({tm, iv.tb, m_arena.size(), m_right.size()});
            m_arena.insert(m_arena.end(), m_right.begin(), m_right.end());
        }
    }
}

// One pass over the path: row 0, then row i + 1 and the motion i -> i + 1 for every i (a collision found
// at a row is reported before one in the motion that ends there; after a collision only rows are checked).
void PathVerifier::pass() {
    const auto nv = static_cast<size_t>(m_v);
    std::fill(m_S.begin(), m_S.end(), 0.0);
    std::fill(m_minKey.begin(), m_minKey.end(), -kInf);
    std::fill(m_key.begin(), m_key.end(), -kInf);
    std::fill(m_halfD.begin(), m_halfD.end(), 0.0);
    m_cands.clear();
    m_dropped = kInf;
    std::vector<double>& D = m_D;
    std::vector<double>& Dnext = m_Dnext;
    std::vector<double>& none = m_none;
    std::fill(D.begin(), D.end(), 0.0);
    std::fill(none.begin(), none.end(), 0.0);
    // A larger swept bound than the skipping threshold assumed: re-arm the link (its pairs are evaluated at
    // the next row) with some headroom so that a slowly accelerating link is not re-armed at every row.
    auto rearm = [&](const std::vector<double>& d) {
        for (size_t t = 0; t < nv; ++t) {
            if (0.5 * d[t] > m_halfD[t]) {
                m_halfD[t] = 0.75 * d[t];
                m_minKey[t] = -kInf;
                std::fill_n(m_key.begin() + static_cast<std::ptrdiff_t>(t * static_cast<size_t>(m_m)), m_m,
                            -kInf);
            }
        }
    };
    m_r.maxJointStep = 0;
    m_r.maxJointStepRow = -1;
    m_r.uncheckedMotions = 0;
    m_r.firstUncheckedRow = -1;
    m_bisections = 0;
    // Swept bounds of motion i; false (and zero bounds) when the motion has a gap: it is not bisected (with a
    // step of 1e300 rad that would never end), so it is not certified and the path cannot be ok anyway.
    auto step = [&](size_t i, std::vector<double>& d) {
        const double s = sweep(i, d);
        if (s > m_r.maxJointStep || std::isnan(s)) {
            m_r.maxJointStep = s;
            m_r.maxJointStepRow = static_cast<int>(i);
        }
        const bool swept = s <= m_opt.maxJointStep &&
                           std::all_of(d.begin(), d.end(), [](double x) { return std::isfinite(x); });
        if (swept) return true;
        if (m_r.uncheckedMotions++ == 0) m_r.firstUncheckedRow = static_cast<int>(i);
        std::fill(d.begin(), d.end(), 0.0);
        return false;
    };
    bool swept = step(0, D);
    rearm(D);
    evalRow(0, none, D, m_lowA);
    for (size_t i = 0; i + 1 < m_rows.size() && !m_r.cancelled; ++i) {
        const bool sweptNext = step(i + 1, Dnext);
        for (size_t t = 0; t < nv; ++t) m_S[t] += D[t];
        if (!swept) {
            // The row after an unchecked motion is unrelated to the rows before it: no pair may be skipped
            // on a bound derived before the jump (its swept bound was left out of S).
            std::fill(m_minKey.begin(), m_minKey.end(), -kInf);
            std::fill(m_key.begin(), m_key.end(), -kInf);
        }
        rearm(Dnext);
        evalRow(i + 1, D, Dnext, m_lowB);
        if (swept && !m_r.firstCollision && !m_r.budgetExhausted && !stopRequested()) motion(i, D);
        std::swap(m_lowA, m_lowB);
        std::swap(D, Dnext);
        swept = sweptNext;
    }
    if (m_r.cancelled) return;
    std::sort_heap(m_cands.begin(), m_cands.end(),
                   [](const Candidate& x, const Candidate& y) { return x.lower < y.lower; });
    for (const Candidate& c : m_cands) {
        if (c.lower >= m_r.minClearance.clearance) break;
        resolve(c);
    }
}

void PathVerifier::run() {
    m_v = m_arm.size();
    m_m = static_cast<int>(m_obs.size());
    const auto nv = static_cast<size_t>(m_v);
    const auto nP = nv * static_cast<size_t>(m_m);
    m_order = m_arm.order();
    m_pos.assign(nv, 0);
    for (size_t k = 0; k < nv; ++k) m_pos[static_cast<size_t>(m_order[k])] = static_cast<int>(k);
    m_parent.resize(nv);
    m_len.resize(nv);
    for (int t = 0; t < m_v; ++t) {
        m_parent[static_cast<size_t>(t)] = m_arm.link(t).parent;
        m_len[static_cast<size_t>(t)] = m_arm.link(t).length;
    }
    m_bases.resize(nv);
    m_tips.resize(nv);
    m_scratchBases.resize(nv);
    m_scratchTips.resize(nv);
    // Each addition to S rounds by at most half an ulp of S, and S stays below a skipped pair's key.
    m_slackRel = 2.0 * (static_cast<double>(m_rows.size()) + 4.0) * std::numeric_limits<double>::epsilon();
    m_S.resize(nv);
    m_minKey.resize(nv);
    m_halfD.resize(nv);
    m_D.resize(nv);
    m_Dnext.resize(nv);
    m_none.resize(nv);
    m_key.resize(nP);
    m_lowA.reserve(nP);
    m_lowB.reserve(nP);
    m_cands.reserve(kMaxCandidates);

    m_budget = sweptBudget(m_opt, m_rows.size(), nP);
    seed();
    pass();
    if (m_r.cancelled || m_r.budgetExhausted || !(m_dropped < m_r.minClearance.clearance)) return;
    // Some candidate was dropped that could still be below the minimum: again, with the minimum known from
    // the start (so few places are candidates) and overflowing ones settled at once.
    m_seed = std::min(m_seed, m_r.minClearance.clearance);
    m_r.minClearance = ClearanceAt{};
    m_r.minClearance.clearance = kInf;
    m_r.firstCollision.reset();
    m_resolveOverflow = true;
    pass();
}

}  // namespace

std::string describe(const Arm& arm, const std::vector<Obstacle>& obstacles, const ClearanceAt& c) {
    return Validity(arm, obstacles, 0.0).describe(c);
}

VerifyResult verifyPath(const Arm& arm, const std::vector<Obstacle>& obstacles, const std::vector<Vec>& rows,
                        const Vec* start, const Vec* goal, const VerifyOptions& opt) {
    return verifyPath(Validity(arm, obstacles, opt.margin), rows, start, goal, opt);
}

VerifyResult verifyPath(const Validity& val, const std::vector<Vec>& rows, const Vec* start, const Vec* goal,
                        const VerifyOptions& opt) {
    VerifyResult r;
    const int v = val.dim();
    const std::vector<Obstacle>& obstacles = val.obstacles();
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

    if (obstacles.empty()) {
        for (size_t i = 0; i + 1 < rows.size(); ++i) {
            const double s = (rows[i + 1] - rows[i]).lpNorm<Eigen::Infinity>();
            if (s > r.maxJointStep) {
                r.maxJointStep = s;
                r.maxJointStepRow = static_cast<int>(i);
            }
        }
        r.collisionFree = true;
    } else {
        PathVerifier(val, rows, opt, r).run();  // the largest joint step comes with it
        r.collisionFree = !r.firstCollision && !r.cancelled && r.uncheckedMotions == 0 && !r.budgetExhausted;
    }
    if (!val.selfCollision().empty() && !r.cancelled) {
        selfCollisionPass(val, rows, opt, obstacles.empty(), r);
        r.collisionFree = r.collisionFree && !r.firstCollision && !r.cancelled && !r.budgetExhausted &&
                          r.uncheckedMotions == 0;
    }
    if (!val.limits().empty() && !r.cancelled) {
        limitRows(val.limits(), rows, r);
        r.collisionFree = r.collisionFree && !r.firstCollision;
    }
    r.gapFree = std::isfinite(r.maxJointStep) && r.maxJointStep <= opt.maxJointStep;

    r.ok = r.collisionFree && r.gapFree && r.startsAtStart && r.endsAtGoal;
    if (r.ok) return r;  // nothing to explain (a stream costs thousands of instructions)
    r.reason = reason(val, rows, opt, r);
    return r;
}

}  // namespace hppm
