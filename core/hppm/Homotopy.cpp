#include "hppm/Homotopy.h"

#include <Eigen/Dense>
#include <cmath>
#include <limits>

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
        Eigen::JacobiSVD<Mat> svd(m_aux.topRows(m_v - 1), Eigen::ComputeFullV);
        m_plane.d = svd.matrixV().col(m_v - 1);
    }
    m_plane.c = m_aux.row(m_v - 1).dot(m_plane.d);
    if (m_plane.c < 0) {
        m_plane.d = -m_plane.d;
        m_plane.c = -m_plane.c;
    }
}

template <bool WithGrad>
double Homotopy::evalField(const Eigen::Ref<const Vec>& w, Eigen::Ref<Vec>* grad) const {
    const Arm& arm = m_arm;
    const auto& order = arm.order();
    double W = 0;
    // Forward pass: link bases, then every singular point against every obstacle.
    for (int t : order) {
        const auto ti = static_cast<size_t>(t);
        const Link& L = arm.link(t);
        const double c = std::cos(w[t]), s = std::sin(w[t]);
        m_cos[ti] = c;
        m_sin[ti] = s;
        double bx, by;
        if (L.parent < 0) {
            bx = arm.base().x();
            by = arm.base().y();
        } else {
            const auto pi = static_cast<size_t>(L.parent);
            const double lp = arm.link(L.parent).length;
            bx = m_bx[pi] + lp * m_cos[pi];
            by = m_by[pi] + lp * m_sin[pi];
        }
        m_bx[ti] = bx;
        m_by[ti] = by;
        const int n = m_points[ti];
        double Sx = 0, Sy = 0, Tx = 0, Ty = 0;
        for (int k = 1; k <= n; ++k) {
            const double q = static_cast<double>(k) / n;
            const double px = bx + q * L.length * c, py = by + q * L.length * s;
            // Sum of P / C over the obstacles at this point, and of -P / C^2 * grad C.
            double Wp = 0, Gx = 0, Gy = 0;
            auto add = [&](double P, double C, double gx, double gy) {
                const double inv = 1.0 / C;
                Wp += P * inv;
                if constexpr (WithGrad) {
                    const double coef = -P * inv * inv;
                    Gx += coef * gx;
                    Gy += coef * gy;
                }
            };
            for (const Term& tm : m_circles) {
                const ImplicitObstacle& o = tm.o;
                const double dx = px - o.cx, dy = py - o.cy;
                add(o.P, dx * dx + dy * dy - o.r2, 2 * dx, 2 * dy);
            }
            for (const Term& tm : m_super4) {
                const ImplicitObstacle& o = tm.o;
                const double u = (px - o.cx) * o.ia, w2 = (py - o.cy) * o.ib;
                const double u2 = u * u, v2 = w2 * w2;
                add(o.P, u2 * u2 + v2 * v2 - 1.0, 4 * u2 * u * o.ia, 4 * v2 * w2 * o.ib);
            }
            for (const Term& tm : m_superN) {
                if constexpr (WithGrad) {
                    double gx, gy;
                    const double C = tm.o.valueGrad(px, py, gx, gy);
                    add(tm.o.P, C, gx, gy);
                } else {
                    add(tm.o.P, tm.o.value(px, py), 0, 0);
                }
            }
            W += Wp;
            if constexpr (WithGrad) {
                Sx += Gx;
                Sy += Gy;
                Tx += q * Gx;
                Ty += q * Gy;
            }
        }
        if constexpr (WithGrad) {
            m_gx[ti] = Sx;  // subtree sums are accumulated below
            m_gy[ti] = Sy;
            m_hx[ti] = Tx;
            m_hy[ti] = Ty;
        }
    }
    if constexpr (WithGrad) {
        // Reverse pass: a link's angle moves its own points (weighted by k/n) and every point of its subtree.
        auto& g = *grad;
        for (auto it = order.rbegin(); it != order.rend(); ++it) {
            const int t = *it;
            const auto ti = static_cast<size_t>(t);
            const Link& L = arm.link(t);
            // m_gx/m_gy: subtree sum of t (own points + descendants), complete once all children are done.
            // m_hx/m_hy: own weighted sum + descendants' sums (children add their subtree sums into it).
            const double dx = -m_sin[ti] * L.length, dy = m_cos[ti] * L.length;
            g[t] = dx * m_hx[ti] + dy * m_hy[ti];
            if (L.parent >= 0) {
                const auto pi = static_cast<size_t>(L.parent);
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
    return evalField<false>(w, nullptr);
}

double Homotopy::fieldGrad(const Eigen::Ref<const Vec>& w, Eigen::Ref<Vec> grad) const {
    return evalField<true>(w, &grad);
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
    out[m_v - 1] += evalField<false>(x.head(m_v), nullptr) - m_Q;
    out -= (1.0 - lambda) * m_fStart;
}

void Homotopy::HJ(const Vec& x, Vec& out, Mat& J) const {
    const double lambda = x[m_v];
    Eigen::Ref<Vec> grad(m_gradScratch);
    const double W = evalField<true>(x.head(m_v), &grad);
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
    Eigen::Ref<Vec> grad(m_gradScratch);
    const double W = evalField<true>(m_wScratch, &grad);
    // dw/ds = d, dw/dlambda = -(start - goal).
    dgds = m_plane.c + m_gradScratch.dot(m_plane.d);
    dgdlambda = -m_gradScratch.dot(m_plane.toStart) + (m_Wstart - m_Q);
    return m_plane.c * s + W - m_Q - (1.0 - lambda) * (m_Wstart - m_Q);
}

void Homotopy::implicitValues(const Eigen::Ref<const Vec>& w, std::vector<double>& values) const {
    const Arm& arm = m_arm;
    values.resize(static_cast<size_t>(m_totalPoints) * m_obs.size());
    size_t idx = 0;
    for (int t : arm.order()) {
        const auto ti = static_cast<size_t>(t);
        const Link& L = arm.link(t);
        const double c = std::cos(w[t]), s = std::sin(w[t]);
        m_cos[ti] = c;
        m_sin[ti] = s;
        double bx, by;
        if (L.parent < 0) {
            bx = arm.base().x();
            by = arm.base().y();
        } else {
            const auto pi = static_cast<size_t>(L.parent);
            const double lp = arm.link(L.parent).length;
            bx = m_bx[pi] + lp * m_cos[pi];
            by = m_by[pi] + lp * m_sin[pi];
        }
        m_bx[ti] = bx;
        m_by[ti] = by;
        const int n = m_points[ti];
        for (int k = 1; k <= n; ++k) {
            const double q = static_cast<double>(k) / n;
            const double px = bx + q * L.length * c, py = by + q * L.length * s;
            // In m_obs order; the grouped loops avoid the shape branch and the exponent loop.
            double* out = values.data() + idx;
            for (const Term& tm : m_circles) {
                const double dx = px - tm.o.cx, dy = py - tm.o.cy;
                out[tm.slot] = dx * dx + dy * dy - tm.o.r2;
            }
            for (const Term& tm : m_super4) {
                const double u = (px - tm.o.cx) * tm.o.ia, w2 = (py - tm.o.cy) * tm.o.ib;
                const double u2 = u * u, v2 = w2 * w2;
                out[tm.slot] = u2 * u2 + v2 * v2 - 1.0;
            }
            for (const Term& tm : m_superN) out[tm.slot] = tm.o.value(px, py);
            idx += m_obs.size();
        }
    }
}

}  // namespace hppm
