// The repulsion LP of a connected plane: g(s, lambda) = c s + sum_j P_j psi_j(s, lambda) is linear in (c, P),
// and the candidate scenario its solution describes.

#include <algorithm>
#include <cmath>

#include "hppm/method/Field.h"
#include "hppm/tune/Pipeline.h"

namespace hppm::tune::detail {

namespace {

// The per-obstacle singular sums W_j(w) = sum over links and points of 1 / C_j (unit repulsion): the field
// kernel's per-obstacle output, with every P = 1.
class PerObstacleField {
public:
    PerObstacleField(const Scenario& s, const std::vector<int>& points)
        : m_arm(s.arm),
          m_model(s.arm, s.obstacles, points, s.planner.safetyMargin,
                  std::vector<double>(s.obstacles.size(), 1.0)),
          m_scratch(m_model) {}
    void operator()(const Vec& w, std::vector<double>& out) {
        out.resize(static_cast<size_t>(m_model.obstacleCount()));
        FieldOut o;
        o.perObstacle = out.data();
        m_model.eval(m_arm, w.data(), m_scratch, o);
    }

private:
    const Arm& m_arm;
    FieldModel m_model;
    FieldScratch m_scratch;
};

}  // namespace

// The linear program in (c, P+, P-, slack): sigma_i g_i + xi_i >= margin_i on sampled free cells, with
// g(s, lambda) = c s + sum_j P_j psi_j(s, lambda) linear in (c, P). marginScale scales the wanted margin.
LinearProgram buildLp(const Scenario& s, const PlaneRaster& r, const Vec& d, const Fit& f, int n,
                      double marginScale, const Run& run, LpColumns& cols, int& samples) {
    const int v = s.dof(), m = static_cast<int>(s.obstacles.size());
    const Vec delta = s.start - s.goal;
    const std::vector<int> npts(static_cast<size_t>(v), n);
    PerObstacleField perObstacle(s, npts);
    std::vector<double> Wj, Wgoal, Wstart;
    perObstacle(s.goal, Wgoal);
    perObstacle(s.start, Wstart);
    Vec w(v);
    LinearProgram lp;
    cols.c = lp.addColumn(0.0, 1e-6, kInf);
    cols.pp.assign(static_cast<size_t>(m), -1);
    cols.pm.assign(static_cast<size_t>(m), -1);
    const double mu = 1e-3;
    for (int j = 0; j < m; ++j) {
        const auto ju = static_cast<size_t>(j);
        if (run.locked[ju]) continue;
        cols.pp[ju] = lp.addColumn(mu, 0.0, f.vote[ju] < 0 ? 0.0 : kInf);
        cols.pm[ju] = lp.addColumn(mu, 0.0, f.vote[ju] > 0 ? 0.0 : kInf);
    }
    const int kStart = r.startCell / r.ns;
    const int stride = lpStride(r, run.o);
    samples = 0;
    for (int k = kStart; k < r.nl; k += stride) {
        for (int i = 0; i < r.ns; i += stride) {
            const size_t c = static_cast<size_t>(k * r.ns + i);
            if (r.blocked[c] || f.barrier[c] || (!r.known.empty() && !r.known[c])) continue;
            const double lam = r.lambda(k), sc = r.s(i);
            w = s.goal + (1.0 - lam) * delta + sc * d;
            perObstacle(w, Wj);
            const double sigma = f.left[c] ? -1.0 : 1.0;
            LinearProgram::Row row;
            row.index.push_back(cols.c);
            row.value.push_back(sigma * sc);
            double fixed = 0;
            bool sane = true;
            for (int j = 0; j < m; ++j) {
                const auto ju = static_cast<size_t>(j);
                const double psi = Wj[ju] - Wgoal[ju] - (1.0 - lam) * (Wstart[ju] - Wgoal[ju]);
                if (!std::isfinite(psi) || std::abs(psi) > 1e12) sane = false;
                if (run.locked[ju]) {
                    fixed += sigma * s.obstacles[ju].repulsion * psi;
                } else {
                    row.index.push_back(cols.pp[ju]);
                    row.value.push_back(sigma * psi);
                    row.index.push_back(cols.pm[ju]);
                    row.value.push_back(-sigma * psi);
                }
            }
            if (!sane) continue;
            row.index.push_back(lp.addColumn(f.reach[c] ? 1.0 : 0.2, 0.0, kInf));
            row.value.push_back(1.0);
            row.lo = marginScale * std::min(1.0, f.dBar[c] / 6.0) - fixed;
            row.hi = kInf;
            lp.rows.push_back(std::move(row));
            ++samples;
        }
    }
    return lp;
}

// The scenario the LP's solution describes: aux rows for d with its c, every unlocked P (each keeps a real,
// if weak, pole), n points per link.
Scenario candidateFrom(const Scenario& s, const Vec& d, const LpSolution& sol, const LpColumns& cols,
                       const Fit& f, int n, const Run& run, double& pmax) {
    Scenario cand = s;
    const int m = static_cast<int>(s.obstacles.size());
    const double c = sol.x[static_cast<size_t>(cols.c)];
    pmax = 0;
    for (int j = 0; j < m; ++j) {
        const auto ju = static_cast<size_t>(j);
        if (run.locked[ju]) continue;
        const double P = sol.x[static_cast<size_t>(cols.pp[ju])] - sol.x[static_cast<size_t>(cols.pm[ju])];
        cand.obstacles[ju].repulsion = P;
        pmax = std::max(pmax, std::abs(P));
    }
    for (int j = 0; j < m; ++j) {
        auto& P = cand.obstacles[static_cast<size_t>(j)].repulsion;
        if (!run.locked[static_cast<size_t>(j)] && std::abs(P) < 1e-9 * std::max(pmax, 1e-12))
            P = (f.vote[static_cast<size_t>(j)] < 0 ? -1.0 : 1.0) * 1e-6 * std::max(pmax, 1e-9);
    }
    cand.planner.aux = auxForDirection(d, c);
    cand.planner.pointsPerLink.assign(static_cast<size_t>(s.dof()), n);
    cand.planner.maxSteps = run.o.maxTrackSteps;
    cand.planner.firstCrossing = false;
    return cand;
}

}  // namespace hppm::tune::detail
