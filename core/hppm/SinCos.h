#pragma once
// sin and cos of one angle in one call, for the field's inner loops: the arm's forward kinematics needs both
// for every link at every evaluation, and the libm call (about 95 instructions, not inlined) was a fifth of
// a Case 1 plan. Branch-free for |x| <= kSinCosFastLimit; accurate to about one ulp (tst_kernel checks it
// against std::sin / std::cos); larger or non-finite arguments go to the libm functions.

#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>

namespace hppm {

/// Arguments up to this magnitude take the inline path (the tracker's angles are bounded by 1e3).
inline constexpr double kSinCosFastLimit = 1e5;

namespace detail {

// The argument reduction and the two polynomials, for T = double or a vector of doubles (GCC/Clang vector
// extension): x = k pi/2 + r with |r| <= pi/4 (plus rounding); returns k + 1.5 * 2^52, whose low bits hold
// k mod 4. pi/2 is split into three parts (Cody and Waite): the first two have 33 significant bits, so
// k * part is exact for |k| < 2^20 and the reduction loses nothing.
template <class T>
inline T sinCosKernel(T x, T& sr, T& cr) {
    constexpr double kTwoOverPi = 0.6366197723675814;
    constexpr double kPio2a = 1.5707963267341256;      // first 33 bits of pi/2
    constexpr double kPio2b = 6.077100506303966e-11;   // next 33 bits
    constexpr double kPio2c = 2.0222662487959506e-21;  // the rest
    constexpr double kRound = 6755399441055744.0;      // 1.5 * 2^52: adding it rounds to an integer
    const T kBig = x * kTwoOverPi + kRound;
    const T k = kBig - kRound;
    const T r = ((x - k * kPio2a) - k * kPio2b) - k * kPio2c;
    const T z = r * r;
    // Taylor series on |r| <= pi/4: the first omitted terms (r^19 / 19!, r^20 / 20!) are below 1e-19.
    // Estrin's scheme (pairs, then powers z^2, z^4) halves the dependent chain of Horner's, which the field's
    // forward kinematics waits on.
    const T z2 = z * z, z4 = z2 * z2;
    const T ps = ((-1.0 / 6 + z * (1.0 / 120)) + z2 * (-1.0 / 5040 + z * (1.0 / 362880))) +
                 z4 * ((-1.0 / 39916800 + z * (1.0 / 6227020800)) +
                       z2 * (-1.0 / 1307674368000 + z * (1.0 / 355687428096000)));
    const T pc = ((1.0 / 24 + z * (-1.0 / 720)) + z2 * (1.0 / 40320 + z * (-1.0 / 3628800))) +
                 z4 * ((1.0 / 479001600 + z * (-1.0 / 87178291200)) +
                       z2 * (1.0 / 20922789888000 + z * (-1.0 / 6402373705728000)));
    sr = r + r * z * ps;
    // 1 - z/2 loses the low bits of z/2; add them back (hz's rounding error) before the small terms.
    const T hz = 0.5 * z, one = 1.0 - hz;
    cr = one + (((1.0 - one) - hz) + z2 * pc);
    return kBig;
}

}  // namespace detail

/// s = sin(x), c = cos(x).
inline void sinCos(double x, double& s, double& c) {
    if (!(std::abs(x) <= kSinCosFastLimit)) {
        s = std::sin(x);
        c = std::cos(x);
        return;
    }
    double sr, cr;
    const double kBig = detail::sinCosKernel(x, sr, cr);
    std::int64_t bits;
    std::memcpy(&bits, &kBig, sizeof bits);
    // Quadrant k mod 4 (the low bits of kBig hold k + 2^51, so this is right for negative k too).
    const auto q = static_cast<unsigned>(bits & 3);
    const double s0 = (q & 1) ? cr : sr, c0 = (q & 1) ? sr : cr;
    s = (q & 2) ? -s0 : s0;
    c = ((q + 1) & 2) ? -c0 : c0;
}

/// s[i] = sin(x[i]), c[i] = cos(x[i]) for i < n: two at a time, with the same results as sinCos.
inline void sinCos(const double* x, double* s, double* c, int n) {
    using D2 = double __attribute__((vector_size(16)));
    using I2 = std::int64_t __attribute__((vector_size(16)));
    int i = 0;
    for (; i + 2 <= n; i += 2) {
        if (!(std::abs(x[i]) <= kSinCosFastLimit && std::abs(x[i + 1]) <= kSinCosFastLimit)) {
            sinCos(x[i], s[i], c[i]);
            sinCos(x[i + 1], s[i + 1], c[i + 1]);
            continue;
        }
        D2 xv, sr, cr;
        std::memcpy(&xv, x + i, sizeof xv);
        const D2 kBig = detail::sinCosKernel(xv, sr, cr);
        const I2 q = std::bit_cast<I2>(kBig) & 3;
        const I2 swap = -(q & 1);  // all ones where sin and cos trade places
        const I2 srb = std::bit_cast<I2>(sr), crb = std::bit_cast<I2>(cr);
        const I2 s0 = (srb & ~swap) | (crb & swap), c0 = (crb & ~swap) | (srb & swap);
        const I2 sv = s0 ^ ((q & 2) << 62), cv = c0 ^ (((q + 1) & 2) << 62);  // sign flips
        std::memcpy(s + i, &sv, sizeof sv);
        std::memcpy(c + i, &cv, sizeof cv);
    }
    if (i < n) sinCos(x[i], s[i], c[i]);
}

}  // namespace hppm
