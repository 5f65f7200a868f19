#pragma once
// Small numerical building blocks the core's inner loops share: two-lane vectors of doubles (GCC/Clang
// vector extension: SSE2 on x86-64, plain code elsewhere) and a golden-section search.

#include <cstdint>
#include <cstring>

namespace hppm {

using D2 = double __attribute__((vector_size(16)));
using I2 = std::int64_t __attribute__((vector_size(16)));
inline D2 load2(const double* p) {
    D2 r;
    std::memcpy(&r, p, sizeof r);
    return r;
}
inline void store2(double* p, D2 v) {
    std::memcpy(p, &v, sizeof v);
}

/// The last two probes of a golden-section search (x1 < x2 inside the final bracket).
struct GoldenProbes {
    double x1, f1, x2, f2;
};

/// Golden-section search for a maximum of f on [lo, hi]: at most `steps` shrinkings of the bracket by
/// 0.618, fewer when `more(f1, f2)` returns false. To minimise, maximise -f.
template <class F, class More>
GoldenProbes goldenSectionMax(F&& f, double lo, double hi, int steps, More&& more) {
    constexpr double kPhi = 0.6180339887498949;
    double x1 = hi - kPhi * (hi - lo), x2 = lo + kPhi * (hi - lo);
    double f1 = f(x1), f2 = f(x2);
    for (int it = 0; it < steps && more(f1, f2); ++it) {
        if (f1 < f2) {
            lo = x1;
            x1 = x2;
            f1 = f2;
            x2 = lo + kPhi * (hi - lo);
            f2 = f(x2);
        } else {
            hi = x2;
            x2 = x1;
            f2 = f1;
            x1 = hi - kPhi * (hi - lo);
            f1 = f(x1);
        }
    }
    return {x1, f1, x2, f2};
}
template <class F>
GoldenProbes goldenSectionMax(F&& f, double lo, double hi, int steps) {
    return goldenSectionMax(f, lo, hi, steps, [](double, double) { return true; });
}

}  // namespace hppm
