// Built without OMPL (-DHPPM_WITH_OMPL=OFF, or the sanitizer build): no sampling planners.
#include "hppm/sampling/Sampling.h"

namespace hppm::sampling {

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

}  // namespace hppm::sampling
