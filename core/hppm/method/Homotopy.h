#pragma once
// The HPPM-PRA system for one segment (start -> goal): singularity field W (eq. 23), auxiliary lines
// (eq. 24), f (eq. 25) and Newton's homotopy H(w, lambda) = f(w) - (1 - lambda) f(start) (eq. 26).

#include <cstddef>
#include <optional>
#include <vector>

#include "hppm/geometry/JointLimits.h"
#include "hppm/geometry/SelfCollision.h"
#include "hppm/method/Field.h"
#include "hppm/model/Scenario.h"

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

class Homotopy;

/// The implicit values of every (singular point, obstacle) pair and the angles they were evaluated at: an
/// explicit output of the evaluations that the step guard reads (its values at a corrected point, for free).
struct PairSample {
    std::vector<double> values;  // Homotopy::pairCount() values, FieldModel's pair order
    Vec angles;                  // dim v
    void resize(const Homotopy& h);
    std::size_t bytes() const;
};

/// The scratch of a homotopy's evaluations on one thread: the field kernel's buffers, the gradient and the
/// plane point. Sized once for a model; then every evaluation that takes it allocates nothing.
class HomotopyWorkspace {
public:
    HomotopyWorkspace() = default;
    explicit HomotopyWorkspace(const Homotopy& h) { resize(h); }
    /// Sizes for h (allocates only when h needs more than is held).
    void resize(const Homotopy& h);
    /// Heap bytes held.
    std::size_t bytes() const;

    FieldScratch field;
    Vec grad;  // dW/dw of the last gradient evaluation (dim v)
    Vec w;     // the plane point w(s, lambda) of the last g / gGrad (dim v)
};

/// The system of one segment: a const model that owns everything it reads (the rule of every model in the
/// method, Pinocchio's Model/Data split: docs/architecture.md). It holds its own aux rows and start pose,
/// the field kernel (which holds its own copy of the arm's kinematics and the inflated obstacles) and what it
/// derives: a0, Q, f(start) and the plane (which holds the goal). A copy is a full, independent copy; nothing
/// of the caller's (the scenario it was built from) is referred to. Its one data type is HomotopyWorkspace,
/// the scratch of its evaluations: one per thread, so one model is shared by any number of threads.
class Homotopy {
public:
    /// `repulsion`: one P per obstacle replacing the obstacles' own (a segment's values), or empty. Pass a
    /// derived aux (defaultAux) and start by std::move: the homotopy keeps them. `limitRepulsion`: the P of
    /// the singular terms on the joint-limit hyperplanes of the arm's limited links (FieldModel).
    Homotopy(const Arm& arm, const std::vector<Obstacle>& obstacles, const std::vector<int>& pointsPerLink,
             double margin, Mat aux, Vec start, const Vec& goal, const std::vector<double>& repulsion = {},
             double limitRepulsion = 0.0);

    int dim() const { return m_v; }
    const Mat& aux() const { return m_aux; }
    const Vec& a0() const { return m_a0; }
    const Vec& start() const { return m_start; }
    const Vec& goal() const { return m_plane.goal; }
    double Q() const { return m_Q; }
    const Vec& fStart() const { return m_fStart; }
    const HomotopyPlane& plane() const { return m_plane; }
    const FieldModel& fieldModel() const { return m_field; }
    /// The arm's joint limits, the validity seam's part (the step guard keeps every step inside them).
    const JointLimitConstraint& limits() const { return m_limits; }
    /// The arm the model was built from (its own copy).
    const Arm& arm() const { return m_arm; }
    /// The arm's self-collision pairs with the margin (empty unless Arm::selfCollision): the step guard's.
    const SelfCollisionConstraint& selfCollision() const { return m_self; }
    int pointsOnLink(int t) const { return m_field.pointsOnLink(t); }
    int singularPointCount() const { return m_field.pointCount(); }
    const std::vector<ImplicitObstacle>& implicitObstacles() const { return m_field.obstacles(); }
    /// W(start) (the field at the segment's start pose).
    double Wstart() const { return m_Wstart; }
    /// Number of (singular point, obstacle) pairs.
    int pairCount() const { return m_field.pairCount(); }
    /// 1 / (Lipschitz constant of an obstacle's implicit function over the disc the arm can reach), one per
    /// obstacle in pairValues' order (its values j * singularPointCount() ...): a pair with |C| * this > the
    /// motion of its point cannot change sign.
    const std::vector<double>& pairInverseLipschitz() const { return m_field.pairInverseLipschitz(); }

    // Evaluations on a workspace (allocate nothing). `pairs` (may be null) receives the pair values of the
    // evaluation and its angles.
    /// Singularity field W(w) = sum over obstacles, links and singular points of P / C (eq. 23).
    double field(const Eigen::Ref<const Vec>& w, HomotopyWorkspace& ws) const;
    /// W(w) and its gradient dW/dw (grad must have dim v).
    double fieldGrad(const Eigen::Ref<const Vec>& w, Eigen::Ref<Vec> grad, HomotopyWorkspace& ws,
                     PairSample* pairs = nullptr) const;
    /// f(w) (eq. 25), out dim v.
    void f(const Eigen::Ref<const Vec>& w, Vec& out, HomotopyWorkspace& ws) const;
    /// H(w, lambda) for x = (w, lambda) (dim v + 1), out dim v.
    void H(const Vec& x, Vec& out, HomotopyWorkspace& ws, PairSample* pairs = nullptr) const;
    /// H and its Jacobian dH/dx (v x (v + 1)); the last column is dH/dlambda = f(start).
    void HJ(const Vec& x, Vec& out, Mat& J, HomotopyWorkspace& ws, PairSample* pairs = nullptr) const;
    /// The scalar whose zero set in the plane is the homotopy curve:
    /// g(s, lambda) = c s + W(w(s, lambda)) - Q - (1 - lambda) (W(start) - Q).
    double g(double s, double lambda, HomotopyWorkspace& ws) const;
    /// g(s, lambda) and its partial derivatives dg/ds, dg/dlambda in one pass over the singular points.
    double gGrad(double s, double lambda, double& dgds, double& dgdlambda, HomotopyWorkspace& ws,
                 PairSample* pairs = nullptr) const;
    /// The implicit values of every pair at w (dim v) into out (pairCount() values) in the kernel's own order
    /// (obstacle-major). For the step guard, which only compares them between configurations: a sign change
    /// means a pole was crossed. No division.
    void pairValues(const double* w, double* out, HomotopyWorkspace& ws) const;

    // The same for one-off use (tests, pictures): each call makes a workspace, so it allocates.
    double field(const Eigen::Ref<const Vec>& w) const;
    double fieldGrad(const Eigen::Ref<const Vec>& w, Eigen::Ref<Vec> grad) const;
    void f(const Eigen::Ref<const Vec>& w, Vec& out) const;
    void H(const Vec& x, Vec& out) const;
    void HJ(const Vec& x, Vec& out, Mat& J) const;
    double g(double s, double lambda) const;
    double gGrad(double s, double lambda, double& dgds, double& dgdlambda) const;
    void pairValues(const double* w, double* out) const;
    /// The implicit function of every (singular point, obstacle) pair, points in link order, k = 1..n.
    void implicitValues(const Eigen::Ref<const Vec>& w, std::vector<double>& values) const;

private:
    void derive(const Vec& goal);
    [[gnu::always_inline]] inline double evalField(const double* w, HomotopyWorkspace& ws, double* grad,
                                                   PairSample* pairs) const;

    int m_v;
    FieldModel m_field;
    JointLimitConstraint m_limits;
    SelfCollisionConstraint m_self;
    Arm m_arm;  // its own copy: the step guard's self-collision check reads the link ends
    Mat m_aux;
    Vec m_start;
    Vec m_a0;
    double m_Q = 0;
    double m_Wstart = 0;
    Vec m_fStart;
    HomotopyPlane m_plane;  // holds the goal
};

}  // namespace hppm
