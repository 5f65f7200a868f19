// libFuzzer target: the serial codec, robot -> host. Arbitrary bytes go to the host's LineDecoder in one
// piece and in pseudo-random chunks (the split and the outstanding command are derived from the input). The
// events must not depend on the split and must be well formed (printable text, no line over kMaxLine,
// prompts are "$ "); the dropped-byte count must match the noise bytes; an Exchange driven by the events
// must end consistently. Reply lines also go through parseJointsLine (a JOINTS line re-formatted parses to
// the same joints) and the robot-side parseCommandLine (never crash; accepted lines fit their command's
// argument counts). (A JOINTS value of 1e9 degrees or more is not re-checked: no robot reports one.)

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iterator>
#include <string>
#include <string_view>
#include <vector>

#include "hppm/robot/Protocol.h"

namespace {

using namespace hppm::robot;

[[noreturn]] void fail(const char* what, const std::string& detail) {
    std::fprintf(stderr, "fuzz_protocol: %s: %s\n", what, detail.c_str());
    std::abort();
}

bool printable(std::string_view s) {
    for (const char c : s) {
        const auto u = static_cast<unsigned char>(c);
        if (u < 0x20 || u >= 0x7F) return false;
    }
    return true;
}

std::vector<Event> decode(std::string_view bytes, std::string_view pending, std::uint64_t splitSeed,
                          long& dropped) {
    LineDecoder d;
    d.setPending(pending);
    std::vector<Event> out;
    if (splitSeed == 0) {
        d.feed(bytes, out);
    } else {
        std::uint64_t x = splitSeed;
        size_t i = 0;
        while (i < bytes.size()) {
            x ^= x << 13;  // xorshift64: chunk lengths 1..64
            x ^= x >> 7;
            x ^= x << 17;
            const size_t n = std::min<size_t>(bytes.size() - i, 1 + x % 64);
            d.feed(bytes.substr(i, n), out);
            i += n;
        }
    }
    dropped = d.droppedBytes();
    return out;
}

void checkEvents(const std::vector<Event>& ev, std::string_view pending) {
    for (const Event& e : ev) {
        if (e.kind == Event::Kind::Noise) continue;
        if (e.text.empty() || e.text.size() > kMaxLine || !printable(e.text))
            fail("malformed event text", std::string(eventKindName(e.kind)) + ": " + e.text);
        if (e.kind == Event::Kind::Prompt && e.text != kPrompt) fail("prompt that is not '$ '", e.text);
        if (e.kind == Event::Kind::Echo && e.text != pending) fail("echo of another line", e.text);
    }
}

void checkExchange(const std::vector<Event>& ev, std::string_view pending, bool echo) {
    Exchange x;
    x.begin(pending, echo);
    bool ended = false;
    for (const Event& e : ev) {
        const bool now = x.onEvent(e);
        if (now && ended) fail("exchange ended twice", e.text);
        ended = ended || now;
    }
    const Exchange::State s = x.state();
    if (ended != (s == Exchange::State::Done || s == Exchange::State::Failed))
        fail("exchange end and state disagree", std::to_string(static_cast<int>(s)));
    if (s == Exchange::State::Failed && x.error().empty()) fail("failed without an error", "");
    if (s == Exchange::State::Done && !x.error().empty()) fail("done with an error", x.error());
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string_view bytes(reinterpret_cast<const char*>(data), size);
    long noise = 0;
    for (const char c : bytes) {
        const auto u = static_cast<unsigned char>(c);
        if (c != '\r' && c != '\n' && (u < 0x20 || u >= 0x7F)) ++noise;
    }
    std::uint64_t seed = 0x9E3779B97F4A7C15ull;
    for (const char c : bytes) seed = (seed ^ static_cast<unsigned char>(c)) * 0x100000001B3ull;
    static const std::string_view kPending[] = {
        "", "w", "status", "speed", "speed 20", "echo on", "ma 0.000 90.000 -90.000 0.000 0.000"};
    // One outstanding command per input, picked by its hash: seven per input would cost seven times the
    // executions, and the mutator reaches every choice anyway.
    {
        const std::string_view pending = kPending[(seed >> 32) % std::size(kPending)];
        long dropped = 0, droppedSplit = 0;
        const std::vector<Event> whole = decode(bytes, pending, 0, dropped);
        const std::vector<Event> split = decode(bytes, pending, seed | 1, droppedSplit);
        if (whole != split) fail("events depend on how the bytes are split", std::string(pending));
        if (dropped != noise || droppedSplit != noise)
            fail("dropped-byte count differs from the noise bytes", std::to_string(dropped));
        checkEvents(whole, pending);
        checkExchange(whole, pending, true);
        checkExchange(whole, pending, false);
        for (const Event& e : whole) {
            if (e.kind != Event::Kind::Reply) continue;
            Joints j{};
            // Joint angles are degrees: below 1e9 the %+08.3f form stays within the parser's 32 characters.
            if (parseJointsLine(e.text, j) &&
                std::all_of(j.begin(), j.end(), [](double v) { return std::abs(v) < 1e9; })) {
                Joints k{};
                if (!parseJointsLine(formatJoints(j), k)) fail("formatJoints output does not parse", e.text);
                for (size_t a = 0; a < j.size(); ++a) {
                    if (std::abs(k[a] - j[a]) > 0.0005 * (1 + std::abs(j[a])))
                        fail("JOINTS round trip moved an axis", e.text + " -> " + formatJoints(j));
                }
            }
            const ParsedCommand pc = parseCommandLine(e.text);
            if (pc.ok() && pc.spec) {
                const int n = static_cast<int>(pc.args.size());
                if (n < pc.spec->minArgs || n > pc.spec->maxArgs)
                    fail("accepted a wrong argument count", e.text);
                if (pc.spec->kind != ArgKind::OnOff && pc.numbers.size() != pc.args.size())
                    fail("numbers and arguments differ", e.text);
            }
        }
    }
    return 0;
}
