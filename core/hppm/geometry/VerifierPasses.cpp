#include "hppm/geometry/VerifierPasses.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <sstream>

namespace hppm::verify {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Where a place comes in the order the passes report the first violation in: row 0, row 1, the motion 0 -> 1,
// row 2, the motion 1 -> 2, ... (a row before the motion that ends at it, as the obstacle pass checks them).
long long placeRank(const ClearanceAt& c) {
    return c.tau > 0 ? 2LL * (c.row + 1) + 1 : 2LL * c.row;
}

// The self-collision pass over one path (selfCollisionPass): its state shared by the row and motion steps.
class SelfPass {
public:
    SelfPass(const Validity& val, const std::vector<Vec>& rows, const VerifyOptions& opt, bool countGaps,
             VerifyResult& r)
        : m_self(val.selfCollision()),
          m_pairs(m_self.pairs()),
          m_np(static_cast<int>(m_pairs.size())),
          m_arm(val.arm()),
          m_rows(rows),
          m_opt(opt),
          m_countGaps(countGaps),
          m_r(r),
          m_budget(sweptBudget(opt, rows.size(), m_pairs.size())),
          m_w(m_arm.size()) {}

    void run() {
        const long long stopAt =
            m_r.firstCollision ? placeRank(*m_r.firstCollision) : std::numeric_limits<long long>::max();
        std::vector<double> here(static_cast<size_t>(m_np)), next(static_cast<size_t>(m_np));
        if (stopAt > 0 && !evalRow(0, here)) {
            for (size_t i = 1; i < m_rows.size(); ++i) {
                if (2LL * static_cast<long long>(i) >= stopAt || evalRow(i, next)) break;
                if (2LL * static_cast<long long>(i) + 1 >= stopAt || !motion(i - 1, here, next)) break;
                std::swap(here, next);
            }
        }
        if (m_first && (!m_r.firstCollision || placeRank(*m_first) < placeRank(*m_r.firstCollision)))
            m_r.firstCollision = m_first;
    }

private:
    struct Piece {
        double t0, t1, c0, c1;
    };

    // Records pair p's clearance c at a place; true when it is a violation.
    bool seen(double c, int p, int row, double tau) {
        ++m_r.distanceChecks;
        ClearanceAt a;
        a.clearance = std::isnan(c) ? -kInf : c;
        a.row = row;
        a.tau = tau;
        a.link = m_pairs[static_cast<size_t>(p)].i;
        a.otherLink = m_pairs[static_cast<size_t>(p)].j;
        a.kind = Constraint::Links;
        if (a.clearance < m_r.minClearance.clearance) m_r.minClearance = a;
        if (a.clearance > 0) return false;
        if (!m_first || a.tau < m_first->tau) m_first = a;  // within one place or one motion: the earliest
        return true;
    }

    // Row i's pair clearances into out; true when some pair is a violation.
    bool evalRow(size_t i, std::vector<double>& out) {
        m_arm.linkEnds(m_rows[i], m_bases, m_tips);
        bool bad = false;
        for (int p = 0; p < m_np; ++p) {
            out[static_cast<size_t>(p)] = m_self.pairClearance(p, m_bases.data(), m_tips.data());
            bad = seen(out[static_cast<size_t>(p)], p, static_cast<int>(i), 0.0) || bad;
        }
        return bad;
    }

    // The motion row i -> i + 1 (its rows' clearances in `ca` and `cb`); false when it stopped the pass.
    bool motion(size_t i, const std::vector<double>& ca, const std::vector<double>& cb) {
        const Vec& a = m_rows[i];
        const Vec& b = m_rows[i + 1];
        const double step = (b - a).lpNorm<Eigen::Infinity>();
        if (!(step <= m_opt.maxJointStep)) {
            if (m_countGaps && m_r.uncheckedMotions++ == 0) m_r.firstUncheckedRow = static_cast<int>(i);
            return true;
        }
        for (int p = 0; p < m_np; ++p) {
            if (!bisect(p, a, b, static_cast<int>(i), ca[static_cast<size_t>(p)], cb[static_cast<size_t>(p)]))
                return false;
        }
        return !m_first;
    }

    // Pair p along the motion a -> b (row `row`) from its end clearances; false when the budget ran out or
    // the caller cancelled.
    bool bisect(int p, const Vec& a, const Vec& b, int row, double ca, double cb) {
        const double rate = m_self.pairRate(p, a, b);
        m_stack.assign(1, {0.0, 1.0, ca, cb});
        while (!m_stack.empty()) {
            const Piece q = m_stack.back();
            m_stack.pop_back();
            if (m_first && m_first->tau <= q.t0) break;  // the pieces left lie right of a violation
            const double len = q.t1 - q.t0;
            if (0.5 * (q.c0 + q.c1 - rate * len) > 0) continue;  // certified clear
            if (0.5 * rate * len < m_opt.resolution) continue;   // resolved to the resolution
            if (!spend(row)) return false;
            const double tm = 0.5 * (q.t0 + q.t1);
            m_w = a + tm * (b - a);
            m_arm.linkEnds(m_w, m_bases, m_tips);
            const double cm = m_self.pairClearance(p, m_bases.data(), m_tips.data());
            if (!seen(cm, p, row, tm)) m_stack.push_back({tm, q.t1, cm, q.c1});
            m_stack.push_back({q.t0, tm, q.c0, cm});
        }
        return true;
    }

    // One more distance check in the motion after `row`: false when the budget is spent or the caller
    // stopped.
    bool spend(int row) {
        if (++m_used > m_budget) {
            m_r.budgetExhausted = true;
            if (m_r.budgetRow < 0 || row < m_r.budgetRow) m_r.budgetRow = row;
            return false;
        }
        if (m_opt.stop && m_used >= m_nextPoll) {
            m_nextPoll = m_used + 4096;
            if (m_opt.stop()) {
                m_r.cancelled = true;
                return false;
            }
        }
        return true;
    }

    const SelfCollisionConstraint& m_self;
    const std::vector<SelfCollisionConstraint::Pair>& m_pairs;
    const int m_np;
    const Arm& m_arm;
    const std::vector<Vec>& m_rows;
    const VerifyOptions& m_opt;
    const bool m_countGaps;
    VerifyResult& m_r;
    const long long m_budget;
    long long m_used = 0, m_nextPoll = 4096;
    std::vector<Vec2> m_bases, m_tips;
    std::vector<Piece> m_stack;
    Vec m_w;
    std::optional<ClearanceAt> m_first;
};

}  // namespace

long long sweptBudget(const VerifyOptions& opt, std::size_t rows, std::size_t pairs) {
    if (opt.sweptCheckBudget > 0) return opt.sweptCheckBudget;
    const double motions = rows > 1 ? static_cast<double>(rows - 1) : 1.0;
    const double automatic = std::max(16777216.0, 1024.0 * motions * static_cast<double>(pairs));
    return static_cast<long long>(std::min(automatic, 1e18));
}

void limitRows(const JointLimitConstraint& limits, const std::vector<Vec>& rows, VerifyResult& r) {
    for (size_t i = 0; i < rows.size(); ++i) {
        ClearanceAt c = limits.clearance(rows[i].data());
        c.row = static_cast<int>(i);
        if (c.clearance < r.minClearance.clearance) r.minClearance = c;
        if (c.clearance > 0) continue;
        const ClearanceAt* f = r.firstCollision ? &*r.firstCollision : nullptr;
        if (!f || c.row <= (f->tau > 0 ? f->row + 1 : f->row)) r.firstCollision = c;
    }
}

void selfCollisionPass(const Validity& val, const std::vector<Vec>& rows, const VerifyOptions& opt,
                       bool countGaps, VerifyResult& r) {
    SelfPass(val, rows, opt, countGaps, r).run();
}

std::string reason(const Validity& val, const std::vector<Vec>& rows, const VerifyOptions& opt,
                   const VerifyResult& r) {
    std::ostringstream why;
    if (r.cancelled) {
        why << "verification cancelled by the caller after " << r.distanceChecks << " distance checks";
    } else if (r.firstCollision) {
        const Constraint k = r.firstCollision->kind;
        why << (k == Constraint::JointMin || k == Constraint::JointMax ? "outside a joint limit at "
                : k == Constraint::Links                               ? "self-collision at "
                                                                       : "collision at ")
            << val.describe(*r.firstCollision) << " (clearance " << r.firstCollision->clearance << ")";
    } else if (!r.gapFree) {
        why << "gap after row " << r.maxJointStepRow << ": a joint moves " << r.maxJointStep << " rad (limit "
            << opt.maxJointStep << ")";
        if (r.uncheckedMotions > 0) {
            why << "; " << r.uncheckedMotions << (r.uncheckedMotions == 1 ? " motion" : " motions")
                << " with a gap not checked for collisions, the first after row " << r.firstUncheckedRow;
        }
    } else if (r.budgetExhausted) {
        why << "not certified: verification budget exhausted ("
            << sweptBudget(opt, rows.size(), static_cast<size_t>(val.dim()) * val.obstacles().size())
            << " swept-motion distance checks) in the motion after row " << r.budgetRow
            << "; that motion and the later ones are not checked for collisions";
    } else if (!r.collisionFree) {
        why << "the motion after row " << r.firstUncheckedRow
            << " is not checked for collisions: its swept bound is not finite";
    } else if (!r.startsAtStart) {
        why << "the first row is not the start pose";
    } else if (!r.endsAtGoal) {
        why << "the last row is not the goal pose";
    }
    return why.str();
}

}  // namespace hppm::verify
