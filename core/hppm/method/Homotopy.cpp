#include "hppm/method/Homotopy.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <utility>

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

void PairSample::resize(const Homotopy& h) {
    values.resize(static_cast<std::size_t>(h.pairCount()));
    angles.resize(h.dim());
}

std::size_t PairSample::bytes() const {
    return values.capacity() * sizeof(double) + static_cast<std::size_t>(angles.size()) * sizeof(double);
}

void HomotopyWorkspace::resize(const Homotopy& h) {
    field.resize(h.fieldModel());
    grad.resize(h.dim());
    w.resize(h.dim());
}

std::size_t HomotopyWorkspace::bytes() const {
    return field.bytes() + static_cast<std::size_t>(grad.size() + w.size()) * sizeof(double);
}

Homotopy::Homotopy(const Arm& arm, const std::vector<Obstacle>& obstacles,
                   const std::vector<int>& pointsPerLink, double margin, Mat aux, Vec start, const Vec& goal,
                   const std::vector<double>& repulsion, double limitRepulsion)
    : m_v(arm.size()),
      m_field(arm, obstacles, pointsPerLink, margin, repulsion, limitRepulsion),
      m_limits(arm),
      m_self(arm, margin),
      m_arm(arm),
      m_aux(std::move(aux)),
      m_start(std::move(start)) {
    derive(goal);
}

// a0, Q, W(start), f(start) and the plane (with the goal): everything the model derives from its inputs.
void Homotopy::derive(const Vec& goal) {
    const Mat& A = m_aux;
    const Vec& start = m_start;
    HomotopyWorkspace ws(*this);
    m_a0 = -(A * goal);  // l_k(goal) = 0: a0_k = -sum_j a_kj goal_j (Algorithm 2 overwrites instead)
    m_Q = field(goal, ws);
    m_Wstart = field(start, ws);
    m_fStart.resize(m_v);
    f(start, m_fStart, ws);

    // Plane: null space of the first v - 1 rows.
    m_plane.goal = goal;
    m_plane.toStart = start - goal;
    if (m_v == 1) {
        m_plane.d = Vec::Ones(1);
    } else {
        // The last column of Q in A^T = QR (A: the first v - 1 rows) is orthogonal to every row. Applying
        // the reflectors to e_v needs no v x v matrix (the SVD's workspace was most of a 20-link tracker's
        // memory).
        const Eigen::HouseholderQR<Mat> qr(A.topRows(m_v - 1).transpose());
        m_plane.d = qr.householderQ() * Vec::Unit(m_v, m_v - 1);
    }
    m_plane.c = A.row(m_v - 1).dot(m_plane.d);
    if (m_plane.c < 0) {
        m_plane.d = -m_plane.d;
        m_plane.c = -m_plane.c;
    }
}

double Homotopy::evalField(const double* w, HomotopyWorkspace& ws, double* grad, PairSample* pairs) const {
    FieldOut out;
    out.grad = grad;
    if (pairs) {
        out.pairs = pairs->values.data();
        std::copy_n(w, m_v, pairs->angles.data());
    }
    return m_field.eval(w, ws.field, out);
}

double Homotopy::field(const Eigen::Ref<const Vec>& w, HomotopyWorkspace& ws) const {
    return evalField(w.data(), ws, nullptr, nullptr);
}

double Homotopy::fieldGrad(const Eigen::Ref<const Vec>& w, Eigen::Ref<Vec> grad, HomotopyWorkspace& ws,
                           PairSample* pairs) const {
    return evalField(w.data(), ws, grad.data(), pairs);
}

void Homotopy::f(const Eigen::Ref<const Vec>& w, Vec& out, HomotopyWorkspace& ws) const {
    out.noalias() = aux() * w;
    out += m_a0;
    out[m_v - 1] += field(w, ws) - m_Q;
}

void Homotopy::H(const Vec& x, Vec& out, HomotopyWorkspace& ws, PairSample* pairs) const {
    const double lambda = x[m_v];
    out.noalias() = aux() * x.head(m_v);
    out += m_a0;
    out[m_v - 1] += evalField(x.data(), ws, nullptr, pairs) - m_Q;
    out -= (1.0 - lambda) * m_fStart;
}

void Homotopy::HJ(const Vec& x, Vec& out, Mat& J, HomotopyWorkspace& ws, PairSample* pairs) const {
    const double lambda = x[m_v];
    const double W = evalField(x.data(), ws, ws.grad.data(), pairs);
    out.noalias() = aux() * x.head(m_v);
    out += m_a0;
    out[m_v - 1] += W - m_Q;
    out -= (1.0 - lambda) * m_fStart;
    J.leftCols(m_v) = aux();
    J.row(m_v - 1).head(m_v) += ws.grad.transpose();
    J.col(m_v) = m_fStart;
}

double Homotopy::g(double s, double lambda, HomotopyWorkspace& ws) const {
    ws.w = m_plane.goal + (1.0 - lambda) * m_plane.toStart + s * m_plane.d;
    return m_plane.c * s + field(ws.w, ws) - m_Q - (1.0 - lambda) * (m_Wstart - m_Q);
}

double Homotopy::gGrad(double s, double lambda, double& dgds, double& dgdlambda, HomotopyWorkspace& ws,
                       PairSample* pairs) const {
    ws.w = m_plane.goal + (1.0 - lambda) * m_plane.toStart + s * m_plane.d;
    const double W = evalField(ws.w.data(), ws, ws.grad.data(), pairs);
    // dw/ds = d, dw/dlambda = -(start - goal).
    dgds = m_plane.c + ws.grad.dot(m_plane.d);
    dgdlambda = -ws.grad.dot(m_plane.toStart) + (m_Wstart - m_Q);
    return m_plane.c * s + W - m_Q - (1.0 - lambda) * (m_Wstart - m_Q);
}

void Homotopy::pairValues(const double* w, double* out, HomotopyWorkspace& ws) const {
    m_field.pairValues(w, ws.field, out);
}

double Homotopy::field(const Eigen::Ref<const Vec>& w) const {
    HomotopyWorkspace ws(*this);
    return field(w, ws);
}

double Homotopy::fieldGrad(const Eigen::Ref<const Vec>& w, Eigen::Ref<Vec> grad) const {
    HomotopyWorkspace ws(*this);
    return fieldGrad(w, grad, ws);
}

void Homotopy::f(const Eigen::Ref<const Vec>& w, Vec& out) const {
    HomotopyWorkspace ws(*this);
    f(w, out, ws);
}

void Homotopy::H(const Vec& x, Vec& out) const {
    HomotopyWorkspace ws(*this);
    H(x, out, ws);
}

void Homotopy::HJ(const Vec& x, Vec& out, Mat& J) const {
    HomotopyWorkspace ws(*this);
    HJ(x, out, J, ws);
}

double Homotopy::g(double s, double lambda) const {
    HomotopyWorkspace ws(*this);
    return g(s, lambda, ws);
}

double Homotopy::gGrad(double s, double lambda, double& dgds, double& dgdlambda) const {
    HomotopyWorkspace ws(*this);
    return gGrad(s, lambda, dgds, dgdlambda, ws);
}

void Homotopy::pairValues(const double* w, double* out) const {
    HomotopyWorkspace ws(*this);
    pairValues(w, out, ws);
}

void Homotopy::implicitValues(const Eigen::Ref<const Vec>& w, std::vector<double>& values) const {
    // pairValues' numbers (obstacle-major, grouped by kind) in the obstacles' order, point after point.
    std::vector<double> pairs(static_cast<std::size_t>(pairCount()));
    pairValues(w.data(), pairs.data());
    m_field.toPointMajor(pairs.data(), values);
}

}  // namespace hppm
