#include <cmath>
#include <coin/ClpSimplex.hpp>
#include <limits>

#include "hppm/tune/LinearProgram.h"

namespace hppm::tune {

namespace {

// CLP's dual simplex (coinor-libclp).
class ClpSolver final : public LpSolver {
public:
    LpSolution solve(const LinearProgram& lp) override {
        LpSolution sol;
        ClpSimplex m;
        m.setLogLevel(0);
        const int nr = static_cast<int>(lp.rows.size());
        std::vector<int> starts{0}, idx;
        std::vector<double> val, rlo, rhi;
        for (const auto& r : lp.rows) {
            idx.insert(idx.end(), r.index.begin(), r.index.end());
            val.insert(val.end(), r.value.begin(), r.value.end());
            starts.push_back(static_cast<int>(idx.size()));
            rlo.push_back(std::isfinite(r.lo) ? r.lo : -COIN_DBL_MAX);
            rhi.push_back(std::isfinite(r.hi) ? r.hi : COIN_DBL_MAX);
        }
        std::vector<double> clo, chi;
        for (int j = 0; j < lp.columns; ++j) {
            clo.push_back(std::isfinite(lp.colLo[static_cast<size_t>(j)]) ? lp.colLo[static_cast<size_t>(j)]
                                                                          : -COIN_DBL_MAX);
            chi.push_back(std::isfinite(lp.colHi[static_cast<size_t>(j)]) ? lp.colHi[static_cast<size_t>(j)]
                                                                          : COIN_DBL_MAX);
        }
        CoinPackedMatrix A(false, lp.columns, nr, static_cast<CoinBigIndex>(idx.size()), val.data(),
                           idx.data(), starts.data(), nullptr);
        m.loadProblem(A, clo.data(), chi.data(), lp.cost.data(), rlo.data(), rhi.data());
        m.setOptimizationDirection(lp.maximise ? -1 : 1);
        // No scaling: on the tuner's dual LPs CLP's default scaling made one LP in twenty take ~1800
        // iterations (~75 ms) and stop at a slightly worse "optimum"; unscaled, the same LPs take at most 241
        // iterations and reach an optimum at least as good (265 LPs, docs/bench-results/clp-scaling.txt).
        m.scaling(0);
        if (lp.timeLimitSeconds > 0) m.setMaximumSeconds(lp.timeLimitSeconds);
        m.dual();
        sol.optimal = m.status() == 0;
        if (!sol.optimal) sol.message = "clp: status " + std::to_string(m.status());
        sol.objective = m.objectiveValue();
        sol.x.assign(m.primalColumnSolution(), m.primalColumnSolution() + lp.columns);
        sol.rowDual.assign(m.dualRowSolution(), m.dualRowSolution() + nr);
        return sol;
    }
};

}  // namespace

std::unique_ptr<LpSolver> makeClpSolver() {
    return std::make_unique<ClpSolver>();
}

}  // namespace hppm::tune
