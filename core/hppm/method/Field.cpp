#include "hppm/method/Field.h"

// A table of shape operations (hppm/model/Shape.h): a switch that misses a shape is an error, default or not.
#pragma GCC diagnostic error "-Wswitch-enum"

#include <algorithm>
#include <cmath>
#include <limits>

#include "hppm/method/FieldFloor.h"
#include "hppm/model/Numeric.h"
#include "hppm/model/SinCos.h"

namespace hppm {

namespace {

// C = |p - c|^2 - r^2, grad C = 2 (p - c); the gradient terms carry -P.
struct CircleOp {
    double cx, cy, r2, P, m2P;
    explicit CircleOp(const ImplicitObstacle& o) : cx(o.cx), cy(o.cy), r2(o.r2), P(o.P), m2P(-2 * o.P) {}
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
    explicit Super4Op(const ImplicitObstacle& o)
        : cx(o.cx), cy(o.cy), ia(o.ia), ib(o.ib), P(o.P), kx(-4 * o.P * o.ia), ky(-4 * o.P * o.ib) {}
    void operator()(D2 x, D2 y, D2& C, D2& tx, D2& ty) const {
        const D2 u = (x - cx) * ia, v = (y - cy) * ib;
        const D2 u2 = u * u, v2 = v * v;
        C = u2 * u2 + v2 * v2 - 1.0;
        tx = (u2 * u) * kx;
        ty = (v2 * v) * ky;
    }
};

// A turned superellipse of exponent 4: the same in its own axes u = (c dx + s dy) / a, v = (c dy - s dx) / b;
// the gradient turned back.
struct TurnedSuper4Op {
    double cx, cy, ia, ib, cs, sn, P, kx, ky;
    explicit TurnedSuper4Op(const ImplicitObstacle& o)
        : cx(o.cx),
          cy(o.cy),
          ia(o.ia),
          ib(o.ib),
          cs(o.cs),
          sn(o.sn),
          P(o.P),
          kx(-4 * o.P * o.ia),
          ky(-4 * o.P * o.ib) {}
    void operator()(D2 x, D2 y, D2& C, D2& tx, D2& ty) const {
        const D2 dx = x - cx, dy = y - cy;
        const D2 u = (cs * dx + sn * dy) * ia, v = (cs * dy - sn * dx) * ib;
        const D2 u2 = u * u, v2 = v * v;
        C = u2 * u2 + v2 * v2 - 1.0;
        const D2 tu = (u2 * u) * kx, tv = (v2 * v) * ky;
        tx = cs * tu - sn * tv;
        ty = sn * tu + cs * tv;
    }
};

// A wall: C = |p - q|^2 - R^2 with q the nearest point of the segment a + t d, t in [0, 1]; grad C = 2 (p -
// q).
struct WallOp {
    double ax, ay, dx, dy, il2, r2, P, m2P;
    explicit WallOp(const ImplicitObstacle& o)
        : ax(o.cx), ay(o.cy), dx(o.dx), dy(o.dy), il2(o.il2), r2(o.r2), P(o.P), m2P(-2 * o.P) {}
    void operator()(D2 x, D2 y, D2& C, D2& tx, D2& ty) const {
        const D2 ux = x - ax, uy = y - ay;
        D2 t = (ux * dx + uy * dy) * il2;
        const D2 zero{}, one{1.0, 1.0};
        t = t < zero ? zero : t;
        t = t > one ? one : t;
        const D2 qx = ux - t * dx, qy = uy - t * dy;
        C = qx * qx + qy * qy - r2;
        tx = qx * m2P;
        ty = qy * m2P;
    }
};

// A polygon: lane by lane (the nearest edge differs between lanes) through its own function.
struct PolygonOp {
    const ImplicitObstacle* o;
    double P;
    explicit PolygonOp(const ImplicitObstacle& ob) : o(&ob), P(ob.P) {}
    void operator()(D2 x, D2 y, D2& C, D2& tx, D2& ty) const {
        double gx0, gy0, gx1, gy1;
        const double c0 = o->polygonValueGrad(x[0], y[0], gx0, gy0);
        const double c1 = o->polygonValueGrad(x[1], y[1], gx1, gy1);
        C = D2{c0, c1};
        tx = D2{gx0, gx1} * -P;
        ty = D2{gy0, gy1} * -P;
    }
};

// Other exponents: lane by lane through the obstacle's own function.
template <bool WithGrad>
struct SuperNOp {
    const ImplicitObstacle* o;
    double P;
    explicit SuperNOp(const ImplicitObstacle& ob) : o(&ob), P(ob.P) {}
    void operator()(D2 x, D2 y, D2& C, D2& tx, D2& ty) const {
        for (int l = 0; l < 2; ++l) {
            double vx = 0, vy = 0;
            C[l] = WithGrad ? o->valueGrad(x[l], y[l], vx, vy) : o->value(x[l], y[l]);
            tx[l] = -P * vx;
            ty[l] = -P * vy;
        }
    }
};

// One obstacle over all points, two points at a time: P / C added to W (the pairs' part, then the odd last
// point) and, when own is not null, the obstacle's own sum into *own; -P / C^2 grad C into the points'
// gradients (the first obstacle stores them, the others add), C into c. The obstacle's constants stay in
// registers for the whole loop.
template <bool WithGrad, bool WithPairs, class Op>
[[gnu::always_inline]] inline void sweep(const Op op, const double* __restrict px,
                                         const double* __restrict py, double* __restrict gx,
                                         double* __restrict gy, double* __restrict c, std::size_t np,
                                         bool first, double& W, double* own) {
    D2 Wv{};
    std::size_t i = 0;
    for (; i + 2 <= np; i += 2) {
        D2 C, tx, ty;
        op(load2(px + i), load2(py + i), C, tx, ty);
        if constexpr (WithPairs) store2(c + i, C);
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
    double sum = Wv[0] + Wv[1];
    W += sum;
    if (i < np) {
        D2 C, tx, ty;
        op(D2{px[i], px[i]}, D2{py[i], py[i]}, C, tx, ty);
        if constexpr (WithPairs) c[i] = C[0];
        const double inv = 1.0 / C[0];
        const double tail = inv * op.P;
        W += tail;
        sum += tail;
        if constexpr (WithGrad) {
            const double ii = inv * inv;
            gx[i] = (first ? 0.0 : gx[i]) + ii * tx[0];
            gy[i] = (first ? 0.0 : gy[i]) + ii * ty[0];
        }
    }
    if (own) *own = sum;
}

// fn(kind, begin, end) for each non-empty run of obstacles of one kernel (FieldModel groups them by
// FieldKernel, in its order). The scan stops at the last obstacle: a scene of circles only (the paper's)
// pays one comparison, not one per kind.
template <class Fn>
[[gnu::always_inline]] inline void forEachRun(const std::array<int, kFieldKernels + 1>& start, Fn&& fn) {
    const int n = start[kFieldKernels];
    std::size_t kind = 0;
    for (int j = 0; j < n;) {
        while (start[kind + 1] <= j) ++kind;
        const int e = start[kind + 1];
        fn(static_cast<FieldKernel>(kind), j, e);
        j = e;
    }
}

// The kernels of the shapes beyond the paper's (turned superellipses, walls, polygons, other exponents) for
// obstacles [b, e) of one kind, out of line so that the paper's circles and superellipses keep their loop.
template <bool WithGrad, bool WithPairs>
[[gnu::noinline]] void sweepRest(FieldKernel kind, const ImplicitObstacle* obs, const int* order, int b,
                                 int e, const double* px, const double* py, double* gx, double* gy,
                                 const FieldOut& out, std::size_t np, bool first, double& W) {
    for (int j = b; j < e; ++j, first = false) {
        const ImplicitObstacle& o = obs[j];
        double* c = WithPairs ? out.pairs + static_cast<std::size_t>(j) * np : nullptr;
        double* own = out.perObstacle ? out.perObstacle + order[j] : nullptr;
        switch (kind) {
            case FieldKernel::TurnedSuper4:
                sweep<WithGrad, WithPairs>(TurnedSuper4Op(o), px, py, gx, gy, c, np, first, W, own);
                break;
            case FieldKernel::Wall:
                sweep<WithGrad, WithPairs>(WallOp(o), px, py, gx, gy, c, np, first, W, own);
                break;
            case FieldKernel::Polygon:
                sweep<WithGrad, WithPairs>(PolygonOp(o), px, py, gx, gy, c, np, first, W, own);
                break;
            case FieldKernel::Other:
                sweep<WithGrad, WithPairs>(SuperNOp<WithGrad>(o), px, py, gx, gy, c, np, first, W, own);
                break;
            case FieldKernel::Circle:  // inline in sweepAll
            case FieldKernel::Super4:
                break;
        }
    }
}

// Lipschitz constant of an obstacle's implicit function over the disc the arm can reach: D bounds the
// distance from a reachable point to the obstacle's centre (circle, superellipse: from the base to it plus
// the arm's total length) or to every point of the obstacle (wall, polygon: the farthest end or vertex).
double lipschitz(const Arm& arm, const ImplicitObstacle& o) {
    const Vec2 base = arm.base();
    const double reach = arm.totalLength();
    switch (o.shape) {
        case Shape::Circle: {
            const double D = std::hypot(base.x() - o.cx, base.y() - o.cy) + reach;
            return 2 * D;
        }
        case Shape::Superellipse: {
            // |grad R| in the shape's axes: the rotation changes neither the bound on |x'|, |y'| nor the
            // norm.
            const double D = std::hypot(base.x() - o.cx, base.y() - o.cy) + reach;
            const double ea = o.e * ImplicitObstacle::ipow(D * o.ia, o.e - 1) * o.ia;
            const double eb = o.e * ImplicitObstacle::ipow(D * o.ib, o.e - 1) * o.ib;
            return std::hypot(ea, eb);
        }
        case Shape::Wall: {
            // |grad C| = 2 |p - q| <= 2 (the farthest end from the base + the reach).
            const double D = std::max(std::hypot(base.x() - o.cx, base.y() - o.cy),
                                      std::hypot(base.x() - o.cx - o.dx, base.y() - o.cy - o.dy)) +
                             reach;
            return 2 * D;
        }
        case Shape::Polygon: {
            // |grad C| = 2 |s - m + rho| |grad s| with |grad s| = 1 and |s| <= the farthest vertex + the
            // reach.
            double far = 0;
            for (const PolygonEdge& e : o.edges)
                far = std::max(far, std::hypot(base.x() - e.vx, base.y() - e.vy));
            return 2 * (far + reach + o.m + o.rho);
        }
    }
    return std::numeric_limits<double>::infinity();
}

}  // namespace

FieldKernel kernelOf(const ImplicitObstacle& o) {
    switch (o.shape) {
        case Shape::Circle:
            return FieldKernel::Circle;
        case Shape::Superellipse:
            if (o.e != 4) return FieldKernel::Other;
            return o.rotated() ? FieldKernel::TurnedSuper4 : FieldKernel::Super4;
        case Shape::Wall:
            return FieldKernel::Wall;
        case Shape::Polygon:
            return FieldKernel::Polygon;
    }
    return FieldKernel::Other;
}

void FieldScratch::resize(const FieldModel& m) {
    m_v = static_cast<std::size_t>(m.dim());
    m_np = static_cast<std::size_t>(m.pointCount());
    m_buf.assign(8 * m_v + 4 * m_np, 0.0);
    carve();
}

FieldScratch& FieldScratch::operator=(const FieldScratch& o) {
    m_buf = o.m_buf;
    m_v = o.m_v;
    m_np = o.m_np;
    carve();
    return *this;
}

void FieldScratch::carve() {
    double* b = m_buf.data();
    for (double** p : {&cos, &sin, &bx, &by, &gx, &gy, &hx, &hy}) {
        *p = b;
        b += m_v;
    }
    for (double** p : {&px, &py, &pgx, &pgy}) {
        *p = b;
        b += m_np;
    }
}

FieldModel::FieldModel(const Arm& arm, const std::vector<Obstacle>& obstacles,
                       const std::vector<int>& pointsPerLink, double margin,
                       const std::vector<double>& repulsion, double limitRepulsion)
    : m_v(arm.size()), m_x0(arm.base().x()), m_y0(arm.base().y()), m_limitP(limitRepulsion) {
    m_chain.reserve(static_cast<std::size_t>(m_v));
    m_length.reserve(static_cast<std::size_t>(m_v));
    for (const Link& l : arm.links()) m_length.push_back(l.length);
    for (const int t : arm.order()) {
        const int p = arm.link(t).parent;
        m_chain.push_back({t, p, arm.link(t).length, p < 0 ? 0.0 : arm.link(p).length});
    }
    if (arm.hasLimits()) {
        for (int t = 0; t < m_v; ++t) {
            const Link& l = arm.link(t);
            if (l.limits) m_limits.push_back({t, l.parent, l.limits->lo, l.limits->hi});
        }
    }
    m_obs.reserve(obstacles.size());
    // A wall thinner than the field's floor gets that inside (hppm/method/FieldFloor.h).
    const double wallFloor = kWallFieldFloor * arm.totalLength();
    for (const auto& o : obstacles) {
        m_obs.push_back(ImplicitObstacle::from(o, margin));
        ImplicitObstacle& f = m_obs.back();
        if (f.shape == Shape::Wall) f.r2 = std::max(f.r2, wallFloor * wallFloor);
    }
    if (repulsion.size() == m_obs.size()) {
        for (std::size_t j = 0; j < m_obs.size(); ++j) m_obs[j].P = repulsion[j];
    }
    m_kernelOrder.reserve(m_obs.size());
    for (int kind = 0; kind < kFieldKernels; ++kind) {
        m_kindStart[static_cast<std::size_t>(kind)] = static_cast<int>(m_kernelOrder.size());
        for (std::size_t j = 0; j < m_obs.size(); ++j) {
            if (static_cast<int>(kernelOf(m_obs[j])) == kind) m_kernelOrder.push_back(static_cast<int>(j));
        }
    }
    m_kindStart[kFieldKernels] = static_cast<int>(m_kernelOrder.size());
    // Each link's first point (the counts' running sum), then the points, each array allocated once.
    m_linkFirst.assign(static_cast<std::size_t>(m_v) + 1, 0);
    for (int t = 0; t < m_v; ++t) {
        const auto ti = static_cast<std::size_t>(t);
        m_linkFirst[ti + 1] = m_linkFirst[ti] + (ti < pointsPerLink.size() ? pointsPerLink[ti] : 1);
    }
    const auto points = static_cast<std::size_t>(std::max(m_linkFirst.back(), 0));
    m_ptQ.reserve(points);
    m_ptQL.reserve(points);
    m_ptLink.reserve(points);
    m_kernelObs.reserve(m_obs.size());
    for (int t = 0; t < m_v; ++t) {
        const auto ti = static_cast<std::size_t>(t);
        const int n = m_linkFirst[ti + 1] - m_linkFirst[ti];
        for (int k = 1; k <= n; ++k) {
            const double q = static_cast<double>(k) / n;
            m_ptQ.push_back(q);
            m_ptQL.push_back(q * arm.link(t).length);
            m_ptLink.push_back(t);
        }
    }
    for (const int slot : m_kernelOrder) m_kernelObs.push_back(m_obs[static_cast<std::size_t>(slot)]);
    m_pairInvLip.reserve(m_obs.size());
    for (const int slot : m_kernelOrder)
        m_pairInvLip.push_back(1.0 / lipschitz(arm, m_obs[static_cast<std::size_t>(slot)]));
}

int FieldModel::pointsOnLink(int t) const {
    const auto ti = static_cast<std::size_t>(t);
    return m_linkFirst[ti + 1] - m_linkFirst[ti];
}

void FieldModel::placePoints(const double* w, FieldScratch& sc) const {
    double* const cs = sc.cos;
    double* const sn = sc.sin;
    double* const bxs = sc.bx;
    double* const bys = sc.by;
    double* const px = sc.px;
    double* const py = sc.py;
    const double* const ql = m_ptQL.data();
    sinCos(w, sn, cs, m_v);
    for (const Joint& j : m_chain) {
        const auto ti = static_cast<std::size_t>(j.link);
        double bx, by;
        if (j.parent < 0) {
            bx = m_x0;
            by = m_y0;
        } else {
            const auto pi = static_cast<std::size_t>(j.parent);
            bx = bxs[pi] + j.parentLength * cs[pi];
            by = bys[pi] + j.parentLength * sn[pi];
        }
        bxs[ti] = bx;
        bys[ti] = by;
    }
    // All points in one flat loop (a loop per link costs more in set-up than its few points do).
    const int* const link = m_ptLink.data();
    for (std::size_t i = 0, n = m_ptQL.size(); i < n; ++i) {
        const auto t = static_cast<std::size_t>(link[i]);
        px[i] = bxs[t] + ql[i] * cs[t];
        py[i] = bys[t] + ql[i] * sn[t];
    }
}

template <bool WithGrad, bool WithPairs>
double FieldModel::sweepAll(FieldScratch& sc, const FieldOut& out) const {
    const std::size_t np = m_ptQ.size();
    const double* px = sc.px;
    const double* py = sc.py;
    double* gx = sc.pgx;
    double* gy = sc.pgy;
    double W = 0;
    bool first = true;
    const int* const order = m_kernelOrder.data();
    const ImplicitObstacle* const obs = m_kernelObs.data();
    auto pairsOf = [&](int j) { return WithPairs ? out.pairs + static_cast<std::size_t>(j) * np : nullptr; };
    auto ownOf = [&](int j) { return out.perObstacle ? out.perObstacle + order[j] : nullptr; };
    // One kernel per kind of implicit function, the obstacles of a kind in a row; the paper's two inline.
    // (always_inline: out of line, the lambda costs the paper's scenes a call and a frame per evaluation.)
    forEachRun(
        m_kindStart, [&](FieldKernel kind, int b, int e) __attribute__((always_inline)) {
            switch (kind) {
                case FieldKernel::Circle:
                    for (int j = b; j < e; ++j, first = false)
                        sweep<WithGrad, WithPairs>(CircleOp(obs[j]), px, py, gx, gy, pairsOf(j), np, first, W,
                                                   ownOf(j));
                    return;
                case FieldKernel::Super4:
                    for (int j = b; j < e; ++j, first = false)
                        sweep<WithGrad, WithPairs>(Super4Op(obs[j]), px, py, gx, gy, pairsOf(j), np, first, W,
                                                   ownOf(j));
                    return;
                case FieldKernel::TurnedSuper4:
                case FieldKernel::Wall:
                case FieldKernel::Polygon:
                case FieldKernel::Other:
                    sweepRest<WithGrad, WithPairs>(kind, obs, order, b, e, px, py, gx, gy, out, np, first, W);
                    first = false;
                    return;
            }
        });
    if constexpr (WithGrad) {
        if (first) {  // no obstacles
            std::fill_n(gx, np, 0.0);
            std::fill_n(gy, np, 0.0);
        }
    }
    return W;
}

void FieldModel::chainGradient(FieldScratch& sc, double* grad) const {
    const double* gx = sc.pgx;
    const double* gy = sc.pgy;
    double* const Gx = sc.gx;
    double* const Gy = sc.gy;
    double* const Hx = sc.hx;
    double* const Hy = sc.hy;
    const double* cs = sc.cos;
    const double* sn = sc.sin;
    const int* const first = m_linkFirst.data();
    const double* const q = m_ptQ.data();
    // Per link: the sum of its points' gradients (Gx) and of q times them (Hx).
    for (int t = 0; t < m_v; ++t) {
        const auto ti = static_cast<std::size_t>(t);
        double Sx = 0, Sy = 0, Tx = 0, Ty = 0;
        for (int k = first[ti], e = first[ti + 1]; k < e; ++k) {
            const auto uk = static_cast<std::size_t>(k);
            Sx += gx[uk];
            Sy += gy[uk];
            Tx += q[uk] * gx[uk];
            Ty += q[uk] * gy[uk];
        }
        Gx[ti] = Sx;
        Gy[ti] = Sy;
        Hx[ti] = Tx;
        Hy[ti] = Ty;
    }
    // Reverse pass: a link's angle moves its own points (weighted by k/n) and every point of its subtree.
    // Gx/Gy: subtree sum of t (own points + descendants), complete once all children are done. Hx/Hy: own
    // weighted sum + descendants' sums (children add their subtree sums into it).
    for (auto it = m_chain.rbegin(); it != m_chain.rend(); ++it) {
        const int t = it->link;
        const auto ti = static_cast<std::size_t>(t);
        const double L = it->length;
        grad[t] = -sn[ti] * L * Hx[ti] + cs[ti] * L * Hy[ti];
        const int p = it->parent;
        if (p >= 0) {
            const auto pi = static_cast<std::size_t>(p);
            Gx[pi] += Gx[ti];
            Gy[pi] += Gy[ti];
            Hx[pi] += Gx[ti];
            Hy[pi] += Gy[ti];
        }
    }
}

// The joint-limit terms P (1 / (r - lo) + 1 / (hi - r)) added to W (and their gradient to grad, after the
// chain rule has written it): r = w_k - w_parent is linear in w, so dr/dw_k = 1 and dr/dw_parent = -1.
template <bool WithGrad>
double FieldModel::addLimits(const double* w, const FieldOut& out) const {
    double sum = 0;
    for (const LimitTerm& t : m_limits) {
        const double r = t.parent < 0 ? w[t.link] : w[t.link] - w[t.parent];
        const double ia = 1.0 / (r - t.lo), ib = 1.0 / (t.hi - r);
        sum += ia + ib;
        if constexpr (WithGrad) {
            if (m_limitP == 0) continue;
            const double d = m_limitP * (ib * ib - ia * ia);
            out.grad[t.link] += d;
            if (t.parent >= 0) out.grad[t.parent] -= d;
        }
    }
    if (out.limits) *out.limits = sum;
    return m_limitP != 0 ? m_limitP * sum : 0.0;  // P = 0: no term (not 0 * inf on a bound)
}

template <bool WithGrad, bool WithPairs>
double FieldModel::evalT(const double* w, FieldScratch& sc, const FieldOut& out) const {
    placePoints(w, sc);
    double W = sweepAll<WithGrad, WithPairs>(sc, out);
    if constexpr (WithGrad) chainGradient(sc, out.grad);
    if (!m_limits.empty() && (m_limitP != 0 || out.limits)) W += addLimits<WithGrad>(w, out);
    return W;
}

template double FieldModel::evalT<true, true>(const double*, FieldScratch&, const FieldOut&) const;
template double FieldModel::evalT<true, false>(const double*, FieldScratch&, const FieldOut&) const;
template double FieldModel::evalT<false, true>(const double*, FieldScratch&, const FieldOut&) const;
template double FieldModel::evalT<false, false>(const double*, FieldScratch&, const FieldOut&) const;

namespace {

// The implicit values alone (no division): the step guard's numbers.
template <class Op>
void valuesOf(const Op op, const double* __restrict px, const double* __restrict py, double* __restrict o,
              std::size_t np) {
    std::size_t i = 0;
    for (; i + 2 <= np; i += 2) {
        D2 C, tx, ty;
        op(load2(px + i), load2(py + i), C, tx, ty);
        store2(o + i, C);
    }
    if (i < np) {
        D2 C, tx, ty;
        op(D2{px[i], px[i]}, D2{py[i], py[i]}, C, tx, ty);
        o[i] = C[0];
    }
}

}  // namespace

void FieldModel::pairValues(const double* w, FieldScratch& sc, double* out) const {
    placePoints(w, sc);
    const std::size_t np = m_ptQ.size();
    const double* __restrict px = sc.px;
    const double* __restrict py = sc.py;
    forEachRun(
        m_kindStart, [&](FieldKernel kind, int b, int e) __attribute__((always_inline)) {
            for (int j = b; j < e; ++j) {
                const ImplicitObstacle& ob = m_kernelObs[static_cast<std::size_t>(j)];
                double* __restrict o = out + static_cast<std::size_t>(j) * np;
                switch (kind) {
                    case FieldKernel::Circle: {
                        const double cx = ob.cx, cy = ob.cy, r2 = ob.r2;
                        for (std::size_t i = 0; i < np; ++i) {
                            const double dx = px[i] - cx, dy = py[i] - cy;
                            o[i] = dx * dx + dy * dy - r2;
                        }
                        break;
                    }
                    case FieldKernel::Super4: {
                        const double cx = ob.cx, cy = ob.cy, ia = ob.ia, ib = ob.ib;
                        for (std::size_t i = 0; i < np; ++i) {
                            const double u = (px[i] - cx) * ia, v = (py[i] - cy) * ib;
                            const double u2 = u * u, v2 = v * v;
                            o[i] = u2 * u2 + v2 * v2 - 1.0;
                        }
                        break;
                    }
                    case FieldKernel::TurnedSuper4:
                        valuesOf(TurnedSuper4Op(ob), px, py, o, np);
                        break;
                    case FieldKernel::Wall:
                        valuesOf(WallOp(ob), px, py, o, np);
                        break;
                    case FieldKernel::Polygon:
                        valuesOf(PolygonOp(ob), px, py, o, np);
                        break;
                    case FieldKernel::Other:
                        for (std::size_t i = 0; i < np; ++i) o[i] = ob.value(px[i], py[i]);
                        break;
                }
            }
        });
}

void FieldModel::toPointMajor(const double* pairs, std::vector<double>& values) const {
    const std::size_t m = m_obs.size(), np = m_ptQ.size();
    values.resize(np * m);
    for (std::size_t j = 0; j < m; ++j) {
        const auto slot = static_cast<std::size_t>(m_kernelOrder[j]);
        for (std::size_t i = 0; i < np; ++i) values[i * m + slot] = pairs[j * np + i];
    }
}

}  // namespace hppm
