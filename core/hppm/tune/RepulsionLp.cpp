// The repulsion LP of a connected plane: g(s, lambda) = c s + sum_j P_j psi_j(s, lambda) is linear in (c, P),
// and the candidate scenario its solution describes.

#include <algorithm>
#include <cmath>

#include "hppm/method/Field.h"
#include "hppm/tune/Pipeline.h"

namespace hppm::tune::detail {

namespace {

// The per-obstacle singular sums W_j(w) = sum over links and points of 1 / C_j (unit repulsion): the field
// kernel's per-obstacle output, with every P = 1; and the joint-limit terms' sum (their P is not the LP's).
class PerObstacleField {
public:
    PerObstacleField(const Scenario& s, const std::vector<int>& points)
        : m_model(s.arm, s.obstacles, points, s.planner.safetyMargin,
                  std::vector<double>(s.obstacles.size(), 1.0)),
          m_scratch(m_model) {}
    void operator()(const Vec& w, std::vector<double>& out, double& limits) {
        out.resize(static_cast<size_t>(m_model.obstacleCount()));
        FieldOut o;
        o.perObstacle = out.data();
        limits = 0;
        o.limits = &limits;
        m_model.eval(w.data(), m_scratch, o);
    }

private:
    FieldModel m_model;
    FieldScratch m_scratch;
};

}  // namespace

LpRows sampleRows(const Scenario& s, const PlaneRaster& r, const Vec& d, const Fit& f, int n,
                  double marginScale, const Run& run) {
    const int v = s.dof(), m = static_cast<int>(s.obstacles.size());
    const Vec delta = s.start - s.goal;
    const std::vector<int> npts(static_cast<size_t>(v), n);
    PerObstacleField perObstacle(s, npts);
    std::vector<double> Wj, Wgoal, Wstart, psi(static_cast<size_t>(m));
    double Lj = 0, Lgoal = 0, Lstart = 0;  // the joint-limit terms (0 without limits)
    perObstacle(s.goal, Wgoal, Lgoal);
    perObstacle(s.start, Wstart, Lstart);
    const double limitP = s.arm.hasLimits() ? s.planner.limitRepulsion : 0.0;
    Vec w(v);
    LpRows rows;
    rows.m = m;
    const int kStart = r.startCell / r.ns;
    const int stride = lpStride(r, run.o);
    for (int k = kStart; k < r.nl; k += stride) {
        for (int i = 0; i < r.ns; i += stride) {
            const size_t c = static_cast<size_t>(k * r.ns + i);
            if (r.blocked[c] || f.barrier[c] || (!r.known.empty() && !r.known[c])) continue;
            const double lam = r.lambda(k), sc = r.s(i);
            w = s.goal + (1.0 - lam) * delta + sc * d;
            perObstacle(w, Wj, Lj);
            const double sigma = f.left[c] ? -1.0 : 1.0;
            // The joint-limit terms are in g with their fixed P, as a locked obstacle's are.
            const double psiL = sigma * (Lj - Lgoal - (1.0 - lam) * (Lstart - Lgoal));
            double fixed = limitP != 0 ? limitP * psiL : 0.0;
            bool sane = limitP == 0 || (std::isfinite(psiL) && std::abs(psiL) < 1e12);
            for (int j = 0; j < m; ++j) {
                const auto ju = static_cast<size_t>(j);
                psi[ju] = sigma * (Wj[ju] - Wgoal[ju] - (1.0 - lam) * (Wstart[ju] - Wgoal[ju]));
                if (!std::isfinite(psi[ju]) || std::abs(psi[ju]) > 1e12) sane = false;
                if (run.locked[ju]) fixed += s.obstacles[ju].repulsion * psi[ju];
            }
            if (!sane) continue;
            rows.cs.push_back(sigma * sc);
            rows.psi.insert(rows.psi.end(), psi.begin(), psi.end());
            rows.lo.push_back(marginScale * std::min(1.0, f.dBar[c] / 6.0) - fixed);
            rows.weight.push_back(f.reach[c] ? 1.0 : 0.2);
        }
    }
    return rows;
}

namespace {

constexpr double kMu = 1e-3;    // the L1 regulariser on P
constexpr double kMinC = 1e-6;  // c >= kMinC: the plane's own term keeps its sign

// P_j's sign as the LP may choose it: +1 only >= 0, -1 only <= 0, 0 either; the locked are not columns.
int allowedSign(const std::vector<int>& vote, int j) {
    const int vj = vote[static_cast<size_t>(j)];
    return vj > 0 ? 1 : (vj < 0 ? -1 : 0);
}

}  // namespace

LinearProgram primalLp(const LpRows& rows, const std::vector<int>& vote, const std::vector<bool>& locked,
                       LpColumns& cols) {
    const int m = rows.m;
    LinearProgram lp;
    cols.c = lp.addColumn(0.0, kMinC, kInf);
    cols.pp.assign(static_cast<size_t>(m), -1);
    cols.pm.assign(static_cast<size_t>(m), -1);
    for (int j = 0; j < m; ++j) {
        const auto ju = static_cast<size_t>(j);
        if (locked[ju]) continue;
        cols.pp[ju] = lp.addColumn(kMu, 0.0, allowedSign(vote, j) < 0 ? 0.0 : kInf);
        cols.pm[ju] = lp.addColumn(kMu, 0.0, allowedSign(vote, j) > 0 ? 0.0 : kInf);
    }
    for (int i = 0; i < rows.size(); ++i) {
        const auto iu = static_cast<size_t>(i);
        LinearProgram::Row row;
        row.index.push_back(cols.c);
        row.value.push_back(rows.cs[iu]);
        for (int j = 0; j < m; ++j) {
            const auto ju = static_cast<size_t>(j);
            if (locked[ju]) continue;
            const double a = rows.psi[iu * static_cast<size_t>(m) + ju];
            row.index.push_back(cols.pp[ju]);
            row.value.push_back(a);
            row.index.push_back(cols.pm[ju]);
            row.value.push_back(-a);
        }
        row.index.push_back(lp.addColumn(rows.weight[iu], 0.0, kInf));
        row.value.push_back(1.0);
        row.lo = rows.lo[iu];
        row.hi = kInf;
        lp.rows.push_back(std::move(row));
    }
    return lp;
}

// The dual of primalLp, with c = kMinC + c' (c' >= 0) and P_j = P+_j - P-_j:
//   maximise sum_i (lo_i - kMinC cs_i) y_i  s.t.  0 <= y_i <= weight_i,  sum_i cs_i y_i <= 0,
//   and per unlocked obstacle j: -mu <= sum_i psi_ij y_i <= mu (one side open when P_j's sign is fixed).
// One row per unknown (c and each P_j) and one bounded column per sample: the simplex works on a basis of
// 1 + m rows instead of one row per sample. Its row duals are c' and the P_j.
LinearProgram dualLp(const LpRows& rows, const std::vector<int>& vote, const std::vector<bool>& locked) {
    const int m = rows.m, n = rows.size();
    LinearProgram lp;
    lp.maximise = true;
    for (int i = 0; i < n; ++i) {
        const auto iu = static_cast<size_t>(i);
        lp.addColumn(rows.lo[iu] - kMinC * rows.cs[iu], 0.0, rows.weight[iu]);
    }
    LinearProgram::Row c;
    c.lo = -kInf;
    c.hi = 0;
    for (int i = 0; i < n; ++i) {
        if (rows.cs[static_cast<size_t>(i)] == 0) continue;
        c.index.push_back(i);
        c.value.push_back(rows.cs[static_cast<size_t>(i)]);
    }
    lp.rows.push_back(std::move(c));
    for (int j = 0; j < m; ++j) {
        if (locked[static_cast<size_t>(j)]) continue;
        LinearProgram::Row row;
        const int sg = allowedSign(vote, j);
        row.lo = sg > 0 ? -kInf : -kMu;
        row.hi = sg < 0 ? kInf : kMu;
        for (int i = 0; i < n; ++i) {
            const double a =
                rows.psi[static_cast<size_t>(i) * static_cast<size_t>(m) + static_cast<size_t>(j)];
            if (a == 0) continue;
            row.index.push_back(i);
            row.value.push_back(a);
        }
        lp.rows.push_back(std::move(row));
    }
    return lp;
}

RepulsionFit solveRepulsion(const LpRows& rows, const std::vector<int>& vote, const std::vector<bool>& locked,
                            LpSolver& solver, double timeLimitSeconds, LpForm form) {
    RepulsionFit fit;
    const int m = rows.m;
    fit.P.assign(static_cast<size_t>(m), 0.0);
    if (form == LpForm::Primal) {
        LpColumns cols;
        LinearProgram lp = primalLp(rows, vote, locked, cols);
        lp.timeLimitSeconds = timeLimitSeconds;
        const LpSolution sol = solver.solve(lp);
        fit.ok = sol.optimal;
        fit.message = sol.message;
        fit.objective = sol.objective;
        if (!fit.ok) return fit;
        fit.c = sol.x[static_cast<size_t>(cols.c)];
        for (int j = 0; j < m; ++j) {
            const auto ju = static_cast<size_t>(j);
            if (!locked[ju])
                fit.P[ju] = sol.x[static_cast<size_t>(cols.pp[ju])] - sol.x[static_cast<size_t>(cols.pm[ju])];
        }
        return fit;
    }
    LinearProgram lp = dualLp(rows, vote, locked);
    lp.timeLimitSeconds = timeLimitSeconds;
    const LpSolution sol = solver.solve(lp);
    fit.ok = sol.optimal && sol.rowDual.size() == lp.rows.size();
    fit.message = sol.message;
    fit.objective = sol.objective;
    if (!fit.ok) return fit;
    // A maximisation's row duals: >= 0 on a row at its upper bound, <= 0 at its lower one.
    fit.c = kMinC + std::max(0.0, sol.rowDual[0]);
    size_t k = 1;
    for (int j = 0; j < m; ++j) {
        const auto ju = static_cast<size_t>(j);
        if (locked[ju]) continue;
        const int sg = allowedSign(vote, j);
        double P = sol.rowDual[k++];
        if (sg > 0) P = std::max(0.0, P);
        if (sg < 0) P = std::min(0.0, P);
        fit.P[ju] = P;
    }
    return fit;
}

// The scenario the LP's solution describes: aux rows for d with its c, every unlocked P (each keeps a real,
// if weak, pole), n points per link.
Scenario candidateFrom(const Scenario& s, const Vec& d, const RepulsionFit& fit, const Fit& f, int n,
                       const Run& run, double& pmax) {
    Scenario cand = s;
    const int m = static_cast<int>(s.obstacles.size());
    pmax = 0;
    for (int j = 0; j < m; ++j) {
        const auto ju = static_cast<size_t>(j);
        if (run.locked[ju]) continue;
        cand.obstacles[ju].repulsion = fit.P[ju];
        pmax = std::max(pmax, std::abs(fit.P[ju]));
    }
    for (int j = 0; j < m; ++j) {
        auto& P = cand.obstacles[static_cast<size_t>(j)].repulsion;
        if (!run.locked[static_cast<size_t>(j)] && std::abs(P) < 1e-9 * std::max(pmax, 1e-12))
            P = (f.vote[static_cast<size_t>(j)] < 0 ? -1.0 : 1.0) * 1e-6 * std::max(pmax, 1e-9);
    }
    cand.planner.aux = auxForDirection(d, fit.c);
    cand.planner.pointsPerLink.assign(static_cast<size_t>(s.dof()), n);
    cand.planner.maxSteps = run.o.maxTrackSteps;
    cand.planner.firstCrossing = false;
    return cand;
}

}  // namespace hppm::tune::detail
