#pragma once
// Sends a prepared path over a RobotLink: `echo on`, `status` (power and homing), `speed`, `w` (is the arm
// where the path starts?), then one `ma` per waypoint, each acknowledged by its prompt within a timeout
// from the predicted move time. Stops at the first error, timeout or disconnect and reports the last
// acknowledged waypoint; start(path, last + 1) resumes. A resume does not send again a move whose prompt was
// lost when `w` shows the arm reached it. Keeps a timestamped transfer log.

#include <QElapsedTimer>
#include <QObject>
#include <QStringList>

#include "hppm/robot/JointPath.h"
#include "hppm/serial/RobotLink.h"

namespace hppm::robot {

class Sender : public QObject {
    Q_OBJECT
public:
    enum class State { Idle, Running, Paused, Done, Failed, Aborted };
    Q_ENUM(State)
    /// How the last transfer ended, for exit codes: NothingSent = it ended before a motion command went out
    /// (a check refused it: limits, speed cap, power, homing, the arm's pose; or the line failed during the
    /// set-up: no answer, a hang-up), so the arm did not move; Stopped = it ended after moves went out.
    enum class Outcome { None, Done, NothingSent, Stopped, Aborted };
    Q_ENUM(Outcome)

    Sender(RobotLink* link, RobotProfile profile, QObject* parent = nullptr);

    /// Sends waypoints from..N-1 (`from` = 0: the whole path). Without `approach` the arm must already be
    /// at the path's start (or, when resuming, on the move from waypoint from-1 to from). `approach` allows
    /// one unplanned joint move from wherever the arm is to that pose first: to waypoint 0, or, resuming, to
    /// waypoint from-1, the last acknowledged (never straight to waypoint from, which would skip the
    /// verified move from-1 -> from); notice() says so. Only an explicit user action calls this.
    void start(const PreparedPath& path, int from = 0, bool approach = false);
    /// Stops after the waypoint now moving is acknowledged; resume() continues.
    void pause();
    void resume();
    /// Halts the arm at once (Ctrl-Z) and ends the transfer.
    void abort();

    State state() const { return m_state; }
    Outcome outcome() const { return m_outcome; }
    /// Whether the transfer now running (or the last one) sent a motion command.
    bool motionSent() const { return m_motionSent; }
    /// Index of the last waypoint the robot acknowledged, -1 = none.
    int lastAcked() const { return m_lastAcked; }
    int total() const { return static_cast<int>(m_path.waypoints.size()); }
    const PreparedPath& path() const { return m_path; }
    /// "hh:mm:ss.zzz kind text" per line: everything sent and received plus the outcome.
    const QStringList& transferLog() const { return m_log; }

signals:
    /// After every acknowledged waypoint: 1-based count, elapsed and predicted remaining seconds.
    void progress(int acked, int total, double elapsedS, double remainingS);
    void stateChanged(hppm::robot::Sender::State state);
    /// The transfer ended; `lastAcked` is the waypoint to resume after.
    void finished(bool ok, const QString& message, int lastAcked);
    /// Something the user must know about the transfer as it starts (also in the log): an approach move and
    /// where it goes, a waypoint found reached before the stop and not sent again.
    void notice(const QString& text);

private:
    enum class Step { None, Echo, Status, Speed, Where, Move, Final };
    void onFinished(const QString& line, const QStringList& reply, const QString& error);
    // The steps of onFinished, one per command answered; t is the command timeout in ms.
    void onWhere(const QStringList& reply, int t);  // the arm's pose: check the start, approach, then move
    bool reachedBeforeTheStop(const Joints& at, int t);  // resume: the lost prompt's move did run (counted)
    void onMoveAcknowledged(int t);
    void onFinal(const QStringList& reply);
    static bool parseReplyJoints(const QStringList& reply, Joints& at);
    void sendMove(int k);
    void issue(const QString& line, int timeoutMs, bool echo = true);
    void fail(const QString& message);
    void say(const QString& text);
    /// The failure of a set-up command (`echo on` ... `w`) in words: a silent line says so.
    QString setupFailure(const QString& line, const QString& error) const;
    void rememberInFlight();
    void succeed(const QString& message);
    void setState(State s);
    void note(const QString& kind, const QString& text);

    RobotLink* m_link;
    RobotProfile m_profile;
    PreparedPath m_path;
    State m_state = State::Idle;
    Step m_step = Step::None;
    int m_from = 0;
    int m_next = 0;
    int m_lastAcked = -1;
    int m_firstMove = 0;  // the first waypoint this attempt sends (from, or from-1 for a resume's approach)
    bool m_approach = false;
    bool m_motionSent = false;
    Outcome m_outcome = Outcome::None;
    bool m_pauseRequested = false;
    double m_firstMoveS = 0;
    // The move that was outstanding when the last transfer stopped (-1 = none) and the pose the arm was at
    // before it. A resume that finds the arm at waypoint `from`, having moved to get there, knows the robot
    // executed that move and only the prompt was lost (a timeout, a cut line): it is not sent again. For
    // from > 0 the pose before is waypoint from-1; for from = 0 only this memory has it.
    int m_inFlight = -1;
    Joints m_inFlightFrom{};
    Joints m_attemptStart{};  // the pose `w` reported before the first move of this transfer
    QElapsedTimer m_elapsed;
    QStringList m_log;
    QString m_expect;  // the command line whose completion the sender waits for
};

}  // namespace hppm::robot
