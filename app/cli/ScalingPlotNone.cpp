// Built without the GUI libraries (HPPM_BUILD_GUI=OFF): no QCustomPlot, no plot.
#include "BenchScenarios.h"

namespace hppm::cli {

std::string plotScaling(const std::vector<ScalingSeries>&, const QString&) {
    return "--plot: this build has no QCustomPlot (configure with HPPM_BUILD_GUI=ON)";
}

}  // namespace hppm::cli
