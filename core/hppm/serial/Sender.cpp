#include "hppm/serial/Sender.h"

#include <QDateTime>
#include <cmath>
#include <utility>

namespace hppm::robot {

Sender::Sender(RobotLink* link, RobotProfile profile, QObject* parent)
    : QObject(parent), m_link(link), m_profile(std::move(profile)) {
    connect(m_link, &RobotLink::commandFinished, this, &Sender::onFinished);
    connect(m_link, &RobotLink::traffic, this, [this](const QString& kind, const QString& text) {
        if (m_state == State::Running || m_state == State::Paused) note(kind, text);
    });
}

void Sender::note(const QString& kind, const QString& text) {
    m_log << QDateTime::currentDateTimeUtc().toString(QStringLiteral("hh:mm:ss.zzz ")) + kind +
                 QLatin1Char(' ') + text;
}

void Sender::setState(State s) {
    if (m_state == s) return;
    m_state = s;
    emit stateChanged(s);
}

void Sender::start(const PreparedPath& path, int from, bool approach) {
    if (m_state == State::Running || m_state == State::Paused) return;
    if (path.waypoints != m_path.waypoints) m_inFlight = -1;  // a different path: nothing to resume
    m_path = path;
    m_from = std::clamp(from, 0, total());
    m_next = m_from;
    m_lastAcked = m_from - 1;
    m_firstMove = m_from;
    m_approach = approach;
    m_pauseRequested = false;
    m_motionSent = false;
    m_outcome = Outcome::None;
    note(QStringLiteral("info"), QStringLiteral("send waypoints %1..%2 of %3 at speed %4 %")
                                     .arg(m_from)
                                     .arg(total() - 1)
                                     .arg(total())
                                     .arg(path.speedPct));
    setState(State::Running);
    m_elapsed.start();
    if (m_from >= total()) {
        succeed(QStringLiteral("nothing to send"));
        return;
    }
    if (path.speedPct < 1 || path.speedPct > m_profile.speedCapPct) {
        fail(QStringLiteral("speed %1 % is above the profile's cap of %2 %")
                 .arg(path.speedPct)
                 .arg(m_profile.speedCapPct));
        return;
    }
    // Last line of defence: nothing outside the limits leaves this class, whoever prepared the path.
    if (const auto v = checkLimits(m_profile, path.waypoints)) {
        fail(QStringLiteral("refused before sending: ") + QString::fromStdString(v->text(m_profile)));
        return;
    }
    const int t = static_cast<int>(m_profile.timeoutMarginS * 1000);
    m_step = Step::Echo;
    issue(QStringLiteral("echo on"), t, false);
}

void Sender::pause() {
    if (m_state == State::Running) m_pauseRequested = true;
}

void Sender::resume() {
    if (m_state != State::Paused) return;
    m_pauseRequested = false;
    note(QStringLiteral("info"), QStringLiteral("resumed after waypoint %1").arg(m_lastAcked));
    setState(State::Running);
    sendMove(m_next);
}

void Sender::abort() {
    if (m_state != State::Running && m_state != State::Paused) return;
    m_link->halt();
    if (m_state == State::Running) rememberInFlight();
    m_step = Step::None;
    m_outcome = Outcome::Aborted;
    note(QStringLiteral("info"),
         QStringLiteral("aborted by the user: halted after waypoint %1 of %2").arg(m_lastAcked).arg(total()));
    setState(State::Aborted);
    emit finished(false,
                  m_lastAcked >= 0 ? QStringLiteral("aborted; last acknowledged waypoint %1").arg(m_lastAcked)
                                   : QStringLiteral("aborted; no waypoint was acknowledged"),
                  m_lastAcked);
}

void Sender::rememberInFlight() {
    // A stop before the first move of a resume (its `echo on` timed out behind a stalled move, say) leaves
    // the earlier unknown move unknown; once all waypoints are acknowledged nothing is.
    if (m_step == Step::Echo || m_step == Step::Status || m_step == Step::Speed || m_step == Step::Where)
        return;
    m_inFlight = -1;
    if (m_step != Step::Move || m_next >= total()) return;
    m_inFlight = m_next;
    m_inFlightFrom =
        m_next == m_firstMove ? m_attemptStart : m_path.waypoints[static_cast<size_t>(m_next - 1)];
}

void Sender::fail(const QString& message) {
    rememberInFlight();
    m_step = Step::None;
    m_outcome = m_motionSent ? Outcome::Stopped : Outcome::NothingSent;
    // "-1" names no waypoint: say what happened instead.
    const QString last = QStringLiteral("last acknowledged waypoint %1 of %2").arg(m_lastAcked).arg(total());
    QString m = message;
    if (!m_motionSent) {
        m += QStringLiteral("; nothing was sent") +
             (m_lastAcked >= 0 ? QStringLiteral("; ") + last : QString());
    } else {
        m += m_lastAcked >= 0 ? QStringLiteral("; ") + last
                              : QStringLiteral("; no waypoint was acknowledged (of %1)").arg(total());
    }
    note(QStringLiteral("fail"), m);
    setState(State::Failed);
    emit finished(false, m, m_lastAcked);
}

void Sender::say(const QString& text) {
    note(QStringLiteral("info"), text);
    emit notice(text);
}

QString Sender::setupFailure(const QString& line, const QString& error) const {
    // Nothing at all came back since the line opened: no robot is listening (or not at this baud rate).
    if (m_link->silentSinceOpen() && error.startsWith(QLatin1String("timeout"))) {
        return QStringLiteral(
                   "the robot does not answer on %1: nothing was received in reply to '%2' (is the "
                   "controller "
                   "switched on and its serial cable connected, and is it set to %3 baud, %4%5%6?)")
            .arg(m_link->transport()->name(), line)
            .arg(m_profile.serial.baud)
            .arg(m_profile.serial.dataBits)
            .arg(QChar::fromLatin1(m_profile.serial.parity))
            .arg(m_profile.serial.stopBits);
    }
    return QStringLiteral("'%1': %2").arg(line, error);
}

void Sender::succeed(const QString& message) {
    m_step = Step::None;
    m_outcome = Outcome::Done;
    note(QStringLiteral("done"), message);
    setState(State::Done);
    emit finished(true, message, m_lastAcked);
}

void Sender::issue(const QString& line, int timeoutMs, bool echo) {
    m_expect = line;
    m_link->command(line, timeoutMs, echo);
}

void Sender::sendMove(int k) {
    m_step = Step::Move;
    m_motionSent = true;
    const double predicted =
        k == m_firstMove && m_firstMoveS > 0 ? m_firstMoveS : m_path.moveSeconds[static_cast<size_t>(k)];
    const int timeout =
        static_cast<int>(std::ceil((m_profile.timeoutFactor * predicted + m_profile.timeoutMarginS) * 1000));
    issue(QString::fromStdString(formatMa(m_path.waypoints[static_cast<size_t>(k)])), timeout);
}

void Sender::onFinished(const QString& line, const QStringList& reply, const QString& error) {
    // Commands queued by others on the same link (a state query) finish too: only ours count.
    if (m_state != State::Running || m_step == Step::None || line != m_expect) return;
    m_expect.clear();
    const int t = static_cast<int>(m_profile.timeoutMarginS * 1000);
    if (!error.isEmpty()) {
        if (m_step == Step::Move) {
            fail(QStringLiteral("waypoint %1 (%2): %3").arg(m_next).arg(line, error));
        } else {
            fail(setupFailure(line, error));
        }
        return;
    }
    switch (m_step) {
        case Step::Echo:
            m_step = Step::Status;
            issue(QStringLiteral("status"), t);
            return;
        case Step::Status:
            if (reply.contains(QStringLiteral("POWER OFF"))) return fail(QStringLiteral("arm power is off"));
            if (reply.contains(QStringLiteral("HOMED N")))
                return fail(QStringLiteral("the robot is not homed (Home it first)"));
            m_step = Step::Speed;
            issue(QStringLiteral("speed %1").arg(m_path.speedPct), t);
            return;
        case Step::Speed:
            m_step = Step::Where;
            issue(QStringLiteral("w"), t);
            return;
        case Step::Where:
            return onWhere(reply, t);
        case Step::Move:
            return onMoveAcknowledged(t);
        case Step::Final:
            return onFinal(reply);
        case Step::None:
            return;
    }
}

bool Sender::parseReplyJoints(const QStringList& reply, Joints& at) {
    bool parsed = false;
    for (const QString& r : reply) parsed = parsed || parseJointsLine(r.toStdString(), at);
    return parsed;
}

void Sender::onWhere(const QStringList& reply, int t) {
    Joints at{};
    const bool parsed = parseReplyJoints(reply, at);
    if (!parsed) return fail(QStringLiteral("no JOINTS line in the reply to 'w'"));
    // Where must the arm be? At the start, or (resuming) anywhere on the last unacknowledged move.
    const StartCheck where = checkTransferStart(m_path, m_from, at);
    const double off = where.offDeg;
    m_firstMoveS = moveSeconds(m_profile, at, m_path.waypoints[static_cast<size_t>(m_from)], m_path.speedPct);
    if (!where.atStart() && !m_approach) {
        return fail(QStringLiteral("the arm is %1 deg away from waypoint %2 (%3); move it there first or "
                                   "allow the approach move")
                        .arg(off, 0, 'f', 3)
                        .arg(std::max(m_from - 1, 0))
                        .arg(m_from == 0 ? QStringLiteral("the path's start")
                                         : QStringLiteral("the last acknowledged, where the resume starts")));
    }
    const bool approaching = !where.atStart();
    if (approaching) {
        // The unplanned move goes to the pose the arm should stand at: the path's start, or the last
        // acknowledged waypoint. From there the path goes on along its verified moves.
        m_firstMove = where.waypoint;
        m_next = m_firstMove;
        m_firstMoveS =
            moveSeconds(m_profile, at, m_path.waypoints[static_cast<size_t>(m_firstMove)], m_path.speedPct);
        say(m_from == 0
                ? QStringLiteral("approach: the arm is %1 deg away from the path's start (waypoint 0); "
                                 "it moves there first in one unplanned joint move")
                      .arg(off, 0, 'f', 3)
                : QStringLiteral("approach: the arm is %1 deg away from waypoint %2 (the last "
                                 "acknowledged); it moves back there first in one unplanned joint "
                                 "move, then the path resumes with waypoint %3")
                      .arg(off, 0, 'f', 3)
                      .arg(m_firstMove)
                      .arg(m_from));
    }
    m_attemptStart = at;
    m_elapsed.restart();
    const int lost = std::exchange(m_inFlight, -1);
    // Resuming after waypoint k-1: the arm stood there, so finding it at waypoint k (a different
    // pose) means the move to k ran and only its prompt was lost. That needs no memory, so it also
    // holds for `hppm send --from` in a new process. Resuming at 0, only this Sender knows where
    // the arm was before its first move.
    if (!approaching && m_from < total() && (m_from > 0 || lost == 0) && reachedBeforeTheStop(at, t)) return;
    sendMove(m_next);
}

bool Sender::reachedBeforeTheStop(const Joints& at, int t) {
    // `w` is answered only once motion has ended. The robot reports a pose with three decimals
    // of a target it parsed with three: 0.002 deg apart is the same pose.
    constexpr double kSameDeg = 0.002;
    const Joints& target = m_path.waypoints[static_cast<size_t>(m_from)];
    const Joints& before = m_from > 0 ? m_path.waypoints[static_cast<size_t>(m_from - 1)] : m_inFlightFrom;
    if (maxJointDelta(at, target) <= kSameDeg && maxJointDelta(before, target) > kSameDeg) {
        say(QStringLiteral("waypoint %1 was reached before the stop (its prompt was lost); not "
                           "sent again")
                .arg(m_from));
        m_lastAcked = m_from;
        m_next = m_from + 1;
        emit progress(m_lastAcked + 1, total(), 0.0, m_path.remainingSeconds(m_lastAcked));
        if (m_next >= total()) {
            m_step = Step::Final;
            issue(QStringLiteral("w"), t);
            return true;
        }
    }
    return false;
}

void Sender::onMoveAcknowledged(int t) {
    m_lastAcked = m_next;
    ++m_next;
    const double elapsed = static_cast<double>(m_elapsed.elapsed()) / 1000.0;
    emit progress(m_lastAcked + 1, total(), elapsed, m_path.remainingSeconds(m_lastAcked));
    if (m_next >= total()) {
        m_step = Step::Final;
        issue(QStringLiteral("w"), t);
    } else if (m_pauseRequested) {
        m_step = Step::Move;
        note(QStringLiteral("info"), QStringLiteral("paused after waypoint %1").arg(m_lastAcked));
        setState(State::Paused);
    } else {
        sendMove(m_next);
    }
}

void Sender::onFinal(const QStringList& reply) {
    Joints at{};
    const bool parsed = parseReplyJoints(reply, at);
    const double off = parsed ? maxJointDelta(at, m_path.waypoints.back()) : 1e9;
    if (off > 0.01)
        return fail(QStringLiteral("the arm reports a pose %1 deg away from the goal").arg(off, 0, 'g', 3));
    // Every waypoint sent, counted once; an approach back to the last acknowledged one is said.
    succeed(m_firstMove < m_from
                ? QStringLiteral("sent waypoint %1 again as the approach, then waypoints %2..%3; the arm "
                                 "is at the goal")
                      .arg(m_firstMove)
                      .arg(m_from)
                      .arg(total() - 1)
                : QStringLiteral("sent %1 waypoints; the arm is at the goal").arg(total() - m_from));
}

}  // namespace hppm::robot
