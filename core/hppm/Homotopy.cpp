#include "hppm/Homotopy.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

#include "hppm/Numeric.h"
#include "hppm/SinCos.h"

namespace hppm {

Mat defaultAux(const Vec& start, const Vec& goal) {
    const Eigen::Index v = start.size();
    if (v == 0) return Mat(0, 0);
    if (v == 1) return Mat::Identity(1, 1);
    const Vec delta = start - goal;
    const double dn = delta.norm();
    const Vec e = dn > 0 ? Vec(delta / dn) : Vec::Zero(v);
    // Candidate directions: alternating signs first, then the unit axes; take the first with a usable
    // component orthogonal to start - goal.
    Vec d;
    for (Eigen::Index k = -1; k < v; ++k) {
        Vec cand(v);
        if (k < 0) {
            for (Eigen::Index j = 0; j < v; ++j) cand[j] = (j % 2 == 0) ? 1.0 : -1.0;
        } else {
            cand = Vec::Unit(v, k);
        }
        cand -= e * e.dot(cand);
        if (cand.norm() > 1e-3 * std::sqrt(static_cast<double>(v))) {
            d = cand.normalized();
            break;
        }
    }
    return auxForDirection(d, 1.0);
}

Mat auxForDirection(const Vec& d, double c) {
    const Eigen::Index v = d.size();
    Mat A(v, v);
    if (v == 0) return A;  // an empty arm (a new, empty scenario in the studio) has no rows
    if (v == 1) {
        A(0, 0) = c * d[0];
        return A;
    }
    // Orthonormal basis of the complement of d: QR of [d, I].
    Mat M(v, v + 1);
    M.col(0) = d;
    M.rightCols(v) = Mat::Identity(v, v);
    Eigen::HouseholderQR<Mat> qr(M);
    const Mat Qm = qr.householderQ() * Mat::Identity(v, v);
    for (Eigen::Index k = 0; k < v - 1; ++k) A.row(k) = Qm.col(k + 1).transpose();
    A.row(v - 1) = c * d.transpose();
    return A;
}

Homotopy::Homotopy(const Arm& arm, const std::vector<Obstacle>& obstacles,
                   const std::vector<int>& pointsPerLink, double margin, const Mat& aux, const Vec& start,
                   const Vec& goal)
    : m_arm(arm), m_v(arm.size()), m_points(pointsPerLink), m_aux(aux), m_start(start), m_goal(goal) {
    m_obs.reserve(obstacles.size());
    for (const auto& o : obstacles) m_obs.push_back(ImplicitObstacle::from(o, margin));
    for (size_t j = 0; j < m_obs.size(); ++j) {
        const ImplicitObstacle& o = m_obs[j];
        auto& group = o.shape == Shape::Circle ? m_circles : (o.e == 4 ? m_super4 : m_superN);
        group.push_back({o, static_cast<int>(j)});
    }
    m_points.resize(static_cast<size_t>(m_v), 1);
    for (int n : m_points) m_totalPoints += n;
    for (int t = 0; t < m_v; ++t) {
        const int n = m_points[static_cast<size_t>(t)];
        for (int k = 1; k <= n; ++k) {
            const double q = static_cast<double>(k) / n;
            m_ptLink.push_back(t);
            m_ptQ.push_back(q);
            m_ptQL.push_back(q * m_arm.link(t).length);
        }
    }
    for (auto* buf : {&m_px, &m_py, &m_pgx, &m_pgy}) buf->assign(m_ptLink.size(), 0.0);
    m_pairC.assign(static_cast<size_t>(pairCount()), 0.0);
    m_lastAngles.assign(static_cast<size_t>(m_v), 0.0);
    m_linkFirst.assign(static_cast<size_t>(m_v) + 1, 0);
    for (int t = 0; t < m_v; ++t) {
        const auto ti = static_cast<size_t>(t);
        m_linkFirst[ti + 1] = m_linkFirst[ti] + m_points[ti];
        m_linkParent.push_back(m_arm.link(t).parent);
        m_linkLength.push_back(m_arm.link(t).length);
    }
    // Lipschitz constant of every obstacle's implicit function over the disc the arm can reach (radius:
    // distance from the base to the centre plus the arm's total length), for Homotopy::pairSlack.
    const double reach = m_arm.totalLength();
    auto lipschitz = [&](const ImplicitObstacle& o) {
        const double D = std::hypot(m_arm.base().x() - o.cx, m_arm.base().y() - o.cy) + reach;
        if (o.shape == Shape::Circle) return 2 * D;
        const double ea = o.e * ImplicitObstacle::ipow(D * o.ia, o.e - 1) * o.ia;
        const double eb = o.e * ImplicitObstacle::ipow(D * o.ib, o.e - 1) * o.ib;
        return std::hypot(ea, eb);
    };
    for (const auto* group : {&m_circles, &m_super4, &m_superN}) {
        for (const Term& tm : *group) m_pairInvLip.push_back(1.0 / lipschitz(tm.o));
    }
    const auto nv = static_cast<size_t>(m_v);
    for (auto* buf : {&m_cos, &m_sin, &m_bx, &m_by, &m_gx, &m_gy, &m_hx, &m_hy}) buf->assign(nv, 0.0);
    m_gradScratch = Vec::Zero(m_v);
    m_wScratch = Vec::Zero(m_v);

    m_a0 = -(m_aux * m_goal);  // l_k(goal) = 0: a0_k = -sum_j a_kj goal_j (Algorithm 2 overwrites instead)
    m_Q = field(m_goal);
    m_Wstart = field(m_start);
    m_fStart.resize(m_v);
    f(m_start, m_fStart);

    // Plane: null space of the first v - 1 rows.
    m_plane.goal = m_goal;
    m_plane.toStart = m_start - m_goal;
    if (m_v == 1) {
        m_plane.d = Vec::Ones(1);
    } else {
        // The last column of Q in A^T = QR (A: the first v - 1 rows) is orthogonal to every row. Applying
        // the reflectors to e_v needs no v x v matrix (the SVD's workspace was most of a 20-link tracker's
        // memory).
        const Eigen::HouseholderQR<Mat> qr(m_aux.topRows(m_v - 1).transpose());
        m_plane.d = qr.householderQ() * Vec::Unit(m_v, m_v - 1);
    }
    m_plane.c = m_aux.row(m_v - 1).dot(m_plane.d);
    if (m_plane.c < 0) {
        m_plane.d = -m_plane.d;
        m_plane.c = -m_plane.c;
    }
}

void Homotopy::placePoints(const double* w) const {
    sinCos(w, m_sin.data(), m_cos.data(), m_v);
    for (const int t : m_arm.order()) {
        const auto ti = static_cast<size_t>(t);
        const double c = m_cos[ti], s = m_sin[ti];
        const int p = m_linkParent[ti];
        double bx, by;
        if (p < 0) {
            bx = m_arm.base().x();
            by = m_arm.base().y();
        } else {
            const auto pi = static_cast<size_t>(p);
            bx = m_bx[pi] + m_linkLength[pi] * m_cos[pi];
            by = m_by[pi] + m_linkLength[pi] * m_sin[pi];
        }
        m_bx[ti] = bx;
        m_by[ti] = by;
        for (int i = m_linkFirst[ti], e = m_linkFirst[ti + 1]; i < e; ++i) {
            const auto ui = static_cast<size_t>(i);
            m_px[ui] = bx + m_ptQL[ui] * c;
            m_py[ui] = by + m_ptQL[ui] * s;
        }
    }
}

template <bool WithGrad>
double Homotopy::evalField(const double* w, double* grad) const {
    placePoints(w);
    std::copy_n(w, m_v, m_lastAngles.data());
    const size_t np = m_ptLink.size();
    const double* __restrict px = m_px.data();
    const double* __restrict py = m_py.data();
    double* __restrict gx = m_pgx.data();
    double* __restrict gy = m_pgy.data();
    double* __restrict cv = m_pairC.data();  // implicit value of every pair, obstacle-major
    // Obstacle by obstacle over all points, two points at a time: P / C into W, -P / C^2 grad C into the
    // points' gradients (the first obstacle stores them, the others add). The obstacle's constants stay in
    // registers for the whole loop. `op(x, y, C, gxTerm, gyTerm)` is the obstacle's arithmetic.
    double W = 0;
    bool first = true;
    size_t j = 0;  // obstacle slot in m_pairC
    auto sweep = [&](auto&& op) {
        double* __restrict c = cv + j * np;
        D2 Wv{};
        size_t i = 0;
        for (; i + 2 <= np; i += 2) {
            D2 C, tx, ty;
            op(load2(px + i), load2(py + i), C, tx, ty);
            store2(c + i, C);
            const D2 inv = 1.0 / C;
            Wv += inv * op.P;
            if constexpr (WithGrad) {
                const D2 ii = inv * inv;
                if (first) {
                    store2(gx + i, ii * tx);
                    store2(gy + i, ii * ty);
                } else {
                    store2(gx + i, load2(gx + i) + ii * tx);
                    store2(gy + i, load2(gy + i) + ii * ty);
                }
            }
        }
        W += Wv[0] + Wv[1];
        if (i < np) {
            D2 C, tx, ty;
            op(D2{px[i], px[i]}, D2{py[i], py[i]}, C, tx, ty);
            c[i] = C[0];
            const double inv = 1.0 / C[0];
            W += inv * op.P;
            if constexpr (WithGrad) {
                const double ii = inv * inv;
                gx[i] = (first ? 0.0 : gx[i]) + ii * tx[0];
                gy[i] = (first ? 0.0 : gy[i]) + ii * ty[0];
            }
        }
        first = false;
        ++j;
    };
    // C = |p - c|^2 - r^2, grad C = 2 (p - c); the gradient terms carry -P.
    struct CircleOp {
        double cx, cy, r2, P, m2P;
        void operator()(D2 x, D2 y, D2& C, D2& tx, D2& ty) const {
            const D2 dx = x - cx, dy = y - cy;
            C = dx * dx + dy * dy - r2;
            tx = dx * m2P;
            ty = dy * m2P;
        }
    };
    // C = u^4 + v^4 - 1 with u = (x - cx) / a, v = (y - cy) / b; grad C = 4 (u^3 / a, v^3 / b).
    struct Super4Op {
        double cx, cy, ia, ib, P, kx, ky;  // kx = -4 P / a, ky = -4 P / b
        void operator()(D2 x, D2 y, D2& C, D2& tx, D2& ty) const {
            const D2 u = (x - cx) * ia, v = (y - cy) * ib;
            const D2 u2 = u * u, v2 = v * v;
            C = u2 * u2 + v2 * v2 - 1.0;
            tx = (u2 * u) * kx;
            ty = (v2 * v) * ky;
        }
    };
    // Other exponents: lane by lane through the obstacle's own function.
    struct SuperNOp {
        const ImplicitObstacle* o;
        double P;
        void operator()(D2 x, D2 y, D2& C, D2& tx, D2& ty) const {
            for (int l = 0; l < 2; ++l) {
                double vx = 0, vy = 0;
                C[l] = WithGrad ? o->valueGrad(x[l], y[l], vx, vy) : o->value(x[l], y[l]);
                tx[l] = -P * vx;
                ty[l] = -P * vy;
            }
        }
    };
    for (const Term& tm : m_circles) sweep(CircleOp{tm.o.cx, tm.o.cy, tm.o.r2, tm.o.P, -2 * tm.o.P});
    for (const Term& tm : m_super4) {
        const ImplicitObstacle& o = tm.o;
        sweep(Super4Op{o.cx, o.cy, o.ia, o.ib, o.P, -4 * o.P * o.ia, -4 * o.P * o.ib});
    }
    for (const Term& tm : m_superN) sweep(SuperNOp{&tm.o, tm.o.P});
    if constexpr (WithGrad) {
        if (first) {  // no obstacles
            std::fill_n(gx, np, 0.0);
            std::fill_n(gy, np, 0.0);
        }
    }
    if constexpr (WithGrad) {
        // Per link: the sum of its points' gradients (m_gx) and of q times them (m_hx).
        for (int t = 0; t < m_v; ++t) {
            const auto ti = static_cast<size_t>(t);
            double Sx = 0, Sy = 0, Tx = 0, Ty = 0;
            for (int k = m_linkFirst[ti], e = m_linkFirst[ti + 1]; k < e; ++k) {
                const auto uk = static_cast<size_t>(k);
                Sx += gx[uk];
                Sy += gy[uk];
                Tx += m_ptQ[uk] * gx[uk];
                Ty += m_ptQ[uk] * gy[uk];
            }
            m_gx[ti] = Sx;
            m_gy[ti] = Sy;
            m_hx[ti] = Tx;
            m_hy[ti] = Ty;
        }
        // Reverse pass: a link's angle moves its own points (weighted by k/n) and every point of its subtree.
        const auto& order = m_arm.order();
        for (auto it = order.rbegin(); it != order.rend(); ++it) {
            const int t = *it;
            const auto ti = static_cast<size_t>(t);
            // m_gx/m_gy: subtree sum of t (own points + descendants), complete once all children are done.
            // m_hx/m_hy: own weighted sum + descendants' sums (children add their subtree sums into it).
            const double L = m_linkLength[ti];
            grad[t] = -m_sin[ti] * L * m_hx[ti] + m_cos[ti] * L * m_hy[ti];
            const int p = m_linkParent[ti];
            if (p >= 0) {
                const auto pi = static_cast<size_t>(p);
                m_gx[pi] += m_gx[ti];
                m_gy[pi] += m_gy[ti];
                m_hx[pi] += m_gx[ti];
                m_hy[pi] += m_gy[ti];
            }
        }
    }
    return W;
}

double Homotopy::field(const Eigen::Ref<const Vec>& w) const {
    return evalField<false>(w.data(), nullptr);
}

double Homotopy::fieldGrad(const Eigen::Ref<const Vec>& w, Eigen::Ref<Vec> grad) const {
    return evalField<true>(w.data(), grad.data());
}

void Homotopy::f(const Eigen::Ref<const Vec>& w, Vec& out) const {
    out.noalias() = m_aux * w;
    out += m_a0;
    out[m_v - 1] += field(w) - m_Q;
}

void Homotopy::H(const Vec& x, Vec& out) const {
    const double lambda = x[m_v];
    out.noalias() = m_aux * x.head(m_v);
    out += m_a0;
    out[m_v - 1] += evalField<false>(x.data(), nullptr) - m_Q;
    out -= (1.0 - lambda) * m_fStart;
}

void Homotopy::HJ(const Vec& x, Vec& out, Mat& J) const {
    const double lambda = x[m_v];
    const double W = evalField<true>(x.data(), m_gradScratch.data());
    out.noalias() = m_aux * x.head(m_v);
    out += m_a0;
    out[m_v - 1] += W - m_Q;
    out -= (1.0 - lambda) * m_fStart;
    J.leftCols(m_v) = m_aux;
    J.row(m_v - 1).head(m_v) += m_gradScratch.transpose();
    J.col(m_v) = m_fStart;
}

double Homotopy::g(double s, double lambda) const {
    m_wScratch = m_plane.goal + (1.0 - lambda) * m_plane.toStart + s * m_plane.d;
    return m_plane.c * s + field(m_wScratch) - m_Q - (1.0 - lambda) * (m_Wstart - m_Q);
}

double Homotopy::gGrad(double s, double lambda, double& dgds, double& dgdlambda) const {
    m_wScratch = m_plane.goal + (1.0 - lambda) * m_plane.toStart + s * m_plane.d;
    const double W = evalField<true>(m_wScratch.data(), m_gradScratch.data());
    // dw/ds = d, dw/dlambda = -(start - goal).
    dgds = m_plane.c + m_gradScratch.dot(m_plane.d);
    dgdlambda = -m_gradScratch.dot(m_plane.toStart) + (m_Wstart - m_Q);
    return m_plane.c * s + W - m_Q - (1.0 - lambda) * (m_Wstart - m_Q);
}

void Homotopy::implicitValues(const Eigen::Ref<const Vec>& w, std::vector<double>& values) const {
    // pairValues' numbers (obstacle-major, grouped by kind) in m_obs order, point after point.
    const size_t m = m_obs.size(), np = m_ptLink.size();
    values.resize(np * m);
    const double* c = pairValues(w.data());
    size_t j = 0;
    for (const auto* group : {&m_circles, &m_super4, &m_superN}) {
        for (const Term& tm : *group) {
            const auto slot = static_cast<size_t>(tm.slot);
            for (size_t i = 0; i < np; ++i) values[i * m + slot] = c[j * np + i];
            ++j;
        }
    }
}

const double* Homotopy::pairValues(const double* w) const {
    pairValues(w, m_pairC.data());
    std::copy_n(w, m_v, m_lastAngles.data());
    return m_pairC.data();
}

void Homotopy::pairValues(const double* w, double* out) const {
    placePoints(w);
    const size_t np = m_ptLink.size();
    const double* __restrict px = m_px.data();
    const double* __restrict py = m_py.data();
    double* __restrict o = out;
    for (const Term& tm : m_circles) {
        const double cx = tm.o.cx, cy = tm.o.cy, r2 = tm.o.r2;
        for (size_t i = 0; i < np; ++i) {
            const double dx = px[i] - cx, dy = py[i] - cy;
            o[i] = dx * dx + dy * dy - r2;
        }
        o += np;
    }
    for (const Term& tm : m_super4) {
        const double cx = tm.o.cx, cy = tm.o.cy, ia = tm.o.ia, ib = tm.o.ib;
        for (size_t i = 0; i < np; ++i) {
            const double u = (px[i] - cx) * ia, v = (py[i] - cy) * ib;
            const double u2 = u * u, v2 = v * v;
            o[i] = u2 * u2 + v2 * v2 - 1.0;
        }
        o += np;
    }
    for (const Term& tm : m_superN) {
        for (size_t i = 0; i < np; ++i) o[i] = tm.o.value(px[i], py[i]);
        o += np;
    }
}

}  // namespace hppm
