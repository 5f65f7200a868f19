#include "hppm/robot/Protocol.h"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace hppm::robot {

const std::vector<CommandSpec>& commandTable() {
    static const std::vector<CommandSpec> table{
        {"joint", 2, 2, ArgKind::Axis, true, "joint <axis> <deg>: relative move of one axis"},
        {"jointto", 2, 2, ArgKind::Axis, true, "jointto <axis> <deg>: absolute move of one axis"},
        {"ma", kAxes, kAxes, ArgKind::Number, true, "ma <j1> .. <j5>: absolute joint-interpolated move"},
        {"speed", 0, 1, ArgKind::Number, false, "speed [pct]: set or get the speed, percent of maximum"},
        {"ready", 0, 0, ArgKind::Number, true, "ready: go to the ready pose"},
        {"home", 0, 0, ArgKind::Number, true, "home: home the axes"},
        {"w", 0, 0, ArgKind::Number, false, "w: current joint angles"},
        {"status", 0, 0, ArgKind::Number, false, "status: power, homing, speed, motion"},
        {"limp", 0, 1, ArgKind::Axis, false, "limp [axis]: servos off"},
        {"nolimp", 0, 1, ArgKind::Axis, false, "nolimp [axis]: servos on"},
        {"halt", 0, 0, ArgKind::Number, false, "halt: stop motion"},
        {"abort", 0, 0, ArgKind::Number, false, "abort: stop motion and cancel queued moves"},
        {"finish", 0, 0, ArgKind::Number, false, "finish: wait until queued motion ends"},
        {"online", 1, 1, ArgKind::OnOff, false, "online on|off: queue and blend moves"},
        {"echo", 1, 1, ArgKind::OnOff, false, "echo on|off: input echo"},
    };
    return table;
}

const CommandSpec* findCommand(std::string_view name) {
    for (const CommandSpec& c : commandTable()) {
        if (c.name == name) return &c;
    }
    return nullptr;
}

namespace {

bool parseNumber(std::string_view s, double& v) {
    if (s.empty() || s.size() > 32) return false;
    if (s.front() == '+') s.remove_prefix(1);
    const char* end = s.data() + s.size();
    const auto r = std::from_chars(s.data(), end, v);
    return r.ec == std::errc() && r.ptr == end && std::isfinite(v);
}

std::vector<std::string> splitWords(std::string_view line) {
    std::vector<std::string> w;
    std::size_t i = 0;
    while (i < line.size()) {
        while (i < line.size() && (line[i] == ' ' || line[i] == '\t' || line[i] == ',')) ++i;
        std::size_t j = i;
        while (j < line.size() && line[j] != ' ' && line[j] != '\t' && line[j] != ',') ++j;
        if (j > i) w.emplace_back(line.substr(i, j - i));
        i = j;
    }
    return w;
}

std::string lower(std::string s) {
    for (char& c : s) {
        if (c >= 'A' && c <= 'Z') c = static_cast<char>(c - 'A' + 'a');
    }
    return s;
}

}  // namespace

ParsedCommand parseCommandLine(std::string_view line) {
    ParsedCommand pc;
    std::vector<std::string> words = splitWords(line);
    if (words.empty()) return pc;
    pc.name = lower(words[0]);
    pc.args.assign(words.begin() + 1, words.end());
    pc.spec = findCommand(pc.name);
    if (!pc.spec) {
        pc.error = "unknown command: " + words[0];
        return pc;
    }
    const std::string who = pc.name + ": ";
    const int n = static_cast<int>(pc.args.size());
    if (n < pc.spec->minArgs || n > pc.spec->maxArgs) {
        pc.error = who + "Invalid command line arguments.";
        return pc;
    }
    if (pc.spec->kind == ArgKind::OnOff) {
        const std::string v = lower(pc.args[0]);
        if (v != "on" && v != "off") pc.error = who + "Invalid argument '" + pc.args[0] + "' (on or off)";
        pc.args[0] = v;
        return pc;
    }
    for (int i = 0; i < n; ++i) {
        const std::string& a = pc.args[static_cast<size_t>(i)];
        double v = 0;
        const bool isAxis = pc.spec->kind == ArgKind::Axis && i == 0;
        if (isAxis) {
            if (!parseNumber(a, v) || v != std::floor(v) || v < 1 || v > kAxes) {
                pc.error = who + "Invalid axis '" + a + "'";
                return pc;
            }
        } else if (!parseNumber(a, v)) {
            pc.error = who +
                       (pc.spec->kind == ArgKind::Axis || pc.name == "ma" ? "Invalid distance '"
                                                                          : "Invalid argument '") +
                       a + "'";
            return pc;
        }
        pc.numbers.push_back(v);
    }
    return pc;
}

std::string encodeCommand(std::string_view line) {
    if (line.size() > kMaxLine) throw std::invalid_argument("command line longer than 256 characters");
    for (const char c : line) {
        const auto u = static_cast<unsigned char>(c);
        if (u < 0x20 || u >= 0x7F)
            throw std::invalid_argument("command line contains a control or 8-bit byte");
    }
    std::string b(line);
    b.push_back('\r');
    return b;
}

std::string formatMa(const Joints& j) {
    std::string s = "ma";
    char b[32];
    for (const double v : j) {
        std::snprintf(b, sizeof b, " %.3f", std::abs(v) < 0.0005 ? 0.0 : v);
        s += b;
    }
    return s;
}

std::string formatJoints(const Joints& j) {
    std::string s = "JOINTS";
    char b[32];
    for (const double v : j) {
        std::snprintf(b, sizeof b, " %+08.3f", std::abs(v) < 0.0005 ? 0.0 : v);
        s += b;
    }
    return s;
}

bool parseJointsLine(std::string_view line, Joints& out) {
    const std::vector<std::string> w = splitWords(line);
    if (w.size() != kAxes + 1 || w[0] != "JOINTS") return false;
    Joints j{};
    for (size_t i = 0; i < kAxes; ++i) {
        if (!parseNumber(w[i + 1], j[i])) return false;
    }
    out = j;
    return true;
}

const char* eventKindName(Event::Kind k) {
    switch (k) {
        case Event::Kind::Echo:
            return "echo";
        case Event::Kind::Reply:
            return "reply";
        case Event::Kind::Error:
            return "error";
        case Event::Kind::Prompt:
            return "prompt";
        case Event::Kind::Noise:
            return "noise";
    }
    return "?";
}

bool isErrorLine(std::string_view line, std::string_view name, bool hasArgs) {
    if (line.starts_with("unknown command:") || line.starts_with("^Z detected") || line == "halted")
        return true;
    if (line.starts_with("Process ") && line.find("exception raised") != std::string_view::npos) return true;
    if (!name.empty() && line.size() > name.size() + 1 && line.starts_with(name) &&
        line[name.size()] == ':') {
        // `speed` without arguments answers "speed: 20": that is data, not an error.
        return !(name == "speed" && !hasArgs);
    }
    return false;
}

void LineDecoder::setPending(std::string_view commandLine) {
    m_pending = std::string(commandLine);
    const std::vector<std::string> w = splitWords(commandLine);
    m_pendingName = w.empty() ? std::string() : lower(w[0]);
}

void LineDecoder::reset() {
    m_line.clear();
    m_pending.clear();
    m_pendingName.clear();
    m_overflow = false;
}

void LineDecoder::endLine(std::vector<Event>& out) {
    if (m_overflow) {
        out.push_back({Event::Kind::Noise, "over-long line dropped"});
        m_overflow = false;
        m_line.clear();
        return;
    }
    if (m_line.empty()) return;
    Event::Kind k = Event::Kind::Reply;
    if (!m_pending.empty() && m_line == m_pending) {
        k = Event::Kind::Echo;
    } else {
        const bool hasArgs = splitWords(m_pending).size() > 1;
        if (isErrorLine(m_line, m_pendingName, hasArgs)) k = Event::Kind::Error;
    }
    out.push_back({k, m_line});
    m_line.clear();
}

void LineDecoder::feed(std::string_view bytes, std::vector<Event>& out) {
    for (const char c : bytes) {
        const auto u = static_cast<unsigned char>(c);
        if (c == '\r' || c == '\n') {
            endLine(out);
            continue;
        }
        if (u < 0x20 || u >= 0x7F) {
            // Line noise, ACK (0x06) of the older firmware, 8-bit bytes from a baud mismatch: never text.
            ++m_dropped;
            continue;
        }
        if (m_overflow) continue;
        m_line.push_back(c);
        if (m_line.size() > kMaxLine) {
            m_overflow = true;
            continue;
        }
        if (m_line == kPrompt) {
            out.push_back({Event::Kind::Prompt, std::string(kPrompt)});
            m_line.clear();
        }
    }
}

void Exchange::begin(std::string_view line, bool echo) {
    *this = Exchange{};
    m_line = std::string(line);
    m_state = echo ? State::WaitEcho : State::WaitPrompt;
}

bool Exchange::onEvent(const Event& e) {
    if (m_state != State::WaitEcho && m_state != State::WaitPrompt) return false;
    switch (e.kind) {
        case Event::Kind::Echo:
            if (m_state == State::WaitEcho) m_state = State::WaitPrompt;
            return false;
        case Event::Kind::Prompt:
            if (m_state == State::WaitEcho) return false;  // stale prompt of an earlier line
            m_state = m_error.empty() ? State::Done : State::Failed;
            return true;
        case Event::Kind::Error:
            // Errors can only answer this command once its echo was seen (or without echo).
            if (m_state == State::WaitPrompt && m_error.empty()) m_error = e.text;
            return false;
        case Event::Kind::Reply:
            if (m_state == State::WaitPrompt) m_reply.push_back(e.text);
            return false;
        case Event::Kind::Noise:
            return false;
    }
    return false;
}

}  // namespace hppm::robot
