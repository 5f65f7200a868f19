#include "hppm/ui/robot/SerialPanel.h"

#include <QCheckBox>
#include <QComboBox>
#include <QDateTime>
#include <QLabel>
#include <QLineEdit>
#include <QMessageBox>
#include <QPlainTextEdit>
#include <QProgressBar>
#include <QPushButton>
#include <QScrollBar>
#include <QSerialPortInfo>
#include <QSpinBox>

#include "hppm/geometry/Validity.h"
#include "hppm/robot/Approach.h"
#include "hppm/serial/RobotSession.h"
#include "hppm/serial/SerialTransport.h"
#include "hppm/serial/SimTransport.h"
#include "hppm/serial/TransferWorkflow.h"
#include "hppm/ui/widgets/WheelGuard.h"

namespace hppm::ui {

using namespace hppm::robot;

namespace {
QString deg(double v) {
    return QString::number(v, 'f', 3);
}
}  // namespace

QString SerialPanel::simulatedPortName() {
    return QStringLiteral("Simulated robot");
}

SerialPanel::SerialPanel(QWidget* parent)
    : QDockWidget(tr("Robot"), parent),
      m_session(std::make_unique<RobotSession>(defaultProfile())),
      m_workflow(std::make_unique<TransferWorkflow>(m_session.get())) {
    setObjectName(QStringLiteral("SerialPanel"));
    m_workflow->setConfirmHandler([this](const QString& summary) {
        return QMessageBox::question(this, tr("Send path to the robot?"), summary,
                                     QMessageBox::Yes | QMessageBox::Cancel,
                                     QMessageBox::Cancel) == QMessageBox::Yes;
    });
    buildUi();
    // No robot setting ever changes by the wheel: it scrolls the dock, focused or not.
    setWheelPolicy(this, WheelPolicy::Never);
    connectSession();
    connectWorkflow();
    refreshPorts();
    setProfile(m_session->profile());
}

SerialPanel::~SerialPanel() {
    // The session's last signals (a halt, the line closing) must not reach a panel half gone.
    m_session->disconnect(this);
    m_workflow->disconnect(this);
    m_workflow.reset();
    m_session.reset();
}

void SerialPanel::connectSession() {
    RobotSession* s = m_session.get();
    connect(s, &RobotSession::traffic, this, &SerialPanel::log);
    connect(s, &RobotSession::connected, this, &SerialPanel::onConnected);
    connect(s, &RobotSession::connectFailed, this, [this](const QString& m) {
        showPortError(m);
        onDisconnected(m);
    });
    connect(s, &RobotSession::disconnected, this, &SerialPanel::onDisconnected);
    connect(s, &RobotSession::poseChanged, this, &SerialPanel::onPose);
    connect(s, &RobotSession::statusRead, this,
            [this](const QStringList& reply) { m_robot.state->setText(reply.join(QStringLiteral(" · "))); });
    connect(s, &RobotSession::transferStarted, this, &SerialPanel::onTransferStarted);
    connect(s, &RobotSession::progress, this, &SerialPanel::onProgress);
}

void SerialPanel::connectWorkflow() {
    TransferWorkflow* w = m_workflow.get();
    connect(w, &TransferWorkflow::log, this, &SerialPanel::log);
    connect(w, &TransferWorkflow::statusChanged, m_path.status, &QLabel::setText);
    connect(w, &TransferWorkflow::outcomeChanged, m_path.outcome, &QLabel::setText);
    connect(w, &TransferWorkflow::stateChanged, this, &SerialPanel::updateEnabled);
    connect(w, &TransferWorkflow::pathPrepared, this, [this] {
        m_path.summary->setText(pathSummary());
        emit pathPrepared();
    });
    connect(w, &TransferWorkflow::approachPlanned, this, &SerialPanel::approachPlanned);
    connect(w, &TransferWorkflow::transferFinished, this, &SerialPanel::transferFinished);
    connect(w, &TransferWorkflow::unplannedFirstMoveAllowedChanged, m_path.approach, [this](bool on) {
        const QSignalBlocker b(m_path.approach);
        m_path.approach->setChecked(on);
    });
    connect(m_path.approach, &QCheckBox::toggled, w, &TransferWorkflow::setUnplannedFirstMoveAllowed);
    connect(m_path.speed, &QSpinBox::valueChanged, w, &TransferWorkflow::setSpeed);
}

void SerialPanel::refreshPorts() {
    const QString current = m_conn.port->currentText();
    m_conn.port->clear();
    m_conn.port->addItem(simulatedPortName());
    for (const QSerialPortInfo& info : QSerialPortInfo::availablePorts()) {
        const QString desc =
            info.description().isEmpty() ? QString() : QStringLiteral(" — ") + info.description();
        m_conn.port->addItem(info.systemLocation() + desc, info.systemLocation());
    }
    const int i = m_conn.port->findText(current);
    if (i >= 0) {
        m_conn.port->setCurrentIndex(i);
    } else if (!current.isEmpty()) {
        m_conn.port->setEditText(current);  // a typed path survives a refresh
    }
}

QString SerialPanel::portText() const {
    const QString text = m_conn.port->currentText().trimmed();
    const int i = m_conn.port->findText(text);
    const QString listed = i >= 0 ? m_conn.port->itemData(i).toString() : QString();
    return listed.isEmpty() ? text : listed;
}

void SerialPanel::showPortError(const QString& message) {
    m_conn.portError->setText(message);
    m_conn.portError->setVisible(!message.isEmpty());
    if (!message.isEmpty()) log(QStringLiteral("err"), tr("cannot connect: %1").arg(message));
}

const RobotProfile& SerialPanel::profile() const {
    return m_session->profile();
}

SimTransport* SerialPanel::simulator() const {
    return m_session->simulator();
}

const std::optional<PreparedPath>& SerialPanel::preparedPath() const {
    return m_workflow->prepared();
}

const std::optional<PreparedPath>& SerialPanel::approachPath() const {
    return m_workflow->approachPath();
}

void SerialPanel::setProfile(const RobotProfile& p) {
    // Closes the line; the simulated robot takes the new profile at the next connect.
    m_session->setProfile(p);
    m_conn.profile->setText(tr("Profile: %1").arg(QString::fromStdString(p.name)));
    m_conn.baud->setCurrentIndex(std::max(0, m_conn.baud->findData(p.serial.baud)));
    m_conn.parity->setCurrentIndex(
        std::max(0, m_conn.parity->findData(QString(QLatin1Char(p.serial.parity)))));
    m_conn.stop->setCurrentIndex(std::max(0, m_conn.stop->findData(p.serial.stopBits)));
    m_conn.flow->setCurrentIndex(std::max(0, m_conn.flow->findData(QString::fromStdString(p.serial.flow))));
    {
        // The cap is the spin box's maximum: a higher speed cannot be entered.
        const QSignalBlocker b(m_path.speed);
        m_path.speed->setRange(1, p.speedCapPct);
        m_path.speed->setValue(p.defaultSpeedPct);
    }
    const int before = m_workflow->speed();
    m_workflow->setSpeed(m_path.speed->value());
    if (m_workflow->speed() == before) m_workflow->reprepare();  // the same speed, a new profile
}

void SerialPanel::setSimulatorOptions(const SimOptions& o) {
    m_simOptions = o;
    if (!isConnected() && m_session->simulator())
        m_session->releaseTransport();  // applies at the next connect
}

void SerialPanel::setConfirmHandler(std::function<bool(const QString&)> confirm) {
    m_workflow->setConfirmHandler(std::move(confirm));
}

bool SerialPanel::isConnected() const {
    return m_session->isConnected();
}

void SerialPanel::log(const QString& kind, const QString& text) {
    const QString arrow = kind == QLatin1String("tx")      ? QStringLiteral("→ ")
                          : kind == QLatin1String("rx")    ? QStringLiteral("← ")
                          : kind == QLatin1String("err")   ? QStringLiteral("✗ ")
                          : kind == QLatin1String("noise") ? QStringLiteral("~ ")
                                                           : QStringLiteral("· ");
    const QString line =
        QDateTime::currentDateTime().toString(QStringLiteral("hh:mm:ss.zzz ")) + arrow + text;
    m_consoleLines << line;
    // Follow new lines unless the user has scrolled up to read; scrolling back to the bottom
    // resumes it. (QPlainTextEdit follows on its own only while visible: a tabbed or not yet
    // shown dock fell behind.)
    QScrollBar* bar = m_console.view->verticalScrollBar();
    const bool follow = bar->value() >= bar->maximum();
    m_console.view->appendPlainText(line);
    if (follow) bar->setValue(bar->maximum());
}

std::unique_ptr<Transport> SerialPanel::makeTransport() {
    const QString port = portText();
    if (port == simulatedPortName())
        return std::make_unique<SimTransport>(m_session->profile(), m_simOptions);
    QString error;
    const QString dev = resolvePortDevice(port, &error);
    if (dev.isEmpty()) {
        showPortError(error);
        return nullptr;
    }
    if (dev != port) log(QStringLiteral("info"), tr("%1 is %2").arg(port, dev));
    SerialSettings s = m_session->profile().serial;
    s.baud = m_conn.baud->currentData().toInt();
    s.parity = m_conn.parity->currentData().toString().toLatin1().at(0);
    s.stopBits = m_conn.stop->currentData().toInt();
    s.flow = m_conn.flow->currentData().toString().toStdString();
    return std::make_unique<SerialTransport>(dev, s);
}

void SerialPanel::connectRobot() {
    if (m_session->connection() != RobotSession::Connection::Closed) return;
    showPortError(QString());
    // The simulated robot the session still holds keeps its pose across a reconnect, as a real arm does.
    if (portText() == simulatedPortName() && m_session->simulator()) {
        m_session->reopen();
        return;
    }
    if (auto t = makeTransport()) m_session->open(std::move(t));
}

void SerialPanel::onConnected(const QString& name) {
    log(QStringLiteral("info"), tr("connected to %1").arg(name));
    m_conn.connect->setText(tr("Disconnect"));
    emit connectedChanged(true);
    updateEnabled();
    queryState();
}

void SerialPanel::onDisconnected(const QString& reason) {
    log(QStringLiteral("info"), reason.isEmpty() ? tr("disconnected") : tr("disconnected: %1").arg(reason));
    m_conn.connect->setText(tr("Connect"));
    emit connectedChanged(false);
    emit robotPoseChanged(Vec());  // no live pose while disconnected
    updateEnabled();
}

void SerialPanel::disconnectRobot() {
    m_session->close();  // halts a transfer first
}

void SerialPanel::halt() {
    m_session->halt();
}

void SerialPanel::queryState() {
    m_session->queryState();
}

void SerialPanel::sendManual(const QString& line) {
    // The session refuses a move outside the joint limits or a speed above the cap.
    if (const QString why = m_session->manualCommand(line); !why.isEmpty()) log(QStringLiteral("err"), why);
}

void SerialPanel::onPose(const Joints& j, bool measured) {
    showRobotPose(j);
    QStringList parts;
    for (size_t i = 0; i < kAxes; ++i) {
        parts << QStringLiteral("%1 %2°").arg(QString::fromStdString(profile().axes[i].name), deg(j[i]));
    }
    // During a transfer the arm stands at each waypoint it acknowledges: the live pose between reads.
    m_robot.joints->setText(parts.join(QStringLiteral(" · ")) +
                            (measured ? QString() : tr("  (the waypoint just acknowledged)")));
    if (!measured) return;
    warnIfColliding(j);
    if (m_pendingTeach && m_scenario) {
        m_pendingTeach = false;
        emit teachRequested(jointsToLinkAngles(profile(), j, m_scenario->dof()), m_pendingTeachGoal);
    }
}

void SerialPanel::warnIfColliding(const Joints& j) {
    QString text;
    if (m_scenario && approachObstacle(profile(), j, m_scenario->dof()).empty()) {
        const Vec w = jointsToLinkAngles(profile(), j, m_scenario->dof());
        const Validity validity = Validity::forScenario(*m_scenario);
        const Violation v = validity.firstViolation(w);
        if (!v.valid()) {
            ClearanceAt at;
            at.kind = v.kind;
            at.link = v.link;
            at.obstacle = v.obstacle;
            at.otherLink = v.otherLink;
            text = tr("The arm's pose is not valid in the scene (%1). No approach can be planned from here; "
                      "move the arm clear first (a manual command or the pendant).")
                       .arg(QString::fromStdString(validity.describe(at)));
        }
    }
    if (text == m_robot.warning->text()) return;
    m_robot.warning->setText(text);
    m_robot.warning->setVisible(!text.isEmpty());
    if (!text.isEmpty()) log(QStringLiteral("err"), text);
}

void SerialPanel::showRobotPose(const Joints& j) {
    if (m_scenario && approachObstacle(profile(), j, m_scenario->dof()).empty()) {
        emit robotPoseChanged(jointsToLinkAngles(profile(), j, m_scenario->dof()));
    }
}

void SerialPanel::teach(bool asGoal) {
    if (!isConnected() || !m_scenario) return;
    m_pendingTeach = true;
    m_pendingTeachGoal = asGoal;
    m_session->readPose();
}

void SerialPanel::setPlan(const hppm::Scenario& scenario, const hppm::PlanResult& result) {
    m_scenario = scenario;
    m_workflow->setPlan(scenario, result.ok() ? result.path : std::vector<Vec>{});
    if (isConnected() && m_session->lastPose()) warnIfColliding(*m_session->lastPose());  // a new scene
}

int SerialPanel::speedPct() const {
    return m_workflow->speed();
}

QString SerialPanel::transferStatus() const {
    return m_workflow->status();
}

QString SerialPanel::pathSummary() const {
    return m_workflow->summary();
}

void SerialPanel::sendPath() {
    m_workflow->send();
}

void SerialPanel::resumePath() {
    m_workflow->resumeAfterFailure();
}

void SerialPanel::moveToStart() {
    m_workflow->moveToStart();
}

void SerialPanel::onTransferStarted(int from, int total) {
    m_path.progress->setFormat(QStringLiteral("%v/%m"));
    m_path.progress->setRange(0, total);
    m_path.progress->setValue(from);
    updateEnabled();
}

void SerialPanel::onProgress(int acked, int total, double elapsedS, double remainingS) {
    m_path.progress->setRange(0, total);
    m_path.progress->setValue(acked);
    m_robot.state->setText(tr("moving · %1 · waypoint %2 of %3 · speed %4 %")
                               .arg(m_workflow->sendingApproach() ? tr("the approach") : tr("the path"))
                               .arg(acked)
                               .arg(total)
                               .arg(m_session->transferPath() ? m_session->transferPath()->speedPct : 0));
    m_path.progressText->setText(tr("waypoint %1/%2 · elapsed %3 s · remaining %4 s")
                                     .arg(acked)
                                     .arg(total)
                                     .arg(elapsedS, 0, 'f', 1)
                                     .arg(remainingS, 0, 'f', 1));
}

void SerialPanel::updateEnabled() {
    const bool connected = isConnected();
    const bool sending = m_session->transferState() == Sender::State::Running;
    const bool paused = m_session->transferState() == Sender::State::Paused;
    const bool lineClosed = m_session->connection() == RobotSession::Connection::Closed;
    const bool busy = m_workflow->busy();
    const bool prepared = m_workflow->prepared().has_value();
    m_conn.port->setEnabled(lineClosed);
    m_conn.refresh->setEnabled(lineClosed);
    for (QWidget* w : {static_cast<QWidget*>(m_conn.baud), static_cast<QWidget*>(m_conn.parity),
                       static_cast<QWidget*>(m_conn.stop), static_cast<QWidget*>(m_conn.flow)}) {
        w->setEnabled(lineClosed);
    }
    m_robot.halt->setEnabled(connected);  // Halt is always available while connected
    for (QPushButton* b : {m_robot.home, m_robot.ready, m_robot.readPose}) b->setEnabled(connected && !busy);
    m_robot.teachStart->setEnabled(connected && !busy && m_scenario.has_value());
    m_robot.teachGoal->setEnabled(connected && !busy && m_scenario.has_value());
    m_path.send->setEnabled(connected && !busy && prepared);
    m_path.moveToStart->setEnabled(connected && !busy && prepared);
    m_path.speed->setEnabled(!busy);
    m_path.approach->setEnabled(!busy);
    m_path.pause->setEnabled(sending);
    m_path.resume->setEnabled(paused);
    m_path.abort->setEnabled(sending || paused);
    m_path.resumeFailed->setEnabled(connected && !busy && prepared && m_workflow->resumeFrom() > 0);
    m_console.commandLine->setEnabled(connected && !sending);
    m_path.exportRapl3->setEnabled(prepared);
}

}  // namespace hppm::ui
