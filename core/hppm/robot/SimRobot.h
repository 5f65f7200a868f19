#pragma once
// A virtual CataLyst-5 controller: the CROS shell of the project's protocol, with motion that takes time,
// joint limits, and fault injection for tests. Pure engine: bytes and the current time (seconds) in, bytes
// out; the pty server and the in-process transport drive it. Uses the codec's command table.

#include <deque>
#include <functional>
#include <random>
#include <string>
#include <vector>

#include "hppm/robot/Protocol.h"
#include "hppm/robot/RobotProfile.h"

namespace hppm::robot {

struct SimOptions {
    double timeScale = 1.0;  // multiplies every motion time (0.01 = 100x faster than the real arm)
    int dropAfter = -1;      // hang up when command N+1 arrives (it is not executed); -1 = never
    double garbageRate = 0;  // probability of a noise byte before each output byte (0..1)
    int failCommand = -1;    // the K-th motion command (1-based) is answered with an error; -1 = never
    int powerOffAfter = -1;  // arm power goes off after N motion commands; -1 = never
    int slowCommand =
        -1;  // the K-th motion command (1-based, online off) takes slowSeconds longer; -1 = never
    double slowSeconds = 0;  // extra time of the slow command, seconds (not scaled by timeScale)
    bool homed = true;       // start homed (false: motion other than `home` is refused until homed)
    unsigned seed = 1;       // noise generator seed
};

class SimRobot {
public:
    SimRobot(RobotProfile profile, SimOptions options);

    /// The start-up banner and first prompt.
    std::string banner() const;
    /// Bytes from the host at time `now` (seconds, monotonic). Ctrl-Z halts at once, even mid-motion.
    void feed(std::string_view bytes, double now);
    /// Advances motion to `now`; completes commands whose motion ended.
    void tick(double now);
    /// Output produced since the last call (echo, replies, prompts, noise).
    std::string takeOutput();

    /// True once a --drop-after hang-up is due (the server closes the line); clearHangup() re-arms nothing.
    bool hangupRequested() const { return m_hangup; }
    void clearHangup() { m_hangup = false; }
    /// Drops the type-ahead (the line was cut).
    void clearInput() { m_input.clear(); }

    /// Every command executed (accepted and started), in order, as received.
    const std::vector<std::string>& executed() const { return m_executed; }
    /// Called with each executed command (for a log file).
    std::function<void(const std::string&)> onExecuted;

    Joints position(double now) const;
    bool moving() const { return m_moving; }
    bool busy() const { return m_busy; }
    bool powered() const { return m_power; }
    bool homed() const { return m_homed; }
    int speed() const { return m_speed; }
    void setPower(bool on) { m_power = on; }
    /// Puts the arm at a pose at once (tests and "start at" set-ups); not a command, not logged.
    void place(const Joints& j);
    const RobotProfile& profile() const { return m_profile; }

    /// The fault settings now in force (dropAfter reads -1 once its hang-up fired).
    const SimOptions& options() const { return m_opt; }
    /// Re-arms or clears faults between transfers (the serial soak); the noise generator keeps its state.
    /// Counts below stay cumulative, so arm a fault at commandCount() / motionCount() + n.
    void setOptions(const SimOptions& options) { m_opt = options; }
    /// Non-empty command lines received so far (what dropAfter counts).
    int commandCount() const { return m_commands; }
    /// Motion commands received so far (what failCommand, powerOffAfter and slowCommand count).
    int motionCount() const { return m_motionCommands; }

private:
    void emitText(std::string_view s);
    void processInput(double now);
    void execute(const std::string& line, double now);
    void motion(const ParsedCommand& pc, const Joints& target, double now);
    void startMove(const Joints& target, double now);
    void halt(double now);
    bool limitError(const std::string& who, const Joints& target);
    void prompt() { emitText(kPrompt); }

    RobotProfile m_profile;
    SimOptions m_opt;
    std::mt19937 m_rng;
    std::string m_out;
    std::string m_input;
    bool m_lastWasCr = false;
    bool m_hangup = false;
    int m_commands = 0;
    int m_motionCommands = 0;
    std::vector<std::string> m_executed;

    Joints m_pos{};
    Joints m_from{};
    Joints m_to{};
    double m_t0 = 0, m_tArrive = 0, m_t1 = 0;  // motion from t0 to tArrive, then the settle time to t1
    bool m_moving = false;
    bool m_busy = false;       // a blocking command is running: the prompt returns when it ends
    bool m_finishing = false;  // `finish` waits for the online queue
    std::deque<Joints> m_queue;
    bool m_online = false;
    bool m_echo = true;
    bool m_power = true;
    bool m_limp = false;
    bool m_homed = true;
    int m_speed = 20;
};

}  // namespace hppm::robot
