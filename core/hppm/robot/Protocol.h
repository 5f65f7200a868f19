#pragma once
// The project's CataLyst-5 serial protocol (docs/robot.md, reference catalyst5-protocol.md) as a pure codec:
// one command table shared by the host and the simulator, command lines -> bytes, bytes -> events.
// Plain C++, no I/O, no clock.

#include <string>
#include <string_view>
#include <vector>

#include "hppm/robot/RobotProfile.h"

namespace hppm::robot {

constexpr char kHaltByte = 0x1A;  // Ctrl-Z: halt at once, ahead of anything queued
constexpr std::string_view kPrompt = "$ ";
constexpr std::size_t kMaxLine = 256;  // longer lines are line noise and are dropped

enum class ArgKind { Number, Axis, OnOff };

/// One command of the robot's shell.
struct CommandSpec {
    std::string_view name;
    int minArgs;
    int maxArgs;
    ArgKind kind;  // what the arguments are (Axis: first argument is an axis 1..5, the rest numbers)
    bool motion;   // moves the arm (needs power, servos, homing; counts for --fail-command)
    std::string_view help;
};

/// Every command, in the order the help lists them.
const std::vector<CommandSpec>& commandTable();
/// The spec of a command name (exact, lower case), or nullptr.
const CommandSpec* findCommand(std::string_view name);

struct ParsedCommand {
    const CommandSpec* spec = nullptr;
    std::string name;
    std::vector<std::string> args;
    std::vector<double> numbers;  // the numeric arguments (Axis: the axis first), when kind is not OnOff
    std::string error;            // the robot's error line ("joint: Invalid axis '7'") when not ok
    bool ok() const { return error.empty(); }
};

/// Splits and checks one command line against the table (argument count, numbers, axis range).
ParsedCommand parseCommandLine(std::string_view line);

/// The bytes the host sends for a command line (line + CR). Throws std::invalid_argument for lines with
/// control characters or longer than kMaxLine, which would desynchronise the robot's shell.
std::string encodeCommand(std::string_view line);

/// "ma j1 j2 j3 j4 j5" with three decimals (degrees).
std::string formatMa(const Joints& j);
/// "JOINTS +000.000 +090.000 ..." (the reply of `w`).
std::string formatJoints(const Joints& j);
/// Parses a JOINTS line; false when it is not one.
bool parseJointsLine(std::string_view line, Joints& out);

/// What the host decoder sees in the robot's output.
struct Event {
    enum class Kind { Echo, Reply, Error, Prompt, Noise };
    Kind kind;
    std::string text;  // the line (without CR/LF); for Noise a description
    bool operator==(const Event&) const = default;
};
const char* eventKindName(Event::Kind k);

/// Host side: bytes in, events out. Line noise (control and 8-bit bytes, ACK 0x06) is dropped, over-long
/// lines are discarded, and `$ ` at the start of a line is the prompt. When a command is pending, the line
/// equal to it is its echo and lines that report an error for it are Error events.
class LineDecoder {
public:
    /// Feeds bytes; appends the events they complete.
    void feed(std::string_view bytes, std::vector<Event>& out);
    /// The command line now outstanding (for echo and error classification); "" = none.
    void setPending(std::string_view commandLine);
    void reset();
    long droppedBytes() const { return m_dropped; }

private:
    void endLine(std::vector<Event>& out);
    std::string m_line;
    std::string m_pending;
    std::string m_pendingName;
    bool m_overflow = false;
    long m_dropped = 0;
};

/// True for a robot line that reports a failure of command `name` (or a general failure).
bool isErrorLine(std::string_view line, std::string_view name, bool hasArgs);

/// One command/response exchange on top of the decoder's events: the command is complete when the
/// prompt comes back after its echo (prompts before the echo are stale and ignored).
class Exchange {
public:
    enum class State { Idle, WaitEcho, WaitPrompt, Done, Failed };
    /// Starts waiting for `line`; `echo` = the robot echoes input (prompts before the echo are stale).
    void begin(std::string_view line, bool echo = true);
    /// Consumes one event; returns true when the exchange just ended (Done or Failed).
    bool onEvent(const Event& e);
    State state() const { return m_state; }
    const std::string& line() const { return m_line; }
    const std::vector<std::string>& reply() const { return m_reply; }
    const std::string& error() const { return m_error; }
    void clear() { *this = Exchange{}; }

private:
    State m_state = State::Idle;
    std::string m_line;
    std::vector<std::string> m_reply;
    std::string m_error;
};

}  // namespace hppm::robot
