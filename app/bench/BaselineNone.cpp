// Built when OMPL is not found at configure time: no baselines.
#include "Baseline.h"

namespace hppm::bench {

bool baselinesAvailable() {
    return false;
}
std::string baselineVersion() {
    return {};
}
std::vector<std::string> baselinePlanners() {
    return {};
}
void seedBaselines(unsigned long) {}
BaselineResult planBaseline(const Scenario&, const std::string& planner, const BaselineOptions&) {
    BaselineResult r;
    r.reason = "ompl:" + planner + ": this build has no OMPL (install libompl-dev and reconfigure)";
    return r;
}

}  // namespace hppm::bench
