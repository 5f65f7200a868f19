// Times GLPK and CLP on the tuner's LPs (MPS files written by a temporarily patched solver: every LP of
// `hppm tune case3 --seed 1`). Build: g++ -O2 -std=c++17 lp-glpk-vs-clp.cpp -lglpk -lClp -lCoinUtils. Not
// part of the build; it is the measurement behind the switch from GLPK to CLP (docs/autotune.md).
#include <glpk.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <coin/ClpSimplex.hpp>
#include <cstdio>
#include <string>
#include <vector>
using Clock = std::chrono::steady_clock;
static double since(Clock::time_point t) {
    return std::chrono::duration<double>(Clock::now() - t).count();
}

int main(int argc, char** argv) {
    glp_term_out(GLP_OFF);
    std::vector<double> tg, tgd, tc, tcp, tcb;
    for (int a = 1; a < argc; ++a) {
        const char* f = argv[a];
        const bool mx = std::string(f).find("-dual") != std::string::npos;
        double og = 0, ogd = 0, oc = 0, ocp = 0;
        {  // GLPK primal as the tuner runs it (presolve, auto scaling, primal simplex)
            glp_prob* p = glp_create_prob();
            glp_read_mps(p, GLP_MPS_FILE, nullptr, f);
            glp_set_obj_dir(p, mx ? GLP_MAX : GLP_MIN);
            auto t = Clock::now();
            glp_smcp parm;
            glp_init_smcp(&parm);
            parm.msg_lev = GLP_MSG_OFF;
            parm.presolve = GLP_ON;
            glp_scale_prob(p, GLP_SF_AUTO);
            int rc = glp_simplex(p, &parm);
            tg.push_back(since(t));
            og = glp_get_obj_val(p);
            if (rc || glp_get_status(p) != GLP_OPT) og = NAN;
            glp_delete_prob(p);
        }
        {  // GLPK dual simplex
            glp_prob* p = glp_create_prob();
            glp_read_mps(p, GLP_MPS_FILE, nullptr, f);
            glp_set_obj_dir(p, mx ? GLP_MAX : GLP_MIN);
            auto t = Clock::now();
            glp_smcp parm;
            glp_init_smcp(&parm);
            parm.msg_lev = GLP_MSG_OFF;
            parm.presolve = GLP_ON;
            parm.meth = GLP_DUALP;
            glp_scale_prob(p, GLP_SF_AUTO);
            int rc = glp_simplex(p, &parm);
            tgd.push_back(since(t));
            ogd = glp_get_obj_val(p);
            if (rc || glp_get_status(p) != GLP_OPT) ogd = NAN;
            glp_delete_prob(p);
        }
        {  // CLP dual simplex
            ClpSimplex m;
            m.setLogLevel(0);
            m.readMps(f, true, false);
            m.setOptimizationDirection(mx ? -1 : 1);
            auto t = Clock::now();
            m.dual();
            tc.push_back(since(t));
            oc = m.status() == 0 ? m.objectiveValue() : NAN;
        }
        {  // CLP primal
            ClpSimplex m;
            m.setLogLevel(0);
            m.readMps(f, true, false);
            m.setOptimizationDirection(mx ? -1 : 1);
            auto t = Clock::now();
            m.primal();
            tcp.push_back(since(t));
            ocp = m.status() == 0 ? m.objectiveValue() : NAN;
        }
        {  // CLP barrier-free "initialSolve" (auto choice, presolve)
            ClpSimplex m;
            m.setLogLevel(0);
            m.readMps(f, true, false);
            m.setOptimizationDirection(mx ? -1 : 1);
            auto t = Clock::now();
            m.initialSolve();
            tcb.push_back(since(t));
        }
        std::printf(
            "%s rows %s obj glpk %.9g glpk-dual %.9g clp-dual %.9g clp-primal %.9g | ms %.2f %.2f %.2f %.2f "
            "%.2f\n",
            f, "", og, ogd, oc, ocp, tg.back() * 1e3, tgd.back() * 1e3, tc.back() * 1e3, tcp.back() * 1e3,
            tcb.back() * 1e3);
    }
    auto med = [](std::vector<double> v) {
        std::sort(v.begin(), v.end());
        return v.empty() ? 0 : v[v.size() / 2];
    };
    auto sum = [](const std::vector<double>& v) {
        double s = 0;
        for (double x : v) s += x;
        return s;
    };
    std::printf("median ms: glpk %.2f glpk-dual %.2f clp-dual %.2f clp-primal %.2f clp-initial %.2f\n",
                med(tg) * 1e3, med(tgd) * 1e3, med(tc) * 1e3, med(tcp) * 1e3, med(tcb) * 1e3);
    std::printf("total s:   glpk %.3f glpk-dual %.3f clp-dual %.3f clp-primal %.3f clp-initial %.3f\n",
                sum(tg), sum(tgd), sum(tc), sum(tcp), sum(tcb));
}
