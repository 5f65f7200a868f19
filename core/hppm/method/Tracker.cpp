#include "hppm/method/Tracker.h"

#include <Eigen/Dense>
#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <limits>
#include <memory>

#include "hppm/model/Numeric.h"

namespace hppm {

const char* statusName(Status s) {
    switch (s) {
        case Status::ReachedGoal:
            return "reached_goal";
        case Status::OtherRoot:
            return "other_root";
        case Status::ReturnedBelowZero:
            return "returned_below_zero";
        case Status::Diverged:
            return "diverged";
        case Status::CorrectorFailed:
            return "corrector_failed";
        case Status::MaxSteps:
            return "max_steps";
        case Status::Cancelled:
            return "cancelled";
        case Status::Unsafe:
            return "unsafe";
        case Status::InvalidInput:
            return "invalid_input";
    }
    return "unknown";
}

template <class State>
struct RunState {
    State center, dir, predDir, x, xNew, dirPrev, xLin;
};

namespace detail {

// The full system's vectors and matrices (v + 1 unknowns), sized once.
struct FullScratch {
    Vec Hv, F, Fn, dx, y, By, rhs, rowT, b;
    Mat J, Jf, B;
    Eigen::PartialPivLU<Mat> lu;
    void resize(int v);
    std::size_t bytes() const;
};

// Everything a run works in: the homotopy's evaluation scratch, the corrector's last pair values (its
// explicit output for the step guard) and the guard's accepted ones, the full system's scratch and state
// (the plane system's state is two numbers each, on the stack), the band's and the loop's full points.
struct FullBuffers {
    FullScratch scratch;
    RunState<Vec> state;
};
struct TrackBuffers {
    HomotopyWorkspace hw;
    PairSample last;
    std::vector<double> prev;
    std::unique_ptr<FullBuffers> full;  // made for the full tracker only
    Vec chord, root, wMid, wNew;        // dim v
    Vec xcFull, xFull;                  // dim v + 1: the centre and the accepted point
    void prepare(const Homotopy& h, const PlannerSettings& o);
    std::size_t bytes() const;
};

}  // namespace detail

namespace {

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

// The full system [H; S] in x = (w, lambda), v + 1 unknowns. All its scratch is the workspace's FullScratch
// (sized once), so that a step allocates nothing.
class FullSystem {
public:
    using State = Vec;
    static constexpr bool kQuadraticPredictor = false;  // the paper's vector (chord) predictor
    /// `pairs` (may be null): where the corrector's evaluations leave their pair values for the step guard.
    FullSystem(const Homotopy& h, const PlannerSettings& o, detail::FullScratch& sc, HomotopyWorkspace& ws,
               PairSample* pairs)
        : m_h(h),
          m_o(o),
          m_v(h.dim()),
          m_ws(ws),
          m_pairs(pairs),
          Hv(sc.Hv),
          F(sc.F),
          Fn(sc.Fn),
          dx(sc.dx),
          y(sc.y),
          By(sc.By),
          rhs(sc.rhs),
          rowT(sc.rowT),
          b(sc.b),
          J(sc.J),
          Jf(sc.Jf),
          B(sc.B),
          lu(sc.lu) {}

    State makeState() const { return Vec::Zero(m_v + 1); }
    void startPoint(Vec& p) const {
        p.head(m_v) = m_h.start();
        p[m_v] = 0.0;
    }
    // The orientation at the start: lambda increasing.
    void initialOrient(Vec& dir) const { dir = Vec::Unit(m_v + 1, m_v); }
    void toFull(const Vec& p, Vec& x) const { x = p; }
    double dot(const Vec& a, const Vec& b2) const { return a.dot(b2); }
    double lambdaOf(const Vec& p) const { return p[m_v]; }

    // Unit tangent at p (null vector of the v x (v+1) Jacobian), oriented along `orient`.
    void tangent(const Vec& p, const Vec& orient, Vec& t, TrackStats& st) {
        m_h.HJ(p, Hv, J, m_ws);
        ++st.hEvaluations;
        ++st.jacobianEvaluations;
        Jf.topRows(m_v) = J;
        Jf.row(m_v) = orient.transpose();
        b.setZero();
        b[m_v] = 1.0;
        lu.compute(Jf);
        t.noalias() = lu.solve(b);
        const double nt = t.norm();
        if (!t.allFinite() || nt == 0) {
            t = orient / orient.norm();
            return;
        }
        t /= nt;
        if (t.dot(orient) < 0) t = -t;
    }

    bool correct(const Vec& center, double r, Vec& x, int& iters, TrackStats& st) {
        return m_o.tracking == Tracking::FullNewton ? newton(center, r, x, iters, st)
                                                    : broyden(center, r, x, iters, st);
    }

private:
    void residual(const Vec& x, const Vec& center, double r, Vec& out, TrackStats& st) {
        m_h.H(x, Hv, m_ws, m_pairs);
        ++st.hEvaluations;
        out.head(m_v) = Hv;
        out[m_v] = (x - center).squaredNorm() - r * r;
    }
    void jacobian(const Vec& x, const Vec& center, double r, TrackStats& st) {
        m_h.HJ(x, Hv, J, m_ws, m_pairs);
        ++st.hEvaluations;
        ++st.jacobianEvaluations;
        F.head(m_v) = Hv;
        F[m_v] = (x - center).squaredNorm() - r * r;
        Jf.topRows(m_v) = J;
        Jf.row(m_v) = 2.0 * (x - center).transpose();
    }
    bool newton(const Vec& center, double r, Vec& x, int& iters, TrackStats& st) {
        const double tol = m_o.correctorTolerance(r);
        for (iters = 1; iters <= m_o.maxCorrectorIterations; ++iters) {
            jacobian(x, center, r, st);
            if (!F.allFinite()) return false;
            lu.compute(Jf);
            rhs = -F;
            dx.noalias() = lu.solve(rhs);
            if (!dx.allFinite()) return false;
            x += dx;
            const double stepNorm = dx.lpNorm<Eigen::Infinity>();
            if (stepNorm < tol) return true;
            if (stepNorm > 10 * r + 1.0) return false;  // wildly off: let the caller shrink
        }
        return false;
    }
    bool broyden(const Vec& center, double r, Vec& x, int& iters, TrackStats& st) {
        const double tol = m_o.correctorTolerance(r);
        // Initial Jacobian: analytic at the predictor; then Broyden's ("good") rank-one updates of its
        // inverse.
        jacobian(x, center, r, st);
        if (!F.allFinite()) return false;
        lu.compute(Jf);
        invertInPlace();
        if (!B.allFinite()) return false;
        for (iters = 1; iters <= m_o.maxCorrectorIterations; ++iters) {
            dx.noalias() = B * F;
            dx = -dx;
            if (!dx.allFinite()) return false;
            x += dx;
            const double stepNorm = dx.lpNorm<Eigen::Infinity>();
            if (stepNorm > 10 * r + 1.0) return false;
            residual(x, center, r, Fn, st);
            if (!Fn.allFinite()) return false;
            if (stepNorm < tol) return true;
            y = Fn - F;
            By.noalias() = B * y;
            const double denom = dx.dot(By);
            if (std::abs(denom) < 1e-300) return false;
            rhs = (dx - By) / denom;
            rowT.noalias() = B.transpose() * dx;  // (dx^T B)^T, kept in scratch: no temporary
            B.noalias() += rhs * rowT.transpose();
            F = Fn;
        }
        return false;
    }

    // B = Jf^-1 from the LU: B = P I, then the two triangular solves in place (what lu.solve(I) does, without
    // a stored identity and without the temporaries of lu.inverse()).
    void invertInPlace() {
        B.setZero();
        const auto& p = lu.permutationP().indices();
        for (Eigen::Index i = 0; i < B.cols(); ++i) B(p[i], i) = 1.0;
        lu.matrixLU().triangularView<Eigen::UnitLower>().solveInPlace(B);
        lu.matrixLU().triangularView<Eigen::Upper>().solveInPlace(B);
    }

    const Homotopy& m_h;
    const PlannerSettings& m_o;
    int m_v;
    HomotopyWorkspace& m_ws;
    PairSample* m_pairs;
    Vec &Hv, &F, &Fn, &dx, &y, &By, &rhs, &rowT, &b;
    Mat &J, &Jf, &B;
    Eigen::PartialPivLU<Mat>& lu;
};

// The plane system: p = (s, lambda), x(p) = (goal + (1 - lambda)(start - goal) + s d, lambda) = x0 + M p with
// M = [d, -(start - goal); 0, 1]. On the plane the first v - 1 rows of H vanish identically and the last is
// g(s, lambda), so [g; S] with the sphere S measured in full space, |M (p - c)|^2 = r^2, i.e. with the metric
// G = M^T M, has the same solutions as [H; S]. 2 x 2 Newton; one W + gradient pass per iteration.
class PlaneSystem {
public:
    using State = Eigen::Vector2d;
    // Two unknowns make a quadratic predictor through the last three points free; it starts the corrector
    // closer to the same sphere-curve intersection, so the points are unchanged and iterations are saved.
    static constexpr bool kQuadraticPredictor = true;
    PlaneSystem(const Homotopy& h, const PlannerSettings& o, HomotopyWorkspace& ws, PairSample* pairs)
        : m_h(h), m_o(o), m_v(h.dim()), m_pl(h.plane()), m_ws(ws), m_pairs(pairs) {
        m_g00 = m_pl.d.squaredNorm();
        m_g01 = -m_pl.d.dot(m_pl.toStart);
        m_g11 = m_pl.toStart.squaredNorm() + 1.0;
    }

    State makeState() const { return State::Zero(); }
    void startPoint(State& p) const {
        p[0] = m_pl.sOf(m_h.start(), 0.0);
        p[1] = 0.0;
    }
    // The full tracker's start orientation e_lambda, as the p-vector o with o^T G q = q_lambda: o = G^-1 e_2.
    void initialOrient(State& dir) const {
        const double det = m_g00 * m_g11 - m_g01 * m_g01;
        dir[0] = -m_g01 / det;
        dir[1] = m_g00 / det;
    }
    void toFull(const State& p, Vec& x) const {
        x.head(m_v) = m_pl.goal + (1.0 - p[1]) * m_pl.toStart + p[0] * m_pl.d;
        x[m_v] = p[1];
    }
    double dot(const State& a, const State& b) const {
        return a[0] * (m_g00 * b[0] + m_g01 * b[1]) + a[1] * (m_g01 * b[0] + m_g11 * b[1]);
    }
    double lambdaOf(const State& p) const { return p[1]; }

    void tangent(const State& p, const State& orient, State& t, TrackStats& st) {
        double gs = 0, gl = 0;
        m_h.gGrad(p[0], p[1], gs, gl, m_ws);
        ++st.hEvaluations;
        ++st.jacobianEvaluations;
        t[0] = gl;
        t[1] = -gs;
        const double nt = std::sqrt(dot(t, t));
        if (!std::isfinite(nt) || nt == 0) {
            t = orient / std::sqrt(dot(orient, orient));
            return;
        }
        t /= nt;
        if (dot(t, orient) < 0) t = -t;
    }

    bool correct(const State& center, double r, State& p, int& iters, TrackStats& st) {
        const double tol = m_o.correctorTolerance(r);
        for (iters = 1; iters <= m_o.maxCorrectorIterations; ++iters) {
            double gs = 0, gl = 0;
            const double g = m_h.gGrad(p[0], p[1], gs, gl, m_ws, m_pairs);
            ++st.hEvaluations;
            ++st.jacobianEvaluations;
            const double e0 = p[0] - center[0], e1 = p[1] - center[1];
            const double Ge0 = m_g00 * e0 + m_g01 * e1, Ge1 = m_g01 * e0 + m_g11 * e1;
            const double S = e0 * Ge0 + e1 * Ge1 - r * r;
            if (!std::isfinite(g) || !std::isfinite(gs) || !std::isfinite(gl)) return false;
            // [gs gl; 2Ge0 2Ge1] dp = -[g; S]
            const double a = gs, b = gl, c = 2 * Ge0, d = 2 * Ge1;
            const double det = a * d - b * c;
            const double d0 = -(d * g - b * S) / det, d1 = -(-c * g + a * S) / det;
            if (!std::isfinite(d0) || !std::isfinite(d1)) return false;
            p[0] += d0;
            p[1] += d1;
            // Step size in full space (inf-norm of M dp), the full tracker's convergence measure.
            double stepNorm = std::abs(d1);
            for (int i = 0; i < m_v; ++i) {
                stepNorm = std::max(stepNorm, std::abs(m_pl.d[i] * d0 - m_pl.toStart[i] * d1));
            }
            if (stepNorm < tol) return true;
            if (stepNorm > 10 * r + 1.0) return false;
            // Quadratic convergence: once the steps contract (|dx_k| <= |dx_k-1| / 8, both small), the next
            // step is about |dx_k|^3 / |dx_k-1|^2; when that is below the tolerance, the point is already
            // converged to it and one evaluation is saved.
            if (iters >= 2 && stepNorm < 1e-4 && stepNorm * 8 <= lastStep &&
                stepNorm * stepNorm * stepNorm < tol * lastStep * lastStep) {
                return true;
            }
            lastStep = stepNorm;
        }
        return false;
    }

private:
    double lastStep = 0;
    const Homotopy& m_h;
    const PlannerSettings& m_o;
    int m_v;
    const HomotopyPlane& m_pl;
    HomotopyWorkspace& m_ws;
    PairSample* m_pairs;
    double m_g00 = 1, m_g01 = 0, m_g11 = 1;
};

// Newton's method on the scalar g(s, lambda) = 0 along the plane's line at a fixed lambda, from the
// projection of w (dim v) onto that line; w receives the root. Every root of H(., lambda) lies on that line:
// the first v - 1 rows of H are the aux lines, zero exactly on the plane.
bool planeRoot(const Homotopy& h, HomotopyWorkspace& ws, Vec& w, double lambda, int maxIterations,
               double tolerance) {
    const HomotopyPlane& pl = h.plane();
    double sc = pl.sOf(w, lambda);
    const double dInf = pl.d.lpNorm<Eigen::Infinity>();
    bool converged = false;
    for (int it = 0; it < maxIterations && !converged; ++it) {
        double gs = 0, gl = 0;
        const double g = h.gGrad(sc, lambda, gs, gl, ws);
        const double ds = -g / gs;
        if (!std::isfinite(ds)) return false;
        sc += ds;
        converged = std::abs(ds) * dInf < tolerance;
    }
    w = pl.goal + (1.0 - lambda) * pl.toStart + sc * pl.d;  // into w: no temporary
    return converged;
}

// The band below lambda = 0 (lambdaMin <= lambda < 0). Each row there is a pose like any other, so the
// branch is tracked on through it; it stops (returned_below_zero) when it leaves the band, when it comes
// back to the start and closes (a closed branch would be tracked round again until the step limit), or when
// it has taken more than bandSteps spheres below zero in all (a branch that wanders in the band must end
// quickly, so that failing plans do not get slower).
class BandWatch {
public:
    BandWatch(const Homotopy& h, const PlannerSettings& o, HomotopyWorkspace& ws, Vec& chord, Vec& root)
        : m_h(h), m_o(o), m_v(h.dim()), m_ws(ws), m_chord(chord), m_root(root) {}

    double lowest() const { return m_lowest; }
    int belowSteps() const { return m_below; }

    /// After the accepted chord prev -> cur (full points, dim v + 1) of radius r: false to go on, else true
    /// with why the branch ends here in `why`.
    bool ends(const Vec& prev, const Vec& cur, double r, int steps, int crossings, Why& why) {
        const double l0 = prev[m_v], l1 = cur[m_v];
        m_lowest = std::min(m_lowest, l1);
        if (l1 < 0.0) {
            m_wasBelow = true;
            ++m_below;
        }
        if (l1 < m_o.lambdaMin) return leftBand(l1, steps, crossings, why);
        if (m_o.lambdaMin == 0.0) return false;  // no band: nothing else to watch
        const bool near = nearStart(cur);
        if (l1 < 0.0 && m_o.bandSteps > 0 && m_below > m_o.bandSteps) {
            why << "the branch wandered in the band: more than " << m_o.bandSteps
                << " spheres below lambda = 0 (the band's step budget)";
            return describe(steps, crossings, why);
        }
        if (l1 >= 0.0 && l0 < 0.0 && crossesZeroAtStart(prev, cur, r)) {
            why << "the branch came back to the start and closed (it crossed lambda = 0 again at the start "
                   "pose)";
            return describe(steps, crossings, why);
        }
        if (m_wasBelow && near) {
            why << "the branch came back to the start and closed";
            return describe(steps, crossings, why);
        }
        return false;
    }

private:
    bool describe(int steps, int crossings, Why& why) const {
        why << " after " << steps << " spheres and " << crossings
            << " lambda = 1 crossings; band lambda >= " << m_o.lambdaMin << ", lowest lambda " << m_lowest;
        return true;
    }
    bool leftBand(double l1, int steps, int crossings, Why& why) const {
        if (m_o.lambdaMin == 0.0) {  // no band: the rule before the band existed, and its words
            why << "the branch returned below lambda = 0 after " << steps << " spheres and " << crossings
                << " lambda = 1 crossings";
        } else {
            why << "the branch left the band lambda >= " << m_o.lambdaMin << " (lambda = " << l1 << ") after "
                << steps << " spheres and " << crossings << " lambda = 1 crossings";
        }
        return true;
    }
    // Back within half a nominal sphere of (start, 0) (full-space distance) after having been more than two
    // spheres away: the branch is back where it began. Not the radius of the moment: the adaptive radius
    // can be 10x larger and would call a branch that only passes near the start closed; and the first
    // spheres, often halved, stay near the start without closing anything.
    bool nearStart(const Vec& x) {
        const double dl = x[m_v], r = m_o.sphereRadius;
        const double d2 = (x.head(m_v) - m_h.start()).squaredNorm() + dl * dl;
        if (d2 > 4 * r * r) m_wentAway = true;
        return m_wentAway && d2 < 0.25 * r * r;
    }
    // The chord crosses lambda = 0 upwards; is the root of H(., 0) it crosses at the start pose? Solved
    // exactly on the plane (the roots at lambda = 0 are isolated), with the chord's own crossing point as the
    // fall-back when the solve does not converge.
    bool crossesZeroAtStart(const Vec& prev, const Vec& cur, double r) {
        const double tau = prev[m_v] / (prev[m_v] - cur[m_v]);
        m_chord = prev.head(m_v) + tau * (cur.head(m_v) - prev.head(m_v));
        m_root = m_chord;
        if (planeRoot(m_h, m_ws, m_root, 0.0, 50, 1e-12))
            return (m_root - m_h.start()).lpNorm<Eigen::Infinity>() < 1e-6;
        return m_wentAway && (m_chord - m_h.start()).norm() < r;
    }

    const Homotopy& m_h;
    const PlannerSettings& m_o;
    int m_v;
    double m_lowest = 0;
    int m_below = 0;          // points below lambda = 0, every excursion
    bool m_wasBelow = false;  // some point was below lambda = 0
    bool m_wentAway = false;  // some point was more than two nominal spheres from (start, 0)
    HomotopyWorkspace& m_ws;
    Vec &m_chord, &m_root;  // scratch of the lambda = 0 crossing (the workspace's: no allocation per step)
};

// The tracking loop, shared by both systems: one sphere after another, each the steps of eqs. 27-28:
// predict a point on the next sphere, correct it onto the curve and the sphere, guard the step, then handle
// what the accepted point crossed (lambda = 1, the band below 0). State vectors live in the system's
// coordinates (the workspace's); the output, the guard, the band, the divergence test and the crossing
// solve use full (w, lambda) points.
template <class Sys>
class Run {
public:
    using State = typename Sys::State;

    Run(const Homotopy& h, Sys& sys, const PlannerSettings& o, detail::TrackBuffers& b, RunState<State>& rs,
        std::vector<double>& flat, TrackResult& res, const StopFn& stop, const ProgressFn& progress,
        int segment)
        : m_h(h),
          m_sys(sys),
          m_o(o),
          m_b(b),
          m_rs(rs),
          m_flat(flat),
          m_res(res),
          m_stop(stop),
          m_progress(progress),
          m_segment(segment),
          m_v(h.dim()),
          m_stride(static_cast<size_t>(m_v) + 1),
          m_st(m_res.stats),
          m_minRadius(o.minRadius()),
          m_maxRadius(o.maxRadius()),
          m_guard(h, b.hw, b.last, b.prev),
          m_band(h, o, b.hw, b.chord, b.root) {}

    void run() {
        start();
        for (int step = 0; !m_done; ++step) {
            if (!beginStep(step)) break;
            const double r = acceptSphere();
            if (m_done) break;
            afterSphere(r);
        }
        m_res.crossings.resize(m_nCross);
        m_res.lambdaMinReached = m_band.lowest();
        m_res.belowZeroSteps = m_band.belowSteps();
    }

private:
    // The result reset (its buffers kept), the first point (start, 0) and the orientation lambda increasing.
    void start() {
        m_res.status = Status::CorrectorFailed;
        m_res.reason.clear();
        m_res.points.clear();
        m_st = TrackStats{};
        m_st.minRadiusUsed = m_o.sphereRadius;
        m_st.maxRadiusUsed = m_o.sphereRadius;
        m_flat.clear();
        if (m_flat.capacity() < m_stride * 256) m_flat.reserve(m_stride * 256);
        m_sys.startPoint(m_rs.center);
        m_sys.toFull(m_rs.center, m_b.xcFull);
        // Exactly the start pose (the plane map reproduces it only to rounding).
        m_b.xcFull.head(m_v) = m_h.start();
        push(m_b.xcFull);
        if (m_o.stepGuard) m_guard.reset(m_h.start());
        m_sys.initialOrient(m_rs.dir);
        rCur = m_o.sphereRadius;
    }

    [[gnu::always_inline]] void push(const Vec& xf) {
        const size_t at = m_flat.size();
        m_flat.resize(at + m_stride);
        std::copy_n(xf.data(), m_stride, m_flat.data() + at);
    }
    int pointCount() const { return static_cast<int>(m_flat.size() / m_stride); }
    int crossingCount() const { return static_cast<int>(m_nCross); }
    void finish(Status s, const Why& why) {
        m_res.status = s;
        m_res.reason.assign(why.text());
        m_done = true;
        if (m_progress) m_progress({m_segment, m_st.steps, m_flat.back(), crossingCount()});
    }

    // Step limit, stop and progress, and the predictor direction: the tangent for the first two spheres
    // (Euler), then the chord (vector). False when the run ends here.
    bool beginStep(int step) {
        if (step >= m_o.maxSteps) {
            Why why;
            why << "step limit " << m_o.maxSteps << " reached at lambda = " << m_sys.lambdaOf(m_rs.center);
            finish(Status::MaxSteps, why);
            return false;
        }
        if (step % m_o.progressEvery == 0) {
            if (m_stop && m_stop()) {
                finish(Status::Cancelled, Why() << "cancelled by the caller");
                return false;
            }
            if (m_progress) m_progress({m_segment, m_st.steps, m_sys.lambdaOf(m_rs.center), crossingCount()});
        }
        if (step < 2) {
            m_sys.tangent(m_rs.center, m_rs.dir, m_rs.predDir, m_st);
        } else {
            m_rs.predDir = m_rs.dir;
        }
        return true;
    }

    // The predictor: a point on the sphere of radius r around the centre (eq. 27) along the tangent or the
    // chord, or (the plane system) on the parabola through the last three points.
    void predict(double r) {
        RunState<State>& q = m_rs;
        if (Sys::kQuadraticPredictor && chords >= 2) {
            q.x = q.center + r * q.dir + (r * (r + hCur) / (hPrev + hCur)) * (q.dir - q.dirPrev);
        } else {
            q.x = q.center + r * q.predDir;
        }
    }

    // The step guard: no pair's implicit value changes sign between the centre and the corrected point or
    // their midpoint (a pole was not jumped).
    bool guardAccepts() {
        m_sys.toFull(m_rs.x, m_b.xFull);
        m_b.wNew = m_b.xFull.head(m_v);
        m_b.wMid = 0.5 * (m_b.xcFull.head(m_v) + m_b.wNew);
        if (!m_guard.crossed(m_b.wNew, m_b.wMid)) return true;
        ++m_st.guardRejections;
        return false;
    }

    // Predicts, corrects (eq. 28: [H; S] = 0) and guards one sphere, halving the radius until a step is
    // accepted; returns the radius taken (the run ends with corrector_failed below the smallest radius).
    double acceptSphere() {
        double r = m_o.adaptiveRadius ? rCur : m_o.sphereRadius;
        for (;;) {
            if (r < m_minRadius) {
                Why why;
                why << "no step possible at radius " << m_minRadius << " after " << m_st.steps
                    << " spheres, lambda = " << m_sys.lambdaOf(m_rs.center);
                finish(Status::CorrectorFailed, why);
                return r;
            }
            predict(r);
            int iters = 0;
            const bool ok = m_sys.correct(m_rs.center, r, m_rs.x, iters, m_st);
            m_st.correctorIterations += iters;
            m_rs.xNew = m_rs.x - m_rs.center;
            const bool forward = ok && m_sys.dot(m_rs.xNew, m_rs.dir) > 0;  // never reverse orientation
            if (forward && (!m_o.stepGuard || guardAccepts())) return r;
            ++m_st.rejected;
            r *= 0.5;
        }
    }

    // The radius follows the curvature: the distance from the linear predictor (tangent or chord) to the
    // corrected point, relative to r (about curvature * r / 2), in the full-space metric. It is the same
    // number for both systems (the corrector's iteration count is not: Newton on the plane needs fewer), so
    // the plane tracker takes the same radii as the full one.
    void adapt(double r) {
        m_rs.xLin = m_rs.center + r * m_rs.predDir;
        m_rs.xLin -= m_rs.x;
        const double bend = std::sqrt(m_sys.dot(m_rs.xLin, m_rs.xLin)) / r;
        rCur = bend < 0.05 ? std::min(r * 1.5, m_maxRadius) : (bend > 0.25 ? r * 0.7 : r);
    }

    // The root of f where the chord crosses lambda = 1, into the next crossing record (kept from an earlier
    // run on the same result when there is one: its root vector is reused).
    Crossing& solveCrossing(double l0, double l1) {
        if (m_nCross == m_res.crossings.size()) m_res.crossings.emplace_back();
        Crossing& c = m_res.crossings[m_nCross++];
        const double tau = (1.0 - l0) / (l1 - l0);
        const Vec& xc = m_b.xcFull;
        const Vec& xf = m_b.xFull;
        c.step = pointCount();
        c.root.resize(m_v);
        c.root = xc.head(m_v) + tau * (xf.head(m_v) - xc.head(m_v));
        c.converged = solveRoot(m_h, m_b.hw, c.root);
        c.goalDistance = (c.root - m_h.goal()).lpNorm<Eigen::Infinity>();
        c.isGoal = c.converged && c.goalDistance < m_o.goalTolerance;
        return c;
    }

    // lambda = 1 crossing (either direction): every crossing is a root of f; is it the goal? Ends the run at
    // the goal, at the first crossing (the paper's rule) or at the crossing limit.
    void crossLambdaOne() {
        const double l0 = m_b.xcFull[m_v], l1 = m_b.xFull[m_v];
        if (!((l0 < 1.0 && l1 >= 1.0) || (l0 > 1.0 && l1 <= 1.0))) return;
        const Crossing& c = solveCrossing(l0, l1);
        if (c.isGoal) {
            m_b.xFull.head(m_v) = m_h.goal();
            m_b.xFull[m_v] = 1.0;
            push(m_b.xFull);
            Why why;
            why << "reached the goal at lambda = 1 crossing " << m_nCross << " after " << m_st.steps
                << " spheres";
            finish(Status::ReachedGoal, why);
        } else if (m_o.firstCrossing || crossingCount() >= m_o.maxCrossings) {
            m_b.xFull.head(m_v) = c.root;
            m_b.xFull[m_v] = 1.0;
            push(m_b.xFull);
            Why why;
            why << "lambda = 1 crossing " << m_nCross << " is another root of f, " << c.goalDistance
                << " rad from the goal"
                << (m_o.firstCrossing ? " (stopped at the first crossing)" : " (crossing limit)");
            finish(Status::OtherRoot, why);
        }
    }

    // Everything after an accepted sphere of radius r: statistics, divergence, the lambda = 1 crossing, the
    // band below lambda = 0, and the next chord.
    void afterSphere(double r) {
        m_st.minRadiusUsed = std::min(m_st.minRadiusUsed, r);
        m_st.maxRadiusUsed = std::max(m_st.maxRadiusUsed, r);
        if (m_o.adaptiveRadius) adapt(r);
        if (!m_o.stepGuard) m_sys.toFull(m_rs.x, m_b.xFull);  // the guard already mapped the accepted point
        ++m_st.steps;
        if (!m_b.xFull.allFinite() || m_b.xFull.lpNorm<Eigen::Infinity>() > m_o.divergenceBound) {
            push(m_b.xFull);
            finish(Status::Diverged,
                   Why() << "the curve left the bounded region after " << m_st.steps << " spheres");
            return;
        }
        crossLambdaOne();
        if (m_done) return;
        push(m_b.xFull);
        if (Why why; m_band.ends(m_b.xcFull, m_b.xFull, r, m_st.steps, crossingCount(), why)) {
            finish(Status::ReturnedBelowZero, why);
            return;
        }
        nextChord();
    }

    // The accepted point becomes the next sphere's centre; the chord to it the next predictor direction.
    void nextChord() {
        RunState<State>& q = m_rs;
        q.dirPrev = q.dir;
        hPrev = hCur;
        hCur = std::sqrt(m_sys.dot(q.xNew, q.xNew));
        q.dir = q.xNew / hCur;
        ++chords;
        q.center = q.x;
        m_b.xcFull = m_b.xFull;
    }

    const Homotopy& m_h;
    Sys& m_sys;
    const PlannerSettings& m_o;
    detail::TrackBuffers& m_b;
    RunState<State>& m_rs;
    std::vector<double>& m_flat;
    TrackResult& m_res;
    const StopFn& m_stop;
    const ProgressFn& m_progress;
    int m_segment;
    int m_v;
    size_t m_stride;
    TrackStats& m_st;
    double m_minRadius;  // the settings' radius bounds, computed once
    double m_maxRadius;
    StepGuard m_guard;
    BandWatch m_band;
    bool m_done = false;
    std::size_t m_nCross = 0;
    double hPrev = 0, hCur = 0;  // lengths of the last two chords (full-space metric)
    int chords = 0;
    double rCur = 0;
};

}  // namespace

namespace detail {

void FullScratch::resize(int v) {
    const Eigen::Index n = v + 1;
    if (J.rows() == v && lu.rows() == n) return;
    Hv.resize(v);
    for (Vec* x : {&F, &Fn, &dx, &y, &By, &rhs, &rowT, &b}) x->resize(n);
    J.resize(v, n);
    Jf.resize(n, n);
    B.resize(n, n);
    lu = Eigen::PartialPivLU<Mat>(n);
}

std::size_t FullScratch::bytes() const {
    if (J.size() == 0) return 0;
    const auto n = static_cast<std::size_t>(Jf.rows());
    // 9 vectors, J, Jf, B, and the LU's matrix, permutation and transpositions.
    return (static_cast<std::size_t>(Hv.size()) + 8 * n + static_cast<std::size_t>(J.size()) + 3 * n * n) *
               sizeof(double) +
           2 * n * sizeof(int);
}

void TrackBuffers::prepare(const Homotopy& h, const PlannerSettings& o) {
    const int v = h.dim();
    hw.resize(h);
    if (o.stepGuard) {
        last.resize(h);
        prev.resize(static_cast<std::size_t>(h.pairCount()));
    }
    if (o.fullTracker()) {
        if (!full) full = std::make_unique<FullBuffers>();
        full->scratch.resize(v);
        RunState<Vec>& q = full->state;
        for (Vec* x : {&q.center, &q.dir, &q.predDir, &q.x, &q.xNew, &q.dirPrev, &q.xLin}) x->setZero(v + 1);
    }
    for (Vec* x : {&chord, &root, &wMid, &wNew}) x->resize(v);
    for (Vec* x : {&xcFull, &xFull}) x->resize(v + 1);
}

std::size_t TrackBuffers::bytes() const {
    std::size_t n = hw.bytes() + last.bytes() + prev.capacity() * sizeof(double);
    for (const Vec* x : {&chord, &root, &wMid, &wNew, &xcFull, &xFull})
        n += static_cast<std::size_t>(x->size()) * sizeof(double);
    if (full) {
        n += sizeof(FullBuffers) + full->scratch.bytes();
        const RunState<Vec>& q = full->state;
        for (const Vec* x : {&q.center, &q.dir, &q.predDir, &q.x, &q.xNew, &q.dirPrev, &q.xLin})
            n += static_cast<std::size_t>(x->size()) * sizeof(double);
    }
    return n;
}

}  // namespace detail

TrackWorkspace::TrackWorkspace() : m(std::make_unique<detail::TrackBuffers>()) {}
TrackWorkspace::TrackWorkspace(const Homotopy& h, const PlannerSettings& o) : TrackWorkspace() {
    prepare(h, o);
}
TrackWorkspace::~TrackWorkspace() = default;
TrackWorkspace::TrackWorkspace(TrackWorkspace&&) noexcept = default;
TrackWorkspace& TrackWorkspace::operator=(TrackWorkspace&&) noexcept = default;

void TrackWorkspace::prepare(const Homotopy& h, const PlannerSettings& o) {
    m->prepare(h, o);
}

std::size_t TrackWorkspace::bytes() const {
    return sizeof(detail::TrackBuffers) + m->bytes();
}

bool solveRoot(const Homotopy& h, HomotopyWorkspace& ws, Vec& w, int maxIterations, double tolerance) {
    // Every root of f lies on the line goal + s d: its first v - 1 rows are the aux lines, zero exactly on
    // the homotopy plane at lambda = 1. So Newton's method runs on the scalar g(s, 1) = c s + W - Q from the
    // projection of w (Newton on the full f lands on that line after its first step and then takes the same
    // steps); no v x v system, no allocation.
    return planeRoot(h, ws, w, 1.0, maxIterations, tolerance);
}

bool solveRoot(const Homotopy& h, Vec& w, int maxIterations, double tolerance) {
    HomotopyWorkspace ws(h);
    return solveRoot(h, ws, w, maxIterations, tolerance);
}

void trackInto(const Homotopy& h, TrackWorkspace& ws, const PlannerSettings& o, std::vector<double>& flat,
               TrackResult& out, const StopFn& stop, const ProgressFn& progress, int segment) {
    ws.prepare(h, o);
    detail::TrackBuffers& b = ws.buffers();
    PairSample* pairs = o.stepGuard ? &b.last : nullptr;
    if (!o.fullTracker()) {
        PlaneSystem sys(h, o, b.hw, pairs);
        RunState<PlaneSystem::State> rs;
        Run<PlaneSystem>(h, sys, o, b, rs, flat, out, stop, progress, segment).run();
    } else {
        FullSystem sys(h, o, b.full->scratch, b.hw, pairs);
        Run<FullSystem>(h, sys, o, b, b.full->state, flat, out, stop, progress, segment).run();
    }
}

TrackResult trackFlat(const Homotopy& h, const PlannerSettings& o, std::vector<double>& flat,
                      const StopFn& stop, const ProgressFn& progress, int segment) {
    TrackWorkspace ws(h, o);
    TrackResult res;
    trackInto(h, ws, o, flat, res, stop, progress, segment);
    return res;
}

TrackResult track(const Homotopy& h, const PlannerSettings& o, const StopFn& stop, const ProgressFn& progress,
                  int segment) {
    std::vector<double> flat;
    TrackResult res = trackFlat(h, o, flat, stop, progress, segment);
    const auto stride = static_cast<size_t>(h.dim()) + 1;
    res.points.reserve(flat.size() / stride);
    for (size_t i = 0; i < flat.size(); i += stride) {
        res.points.emplace_back(Eigen::Map<const Vec>(flat.data() + i, static_cast<Eigen::Index>(stride)));
    }
    return res;
}

}  // namespace hppm
