#pragma once
// The HPPM-PRA system for one segment (start -> goal): singularity field W (eq. 23), auxiliary lines
// (eq. 24), f (eq. 25) and Newton's homotopy H(w, lambda) = f(w) - (1 - lambda) f(start) (eq. 26).

#include <vector>

#include "hppm/Scenario.h"

namespace hppm {

/// The 2-D plane of C-space that contains the whole homotopy curve:
/// w(s, lambda) = goal + (1 - lambda) * (start - goal) + s * d, with d a unit vector spanning the null space
/// of the first v - 1 aux rows (sign chosen so that c = a_v . d > 0).
struct HomotopyPlane {
    Vec goal;      // dim v
    Vec toStart;   // start - goal, dim v
    Vec d;         // unit, dim v
    double c = 0;  // a_v . d
    Vec point(double s, double lambda) const { return goal + (1.0 - lambda) * toStart + s * d; }
    /// Coordinate s of a configuration w that lies on the plane at homotopy parameter lambda.
    double sOf(const Vec& w, double lambda) const { return d.dot(w - goal - (1.0 - lambda) * toStart); }
};

/// Default aux rows for a segment: d is the unit vector orthogonal to (start - goal) nearest to the
/// alternating vector (1, -1, 1, ...); rows 1..v-1 are an orthonormal basis of the complement of d and
/// row v = d (so c = 1). Deterministic; the rows are the planning decision, see docs/scenario-format.md.
Mat defaultAux(const Vec& start, const Vec& goal);

/// Aux rows for a unit direction d: rows 1..v-1 an orthonormal basis of the complement of d (so their null
/// space is exactly span(d)), row v = c * d^T (so a_v . d = c).
Mat auxForDirection(const Vec& d, double c);

/// Immutable system for one segment. Evaluation functions allocate nothing when the output vectors and
/// matrices are already sized (dim v, v x (v+1)). They use internal scratch buffers, so one instance
/// serves one thread at a time; copy it for another thread.
class Homotopy {
public:
    Homotopy(const Arm& arm, const std::vector<Obstacle>& obstacles, const std::vector<int>& pointsPerLink,
             double margin, const Mat& aux, const Vec& start, const Vec& goal);

    int dim() const { return m_v; }
    const Arm& arm() const { return m_arm; }
    const Mat& aux() const { return m_aux; }
    const Vec& a0() const { return m_a0; }
    const Vec& start() const { return m_start; }
    const Vec& goal() const { return m_goal; }
    double Q() const { return m_Q; }
    const Vec& fStart() const { return m_fStart; }
    const HomotopyPlane& plane() const { return m_plane; }
    int pointsOnLink(int t) const { return m_points[static_cast<size_t>(t)]; }
    int singularPointCount() const { return m_totalPoints; }
    const std::vector<ImplicitObstacle>& implicitObstacles() const { return m_obs; }

    /// Singularity field W(w) = sum over obstacles, links and singular points of P / C (eq. 23).
    double field(const Eigen::Ref<const Vec>& w) const;
    /// W(w) and its gradient dW/dw (grad must have dim v).
    double fieldGrad(const Eigen::Ref<const Vec>& w, Eigen::Ref<Vec> grad) const;
    /// f(w) (eq. 25), out dim v.
    void f(const Eigen::Ref<const Vec>& w, Vec& out) const;
    /// H(w, lambda) for x = (w, lambda) (dim v + 1), out dim v.
    void H(const Vec& x, Vec& out) const;
    /// H and its Jacobian dH/dx (v x (v + 1)); the last column is dH/dlambda = f(start).
    void HJ(const Vec& x, Vec& out, Mat& J) const;
    /// The scalar whose zero set in the plane is the homotopy curve:
    /// g(s, lambda) = c s + W(w(s, lambda)) - Q - (1 - lambda) (W(start) - Q).
    double g(double s, double lambda) const;
    /// g(s, lambda) and its partial derivatives dg/ds, dg/dlambda in one pass over the singular points.
    /// Allocates nothing (internal scratch).
    double gGrad(double s, double lambda, double& dgds, double& dgdlambda) const;
    /// W(start) (the field at the segment's start pose).
    double Wstart() const { return m_Wstart; }
    /// The implicit function of every (singular point, obstacle) pair, points in link order, k = 1..n.
    void implicitValues(const Eigen::Ref<const Vec>& w, std::vector<double>& values) const;
    /// Number of (singular point, obstacle) pairs.
    int pairCount() const { return m_totalPoints * static_cast<int>(m_obs.size()); }
    /// The implicit values of every pair at w (dim v) into out (pairCount() values) in the kernel's own order
    /// (obstacle-major). For the step guard, which only compares them between configurations: a sign change
    /// means a pole was crossed. Allocates nothing.
    void pairValues(const double* w, double* out) const;
    /// pairValues into the internal buffer that lastPairValues() returns (so lastEvalAngles() becomes w).
    const double* pairValues(const double* w) const;
    /// The pair values of the last field evaluation (W, g, H, ...; pairCount() values, pairValues' order)
    /// and the angles (dim v) it was made at: the step guard's values at a corrected point, for free.
    const double* lastPairValues() const { return m_pairC.data(); }
    const double* lastEvalAngles() const { return m_lastAngles.data(); }
    /// 1 / (Lipschitz constant of an obstacle's implicit function over the disc the arm can reach), one per
    /// obstacle in pairValues' order (its values j * singularPointCount() ...): a pair with |C| * this > the
    /// motion of its point cannot change sign.
    const std::vector<double>& pairInverseLipschitz() const { return m_pairInvLip; }

private:
    template <bool WithGrad>
    double evalField(const double* w, double* grad) const;
    // Link angles w -> m_cos, m_sin, link bases m_bx, m_by, and every singular point into m_px, m_py.
    void placePoints(const double* w) const;

    Arm m_arm;
    int m_v;
    std::vector<ImplicitObstacle> m_obs;
    // The same obstacles grouped by kind, so that the inner loop has no shape branch and no exponent loop:
    // circles, superellipses of exponent 4 (the paper's), all others. `slot` is the obstacle's index in m_obs
    // (implicitValues keeps that order). The field runs obstacle by obstacle over all singular points, which
    // are laid out as arrays (m_px, m_py, ...), so the compiler vectorises the loop over points.
    struct Term {
        ImplicitObstacle o;
        int slot;
    };
    std::vector<Term> m_circles, m_super4, m_superN;
    std::vector<int> m_points;
    int m_totalPoints = 0;
    std::vector<int> m_ptLink;     // singular point i lies on link m_ptLink[i] (links in index order)
    std::vector<double> m_ptQ;     // at k / n of its link
    std::vector<double> m_ptQL;    // k / n * the link's length
    std::vector<int> m_linkFirst;  // points of link t: [m_linkFirst[t], m_linkFirst[t + 1])
    std::vector<int> m_linkParent;
    std::vector<double> m_linkLength;
    std::vector<double> m_pairInvLip;
    Mat m_aux;
    Vec m_a0;
    Vec m_start, m_goal;
    double m_Q = 0;
    double m_Wstart = 0;
    Vec m_fStart;
    HomotopyPlane m_plane;
    // Scratch for the field evaluation (sized once; mutable so that evaluation stays const).
    mutable Vec m_gradScratch;
    mutable Vec m_wScratch;  // the plane point of g / gGrad
    mutable std::vector<double> m_cos, m_sin, m_bx, m_by, m_gx, m_gy, m_hx, m_hy;
    mutable std::vector<double> m_px, m_py, m_pgx, m_pgy;  // per singular point: position, dW/dp
    mutable std::vector<double> m_pairC;                   // the last evaluation's pair values
    mutable std::vector<double> m_lastAngles;              // and its angles
};

}  // namespace hppm
