#include "hppm/Tracker.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <sstream>

namespace hppm {

const char* statusName(Status s) {
    switch (s) {
        case Status::ReachedGoal: return "reached_goal";
        case Status::OtherRoot: return "other_root";
        case Status::ReturnedBelowZero: return "returned_below_zero";
        case Status::Diverged: return "diverged";
        case Status::CorrectorFailed: return "corrector_failed";
        case Status::MaxSteps: return "max_steps";
        case Status::Cancelled: return "cancelled";
        case Status::Unsafe: return "unsafe";
        case Status::InvalidInput: return "invalid_input";
    }
    return "unknown";
}

namespace {

// Scratch space for one tracking run, sized once (v = number of angles, n = v + 1 unknowns).
struct Workspace {
    explicit Workspace(int v)
        : Hv(v), F(v + 1), Fn(v + 1), dx(v + 1), y(v + 1), By(v + 1), x(v + 1), J(v, v + 1), Jf(v + 1, v + 1),
          B(v + 1, v + 1), lu(v + 1), rhs(v + 1), fv(v), Jr(v, v), gradW(v), luv(v) {}
    Vec Hv, F, Fn, dx, y, By, x;
    Mat J, Jf, B;
    Eigen::PartialPivLU<Mat> lu;
    Vec rhs;
    Vec fv;
    Mat Jr;
    Vec gradW;
    Eigen::PartialPivLU<Mat> luv;
    std::vector<double> guardPrev, guardNew, guardMid;
};

bool allFinite(const Vec& v) { return v.allFinite(); }

// Residual of [H; S] at ws.x into ws.F.
void residual(const Homotopy& h, const Vec& x, const Vec& center, double r, Workspace& ws, Vec& F,
              TrackStats& st) {
    const int v = h.dim();
    h.H(x, ws.Hv);
    ++st.hEvaluations;
    F.head(v) = ws.Hv;
    F[v] = (x - center).squaredNorm() - r * r;
}

// Full Jacobian of [H; S] at x into ws.Jf (and residual into ws.F).
void jacobian(const Homotopy& h, const Vec& x, const Vec& center, double r, Workspace& ws, TrackStats& st) {
    const int v = h.dim();
    h.HJ(x, ws.Hv, ws.J);
    ++st.hEvaluations;
    ++st.jacobianEvaluations;
    ws.F.head(v) = ws.Hv;
    ws.F[v] = (x - center).squaredNorm() - r * r;
    ws.Jf.topRows(v) = ws.J;
    ws.Jf.row(v) = 2.0 * (x - center).transpose();
}

bool newtonCorrect(const Homotopy& h, const Vec& center, double r, Workspace& ws, const TrackOptions& o,
                   TrackStats& st, int& iters) {
    for (iters = 1; iters <= o.maxCorrectorIterations; ++iters) {
        jacobian(h, ws.x, center, r, ws, st);
        if (!allFinite(ws.F)) return false;
        ws.lu.compute(ws.Jf);
        ws.rhs = -ws.F;
        ws.dx.noalias() = ws.lu.solve(ws.rhs);
        if (!allFinite(ws.dx)) return false;
        ws.x += ws.dx;
        if (ws.dx.lpNorm<Eigen::Infinity>() < o.tolerance) return true;
        if (ws.dx.lpNorm<Eigen::Infinity>() > 10 * r + 1.0) return false;  // wildly off: let the caller shrink
    }
    return false;
}

bool broydenCorrect(const Homotopy& h, const Vec& center, double r, Workspace& ws, const TrackOptions& o,
                    TrackStats& st, int& iters) {
    // Initial Jacobian: analytic at the predictor; then Broyden's ("good") rank-one updates of its inverse.
    jacobian(h, ws.x, center, r, ws, st);
    if (!allFinite(ws.F)) return false;
    ws.lu.compute(ws.Jf);
    ws.B = ws.lu.inverse();
    if (!ws.B.allFinite()) return false;
    for (iters = 1; iters <= o.maxCorrectorIterations; ++iters) {
        ws.dx.noalias() = -(ws.B * ws.F);
        if (!allFinite(ws.dx)) return false;
        ws.x += ws.dx;
        const double stepNorm = ws.dx.lpNorm<Eigen::Infinity>();
        if (stepNorm > 10 * r + 1.0) return false;
        residual(h, ws.x, center, r, ws, ws.Fn, st);
        if (!allFinite(ws.Fn)) return false;
        if (stepNorm < o.tolerance) return true;
        ws.y = ws.Fn - ws.F;
        ws.By.noalias() = ws.B * ws.y;
        const double denom = ws.dx.dot(ws.By);
        if (std::abs(denom) < 1e-300) return false;
        ws.rhs = (ws.dx - ws.By) / denom;
        ws.B.noalias() += ws.rhs * (ws.dx.transpose() * ws.B);
        ws.F = ws.Fn;
    }
    return false;
}

// Unit tangent of H(x) = 0 at x (null vector of the v x (v+1) Jacobian), oriented along `orient`.
Vec tangentAt(const Homotopy& h, const Vec& x, const Vec& orient, Workspace& ws, TrackStats& st) {
    const int v = h.dim();
    h.HJ(x, ws.Hv, ws.J);
    ++st.hEvaluations;
    ++st.jacobianEvaluations;
    Mat A(v + 1, v + 1);
    A.topRows(v) = ws.J;
    A.row(v) = orient.transpose();
    Vec b = Vec::Zero(v + 1);
    b[v] = 1.0;
    Vec t = A.partialPivLu().solve(b);
    if (!t.allFinite() || t.norm() == 0) return orient.normalized();
    t.normalize();
    if (t.dot(orient) < 0) t = -t;
    return t;
}

bool guardCrossed(const std::vector<double>& a, const std::vector<double>& b) {
    for (size_t i = 0; i < a.size(); ++i) {
        if ((a[i] > 0) != (b[i] > 0)) return true;
    }
    return false;
}

}  // namespace

bool solveRoot(const Homotopy& h, Vec& w, int maxIterations, double tolerance) {
    const int v = h.dim();
    Vec fv(v), grad(v), dx(v);
    Mat J(v, v);
    for (int it = 0; it < maxIterations; ++it) {
        const double W = h.fieldGrad(w, grad);
        fv.noalias() = h.aux() * w;
        fv += h.a0();
        fv[v - 1] += W - h.Q();
        J = h.aux();
        J.row(v - 1) += grad.transpose();
        dx = J.partialPivLu().solve(-fv);
        if (!dx.allFinite()) return false;
        w += dx;
        if (dx.lpNorm<Eigen::Infinity>() < tolerance) return true;
    }
    return false;
}

TrackResult track(const Homotopy& h, const TrackOptions& o, const StopFn& stop, const ProgressFn& progress,
                  int segment) {
    TrackResult res;
    const int v = h.dim();
    Workspace ws(v);
    TrackStats& st = res.stats;
    st.minRadiusUsed = o.radius;
    st.maxRadiusUsed = o.radius;

    Vec x0(v + 1);
    x0.head(v) = h.start();
    x0[v] = 0.0;
    res.points.reserve(1024);
    res.points.push_back(x0);

    auto finish = [&](Status s, std::string why) {
        res.status = s;
        res.reason = std::move(why);
        if (progress) progress({segment, st.steps, res.points.back()[v], static_cast<int>(res.crossings.size())});
        return res;
    };

    if (o.stepGuard) h.implicitValues(h.start(), ws.guardPrev);

    Vec dir = Vec::Unit(v + 1, v);  // orientation: leave the start with lambda increasing
    Vec center = x0;
    double rCur = o.radius;
    Vec wMid(v);

    for (int step = 0;; ++step) {
        if (step >= o.maxSteps) {
            std::ostringstream why;
            why << "step limit " << o.maxSteps << " reached at lambda = " << center[v];
            return finish(Status::MaxSteps, why.str());
        }
        if (step % o.progressEvery == 0) {
            if (stop && stop()) return finish(Status::Cancelled, "cancelled by the caller");
            if (progress) progress({segment, st.steps, center[v], static_cast<int>(res.crossings.size())});
        }
        // Predictor direction: the tangent for the first two spheres (Euler), then the chord (vector).
        Vec predDir = step < 2 ? tangentAt(h, center, dir, ws, st) : dir;

        double r = o.adaptive ? rCur : o.radius;
        bool accepted = false;
        int iters = 0;
        while (!accepted) {
            if (r < o.minRadius) {
                std::ostringstream why;
                why << "no step possible at radius " << o.minRadius << " after " << st.steps
                    << " spheres, lambda = " << center[v];
                return finish(Status::CorrectorFailed, why.str());
            }
            ws.x = center + r * predDir;
            const bool ok = o.corrector == Corrector::Newton ? newtonCorrect(h, center, r, ws, o, st, iters)
                                                             : broydenCorrect(h, center, r, ws, o, st, iters);
            st.correctorIterations += iters;
            bool good = ok && (ws.x - center).dot(dir) > 0;  // never reverse orientation
            if (good && o.stepGuard) {
                h.implicitValues(ws.x.head(v), ws.guardNew);
                wMid = 0.5 * (center.head(v) + ws.x.head(v));
                h.implicitValues(wMid, ws.guardMid);
                if (guardCrossed(ws.guardPrev, ws.guardNew) || guardCrossed(ws.guardPrev, ws.guardMid)) {
                    good = false;
                    ++st.guardRejections;
                }
            }
            if (!good) {
                ++st.rejected;
                r *= 0.5;
                continue;
            }
            accepted = true;
        }
        st.minRadiusUsed = std::min(st.minRadiusUsed, r);
        st.maxRadiusUsed = std::max(st.maxRadiusUsed, r);
        if (o.adaptive) rCur = iters <= 3 ? std::min(r * 1.5, o.maxRadius) : (iters > 8 ? r * 0.7 : r);

        const Vec xNew = ws.x;
        ++st.steps;
        if (!xNew.allFinite() || xNew.lpNorm<Eigen::Infinity>() > o.divergenceBound) {
            res.points.push_back(xNew);
            std::ostringstream why;
            why << "the curve left the bounded region after " << st.steps << " spheres";
            return finish(Status::Diverged, why.str());
        }

        // lambda = 1 crossing (either direction): every crossing is a root of f; is it the goal?
        const double l0 = center[v], l1 = xNew[v];
        if ((l0 < 1.0 && l1 >= 1.0) || (l0 > 1.0 && l1 <= 1.0)) {
            const double tau = (1.0 - l0) / (l1 - l0);
            Crossing c;
            c.step = static_cast<int>(res.points.size());
            c.root = center.head(v) + tau * (xNew.head(v) - center.head(v));
            c.converged = solveRoot(h, c.root);
            c.goalDistance = (c.root - h.goal()).lpNorm<Eigen::Infinity>();
            c.isGoal = c.converged && c.goalDistance < o.goalTolerance;
            res.crossings.push_back(c);
            if (c.isGoal) {
                Vec last(v + 1);
                last.head(v) = h.goal();
                last[v] = 1.0;
                res.points.push_back(last);
                std::ostringstream why;
                why << "reached the goal at lambda = 1 crossing " << res.crossings.size() << " after "
                    << st.steps << " spheres";
                return finish(Status::ReachedGoal, why.str());
            }
            if (o.firstCrossing || static_cast<int>(res.crossings.size()) >= o.maxCrossings) {
                Vec last(v + 1);
                last.head(v) = c.root;
                last[v] = 1.0;
                res.points.push_back(last);
                std::ostringstream why;
                why << "lambda = 1 crossing " << res.crossings.size() << " is another root of f, "
                    << c.goalDistance << " rad from the goal"
                    << (o.firstCrossing ? " (stopped at the first crossing)" : " (crossing limit)");
                return finish(Status::OtherRoot, why.str());
            }
        }
        res.points.push_back(xNew);
        if (l1 < 0.0) {
            std::ostringstream why;
            why << "the branch returned below lambda = 0 after " << st.steps << " spheres and "
                << res.crossings.size() << " lambda = 1 crossings";
            return finish(Status::ReturnedBelowZero, why.str());
        }
        if (o.stepGuard) std::swap(ws.guardPrev, ws.guardNew);
        dir = (xNew - center).normalized();
        center = xNew;
    }
}

}  // namespace hppm
