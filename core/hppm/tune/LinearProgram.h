#pragma once
// A small linear-program interface, so that the auto-tuner does not depend on one solver.

#include <memory>
#include <string>
#include <vector>

namespace hppm::tune {

/// minimise (or maximise) cost . x  subject to  rowLo <= A x <= rowHi,  colLo <= x <= colHi.
/// Use +-infinity (std::numeric_limits<double>::infinity()) for a free bound.
struct LinearProgram {
    int columns = 0;
    std::vector<double> cost, colLo, colHi;
    struct Row {
        std::vector<int> index;
        std::vector<double> value;
        double lo, hi;
    };
    std::vector<Row> rows;
    double timeLimitSeconds = 0;  // the solver gives up (optimal = false) after this long; 0 = no limit
    bool maximise = false;

    int addColumn(double c, double lo, double hi) {
        cost.push_back(c);
        colLo.push_back(lo);
        colHi.push_back(hi);
        return columns++;
    }
};

struct LpSolution {
    bool optimal = false;
    std::vector<double> x;
    std::vector<double> rowDual;  // per row, d(objective) / d(bound of the row that binds); 0 when slack
    double objective = 0;
    std::string message;
};

class LpSolver {
public:
    virtual ~LpSolver() = default;
    virtual LpSolution solve(const LinearProgram& lp) = 0;
};

/// COIN-OR CLP's dual simplex (coinor-libclp), unscaled. It replaced GLPK: on the tuner's LPs in their dual
/// form it is about 45 times faster (docs/autotune.md, "The LP solver").
std::unique_ptr<LpSolver> makeClpSolver();

}  // namespace hppm::tune
