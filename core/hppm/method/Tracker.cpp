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

#include "hppm/method/TrackerGuard.h"
#include "hppm/method/TrackerSystems.h"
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

namespace {

using tracker::FullSystem;
using tracker::planeRoot;
using tracker::PlaneSystem;
using tracker::StepGuard;
using tracker::Why;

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
