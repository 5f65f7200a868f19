#include "hppm/serial/TransferWorkflow.h"

#include <QFutureWatcher>
#include <QRegularExpression>
#include <QTimer>
#include <QtConcurrent/QtConcurrentRun>
#include <cmath>
#include <utility>

#include "hppm/serial/RobotSession.h"

namespace hppm::robot {

namespace {
// The verifier's smallest clearance, in words (a scene without obstacles has none to report).
QString clearanceText(double c) {
    return std::isfinite(c) ? QStringLiteral("min clearance %1").arg(c, 0, 'g', 3)
                            : QStringLiteral("no obstacle in the scene");
}
}  // namespace

TransferWorkflow::TransferWorkflow(RobotSession* session, QObject* parent)
    : QObject(parent), m_session(session), m_speed(session->profile().defaultSpeedPct) {
    connectSession();
}

TransferWorkflow::~TransferWorkflow() {
    m_session->disconnect(this);
}

void TransferWorkflow::connectSession() {
    RobotSession* s = m_session;
    connect(s, &RobotSession::disconnected, this, &TransferWorkflow::onDisconnected);
    connect(s, &RobotSession::connectFailed, this, &TransferWorkflow::onDisconnected);
    connect(s, &RobotSession::freshPose, this, &TransferWorkflow::onFreshPose);
    connect(s, &RobotSession::transferStarted, this, &TransferWorkflow::onTransferStarted);
    connect(s, &RobotSession::progress, this,
            [this](int, int, double elapsedS, double) { m_elapsedS = elapsedS; });
    connect(s, &RobotSession::transferPaused, this, [this](int last) {
        setStatus(QStringLiteral("Paused at waypoint %1 of %2 (%3)")
                      .arg(last + 1)
                      .arg(transferTotal())
                      .arg(transferWhat()),
                  true);
        emit stateChanged();
    });
    connect(s, &RobotSession::transferResumed, this, [this](int last) {
        setStatus(QStringLiteral("Resumed (%1): from waypoint %2 of %3")
                      .arg(transferWhat())
                      .arg(last + 2)
                      .arg(transferTotal()),
                  true);
        emit stateChanged();
    });
    connect(s, &RobotSession::transferHalted, this, [this](int last) {
        setStatus(QStringLiteral("Halted at waypoint %1 of %2 (%3, aborted by the user)")
                      .arg(last + 1)
                      .arg(transferTotal())
                      .arg(transferWhat()),
                  true);
        emit stateChanged();
    });
    connect(s, &RobotSession::transferFinished, this, &TransferWorkflow::onTransferFinished);
}

void TransferWorkflow::setConfirmHandler(std::function<bool(const QString&)> confirm) {
    m_confirm = std::move(confirm);
}

void TransferWorkflow::setPlan(const Scenario& s, const std::vector<Vec>& rows) {
    m_scenario = s;
    m_rows = rows;
    m_resumeFrom = -1;
    setOutcome({});
    prepare();
}

void TransferWorkflow::setSpeed(int pct) {
    const int v = std::clamp(pct, 1, std::max(1, m_session->profile().speedCapPct));
    if (v == m_speed) return;
    m_speed = v;
    prepare();
}

void TransferWorkflow::reprepare() {
    m_speed = std::clamp(m_speed, 1, std::max(1, m_session->profile().speedCapPct));
    prepare();
}

void TransferWorkflow::setUnplannedFirstMoveAllowed(bool on) {
    if (on == m_allowUnplanned) return;
    m_allowUnplanned = on;
    emit unplannedFirstMoveAllowedChanged(on);
}

void TransferWorkflow::prepare() {
    ++m_planGeneration;  // an approach planned for the previous path no longer applies
    if (!m_approach.sending) clearApproach();
    m_prepared.reset();
    m_prepareError.clear();
    if (m_rows.empty()) {
        m_prepareError = m_scenario ? QStringLiteral("the scenario has no verified path")
                                    : QStringLiteral("no planned path");
    } else {
        const PrepareResult pr = preparePath(m_session->profile(), m_rows, m_speed);
        if (pr.ok()) {
            m_prepared = pr.path;
        } else {
            m_prepareError = QStringLiteral("refused: %1").arg(QString::fromStdString(pr.error));
        }
    }
    emit pathPrepared();
    emit stateChanged();
}

QString TransferWorkflow::summary() const {
    if (!m_prepared) return m_prepareError;
    const PreparedPath& p = *m_prepared;
    return QStringLiteral(
               "%1 waypoints (from %2 path rows) · predicted %3 s at %4 % (cap %5 %) · max joint step %6° · "
               "joint limits OK")
        .arg(p.waypoints.size())
        .arg(p.sourceRows)
        .arg(p.seconds, 0, 'f', 1)
        .arg(p.speedPct)
        .arg(m_session->profile().speedCapPct)
        .arg(p.maxStepDeg, 0, 'f', 3);
}

QString TransferWorkflow::targetName(int from) {
    return from == 0 ? QStringLiteral("the path's start (waypoint 0)")
                     : QStringLiteral("the resume waypoint %1 (the last acknowledged)").arg(from - 1);
}

bool TransferWorkflow::busy() const {
    return m_session->transferActive() || m_pending.has_value() || m_approach.planning;
}

void TransferWorkflow::send() {
    request(0, Intent::Send);
}

void TransferWorkflow::resumeAfterFailure() {
    if (m_resumeFrom < 0) return;
    request(m_resumeFrom, Intent::Send);
}

void TransferWorkflow::moveToStart() {
    request(0, Intent::MoveToStart);
}

void TransferWorkflow::request(int from, Intent intent) {
    if (!m_prepared || !m_session->isConnected() || busy()) return;
    // Where is the arm now? The pose read at connect may be stale (a pendant, another program).
    m_pending = Pending{from, intent};
    setOutcome({});
    setStatus(intent == Intent::Send
                  ? QStringLiteral("Reading the arm's pose before asking to send…")
                  : QStringLiteral("Reading the arm's pose to plan the move to the start…"),
              false);
    if (!m_session->readFreshPose()) {
        m_pending.reset();
        refuse(QStringLiteral("cannot read the arm's pose now; nothing was sent"));
    }
    emit stateChanged();
}

void TransferWorkflow::onFreshPose(const Joints& at, const QString& error) {
    if (!m_pending) return;
    const Pending p = *std::exchange(m_pending, std::nullopt);
    if (!error.isEmpty()) {
        refuse(QStringLiteral("cannot read the arm's pose (%1); nothing was sent").arg(error));
        return;
    }
    // Not from inside the link's signal: the confirmation is a modal dialog.
    QTimer::singleShot(0, this, [this, p, at] { checkPose(p, at); });
}

void TransferWorkflow::checkPose(Pending p, const Joints& at) {
    if (!m_prepared || !m_session->isConnected()) {
        return refuse(
            QStringLiteral("the robot was disconnected or the path withdrawn before the send was asked"));
    }
    const PreparedPath& path = *m_prepared;
    if (p.from >= static_cast<int>(path.waypoints.size())) return confirmAndStart(p.from, {});
    const StartCheck where = checkTransferStart(path, p.from, at);
    if (where.atStart()) {
        if (p.intent == Intent::Send) return confirmAndStart(p.from, {});
        setStatus(QStringLiteral("The arm is at %1 already: nothing to move").arg(targetName(p.from)), true);
        emit stateChanged();
        return;
    }
    const QString away =
        QStringLiteral("The arm is %1° away from %2.").arg(where.offDeg, 0, 'f', 3).arg(targetName(p.from));
    emit log(QStringLiteral("info"), away);
    if (p.intent == Intent::Send && m_allowUnplanned) {
        confirmAndStart(p.from,
                        away + QStringLiteral(" You allowed an unplanned first move: it goes in one straight "
                                              "joint move from the arm's pose to %1 and is NOT checked for "
                                              "collisions.")
                                   .arg(targetName(p.from)));
        return;
    }
    planApproachTo(p, at, away);
}

void TransferWorkflow::planApproachTo(Pending p, const Joints& at, const QString& away) {
    if (!m_scenario) return refuse(away + QStringLiteral(" There is no scenario to plan an approach in."));
    const PreparedPath& path = *m_prepared;
    const auto t = static_cast<size_t>(std::max(p.from - 1, 0));
    const int row = path.sourceRow[t];
    const RobotProfile& prof = m_session->profile();
    const Vec target = row >= 0 && row < static_cast<int>(m_rows.size())
                           ? m_rows[static_cast<size_t>(row)]
                           : jointsToLinkAngles(prof, path.waypoints[t], m_scenario->dof());
    m_approach.planning = true;
    setStatus(QStringLiteral("Planning an approach from the arm's pose to %1…").arg(targetName(p.from)),
              false);
    emit stateChanged();
    const int generation = m_planGeneration;
    const int connection = m_connection;
    auto* watcher = new QFutureWatcher<ApproachPlan>(this);
    connect(watcher, &QFutureWatcherBase::finished, this, [this, watcher, p, away, generation, connection] {
        watcher->deleteLater();
        m_approach.planning = false;
        if (connection != m_connection) {  // the pose was read on a connection that is gone
            return refuse(
                QStringLiteral("disconnected while the approach was planned; press Send path… again"));
        }
        if (generation != m_planGeneration || !m_prepared) {
            return refuse(
                QStringLiteral("the plan changed while the approach was planned; press Send path… again"));
        }
        onApproachPlanned(p, away, watcher->result());
    });
    // The planner runs on a worker thread (a failing run can take a second): the caller never waits.
    watcher->setFuture(
        QtConcurrent::run([s = *m_scenario, prof, at, target, tj = path.waypoints[t], speed = path.speedPct] {
            return planApproach(s, prof, at, target, tj, speed);
        }));
}

void TransferWorkflow::onApproachPlanned(Pending p, const QString& away, const ApproachPlan& a) {
    if (!m_session->isConnected())
        return refuse(QStringLiteral("disconnected while the approach was planned"));
    if (!a.ok()) {
        return refuse(away +
                      QStringLiteral(" No verified approach: %1. Move the arm (a manual command or the "
                                     "pendant) to a pose from which one can be planned and press Move "
                                     "to start, or tick \"Allow an unplanned first move\".")
                          .arg(QString::fromStdString(a.error)));
    }
    m_approach.path = a.path;
    m_approach.rows = a.rows;
    m_approach.leadsTo = p.from;
    m_approach.then = p.intent == Intent::Send;
    emit approachPlanned(m_approach.rows);
    if (!confirmApproach(p.from, away, a)) {
        clearApproach();
        return refuse(away + QStringLiteral(" The planned approach was declined."));
    }
    const PreparedPath& ap = *a.path;
    m_approach.sending = true;
    emit log(QStringLiteral("info"),
             QStringLiteral("sending the planned approach (%1 waypoints)").arg(ap.waypoints.size()));
    m_session->start(ap, 0, false);  // the arm must stand at the approach's first waypoint, its pose
    emit stateChanged();
}

bool TransferWorkflow::confirmApproach(int from, const QString& away, const ApproachPlan& a) {
    const PreparedPath& ap = *a.path;
    const RobotProfile& prof = m_session->profile();
    const QString what =
        QStringLiteral(
            "Planned approach: %1 waypoints from the arm's pose to %2, verified collision-free "
            "(%3), %4 s at %5 %")
            .arg(ap.waypoints.size())
            .arg(targetName(from), clearanceText(a.minClearance))
            .arg(ap.seconds, 0, 'f', 1)
            .arg(ap.speedPct);
    setOutcome(away + QLatin1Char(' ') + what);
    setStatus(QStringLiteral("Approach planned to %1: waiting for your confirmation (nothing sent yet)")
                  .arg(targetName(from)),
              false);
    emit log(QStringLiteral("info"), what);
    const QString then = m_approach.then
                             ? QStringLiteral(
                                   "The path itself is not sent now: once the arm stands at its "
                                   "start you are asked again.")
                             : QStringLiteral("Only the approach is sent: the path is sent by Send path….");
    const QString question =
        QStringLiteral(
            "%1\n\nSend a planned approach first?\n\nApproach: %2 waypoints from the arm's pose to %3, "
            "planned "
            "with the path's planner and verified collision-free (%4)\nPredicted duration: %5 s\nSpeed: %6 % "
            "(cap %7 %)\nJoint limits: OK (%8)\nMax joint step: %9°\n\n")
            .arg(away, QString::number(ap.waypoints.size()), targetName(from), clearanceText(a.minClearance))
            .arg(ap.seconds, 0, 'f', 1)
            .arg(ap.speedPct)
            .arg(prof.speedCapPct)
            .arg(QString::fromStdString(prof.name))
            .arg(ap.maxStepDeg, 0, 'f', 3) +
        then + QStringLiteral("\n\nKeep a hand on the emergency stop. HALT stops the arm at once.");
    return m_confirm && m_confirm(question);
}

void TransferWorkflow::clearApproach() {
    const bool had = m_approach.path.has_value();
    m_approach.path.reset();
    m_approach.rows.clear();
    m_approach.leadsTo = -1;
    m_approach.then = false;
    if (had) emit approachPlanned({});
}

void TransferWorkflow::confirmAndStart(int from, const QString& warning) {
    if (!m_prepared || !m_session->isConnected()) return;
    const PreparedPath& p = *m_prepared;
    const RobotProfile& prof = m_session->profile();
    QString summaryText =
        QStringLiteral(
            "Send %1 to the robot?\n\nWaypoints: %2 (from waypoint %3)\nPredicted duration: %4 s\n"
            "Speed: %5 % (cap %6 %)\nJoint limits: OK (%7)\nMax joint step: %8°")
            .arg(m_scenario ? QString::fromStdString(m_scenario->name) : QStringLiteral("the path"))
            .arg(p.waypoints.size())
            .arg(from)
            .arg(from > 0 ? p.remainingSeconds(from - 1) : p.seconds, 0, 'f', 1)
            .arg(p.speedPct)
            .arg(prof.speedCapPct)
            .arg(QString::fromStdString(prof.name))
            .arg(p.maxStepDeg, 0, 'f', 3);
    if (!warning.isEmpty()) summaryText += QStringLiteral("\n\nWARNING: %1").arg(warning);
    summaryText += QStringLiteral("\n\nKeep a hand on the emergency stop. HALT stops the arm at once.");
    if (!m_confirm || !m_confirm(summaryText)) {
        setStatus(QStringLiteral("Not sent: the send was cancelled"), true);
        emit stateChanged();
        return;
    }
    setOutcome({});
    m_transferFrom = from;
    const bool unplanned = !warning.isEmpty() && m_allowUnplanned;
    if (unplanned) setUnplannedFirstMoveAllowed(false);  // one shot: the next send asks again
    m_session->start(p, from, unplanned);
    emit stateChanged();
}

int TransferWorkflow::transferTotal() const {
    const PreparedPath* p = m_session->transferPath();
    return p ? static_cast<int>(p->waypoints.size()) : 0;
}

QString TransferWorkflow::transferWhat() const {
    return m_approach.sending ? QStringLiteral("approach") : QStringLiteral("path");
}

void TransferWorkflow::onTransferStarted(int /*from*/, int total) {
    m_elapsedS = 0;
    if (!m_approach.sending && m_transferFrom > 0) {
        setStatus(QStringLiteral("Resumed after a failure: from waypoint %1 of %2")
                      .arg(m_transferFrom + 1)
                      .arg(total),
                  true);
    } else {
        setStatus(QStringLiteral("Sending the %1: %2 waypoints").arg(transferWhat()).arg(total), false);
    }
    emit stateChanged();
}

void TransferWorkflow::onTransferFinished(bool ok, const QString& msg, int last) {
    const int total = transferTotal();
    const PreparedPath* sent = m_session->transferPath();
    if (ok) {
        // What was predicted and what it took: on the simulator the two agree.
        const double predicted =
            sent ? (m_approach.sending || m_transferFrom == 0 ? sent->seconds
                                                              : sent->remainingSeconds(m_transferFrom - 1))
                 : 0.0;
        const QString timing =
            QStringLiteral("%1 s, predicted %2 s").arg(m_elapsedS, 0, 'f', 1).arg(predicted, 0, 'f', 1);
        setStatus(
            m_approach.sending
                ? QStringLiteral("Approach done: the arm is at %1 (%2)")
                      .arg(targetName(m_approach.leadsTo), timing)
                : QStringLiteral("Done: the arm is at the goal (%1 waypoints, %2)").arg(total).arg(timing),
            true);
    } else if (m_session->transferState() == Sender::State::Failed) {  // a halt was said already
        setStatus(
            QStringLiteral("Stopped at waypoint %1 of %2 (%3)").arg(last + 1).arg(total).arg(transferWhat()),
            true);
    }
    // "last acknowledged waypoint -1" only says that nothing of this transfer was acknowledged.
    QString shown = msg;
    if (last < 0)
        shown.remove(QRegularExpression(QStringLiteral("; last acknowledged waypoint -1( of \\d+)?")));
    if (m_approach.sending) return onApproachFinished(ok, shown);
    m_resumeFrom = ok ? -1 : last + 1;
    if (!ok) {
        setOutcome(QStringLiteral("Stopped: %1. Resume sends from waypoint %2.").arg(shown).arg(last + 1));
        emit log(QStringLiteral("err"), m_outcome);
    }
    emit transferFinished(ok, msg);
    emit stateChanged();
    if (m_session->isConnected()) m_session->queryState();
}

void TransferWorkflow::onApproachFinished(bool ok, const QString& shown) {
    m_approach.sending = false;
    const int from = m_approach.leadsTo;
    const bool then = m_approach.then;
    clearApproach();
    if (!ok) {
        setOutcome(
            QStringLiteral("The approach stopped: %1. The path was not sent; Move to start or Send path… "
                           "plans a new approach from where the arm stands.")
                .arg(shown));
        emit log(QStringLiteral("err"), m_outcome);
        emit stateChanged();
        if (m_session->isConnected()) m_session->queryState();
        return;
    }
    emit stateChanged();
    if (!then) {
        if (m_session->isConnected()) m_session->queryState();
        return;
    }
    emit log(QStringLiteral("info"), QStringLiteral("approach done; asking to send the path"));
    QTimer::singleShot(0, this, [this, from] { request(from, Intent::Send); });  // pose again, then confirm
}

void TransferWorkflow::onDisconnected() {
    // The session has reported the transfer's failure already; the resume point is kept.
    ++m_connection;
    m_pending.reset();
    if (m_approach.sending) {
        m_approach.sending = false;
        clearApproach();
    }
    emit stateChanged();
}

void TransferWorkflow::setStatus(const QString& text, bool toLog) {
    m_status = text;
    emit statusChanged(text);
    if (toLog) emit log(QStringLiteral("info"), text);
}

void TransferWorkflow::setOutcome(const QString& text) {
    if (text == m_outcome) return;
    m_outcome = text;
    emit outcomeChanged(text);
}

void TransferWorkflow::refuse(const QString& message) {
    setOutcome(QStringLiteral("Not sent: %1").arg(message));
    setStatus(QStringLiteral("Not sent"), false);
    emit log(QStringLiteral("err"), m_outcome);
    emit stateChanged();
}

}  // namespace hppm::robot
