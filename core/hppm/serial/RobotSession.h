#pragma once
// One robot connection and its transfers: owns the transport, the RobotLink on it and the Sender on the link,
// and reports what a view or a command needs as signals (connected / disconnected, the robot's pose and
// status, a transfer started / paused / resumed / halted / finished with its last acknowledged waypoint,
// progress, errors). The studio's robot dock, `hppm send` and `hppm serial-soak` all drive one of these.
//
// Safety stays where it was: the Sender refuses a path outside the joint limits or above the speed cap;
// manualCommand() refuses a typed move or speed that would break them; nothing moves the arm unless the
// caller asks (start(), manualCommand()): the session never starts a transfer on its own. The transport is
// kept after a close (the simulated arm keeps its pose, and the Sender its memory of an unacknowledged move),
// so reopen() and a resume from lastAcked() + 1 continue the same conversation.
//
// QtCore only. Everything happens on the thread that owns the session.

#include <QObject>
#include <QStringList>
#include <memory>
#include <optional>

#include "hppm/robot/JointPath.h"
#include "hppm/robot/RobotProfile.h"
#include "hppm/serial/Sender.h"

namespace hppm::robot {

class RobotLink;
class SimTransport;
class Transport;

class RobotSession : public QObject {
    Q_OBJECT
public:
    enum class Connection { Closed, Opening, Open };
    Q_ENUM(Connection)

    /// Timeout of the state queries (`w`, `status`), milliseconds.
    static constexpr int kStateTimeoutMs = 3000;
    /// Timeout of a manual motion command: the slowest axis a full turn at 1 %, milliseconds.
    static constexpr int kManualMotionTimeoutMs = 600000;

    explicit RobotSession(RobotProfile profile, QObject* parent = nullptr);
    ~RobotSession() override;

    /// Replaces the profile: closes the line (disconnected() at once) and drops the transport, link and
    /// sender, so every later transfer is checked against the new profile (the next open starts afresh).
    void setProfile(const RobotProfile& p);
    const RobotProfile& profile() const { return m_profile; }

    /// Takes `transport` (replacing the one held, which must be closed) and opens it: connected() or
    /// connectFailed() follows. Ignored while a line is opening or open.
    void open(std::unique_ptr<Transport> transport);
    /// Opens the transport held again (after a close or a hang-up). False when there is none or the line is
    /// not closed.
    bool reopen();
    /// Halts a transfer in progress, then closes the line (disconnected("") follows when it was open).
    void close();
    /// Drops the transport held (the line must be closed): the next open() brings a new one.
    void releaseTransport();

    Connection connection() const { return m_connection; }
    bool isConnected() const { return m_connection == Connection::Open; }
    /// The transport held (open or not), or nullptr.
    Transport* transport() const { return m_transport.get(); }
    /// The transport when it is the in-process simulator, else nullptr.
    SimTransport* simulator() const;
    Sender* sender() const { return m_sender.get(); }

    /// Starts a transfer of `path` from waypoint `from` (a resume: lastAcked() + 1). `approach` allows an
    /// unplanned first move (see Sender::start). Only an explicit user action calls this. False (and
    /// errorOccurred) when not connected or a transfer is in progress; the Sender's own checks then report
    /// through transferFinished().
    bool start(const PreparedPath& path, int from = 0, bool approach = false);
    /// Stops after the waypoint now moving is acknowledged (transferPaused follows).
    void pause();
    void resume();
    /// Ctrl-Z at once: ends a transfer in progress (transferHalted, transferFinished), else halts the arm.
    void halt();
    Sender::State transferState() const { return m_sender ? m_sender->state() : Sender::State::Idle; }
    bool transferActive() const {
        return transferState() == Sender::State::Running || transferState() == Sender::State::Paused;
    }
    /// How the last transfer ended: NothingSent when no motion command went out (a refusal, a silent line).
    Sender::Outcome transferOutcome() const { return m_sender ? m_sender->outcome() : Sender::Outcome::None; }
    /// The last waypoint the robot acknowledged in the last transfer (-1 = none).
    int lastAcked() const { return m_sender ? m_sender->lastAcked() : -1; }
    /// The path of the last transfer started.
    const PreparedPath* transferPath() const { return m_sender ? &m_sender->path() : nullptr; }
    QStringList transferLog() const { return m_sender ? m_sender->transferLog() : QStringList(); }

    /// Reads the pose and the status (`w`, `status`): poseChanged() and statusRead() follow.
    void queryState();
    /// Reads the pose (`w`): poseChanged() follows.
    void readPose();
    /// Reads the pose for a decision that needs it fresh (is the arm where a transfer starts?): freshPose()
    /// answers this read only, not one queued before it. False when not connected or one is pending.
    bool readFreshPose();
    bool freshPosePending() const { return m_freshPending; }
    /// The pose last read by `w` on this session.
    const std::optional<Joints>& lastPose() const { return m_lastPose; }

    /// Sends one typed command line; returns "" when it was queued, else why not (not connected, a transfer
    /// is running, or "not sent: ..." for a move outside the joint limits or a speed above the cap).
    QString manualCommand(const QString& line);
    /// Why `line` must not be sent ("" = it may): a speed above the cap, a move outside the joint limits,
    /// or a relative move while the pose is unknown.
    QString refuseManual(const QString& line) const;

signals:
    void connected(const QString& name);
    /// The line closed: `reason` is empty for close(), else the hang-up or error.
    void disconnected(const QString& reason);
    void connectFailed(const QString& message);
    /// Every line that went out or came in (RobotLink::traffic).
    void traffic(const QString& kind, const QString& text);
    /// Every command that completed (RobotLink::commandFinished), the Sender's included.
    void commandFinished(const QString& line, const QStringList& reply, const QString& error);
    /// The arm's pose: `measured` = read by `w`, else the waypoint it just acknowledged.
    void poseChanged(const hppm::robot::Joints& joints, bool measured);
    /// The reply to `status`.
    void statusRead(const QStringList& reply);
    /// The answer to readFreshPose(): `error` is empty when `at` was read.
    void freshPose(const hppm::robot::Joints& at, const QString& error);

    void transferStarted(int from, int total);
    /// What the user must know as a transfer starts (Sender::notice): an approach move and its target, a
    /// waypoint found reached before the stop and not sent again.
    void transferNotice(const QString& text);
    /// After every acknowledged waypoint: 1-based count, elapsed and predicted remaining seconds.
    void progress(int acked, int total, double elapsedS, double remainingS);
    void transferPaused(int lastAcked);
    void transferResumed(int lastAcked);
    void transferHalted(int lastAcked);
    /// The transfer ended (also after a halt or a refusal); resume from lastAcked + 1.
    void transferFinished(bool ok, const QString& message, int lastAcked);
    /// Something the user must see: a connection failure, a lost line, a transfer that stopped, a refusal.
    void errorOccurred(const QString& message);

private:
    void attach(std::unique_ptr<Transport> transport);
    void detach();
    void onOpened();
    void onFailed(const QString& message);
    void onClosed(const QString& reason);
    void onSenderState(Sender::State state);
    void onSenderProgress(int acked, int total, double elapsedS, double remainingS);
    void onSenderFinished(bool ok, const QString& message, int lastAcked);
    void onCommandFinished(const QString& line, const QStringList& reply, const QString& error);

    RobotProfile m_profile;
    // Declared in this order so that the sender goes first, then the link, then the transport they use.
    std::unique_ptr<Transport> m_transport;
    std::unique_ptr<RobotLink> m_link;
    std::unique_ptr<Sender> m_sender;
    Connection m_connection = Connection::Closed;
    Sender::State m_senderState = Sender::State::Idle;
    std::optional<Joints> m_lastPose;
    bool m_freshPending = false;
    int m_freshSkip = 0;  // replies to `w` queued before the fresh read
};

}  // namespace hppm::robot
