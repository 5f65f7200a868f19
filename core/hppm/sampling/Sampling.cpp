// The parts of the sampling interface that do not need OMPL.
#include "hppm/sampling/Sampling.h"

#include <algorithm>
#include <cmath>

namespace hppm::sampling {

std::vector<Vec> interpolate(const std::vector<Vec>& in, double step) {
    std::vector<Vec> out;
    if (in.empty()) return out;
    out.push_back(in.front());
    for (size_t i = 0; i + 1 < in.size(); ++i) {
        const Vec d = in[i + 1] - in[i];
        const int n = std::max(1, static_cast<int>(std::ceil(d.lpNorm<Eigen::Infinity>() / step)));
        for (int k = 1; k <= n; ++k)
            out.push_back(k == n ? in[i + 1] : Vec(in[i] + (static_cast<double>(k) / n) * d));
    }
    return out;
}

std::vector<Vec> shortcut(const std::vector<Vec>& in,
                          const std::function<bool(const Vec&, const Vec&)>& valid) {
    if (in.size() <= 2) return in;
    std::vector<Vec> out{in.front()};
    size_t i = 0;
    while (i + 1 < in.size()) {
        size_t j = in.size() - 1;
        while (j > i + 1 && !valid(in[i], in[j])) --j;
        out.push_back(in[j]);
        i = j;
    }
    return out;
}

}  // namespace hppm::sampling
