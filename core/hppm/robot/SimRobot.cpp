#include "hppm/robot/SimRobot.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace hppm::robot {

namespace {
std::string fmt3(double v) {
    char b[64];
    std::snprintf(b, sizeof b, "%.3f", v);
    return b;
}
}  // namespace

SimRobot::SimRobot(RobotProfile profile, SimOptions options)
    : m_profile(std::move(profile)), m_opt(options), m_rng(options.seed) {
    m_pos = m_profile.readyDeg;
    m_homed = m_opt.homed;
    m_speed = m_profile.defaultSpeedPct;
}

std::string SimRobot::banner() const {
    return "CROS -- CRS Robot Operating System (simulated)\r\nrobotsrv: Metric units in use\r\n$ ";
}

void SimRobot::emitText(std::string_view s) {
    for (const char c : s) {
        if (m_opt.garbageRate > 0 &&
            std::uniform_real_distribution<double>(0, 1)(m_rng) < m_opt.garbageRate) {
            // Line noise as a wrong baud rate or a bad cable produce it: 8-bit and control bytes.
            static constexpr unsigned char kNoise[] = {0x00, 0x03, 0x07, 0x0B, 0x11, 0x13, 0x1B, 0x7F,
                                                       0x80, 0x9A, 0xC3, 0xE0, 0xF8, 0xFE, 0xFF};
            m_out.push_back(static_cast<char>(kNoise[m_rng() % sizeof kNoise]));
        }
        m_out.push_back(c);
    }
}

std::string SimRobot::takeOutput() {
    std::string o;
    o.swap(m_out);
    return o;
}

void SimRobot::place(const Joints& j) {
    m_pos = j;
    m_moving = false;
}

Joints SimRobot::position(double now) const {
    if (!m_moving) return m_pos;
    // The arm moves until m_tArrive, then settles (the profile's overhead) until m_t1.
    const double t = m_tArrive > m_t0 ? std::clamp((now - m_t0) / (m_tArrive - m_t0), 0.0, 1.0) : 1.0;
    Joints j{};
    for (size_t i = 0; i < kAxes; ++i) j[i] = m_from[i] + t * (m_to[i] - m_from[i]);
    return j;
}

void SimRobot::feed(std::string_view bytes, double now) {
    tick(now);
    for (const char c : bytes) {
        if (m_hangup) return;
        if (c == kHaltByte) {
            halt(now);
            continue;
        }
        if (c == '\n' && m_lastWasCr) {  // CRLF is one line end
            m_lastWasCr = false;
            continue;
        }
        m_lastWasCr = c == '\r';
        if (m_input.size() < 4 * kMaxLine) m_input.push_back(c);
    }
    processInput(now);
}

void SimRobot::halt(double now) {
    m_pos = position(now);
    m_moving = false;
    m_queue.clear();
    m_finishing = false;
    emitText("^Z detected - halting robot...\r\nhalted\r\n");
    m_executed.push_back("^Z");
    if (onExecuted) onExecuted("^Z");
    m_busy = false;
    prompt();
}

void SimRobot::tick(double now) {
    if (m_moving && now >= m_t1) {
        m_pos = m_to;
        m_moving = false;
        if (!m_queue.empty()) {
            const Joints next = m_queue.front();
            m_queue.pop_front();
            startMove(next, now);
        }
    }
    if (m_busy && !m_moving && (!m_finishing || m_queue.empty())) {
        m_busy = false;
        m_finishing = false;
        prompt();
    }
    processInput(now);
}

void SimRobot::processInput(double now) {
    while (!m_busy && !m_hangup) {
        const auto end = m_input.find_first_of("\r\n");
        if (end == std::string::npos) {
            if (m_input.size() > kMaxLine) m_input.clear();  // noise without a line end
            return;
        }
        std::string raw = m_input.substr(0, end);
        m_input.erase(0, end + 1);
        // Keep printable ASCII only, as the shell's line editor does; honour backspace.
        std::string line;
        for (const char c : raw) {
            const auto u = static_cast<unsigned char>(c);
            if ((c == '\b' || u == 0x7F) && !line.empty()) line.pop_back();
            if (u >= 0x20 && u < 0x7F) line.push_back(c);
        }
        const auto b = line.find_first_not_of(' ');
        line = b == std::string::npos ? std::string() : line.substr(b, line.find_last_not_of(' ') - b + 1);
        if (!line.empty()) {
            ++m_commands;
            if (m_opt.dropAfter >= 0 && m_commands > m_opt.dropAfter) {
                m_hangup = true;
                m_opt.dropAfter = -1;  // one hang-up per run
                m_input.clear();
                return;
            }
        }
        if (m_echo) emitText(line + "\r\n");
        if (line.empty()) {
            prompt();
            continue;
        }
        execute(line, now);
    }
}

bool SimRobot::limitError(const std::string& who, const Joints& target) {
    for (size_t i = 0; i < kAxes; ++i) {
        const AxisConfig& a = m_profile.axes[i];
        if (target[i] > a.maxDeg || target[i] < a.minDeg) {
            const bool above = target[i] > a.maxDeg;
            emitText(who + "Joint limit exceeded (axis " + std::to_string(i + 1) + ": " + fmt3(target[i]) +
                     (above ? " > " : " < ") + fmt3(above ? a.maxDeg : a.minDeg) + ")\r\n");
            return true;
        }
    }
    return false;
}

void SimRobot::startMove(const Joints& target, double now) {
    m_from = m_pos;
    m_to = target;
    const double f = m_speed / 100.0;
    double t = 0;
    for (size_t i = 0; i < kAxes; ++i) {
        t = std::max(t, std::abs(m_to[i] - m_from[i]) / (m_profile.axes[i].maxSpeedDegS * f));
    }
    // The profile's settle time too, as moveSeconds() predicts it: on the simulator the predicted time of a
    // transfer is the time it takes.
    m_t0 = now;
    m_tArrive = now + t * m_opt.timeScale;
    m_t1 = m_tArrive + m_profile.moveOverheadS * m_opt.timeScale;
    m_moving = true;
}

void SimRobot::motion(const ParsedCommand& pc, const Joints& target, double now) {
    const std::string who = pc.name + ": ";
    ++m_motionCommands;
    if (m_opt.powerOffAfter >= 0 && m_motionCommands > m_opt.powerOffAfter) m_power = false;
    if (!m_power) {
        emitText("Process 1: exception raised (code = 'Arm power is OFF')\r\n");
    } else if (m_limp) {
        emitText(who + "Servos are off (limp)\r\n");
    } else if (!m_homed && pc.name != "home") {
        emitText(who + "Robot is not homed\r\n");
    } else if (m_motionCommands == m_opt.failCommand) {
        emitText(who + "Servo error on axis 2 (simulated fault)\r\n");
    } else if (!limitError(who, target)) {
        std::string logged = pc.name == "ma" ? formatMa(target) : pc.name;
        if (pc.name != "ma") {
            for (const std::string& arg : pc.args) logged += " " + arg;
        }
        m_executed.push_back(logged);
        if (onExecuted) onExecuted(m_executed.back());
        if (pc.name == "home") m_homed = true;
        if (m_online) {
            if (m_moving) {
                m_queue.push_back(target);
            } else {
                startMove(target, now);
            }
            prompt();
        } else {
            startMove(target, now);
            m_busy = true;
        }
        // A stall: the arm gets there late, so the prompt does too (the host's timeout fires first).
        if (m_motionCommands == m_opt.slowCommand && m_moving && !m_online)
            m_t1 += std::max(0.0, m_opt.slowSeconds);
        return;
    }
    prompt();
}

void SimRobot::execute(const std::string& line, double now) {
    const ParsedCommand pc = parseCommandLine(line);
    if (pc.ok() && !pc.spec) {  // only separators (", ,"): an empty command
        prompt();
        return;
    }
    if (!pc.ok()) {
        emitText(pc.error + "\r\n");
        prompt();
        return;
    }
    const std::string& n = pc.name;
    if (pc.spec->motion) {
        // Motion targets are relative to where the arm will be when this move starts.
        Joints base = m_online && !m_queue.empty() ? m_queue.back() : (m_online && m_moving ? m_to : m_pos);
        Joints target = base;
        if (n == "ma") {
            for (size_t i = 0; i < kAxes; ++i) target[i] = pc.numbers[i];
        } else if (n == "joint" || n == "jointto") {
            const auto ax = static_cast<size_t>(pc.numbers[0]) - 1;
            target[ax] = n == "joint" ? base[ax] + pc.numbers[1] : pc.numbers[1];
        } else if (n == "ready") {
            target = m_profile.readyDeg;
        } else if (n == "home") {
            target = m_profile.homeDeg;
        }
        motion(pc, target, now);
        return;
    }
    auto logIt = [&] {
        m_executed.push_back(line);
        if (onExecuted) onExecuted(line);
    };
    if (n == "speed") {
        if (pc.numbers.empty()) {
            emitText("speed: " + std::to_string(m_speed) + "\r\n");
        } else if (pc.numbers[0] != std::floor(pc.numbers[0]) || pc.numbers[0] < 1 || pc.numbers[0] > 100) {
            emitText("speed: Invalid speed '" + pc.args[0] + "'\r\n");
        } else {
            m_speed = static_cast<int>(pc.numbers[0]);
            logIt();
        }
    } else if (n == "w") {
        emitText(formatJoints(position(now)) + "\r\n");
    } else if (n == "status") {
        emitText(std::string("POWER ") + (m_power ? "ON" : "OFF") + "\r\nHOMED " + (m_homed ? "Y" : "N") +
                 "\r\nSPEED " + std::to_string(m_speed) + "\r\nMOVING " + (m_moving ? "Y" : "N") + "\r\n");
    } else if (n == "limp" || n == "nolimp") {
        m_limp = n == "limp";
        if (m_limp) {
            m_pos = position(now);
            m_moving = false;
            m_queue.clear();
        }
        logIt();
    } else if (n == "halt" || n == "abort") {
        m_pos = position(now);
        m_moving = false;
        m_queue.clear();
        emitText("halted\r\n");
        logIt();
    } else if (n == "finish") {
        logIt();
        if (m_moving || !m_queue.empty()) {
            m_busy = true;
            m_finishing = true;
            return;
        }
    } else if (n == "online") {
        m_online = pc.args[0] == "on";
        logIt();
    } else if (n == "echo") {
        m_echo = pc.args[0] == "on";
        logIt();
    }
    prompt();
}

}  // namespace hppm::robot
