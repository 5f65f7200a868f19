#pragma once
// sin and cos of one angle in one call, for the inner loops of the field, the step guard and the verifier:
// the arm's forward kinematics needs both for every link at every evaluation, and the libm call (about 95
// instructions, not inlined) was a fifth of a Case 1 plan. Within about one ulp of libm (tst_kernel checks
// it); arguments beyond kSinCosFastLimit and non-finite ones go to the libm functions.
//
// Method: x = k pi / 128 + r with |r| <= pi / 256 (Cody-Waite reduction; pi / 128 is split so that k times
// the first two parts is exact for |k| < 2^22), then sin(x) = S_k cos r + C_k sin r and cos(x) = C_k cos r -
// S_k sin r with a 256-entry table of S_k = sin(k pi / 128), C_k = cos(k pi / 128) and short Taylor
// polynomials in r (truncation below 1e-19).

#include <array>
#include <cmath>
#include <numbers>

namespace hppm {

/// Arguments up to this magnitude take the table path (joint angles are far below it).
inline constexpr double kSinCosFastLimit = 1e5;

namespace detail {

struct TrigTable {
    std::array<double, 256> s{}, c{};
};
// Built from libm's values in the first octant by exact symmetries (sign changes and swaps), so every entry
// is libm's value of an argument below pi / 4.
inline const TrigTable& trigTable() {
    static const TrigTable table = [] {
        TrigTable r;
        std::array<double, 33> s0{}, c0{};
        for (int o = 0; o <= 32; ++o) {
            s0[static_cast<size_t>(o)] = std::sin(o * (std::numbers::pi / 128));
            c0[static_cast<size_t>(o)] = std::cos(o * (std::numbers::pi / 128));
        }
        for (int k = 0; k < 256; ++k) {
            const int quadrant = k / 64, o = k % 64;
            const auto uo = static_cast<size_t>(o <= 32 ? o : 64 - o);
            const double so = o <= 32 ? s0[uo] : c0[uo], co = o <= 32 ? c0[uo] : s0[uo];
            const double sk[4] = {so, co, -so, -co}, ck[4] = {co, -so, -co, so};
            r.s[static_cast<size_t>(k)] = sk[quadrant];
            r.c[static_cast<size_t>(k)] = ck[quadrant];
        }
        return r;
    }();
    return table;
}

}  // namespace detail

/// s = sin(x), c = cos(x).
inline void sinCos(double x, double& s, double& c) {
    if (!(std::abs(x) < kSinCosFastLimit)) {
        s = std::sin(x);
        c = std::cos(x);
        return;
    }
    // pi / 128 = kHi + kMid + kLo: kHi has 31 significant bits and kMid 22.
    constexpr double kPiStep = std::numbers::pi / 128;
    constexpr double kHi = 0x1.921fb544p-6;  // pi / 128 rounded to 31 bits
    constexpr double kMid = kPiStep - kHi;
    constexpr double kLo = 1.2246467991473532e-16 / 128;  // (pi - double(pi)) / 128
    constexpr double kInvStep = 128 / std::numbers::pi;
    constexpr double kRound = 6755399441055744.0;  // 1.5 * 2^52: adding it rounds to an integer
    const double k = (x * kInvStep + kRound) - kRound;
    const double r = ((x - k * kHi) - k * kMid) - k * kLo;
    const double z = r * r;
    const double sr = r + r * z * (-1.0 / 6 + z * (1.0 / 120 + z * (-1.0 / 5040)));
    const double cr = 1.0 - 0.5 * z + z * z * (1.0 / 24 + z * (-1.0 / 720));
    const detail::TrigTable& t = detail::trigTable();
    const auto i = static_cast<size_t>(static_cast<long long>(k) & 255);
    s = t.s[i] * cr + t.c[i] * sr;
    c = t.c[i] * cr - t.s[i] * sr;
}

/// s[i] = sin(x[i]), c[i] = cos(x[i]) for i < n.
inline void sinCos(const double* x, double* s, double* c, int n) {
    for (int i = 0; i < n; ++i) sinCos(x[i], s[i], c[i]);
}

}  // namespace hppm
