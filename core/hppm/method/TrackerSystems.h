#pragma once
// The tracker's two systems, the full [H; S] in (w, lambda) and the plane's [g; S] in (s, lambda), with the
// scratch they work in (Tracker.cpp's; not an API: include only there).

#include <Eigen/Dense>
#include <cmath>
#include <memory>
#include <vector>

#include "hppm/method/Homotopy.h"
#include "hppm/method/Tracker.h"

namespace hppm {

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

namespace tracker {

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
inline bool planeRoot(const Homotopy& h, HomotopyWorkspace& ws, Vec& w, double lambda, int maxIterations,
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

}  // namespace tracker
}  // namespace hppm
