#pragma once
// The tracker's step guard and its heap-free reason text (Tracker.cpp's; not an API: include only there).

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <vector>

#include "hppm/method/Homotopy.h"
#include "hppm/model/Numeric.h"

namespace hppm::tracker {

// A reason text built without the heap (snprintf into a fixed buffer, the numbers as an ostream writes
// them: %g), so that a run on a reused workspace and result allocates nothing, not even at its end.
class Why {
public:
    Why() { m_buf[0] = '\0'; }
    Why& operator<<(const char* t) { return put("%s", t); }
    Why& operator<<(int i) { return put("%d", i); }
    Why& operator<<(std::size_t i) { return put("%zu", i); }
    Why& operator<<(double d) { return put("%g", d); }
    const char* text() const { return m_buf; }

private:
    template <class T>
    Why& put(const char* fmt, T value) {
        if (m_n + 1 < sizeof m_buf) {
            const int k = std::snprintf(m_buf + m_n, sizeof m_buf - m_n, fmt, value);
            if (k > 0) m_n = std::min(m_n + static_cast<std::size_t>(k), sizeof m_buf - 1);
        }
        return *this;
    }
    char m_buf[512];  // only the first byte is set (in the constructor): a Why made every step costs nothing
    std::size_t m_n = 0;
};

// The step guard: a step is rejected when it leaves the joint limits, or when the implicit value of some
// (singular point, obstacle) pair has a different sign at the new configuration or at the chord's midpoint
// than at the last accepted one (a pole was crossed in between). Every pair is evaluated, at the cost of a
// few operations each on the field's point arrays (Homotopy::pairValues: no division). The new
// configuration's values usually come for free: the corrector's last field evaluation stored them, at a
// configuration within the last corrector step of the new one. They are used when no pair can change sign
// over that distance (a point moves at most sum_j L_j |dw_j|, and an implicit function changes by at most its
// Lipschitz constant over the reachable disc times that); otherwise the new configuration is evaluated.
class StepGuard {
public:
    /// `last` is the corrector's explicit output (the pair values of its last evaluation and their angles);
    /// `prev` holds the last accepted configuration's values. Both live in the workspace.
    StepGuard(const Homotopy& h, HomotopyWorkspace& ws, PairSample& last, std::vector<double>& prev)
        : m_h(h), m_arm(h.arm()), m_ws(ws), m_last(last), m_prev(prev) {
        if (!h.selfCollision().empty()) {  // sized once: a step allocates nothing
            m_bases.resize(static_cast<size_t>(m_arm.size()));
            m_tips.resize(static_cast<size_t>(m_arm.size()));
        }
    }

    void reset(const Vec& w) { m_h.pairValues(w.data(), m_prev.data(), m_ws); }

    /// True if some pair changes sign between the last accepted configuration and `next` or `mid`. Nothing is
    /// committed on acceptance: a `next` that passes has the old signs, so its values replace the old ones
    /// here, and a rejected step keeps those signs.
    bool crossed(const Vec& next, const Vec& mid) {
        // The joint limits, the validity seam's part: a step may not leave them (their hyperplanes carry the
        // field's limit poles; the accepted configurations are inside, so leaving is crossing).
        const JointLimitConstraint& limits = m_h.limits();
        if (!limits.empty() && (!limits.contains(next.data()) || !limits.contains(mid.data()))) return true;
        // Self-collision (when the arm asks for it): the field has no terms for it, so the guard refuses a
        // step whose end or chord midpoint brings two links within the margin; the verifier certifies the
        // motions.
        if (!m_h.selfCollision().empty() && (!clearOfItself(next) || !clearOfItself(mid))) return true;
        // The new configuration first, while the field's last values are still those of the corrector.
        const double* last = m_last.values.data();
        const double* lastW = m_last.angles.data();
        const double motion = m_h.fieldModel().motionBound(lastW, next.data()) * (1 + 1e-9) + 1e-300;
        if (nearestBoundary(last) > motion) {
            if (flips(last)) return true;
            std::copy(last, last + m_prev.size(), m_prev.begin());
        } else {
            double* exact = m_last.values.data();
            m_h.pairValues(next.data(), exact, m_ws);
            if (flips(exact)) return true;
            std::copy(exact, exact + m_prev.size(), m_prev.begin());
        }
        // The new configuration has the old one's signs, so m_prev may hold its values already (only their
        // signs are compared); the midpoint goes into the corrector's buffer, whose values are used up.
        m_h.pairValues(mid.data(), m_last.values.data(), m_ws);
        return flips(m_last.values.data());
    }

private:
    bool clearOfItself(const Vec& w) {
        m_arm.linkEnds(w, m_bases, m_tips);
        return m_h.selfCollision().scan(m_bases.data(), m_tips.data()) < 0;
    }
    // Two lanes at a time (hppm/model/Numeric.h: the comparisons and the minimum compile to branch-free
    // vector code). Whether some value of c has another sign (> 0 or not) than the last accepted
    // configuration's.
    bool flips(const double* c) const {
        const size_t n = m_prev.size();
        const double* p = m_prev.data();
        const D2 zero{};
        I2 acc{};
        size_t i = 0;
        for (; i + 2 <= n; i += 2) acc |= (load2(c + i) > zero) ^ (load2(p + i) > zero);
        bool any = (acc[0] | acc[1]) != 0;
        if (i < n) any = any || ((c[i] > 0) != (p[i] > 0));
        return any;
    }
    // The smallest |c_i| / Lipschitz_i: a lower bound on how far any point is from changing sign. NaN
    // counts as 0 (evaluate exactly).
    double nearestBoundary(const double* c) const {
        const auto np = static_cast<size_t>(m_h.singularPointCount());
        const std::vector<double>& invLip = m_h.pairInverseLipschitz();
        constexpr double kInf = std::numeric_limits<double>::infinity();
        const I2 absMask{0x7fffffffffffffff, 0x7fffffffffffffff};
        double best = kInf;
        for (size_t j = 0; j < invLip.size(); ++j, c += np) {
            D2 m{kInf, kInf};
            size_t i = 0;
            for (; i + 2 <= np; i += 2) {
                const D2 t = std::bit_cast<D2>(std::bit_cast<I2>(load2(c + i)) & absMask);
                const I2 less = t < m, nan = t != t;  // a NaN lane sets the minimum to 0
                m = std::bit_cast<D2>(((std::bit_cast<I2>(t) & less) | (std::bit_cast<I2>(m) & ~less)) &
                                      ~nan);
            }
            double low = std::min(m[0], m[1]);
            for (; i < np; ++i) low = std::isnan(c[i]) ? 0.0 : std::min(low, std::abs(c[i]));
            best = std::min(best, low * invLip[j]);
        }
        return best;
    }

    const Homotopy& m_h;
    const Arm& m_arm;  // the homotopy's own copy
    HomotopyWorkspace& m_ws;
    PairSample& m_last;
    std::vector<double>& m_prev;
    std::vector<Vec2> m_bases, m_tips;  // link ends for the self-collision test (sized only when it is on)
};

}  // namespace hppm::tracker
