#include "hppm/serial/RobotSession.h"

#include <utility>

#include "hppm/robot/Protocol.h"
#include "hppm/serial/RobotLink.h"
#include "hppm/serial/SimTransport.h"
#include "hppm/serial/Transport.h"

namespace hppm::robot {

namespace {
bool jointsOf(const QStringList& reply, Joints& at) {
    bool parsed = false;
    for (const QString& r : reply) parsed = parseJointsLine(r.toStdString(), at) || parsed;
    return parsed;
}
}  // namespace

RobotSession::RobotSession(RobotProfile profile, QObject* parent)
    : QObject(parent), m_profile(std::move(profile)) {}

RobotSession::~RobotSession() {
    // Nothing of ours may answer the transport's last signals while the members go.
    if (m_transport) m_transport->disconnect(this);
    m_sender.reset();
    m_link.reset();
    m_transport.reset();
}

void RobotSession::setProfile(const RobotProfile& p) {
    close();
    // A serial port closes asynchronously: the line is given up now, so that no sender with the old profile
    // (its limits, its speed cap) is left to be reopened. The transport's late closed() no longer reaches us.
    if (m_connection != Connection::Closed) {
        m_connection = Connection::Closed;
        m_freshPending = false;
        emit disconnected(QString());
    }
    detach();
    m_profile = p;
}

SimTransport* RobotSession::simulator() const {
    return qobject_cast<SimTransport*>(m_transport.get());
}

void RobotSession::attach(std::unique_ptr<Transport> transport) {
    detach();
    m_transport = std::move(transport);
    // The link first: it sees a hang-up before we do, so the transfer's failure is reported before
    // disconnected().
    m_link = std::make_unique<RobotLink>(m_transport.get());
    m_sender = std::make_unique<Sender>(m_link.get(), m_profile);
    m_senderState = Sender::State::Idle;
    connect(m_transport.get(), &Transport::opened, this, &RobotSession::onOpened);
    connect(m_transport.get(), &Transport::failed, this, &RobotSession::onFailed);
    connect(m_transport.get(), &Transport::closed, this, &RobotSession::onClosed);
    connect(m_link.get(), &RobotLink::traffic, this, &RobotSession::traffic);
    connect(m_link.get(), &RobotLink::commandFinished, this, &RobotSession::onCommandFinished);
    connect(m_sender.get(), &Sender::stateChanged, this, &RobotSession::onSenderState);
    connect(m_sender.get(), &Sender::progress, this, &RobotSession::onSenderProgress);
    connect(m_sender.get(), &Sender::finished, this, &RobotSession::onSenderFinished);
    connect(m_sender.get(), &Sender::notice, this, &RobotSession::transferNotice);
}

void RobotSession::detach() {
    if (!m_transport) return;
    // The caller may be inside one of their signals: they go once control is back in the event loop.
    m_transport->disconnect(this);
    m_link->disconnect(this);
    m_sender->disconnect(this);
    m_sender.release()->deleteLater();
    m_link.release()->deleteLater();
    m_transport.release()->deleteLater();
    m_lastPose.reset();
}

void RobotSession::releaseTransport() {
    if (m_connection != Connection::Closed) return;
    detach();
}

void RobotSession::open(std::unique_ptr<Transport> transport) {
    if (m_connection != Connection::Closed || !transport) return;
    attach(std::move(transport));
    reopen();
}

bool RobotSession::reopen() {
    if (m_connection != Connection::Closed || !m_transport) return false;
    m_connection = Connection::Opening;
    m_transport->open();  // may answer at once (the simulator)
    return true;
}

void RobotSession::close() {
    if (m_connection == Connection::Closed) return;
    if (transferActive()) m_sender->abort();
    if (m_transport->isOpen()) {
        m_transport->close();  // onClosed() follows
        return;
    }
    // Still opening: give up on it; a late opened() is answered by closing again.
    m_connection = Connection::Closed;
    m_freshPending = false;
    emit disconnected(QString());
}

void RobotSession::onOpened() {
    if (m_connection != Connection::Opening) {
        m_transport->close();  // the open was given up meanwhile
        return;
    }
    m_connection = Connection::Open;
    emit connected(m_transport->name());
}

void RobotSession::onFailed(const QString& message) {
    if (m_connection == Connection::Closed) return;
    m_connection = Connection::Closed;
    emit connectFailed(message);
    emit errorOccurred(QStringLiteral("cannot connect: ") + message);
}

void RobotSession::onClosed(const QString& reason) {
    if (m_connection == Connection::Closed) return;
    m_connection = Connection::Closed;
    m_freshPending = false;
    emit disconnected(reason);
    if (!reason.isEmpty()) emit errorOccurred(QStringLiteral("disconnected: ") + reason);
}

bool RobotSession::start(const PreparedPath& path, int from, bool approach) {
    if (!isConnected()) {
        emit errorOccurred(QStringLiteral("not connected: nothing was sent"));
        return false;
    }
    if (transferActive()) {
        emit errorOccurred(QStringLiteral("a transfer is in progress: nothing else was sent"));
        return false;
    }
    m_sender->start(path, from, approach);
    return true;
}

void RobotSession::pause() {
    if (m_sender) m_sender->pause();
}

void RobotSession::resume() {
    if (m_sender) m_sender->resume();
}

void RobotSession::halt() {
    if (!m_link || m_connection == Connection::Closed) return;
    if (transferActive()) {
        m_sender->abort();  // halts and ends the transfer
    } else {
        m_link->halt();
    }
}

void RobotSession::onSenderState(Sender::State state) {
    const Sender::State before = std::exchange(m_senderState, state);
    const int last = m_sender->lastAcked();
    switch (state) {
        case Sender::State::Running:
            if (before == Sender::State::Paused) {
                emit transferResumed(last);
            } else {
                emit transferStarted(last + 1, m_sender->total());
            }
            return;
        case Sender::State::Paused:
            emit transferPaused(last);
            return;
        case Sender::State::Aborted:
            emit transferHalted(last);
            return;
        case Sender::State::Idle:
        case Sender::State::Done:
        case Sender::State::Failed:
            return;  // transferFinished() says it
    }
}

void RobotSession::onSenderProgress(int acked, int total, double elapsedS, double remainingS) {
    emit progress(acked, total, elapsedS, remainingS);
    // The arm stands at the waypoint it just acknowledged: that is its live pose between reads.
    const auto& wp = m_sender->path().waypoints;
    if (acked > 0 && acked <= static_cast<int>(wp.size()))
        emit poseChanged(wp[static_cast<size_t>(acked - 1)], false);
}

void RobotSession::onSenderFinished(bool ok, const QString& message, int lastAcked) {
    emit transferFinished(ok, message, lastAcked);
    if (!ok && m_sender->state() == Sender::State::Failed) emit errorOccurred(message);
}

void RobotSession::queryState() {
    if (!isConnected()) return;
    m_link->command(QStringLiteral("w"), kStateTimeoutMs);
    m_link->command(QStringLiteral("status"), kStateTimeoutMs);
}

void RobotSession::readPose() {
    if (isConnected()) m_link->command(QStringLiteral("w"), kStateTimeoutMs);
}

bool RobotSession::readFreshPose() {
    if (!isConnected() || m_freshPending) return false;
    m_freshPending = true;
    m_freshSkip = m_link->outstanding(QStringLiteral("w"));  // earlier reads answer first: not ours
    m_link->command(QStringLiteral("w"), kStateTimeoutMs);
    return true;
}

void RobotSession::onCommandFinished(const QString& line, const QStringList& reply, const QString& error) {
    const bool where = line == QLatin1String("w");
    Joints at{};
    const bool parsed = where && error.isEmpty() && jointsOf(reply, at);
    if (parsed) m_lastPose = at;
    const bool fresh = where && m_freshPending && m_freshSkip-- <= 0;
    if (fresh) m_freshPending = false;
    emit commandFinished(line, reply, error);
    if (parsed) emit poseChanged(at, true);
    if (line == QLatin1String("status") && error.isEmpty()) emit statusRead(reply);
    if (fresh) {
        emit freshPose(at, !error.isEmpty() ? error
                           : parsed         ? QString()
                                            : QStringLiteral("no JOINTS line in the reply to 'w'"));
    }
}

QString RobotSession::refuseManual(const QString& line) const {
    const ParsedCommand pc = parseCommandLine(line.toStdString());
    if (!pc.ok() || !pc.spec) return {};  // the robot answers those with its own error
    if (pc.name == "speed" && !pc.numbers.empty() && pc.numbers[0] > m_profile.speedCapPct) {
        return QStringLiteral("speed %1 is above the profile's cap of %2 %")
            .arg(pc.numbers[0])
            .arg(m_profile.speedCapPct);
    }
    if (pc.name != "ma" && pc.name != "joint" && pc.name != "jointto") return {};
    Joints target{};
    if (pc.name == "ma") {
        for (size_t i = 0; i < kAxes; ++i) target[i] = pc.numbers[i];
    } else {
        if (!m_lastPose) return QStringLiteral("the current pose is unknown: press Read pose first");
        target = *m_lastPose;
        const auto ax = static_cast<size_t>(pc.numbers[0]) - 1;
        target[ax] = pc.name == "joint" ? target[ax] + pc.numbers[1] : pc.numbers[1];
    }
    if (const auto v = checkLimits(m_profile, {target})) {
        return QStringLiteral("outside the profile's joint limits: %1")
            .arg(QString::fromStdString(v->text(m_profile)));
    }
    return {};
}

QString RobotSession::manualCommand(const QString& line) {
    if (!isConnected()) return QStringLiteral("not connected");
    if (transferState() == Sender::State::Running)
        return QStringLiteral("a path is being sent; only Halt is available");
    if (const QString why = refuseManual(line); !why.isEmpty()) return QStringLiteral("not sent: ") + why;
    const ParsedCommand pc = parseCommandLine(line.toStdString());
    const bool motion = pc.spec && pc.spec->motion;
    m_link->command(line, motion ? kManualMotionTimeoutMs : kStateTimeoutMs);
    if (motion) queryState();
    return {};
}

}  // namespace hppm::robot
