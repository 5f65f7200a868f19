// libFuzzer target: robot profile JSON bytes -> profile or a clear error (never a crash). An accepted profile
// passes validateProfile, and written back with profileJson it parses to the same profile, field for field,
// with profileJson a fixed point.

#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "hppm/io/ProfileJson.h"

namespace {

using hppm::robot::RobotProfile;

[[noreturn]] void fail(const char* what, const std::string& detail) {
    std::fprintf(stderr, "fuzz_profile: %s: %s\n", what, detail.c_str());
    std::abort();
}

// Bit-for-bit for doubles (JSON numbers round-trip exactly; -0 stays -0).
bool same(double a, double b) {
    return std::memcmp(&a, &b, sizeof a) == 0;
}

bool equal(const RobotProfile& a, const RobotProfile& b) {
    if (a.name != b.name || !same(a.mmPerUnit, b.mmPerUnit) || !same(a.maxStepDeg, b.maxStepDeg) ||
        !same(a.straightTolDeg, b.straightTolDeg) || a.speedCapPct != b.speedCapPct ||
        a.defaultSpeedPct != b.defaultSpeedPct || !same(a.moveOverheadS, b.moveOverheadS) ||
        !same(a.timeoutFactor, b.timeoutFactor) || !same(a.timeoutMarginS, b.timeoutMarginS))
        return false;
    for (size_t i = 0; i < a.axes.size(); ++i) {
        const auto &x = a.axes[i], &y = b.axes[i];
        if (x.name != y.name || !same(x.minDeg, y.minDeg) || !same(x.maxDeg, y.maxDeg) ||
            !same(x.maxSpeedDegS, y.maxSpeedDegS) || x.link != y.link || !same(x.sign, y.sign) ||
            !same(x.offsetDeg, y.offsetDeg) || !same(x.fixedDeg, y.fixedDeg))
            return false;
        if (!same(a.readyDeg[i], b.readyDeg[i]) || !same(a.homeDeg[i], b.homeDeg[i])) return false;
    }
    const auto &s = a.serial, &t = b.serial;
    return s.baud == t.baud && s.dataBits == t.dataBits && s.parity == t.parity && s.stopBits == t.stopBits &&
           s.flow == t.flow;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const QByteArray text =
        QByteArray::fromRawData(reinterpret_cast<const char*>(data), static_cast<qsizetype>(size));
    const hppm::robot::ProfileLoad load = hppm::robot::parseProfile(text, "fuzz");
    if (!load.ok()) {
        if (load.error.rfind("fuzz: ", 0) != 0)
            fail("rejected without an error naming the source", load.error);
        return 0;
    }
    const RobotProfile& p = *load.profile;
    if (const auto issue = hppm::robot::validateProfile(p))
        fail("accepted an invalid profile", issue->text());
    const QByteArray j = hppm::robot::profileJson(p);
    const hppm::robot::ProfileLoad back = hppm::robot::parseProfile(j, "roundtrip");
    if (!back.ok()) fail("profileJson output does not parse back", back.error + "\n" + j.toStdString());
    if (!equal(p, *back.profile)) fail("round trip changed the profile", j.toStdString());
    if (hppm::robot::profileJson(*back.profile) != j)
        fail("profileJson is not a fixed point", j.toStdString());
    return 0;
}
