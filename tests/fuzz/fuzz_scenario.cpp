// libFuzzer target: scenario JSON text -> scenario or a clear error (never a crash), and for every accepted
// scenario the strong property parse(toJson(s)) == s exactly (io::identical) with toJson a fixed point.

#include <cstdio>
#include <cstdlib>

#include "hppm/io/ScenarioJson.h"

namespace {

[[noreturn]] void fail(const char* what, const std::string& detail) {
    std::fprintf(stderr, "fuzz_scenario: %s: %s\n", what, detail.c_str());
    std::abort();
}

void roundTrip(const hppm::Scenario& s, bool checkCollisions) {
    const QByteArray j = hppm::io::toJson(s);
    const auto back = hppm::io::parseScenario(j, "roundtrip", checkCollisions);
    if (!back.ok()) fail("toJson output does not parse back", back.error + "\n" + j.toStdString());
    if (!hppm::io::identical(s, *back.scenario)) fail("round trip is not identical", j.toStdString());
    if (hppm::io::toJson(*back.scenario) != j) fail("toJson is not a fixed point", j.toStdString());
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const QByteArray text =
        QByteArray::fromRawData(reinterpret_cast<const char*>(data), static_cast<qsizetype>(size));
    // Structure only (what an editor opens), then the full validation (what the planner accepts).
    const auto loose = hppm::io::parseScenario(text, "fuzz", false);
    if (loose.ok()) {
        roundTrip(*loose.scenario, false);
        const auto strict = hppm::io::parseScenario(text, "fuzz", true);
        if (strict.ok()) {
            roundTrip(*strict.scenario, true);
        } else if (strict.error.empty()) {
            fail("rejected without an error message", "");
        }
    } else if (loose.error.empty()) {
        fail("rejected without an error message", "");
    }
    return 0;
}
