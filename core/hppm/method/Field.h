#pragma once
// The singularity field W (eq. 23): the sum over obstacles, links and singular points of P / C. One kernel
// for the tracker (Homotopy), the C-space sampler and the tuner's linear program. Besides W it gives, on
// request, the gradient dW/dw, the implicit value C of every (singular point, obstacle) pair (the step
// guard's numbers and the C-space's pole keys), and W split per obstacle (the tuner's LP is linear in P).

#include <array>
#include <cmath>
#include <cstddef>
#include <vector>

#include "hppm/model/Obstacle.h"

namespace hppm {

class FieldModel;

/// The field's kernels, one per kind of implicit function (FieldModel groups the obstacles by kind, in this
/// order, so that its inner loops have no shape branch).
enum class FieldKernel {
    Circle,        // |p - c|^2 - r^2
    Super4,        // a superellipse of exponent 4 in the world's axes (the paper's)
    TurnedSuper4,  // one of exponent 4, turned
    Wall,          // squared distance to a segment - R^2
    Polygon,       // (s - m)(s - m + 2 rho), lane by lane
    Other,         // other superellipses, lane by lane through ImplicitObstacle::valueGrad
};
inline constexpr int kFieldKernels = 6;
FieldKernel kernelOf(const ImplicitObstacle& o);

/// The scratch of field evaluations on one thread: the links' sines, cosines, bases and gradient sums and
/// every singular point's position and dW/dp, in one block. Sized once for a model (resize allocates only
/// when the model needs more than the block holds), then evaluations allocate nothing.
class FieldScratch {
public:
    FieldScratch() = default;
    explicit FieldScratch(const FieldModel& m) { resize(m); }
    FieldScratch(const FieldScratch& o) : m_buf(o.m_buf), m_v(o.m_v), m_np(o.m_np) { carve(); }
    FieldScratch& operator=(const FieldScratch& o);
    void resize(const FieldModel& m);
    /// Heap bytes held.
    std::size_t bytes() const { return m_buf.capacity() * sizeof(double); }

private:
    friend class FieldModel;
    void carve();  // the arrays' starts in the block
    std::vector<double> m_buf;
    std::size_t m_v = 0, m_np = 0;
    double *cos = nullptr, *sin = nullptr, *bx = nullptr, *by = nullptr;
    double *gx = nullptr, *gy = nullptr;    // per link: subtree sums of dW/dp
    double *hx = nullptr, *hy = nullptr;    // per link: own sums weighted by k / n, plus subtrees
    double *px = nullptr, *py = nullptr;    // per singular point: position
    double *pgx = nullptr, *pgy = nullptr;  // per singular point: dW/dp
};

/// What an evaluation writes besides W (every pointer may be null: not wanted).
struct FieldOut {
    double* grad = nullptr;   // dW/dw, dim v
    double* pairs = nullptr;  // C of every pair, pairCount() values in pair order (FieldModel::pairSlot)
    double* perObstacle = nullptr;  // sum over points of P_j / C_j, obstacleCount() values, obstacles' order
    double* limits =
        nullptr;  // the joint-limit terms without their repulsion: sum of 1/(r - lo) + 1/(hi - r)
};

/// The obstacles (inflated by the margin), the arm's kinematics and the singular points, laid out for the
/// kernel. The model owns everything it reads (its own copy of the base, the parents, the link lengths and
/// the order in which a pose is placed; nothing of the arm it was built from is referred to), is immutable
/// and shareable between threads; its one data type is FieldScratch, the caller's, one per thread.
class FieldModel {
public:
    FieldModel() = default;
    /// `pointsPerLink` may be shorter than the arm (missing counts are 1). `repulsion`: one P per obstacle
    /// that replaces the obstacles' own (a segment's values), or empty. Every link with joint limits adds
    /// singular terms on its limit hyperplanes, as the obstacles have on their boundaries:
    /// limitRepulsion * (1 / (r - lo) + 1 / (hi - r)), r the link's angle relative to its parent's.
    FieldModel(const Arm& arm, const std::vector<Obstacle>& obstacles, const std::vector<int>& pointsPerLink,
               double margin, const std::vector<double>& repulsion = {}, double limitRepulsion = 0.0);

    int dim() const { return m_v; }
    int pointCount() const { return static_cast<int>(m_ptQ.size()); }
    int pointsOnLink(int t) const;
    int obstacleCount() const { return static_cast<int>(m_obs.size()); }
    int pairCount() const { return pointCount() * obstacleCount(); }
    /// The obstacles in their own order.
    const std::vector<ImplicitObstacle>& obstacles() const { return m_obs; }
    /// Pairs are obstacle-major in the kernel's order (FieldKernel's: circles, superellipses of exponent 4,
    /// turned ones, walls, polygons, the other superellipses):
    /// block j (values j * pointCount() ...) belongs to obstacle pairSlot(j); points in link order.
    int pairSlot(int j) const { return m_kernelOrder[static_cast<std::size_t>(j)]; }
    /// 1 / (Lipschitz constant of the implicit function of pair block j over the disc the arm can reach).
    const std::vector<double>& pairInverseLipschitz() const { return m_pairInvLip; }
    /// The joints with limits (their singular terms) and the terms' repulsion.
    struct LimitTerm {
        int link = -1, parent = -1;
        double lo = 0, hi = 0;
    };
    const std::vector<LimitTerm>& limitTerms() const { return m_limits; }
    double limitRepulsion() const { return m_limitP; }

    /// The length of link t.
    double linkLength(int t) const { return m_length[static_cast<std::size_t>(t)]; }
    /// A bound on how far any singular point (any point of the arm) moves from angles a to b (dim v), along
    /// the joint-space line: sum over links of L_t |b_t - a_t|.
    double motionBound(const double* a, const double* b) const {
        double motion = 0;
        for (int t = 0; t < m_v; ++t) motion += m_length[static_cast<std::size_t>(t)] * std::abs(b[t] - a[t]);
        return motion;
    }

    /// W at angles w (dim v), and whatever `out` asks for. Allocates nothing (sc sized for this model).
    double eval(const double* w, FieldScratch& sc, const FieldOut& out = {}) const {
        if (out.grad) return out.pairs ? evalT<true, true>(w, sc, out) : evalT<true, false>(w, sc, out);
        return out.pairs ? evalT<false, true>(w, sc, out) : evalT<false, false>(w, sc, out);
    }
    /// The implicit values of every pair at w into out (pairCount() values, pair order); no division.
    void pairValues(const double* w, FieldScratch& sc, double* out) const;
    /// The pair values of pairValues' order rearranged point-major in the obstacles' own order:
    /// values[i * obstacleCount() + j] for point i, obstacle j.
    void toPointMajor(const double* pairs, std::vector<double>& values) const;

private:
    template <bool WithGrad, bool WithPairs>  // instantiated in Field.cpp for all four
    double evalT(const double* w, FieldScratch& sc, const FieldOut& out) const;
    // The steps of one evaluation, inlined into it (one function, as the kernel was before it was split).
    template <bool WithGrad, bool WithPairs>
    [[gnu::always_inline]] inline double sweepAll(FieldScratch& sc, const FieldOut& out) const;
    [[gnu::always_inline]] inline void placePoints(const double* w, FieldScratch& sc) const;
    [[gnu::always_inline]] inline void chainGradient(FieldScratch& sc, double* grad) const;
    template <bool WithGrad>
    double addLimits(const double* w, const FieldOut& out) const;

    // The arm's kinematics, the model's own: a link's base is its parent's tip (the base point for a root).
    struct Joint {
        int link;             // placed in this order: every parent before its children
        int parent;           // -1: on the base
        double length;        // the link's
        double parentLength;  // the parent's (0 for a root)
    };
    int m_v = 0;
    double m_x0 = 0, m_y0 = 0;     // the arm's base
    std::vector<Joint> m_chain;    // the links in placing order
    std::vector<double> m_length;  // per link, in link order
    std::vector<ImplicitObstacle> m_obs;
    // The obstacles grouped by kind (FieldKernel), so that the inner loop has no shape branch and no exponent
    // loop: the slots (indices into m_obs) of the circles, then of the superellipses of exponent 4 (the
    // paper's), and so on. The field runs obstacle by obstacle over all singular points, laid out as arrays,
    // so the compiler vectorises the loop over points.
    std::vector<int> m_kernelOrder;
    std::vector<ImplicitObstacle> m_kernelObs;         // m_obs in that order (the sweep reads them in a row)
    std::array<int, kFieldKernels + 1> m_kindStart{};  // kind k: kernel positions [start[k], start[k + 1])
    std::vector<double> m_ptQ;                         // singular point i at k / n of its link
    std::vector<double> m_ptQL;                        // k / n * the link's length
    std::vector<int> m_linkFirst;  // points of link t: [m_linkFirst[t], m_linkFirst[t + 1])
    std::vector<int> m_ptLink;     // the link of singular point i
    std::vector<double> m_pairInvLip;
    std::vector<LimitTerm> m_limits;  // link order
    double m_limitP = 0;
};

}  // namespace hppm
