#include <glpk.h>

#include <algorithm>
#include <cmath>

#include "hppm/tune/LinearProgram.h"

namespace hppm::tune {

namespace {

int boundType(double lo, double hi) {
    const bool l = std::isfinite(lo), h = std::isfinite(hi);
    if (l && h) return lo == hi ? GLP_FX : GLP_DB;
    if (l) return GLP_LO;
    if (h) return GLP_UP;
    return GLP_FR;
}

class GlpkSolver final : public LpSolver {
public:
    LpSolution solve(const LinearProgram& lp) override {
        LpSolution sol;
        glp_prob* p = glp_create_prob();
        glp_set_obj_dir(p, lp.maximise ? GLP_MAX : GLP_MIN);
        glp_add_cols(p, lp.columns);
        for (int j = 0; j < lp.columns; ++j) {
            const auto ju = static_cast<size_t>(j);
            glp_set_col_bnds(p, j + 1, boundType(lp.colLo[ju], lp.colHi[ju]),
                             std::isfinite(lp.colLo[ju]) ? lp.colLo[ju] : 0.0,
                             std::isfinite(lp.colHi[ju]) ? lp.colHi[ju] : 0.0);
            glp_set_obj_coef(p, j + 1, lp.cost[ju]);
        }
        if (!lp.rows.empty()) glp_add_rows(p, static_cast<int>(lp.rows.size()));
        std::vector<int> idx;
        std::vector<double> val;
        for (size_t i = 0; i < lp.rows.size(); ++i) {
            const auto& r = lp.rows[i];
            const int ri = static_cast<int>(i) + 1;
            glp_set_row_bnds(p, ri, boundType(r.lo, r.hi), std::isfinite(r.lo) ? r.lo : 0.0,
                             std::isfinite(r.hi) ? r.hi : 0.0);
            // GLPK arrays are 1-based: element 0 is ignored.
            idx.assign(1, 0);
            val.assign(1, 0.0);
            for (size_t k = 0; k < r.index.size(); ++k) {
                idx.push_back(r.index[k] + 1);
                val.push_back(r.value[k]);
            }
            glp_set_mat_row(p, ri, static_cast<int>(r.index.size()), idx.data(), val.data());
        }
        glp_smcp parm;
        glp_init_smcp(&parm);
        parm.msg_lev = GLP_MSG_OFF;
        parm.presolve = GLP_ON;
        if (lp.timeLimitSeconds > 0) {  // a large LP must not outlive the tuner's budget
            parm.tm_lim = static_cast<int>(std::clamp(lp.timeLimitSeconds * 1000.0, 1.0, 2.0e9));
        }
        glp_scale_prob(p, GLP_SF_AUTO);
        const int rc = glp_simplex(p, &parm);
        const int status = glp_get_status(p);
        sol.optimal = rc == 0 && status == GLP_OPT;
        if (!sol.optimal)
            sol.message = "glpk: simplex rc " + std::to_string(rc) + ", status " + std::to_string(status);
        sol.objective = glp_get_obj_val(p);
        sol.x.resize(static_cast<size_t>(lp.columns));
        for (int j = 0; j < lp.columns; ++j) sol.x[static_cast<size_t>(j)] = glp_get_col_prim(p, j + 1);
        sol.rowDual.resize(lp.rows.size());
        for (size_t i = 0; i < lp.rows.size(); ++i)
            sol.rowDual[i] = glp_get_row_dual(p, static_cast<int>(i) + 1);
        glp_delete_prob(p);
        return sol;
    }
};

}  // namespace

std::unique_ptr<LpSolver> makeGlpkSolver() {
    glp_term_out(GLP_OFF);
    return std::make_unique<GlpkSolver>();
}

}  // namespace hppm::tune
