#include "hppm/ui/robot/SerialPanel.h"

#include <QCheckBox>
#include <QComboBox>
#include <QDateTime>
#include <QDialog>
#include <QDialogButtonBox>
#include <QFile>
#include <QFileDialog>
#include <QFormLayout>
#include <QFutureWatcher>
#include <QGridLayout>
#include <QGroupBox>
#include <QHBoxLayout>
#include <QLabel>
#include <QLineEdit>
#include <QMessageBox>
#include <QPlainTextEdit>
#include <QProgressBar>
#include <QPushButton>
#include <QRegularExpression>
#include <QScrollBar>
#include <QSerialPortInfo>
#include <QSpinBox>
#include <QTimer>
#include <QVBoxLayout>
#include <QtConcurrent/QtConcurrentRun>

#include "hppm/io/PathCsv.h"
#include "hppm/io/ProfileJson.h"
#include "hppm/io/Save.h"
#include "hppm/robot/Approach.h"
#include "hppm/robot/Rapl3.h"
#include "hppm/serial/RobotSession.h"
#include "hppm/serial/SerialTransport.h"
#include "hppm/serial/SimTransport.h"

namespace hppm::ui {

using namespace hppm::robot;

namespace {
constexpr double kAtStartDeg = 0.05;  // the sender's own tolerance for "the arm is at the start"
QString deg(double v) {
    return QString::number(v, 'f', 3);
}
}  // namespace

QString SerialPanel::simulatedPortName() {
    return QStringLiteral("Simulated robot");
}

SerialPanel::SerialPanel(QWidget* parent)
    : QDockWidget(tr("Robot"), parent), m_session(std::make_unique<RobotSession>(defaultProfile())) {
    setObjectName(QStringLiteral("SerialPanel"));
    m_confirm = [this](const QString& summary) {
        return QMessageBox::question(this, tr("Send path to the robot?"), summary,
                                     QMessageBox::Yes | QMessageBox::Cancel,
                                     QMessageBox::Cancel) == QMessageBox::Yes;
    };
    buildUi();
    connectSession();
    refreshPorts();
    setProfile(m_session->profile());
}

SerialPanel::~SerialPanel() {
    // The session's last signals (a halt, the line closing) must not reach a panel half gone.
    m_session->disconnect(this);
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
    connect(s, &RobotSession::freshPose, this, &SerialPanel::onFreshPose);
    connect(s, &RobotSession::transferStarted, this, &SerialPanel::onTransferStarted);
    connect(s, &RobotSession::progress, this, &SerialPanel::onProgress);
    connect(s, &RobotSession::transferPaused, this, [this](int last) {
        setStatus(
            tr("Paused at waypoint %1 of %2 (%3)").arg(last + 1).arg(transferTotal()).arg(transferWhat()),
            true);
        updateEnabled();
    });
    connect(s, &RobotSession::transferResumed, this, [this](int last) {
        setStatus(
            tr("Resumed (%1): from waypoint %2 of %3").arg(transferWhat()).arg(last + 2).arg(transferTotal()),
            true);
        updateEnabled();
    });
    connect(s, &RobotSession::transferHalted, this, [this](int last) {
        setStatus(tr("Halted at waypoint %1 of %2 (%3, aborted by the user)")
                      .arg(last + 1)
                      .arg(transferTotal())
                      .arg(transferWhat()),
                  true);
        updateEnabled();
    });
    connect(s, &RobotSession::transferFinished, this, &SerialPanel::onTransferFinished);
}

void SerialPanel::buildUi() {
    auto* body = new QWidget(this);
    auto* top = new QVBoxLayout(body);
    top->addWidget(buildConnectionBox(body));
    top->addWidget(buildStateBox(body));
    top->addWidget(buildPathBox(body));

    m_console.view = new QPlainTextEdit(body);
    m_console.view->setObjectName(QStringLiteral("console"));
    m_console.view->setReadOnly(true);
    m_console.view->setMaximumBlockCount(20000);
    m_console.view->setFont(QFont(QStringLiteral("monospace")));
    top->addWidget(m_console.view, 1);
    auto* cmdRow = new QHBoxLayout;
    m_console.commandLine = new QLineEdit(body);
    m_console.commandLine->setPlaceholderText(tr("command, e.g. w, status, speed 10, jointto 2 45"));
    auto* sendCmd = new QPushButton(tr("Send"), body);
    cmdRow->addWidget(m_console.commandLine, 1);
    cmdRow->addWidget(sendCmd);
    top->addLayout(cmdRow);
    setWidget(body);

    auto submit = [this] {
        const QString line = m_console.commandLine->text().trimmed();
        if (line.isEmpty()) return;
        m_console.commandLine->clear();
        sendManual(line);
    };
    connect(m_console.commandLine, &QLineEdit::returnPressed, this, submit);
    connect(sendCmd, &QPushButton::clicked, this, submit);
    updateEnabled();
}

QWidget* SerialPanel::buildConnectionBox(QWidget* body) {
    auto* conn = new QGroupBox(tr("Connection"), body);
    auto* cl = new QGridLayout(conn);
    m_conn.port = new QComboBox(conn);
    m_conn.port->setObjectName(QStringLiteral("port"));
    // Editable: any device path can be typed, e.g. the symlink `hppm sim --link PATH` keeps.
    m_conn.port->setEditable(true);
    m_conn.port->setInsertPolicy(QComboBox::NoInsert);
    m_conn.port->lineEdit()->setPlaceholderText(tr("device path, e.g. /dev/ttyUSB0 or /tmp/robot"));
    m_conn.port->setToolTip(tr("Pick a port or type any device path; symbolic links are followed"));
    m_conn.refresh = new QPushButton(tr("Refresh"), conn);
    m_conn.refresh->setObjectName(QStringLiteral("refresh"));
    m_conn.refresh->setToolTip(tr("List the serial ports again"));
    m_conn.portError = new QLabel(conn);
    m_conn.portError->setObjectName(QStringLiteral("portError"));
    m_conn.portError->setWordWrap(true);
    m_conn.portError->setStyleSheet(QStringLiteral("color: #c62828"));
    m_conn.portError->hide();
    m_conn.baud = new QComboBox(conn);
    for (const int b : {9600, 19200, 38400, 57600, 115200}) m_conn.baud->addItem(QString::number(b), b);
    m_conn.parity = new QComboBox(conn);
    m_conn.parity->addItem(tr("None"), QStringLiteral("N"));
    m_conn.parity->addItem(tr("Even"), QStringLiteral("E"));
    m_conn.parity->addItem(tr("Odd"), QStringLiteral("O"));
    m_conn.stop = new QComboBox(conn);
    m_conn.stop->addItem(QStringLiteral("1"), 1);
    m_conn.stop->addItem(QStringLiteral("2"), 2);
    m_conn.flow = new QComboBox(conn);
    m_conn.flow->addItem(tr("None"), QStringLiteral("none"));
    m_conn.flow->addItem(tr("RTS/CTS"), QStringLiteral("hardware"));
    m_conn.flow->addItem(tr("XON/XOFF"), QStringLiteral("software"));
    m_conn.connect = new QPushButton(tr("Connect"), conn);
    m_conn.connect->setObjectName(QStringLiteral("connect"));
    m_conn.profile = new QLabel(conn);
    auto* loadProfile = new QPushButton(tr("Profile…"), conn);
    auto* editProfileButton = new QPushButton(tr("Edit…"), conn);
    cl->addWidget(new QLabel(tr("Port"), conn), 0, 0);
    cl->addWidget(m_conn.port, 0, 1, 1, 3);
    cl->addWidget(m_conn.refresh, 0, 4);
    cl->addWidget(m_conn.portError, 4, 0, 1, 5);
    cl->addWidget(new QLabel(tr("Baud"), conn), 1, 0);
    cl->addWidget(m_conn.baud, 1, 1);
    cl->addWidget(new QLabel(tr("Parity"), conn), 1, 2);
    cl->addWidget(m_conn.parity, 1, 3);
    cl->addWidget(new QLabel(tr("Stop"), conn), 2, 0);
    cl->addWidget(m_conn.stop, 2, 1);
    cl->addWidget(new QLabel(tr("Flow"), conn), 2, 2);
    cl->addWidget(m_conn.flow, 2, 3);
    cl->addWidget(m_conn.connect, 1, 4, 2, 1);
    cl->addWidget(m_conn.profile, 3, 0, 1, 3);
    cl->addWidget(loadProfile, 3, 3);
    cl->addWidget(editProfileButton, 3, 4);

    connect(m_conn.refresh, &QPushButton::clicked, this, &SerialPanel::refreshPorts);
    connect(m_conn.connect, &QPushButton::clicked, this,
            [this] { isConnected() ? disconnectRobot() : connectRobot(); });
    connect(loadProfile, &QPushButton::clicked, this, &SerialPanel::loadProfileFile);
    connect(editProfileButton, &QPushButton::clicked, this, &SerialPanel::editProfile);
    return conn;
}

QWidget* SerialPanel::buildStateBox(QWidget* body) {
    auto* state = new QGroupBox(tr("Robot"), body);
    auto* sl = new QGridLayout(state);
    m_robot.joints = new QLabel(tr("joints: unknown"), state);
    m_robot.joints->setTextInteractionFlags(Qt::TextSelectableByMouse);
    m_robot.state = new QLabel(tr("state: unknown"), state);
    m_robot.home = new QPushButton(tr("Home"), state);
    m_robot.ready = new QPushButton(tr("Ready"), state);
    m_robot.halt = new QPushButton(tr("HALT"), state);
    m_robot.halt->setObjectName(QStringLiteral("halt"));
    m_robot.halt->setStyleSheet(
        QStringLiteral("QPushButton:enabled { background: #c62828; color: white; font-weight: bold; }"));
    m_robot.halt->setToolTip(tr("Sends Ctrl-Z at once, ahead of anything queued"));
    m_robot.readPose = new QPushButton(tr("Read pose"), state);
    m_robot.teachStart = new QPushButton(tr("Teach start"), state);
    m_robot.teachGoal = new QPushButton(tr("Teach goal"), state);
    sl->addWidget(m_robot.joints, 0, 0, 1, 4);
    sl->addWidget(m_robot.state, 1, 0, 1, 4);
    sl->addWidget(m_robot.home, 2, 0);
    sl->addWidget(m_robot.ready, 2, 1);
    sl->addWidget(m_robot.readPose, 2, 2);
    sl->addWidget(m_robot.halt, 2, 3, 2, 1);
    sl->addWidget(m_robot.teachStart, 3, 0);
    sl->addWidget(m_robot.teachGoal, 3, 1);

    connect(m_robot.home, &QPushButton::clicked, this, [this] { sendManual(QStringLiteral("home")); });
    connect(m_robot.ready, &QPushButton::clicked, this, [this] { sendManual(QStringLiteral("ready")); });
    connect(m_robot.halt, &QPushButton::clicked, this, &SerialPanel::halt);
    connect(m_robot.readPose, &QPushButton::clicked, this, &SerialPanel::queryState);
    connect(m_robot.teachStart, &QPushButton::clicked, this, [this] { teach(false); });
    connect(m_robot.teachGoal, &QPushButton::clicked, this, [this] { teach(true); });
    return state;
}

QWidget* SerialPanel::buildPathBox(QWidget* body) {
    auto* path = new QGroupBox(tr("Path"), body);
    auto* pl = new QGridLayout(path);
    m_path.summary = new QLabel(tr("no planned path"), path);
    m_path.summary->setWordWrap(true);
    m_path.speed = new QSpinBox(path);
    m_path.speed->setSuffix(QStringLiteral(" %"));
    m_path.approach = new QCheckBox(tr("Allow an unplanned first move (no planned approach)"), path);
    m_path.approach->setToolTip(
        tr("When the arm is not at the path's start (or the resume waypoint), move it there in one straight "
           "joint move that is not checked for collisions, instead of planning an approach"));
    m_path.approach->setObjectName(QStringLiteral("approach"));
    m_path.send = new QPushButton(tr("Send path…"), path);
    m_path.send->setObjectName(QStringLiteral("send"));
    m_path.pause = new QPushButton(tr("Pause"), path);
    m_path.resume = new QPushButton(tr("Resume"), path);
    m_path.abort = new QPushButton(tr("Abort"), path);
    m_path.resumeFailed = new QPushButton(tr("Resume after failure…"), path);
    m_path.progress = new QProgressBar(path);
    m_path.progress->setFormat(QStringLiteral("%v/%m"));
    m_path.progress->setValue(0);
    m_path.progressText = new QLabel(path);
    m_path.status = new QLabel(tr("No transfer"), path);
    m_path.status->setObjectName(QStringLiteral("transferStatus"));
    m_path.status->setWordWrap(true);
    m_path.status->setStyleSheet(QStringLiteral("font-weight: bold"));
    m_path.outcome = new QLabel(path);
    m_path.outcome->setWordWrap(true);
    m_path.outcome->setTextInteractionFlags(Qt::TextSelectableByMouse);
    auto* saveLog = new QPushButton(tr("Save transfer log…"), path);
    m_path.exportRapl3 = new QPushButton(tr("Export RAPL-3…"), path);
    pl->addWidget(m_path.summary, 0, 0, 1, 4);
    pl->addWidget(new QLabel(tr("Speed"), path), 1, 0);
    pl->addWidget(m_path.speed, 1, 1);
    pl->addWidget(m_path.approach, 1, 2, 1, 2);
    pl->addWidget(m_path.send, 2, 0);
    pl->addWidget(m_path.pause, 2, 1);
    pl->addWidget(m_path.resume, 2, 2);
    pl->addWidget(m_path.abort, 2, 3);
    pl->addWidget(m_path.progress, 3, 0, 1, 4);
    pl->addWidget(m_path.status, 4, 0, 1, 4);
    pl->addWidget(m_path.progressText, 5, 0, 1, 4);
    pl->addWidget(m_path.outcome, 6, 0, 1, 4);
    pl->addWidget(m_path.resumeFailed, 7, 0, 1, 2);
    pl->addWidget(saveLog, 7, 2, 1, 2);
    pl->addWidget(m_path.exportRapl3, 8, 0, 1, 2);

    connect(m_path.speed, &QSpinBox::valueChanged, this, [this] { prepare(); });
    connect(m_path.send, &QPushButton::clicked, this, &SerialPanel::sendPath);
    connect(m_path.pause, &QPushButton::clicked, this, [this] { m_session->pause(); });
    connect(m_path.resume, &QPushButton::clicked, this, [this] { m_session->resume(); });
    connect(m_path.abort, &QPushButton::clicked, this, [this] { m_session->halt(); });
    connect(m_path.resumeFailed, &QPushButton::clicked, this, &SerialPanel::resumePath);
    connect(saveLog, &QPushButton::clicked, this, &SerialPanel::saveTransferLog);
    connect(m_path.exportRapl3, &QPushButton::clicked, this, &SerialPanel::exportRapl3Dialog);
    return path;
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

void SerialPanel::setProfile(const RobotProfile& p) {
    // Closes the line; the simulated robot takes the new profile at the next connect.
    m_session->setProfile(p);
    m_conn.profile->setText(tr("Profile: %1").arg(QString::fromStdString(p.name)));
    m_conn.baud->setCurrentIndex(std::max(0, m_conn.baud->findData(p.serial.baud)));
    m_conn.parity->setCurrentIndex(
        std::max(0, m_conn.parity->findData(QString(QLatin1Char(p.serial.parity)))));
    m_conn.stop->setCurrentIndex(std::max(0, m_conn.stop->findData(p.serial.stopBits)));
    m_conn.flow->setCurrentIndex(std::max(0, m_conn.flow->findData(QString::fromStdString(p.serial.flow))));
    m_path.speed->setRange(
        1, p.speedCapPct);  // the cap is the spin box's maximum: a higher speed cannot be entered
    m_path.speed->setValue(p.defaultSpeedPct);
    prepare();
}

void SerialPanel::setSimulatorOptions(const SimOptions& o) {
    m_simOptions = o;
    if (!isConnected() && m_session->simulator())
        m_session->releaseTransport();  // applies at the next connect
}

void SerialPanel::setConfirmHandler(std::function<bool(const QString&)> confirm) {
    m_confirm = std::move(confirm);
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
    // The session has reported the transfer's failure already; the resume point is kept.
    ++m_connection;
    m_pendingSend.reset();
    if (m_approach.sending) {
        m_approach.sending = false;
        clearApproach();
    }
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

void SerialPanel::onFreshPose(const Joints& at, const QString& error) {
    if (!m_pendingSend) return;
    const int from = *std::exchange(m_pendingSend, std::nullopt);
    if (!error.isEmpty()) {
        refuseSend(tr("cannot read the arm's pose (%1); nothing was sent").arg(error));
        return;
    }
    // Not from inside the link's signal: the confirmation is a modal dialog.
    QTimer::singleShot(0, this, [this, from, at] { checkPoseThenConfirm(from, at); });
}

void SerialPanel::onPose(const Joints& j, bool measured) {
    showRobotPose(j);
    if (!measured) return;  // an acknowledged waypoint: the live pose between reads
    QStringList parts;
    for (size_t i = 0; i < kAxes; ++i) {
        parts << QStringLiteral("%1 %2°").arg(QString::fromStdString(profile().axes[i].name), deg(j[i]));
    }
    m_robot.joints->setText(parts.join(QStringLiteral(" · ")));
    if (m_pendingTeach && m_scenario) {
        m_pendingTeach = false;
        emit teachRequested(jointsToLinkAngles(profile(), j, m_scenario->dof()), m_pendingTeachGoal);
    }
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
    m_rows = result.ok() ? result.path : std::vector<Vec>{};
    m_resumeFrom = -1;
    m_path.outcome->clear();
    prepare();
}

void SerialPanel::prepare() {
    ++m_planGeneration;  // an approach planned for the previous path no longer applies
    if (!m_approach.sending) clearApproach();
    m_prepared.reset();
    m_prepareError.clear();
    if (m_rows.empty()) {
        m_prepareError = m_scenario ? tr("the scenario has no verified path") : tr("no planned path");
    } else {
        const PrepareResult pr = preparePath(profile(), m_rows, m_path.speed->value());
        if (pr.ok()) {
            m_prepared = pr.path;
        } else {
            m_prepareError = tr("refused: %1").arg(QString::fromStdString(pr.error));
        }
    }
    if (m_path.summary) m_path.summary->setText(pathSummary());
    updateEnabled();
    emit pathPrepared();
}

int SerialPanel::speedPct() const {
    return m_path.speed->value();
}

QString SerialPanel::transferStatus() const {
    return m_path.status->text();
}

QString SerialPanel::pathSummary() const {
    if (!m_prepared) return m_prepareError;
    const PreparedPath& p = *m_prepared;
    return tr("%1 waypoints (from %2 path rows) · predicted %3 s at %4 % (cap %5 %) · max joint "
              "step %6° · "
              "joint limits OK")
        .arg(p.waypoints.size())
        .arg(p.sourceRows)
        .arg(p.seconds, 0, 'f', 1)
        .arg(p.speedPct)
        .arg(profile().speedCapPct)
        .arg(p.maxStepDeg, 0, 'f', 3);
}

QString SerialPanel::targetName(int from) const {
    return from == 0 ? tr("the path's start (waypoint 0)")
                     : tr("the resume waypoint %1 (the last acknowledged)").arg(from - 1);
}

void SerialPanel::setStatus(const QString& text, bool toLog) {
    m_path.status->setText(text);
    if (toLog) log(QStringLiteral("info"), text);
}

void SerialPanel::refuseSend(const QString& message) {
    m_path.outcome->setText(tr("Not sent: %1").arg(message));
    setStatus(tr("Not sent"), false);
    log(QStringLiteral("err"), m_path.outcome->text());
    updateEnabled();
}

void SerialPanel::requestSend(int from) {
    if (!m_prepared || !isConnected() || m_pendingSend || m_approach.planning) return;
    if (m_session->transferActive()) return;
    // Where is the arm now? The pose read at connect may be stale (a pendant, another program).
    m_pendingSend = from;
    m_path.outcome->clear();
    setStatus(tr("Reading the arm's pose before asking to send…"), false);
    m_session->readFreshPose();
    updateEnabled();
}

void SerialPanel::checkPoseThenConfirm(int from, const Joints& at) {
    if (!m_prepared || !isConnected()) {
        return refuseSend(tr("the robot was disconnected or the path withdrawn before the send was asked"));
    }
    const PreparedPath& p = *m_prepared;
    if (from >= static_cast<int>(p.waypoints.size())) return confirmAndStart(from, {});
    // The sender's own rule: at the start, or (resuming) anywhere on the last unacknowledged
    // move.
    const Joints& expect = p.waypoints[static_cast<size_t>(std::max(from - 1, 0))];
    const double tol = from == 0 ? kAtStartDeg : p.maxStepDeg + kAtStartDeg;
    const double off = maxJointDelta(at, expect);
    if (off <= tol) return confirmAndStart(from, {});
    const QString away = tr("The arm is %1° away from %2.").arg(off, 0, 'f', 3).arg(targetName(from));
    log(QStringLiteral("info"), away);
    if (m_path.approach->isChecked()) {
        confirmAndStart(from, away + tr(" You allowed an unplanned first move: it goes in one straight joint "
                                        "move from the arm's pose to %1 and is NOT checked for collisions.")
                                         .arg(targetName(from)));
        return;
    }
    startApproachPlanning(from, at, away);
}

void SerialPanel::startApproachPlanning(int from, const Joints& at, const QString& away) {
    if (!m_scenario) return refuseSend(away + tr(" There is no scenario to plan an approach in."));
    const PreparedPath& p = *m_prepared;
    const auto t = static_cast<size_t>(std::max(from - 1, 0));
    const int row = p.sourceRow[t];
    const Vec target = row >= 0 && row < static_cast<int>(m_rows.size())
                           ? m_rows[static_cast<size_t>(row)]
                           : jointsToLinkAngles(profile(), p.waypoints[t], m_scenario->dof());
    m_approach.planning = true;
    setStatus(tr("Planning an approach from the arm's pose to %1…").arg(targetName(from)), false);
    updateEnabled();
    const int generation = m_planGeneration;
    const int connection = m_connection;
    auto* watcher = new QFutureWatcher<ApproachPlan>(this);
    connect(
        watcher, &QFutureWatcherBase::finished, this, [this, watcher, from, away, generation, connection] {
            watcher->deleteLater();
            m_approach.planning = false;
            if (connection != m_connection) {  // the pose was read on a connection that is gone
                return refuseSend(tr("disconnected while the approach was planned; press Send path… again"));
            }
            if (generation != m_planGeneration || !m_prepared) {
                return refuseSend(
                    tr("the plan changed while the approach was planned; press Send path… again"));
            }
            onApproachPlanned(from, away, watcher->result());
        });
    // The planner runs on a worker thread (a failing run can take a second): the GUI never waits.
    watcher->setFuture(
        QtConcurrent::run([s = *m_scenario, prof = profile(), at, target, tj = p.waypoints[t],
                           speed = p.speedPct] { return planApproach(s, prof, at, target, tj, speed); }));
}

void SerialPanel::onApproachPlanned(int from, const QString& away, const ApproachPlan& a) {
    if (!isConnected()) return refuseSend(tr("disconnected while the approach was planned"));
    if (!a.ok()) {
        return refuseSend(away + tr(" No verified approach: %1. Move the arm to %2 (Ready, Home or a manual "
                                    "command), or tick \"Allow an unplanned first move\".")
                                     .arg(QString::fromStdString(a.error), targetName(from)));
    }
    m_approach.path = a.path;
    m_approach.rows = a.rows;
    m_approach.leadsTo = from;
    emit approachPlanned(m_approach.rows);
    if (!confirmApproach(from, away, a)) {
        clearApproach();
        return refuseSend(away + tr(" The planned approach was declined."));
    }
    const PreparedPath& ap = *a.path;
    m_approach.sending = true;
    m_path.progress->setRange(0, static_cast<int>(ap.waypoints.size()));
    m_path.progress->setValue(0);
    log(QStringLiteral("info"), tr("sending the planned approach (%1 waypoints)").arg(ap.waypoints.size()));
    m_session->start(ap, 0, false);  // the arm must stand at the approach's first waypoint, its pose
    updateEnabled();
}

bool SerialPanel::confirmApproach(int from, const QString& away, const ApproachPlan& a) {
    const PreparedPath& ap = *a.path;
    const QString what =
        tr("Planned approach: %1 waypoints from the arm's pose to %2, verified collision-free "
           "(min clearance %3), %4 s at %5 %")
            .arg(ap.waypoints.size())
            .arg(targetName(from))
            .arg(a.minClearance, 0, 'g', 3)
            .arg(ap.seconds, 0, 'f', 1)
            .arg(ap.speedPct);
    m_path.outcome->setText(away + QLatin1Char(' ') + what);
    setStatus(
        tr("Approach planned to %1: waiting for your confirmation (nothing sent yet)").arg(targetName(from)),
        false);
    log(QStringLiteral("info"), what);
    const QString question =
        tr("%1\n\nSend a planned approach first?\n\nApproach: %2 waypoints from the arm's pose to %3, "
           "planned "
           "with the path's planner and verified collision-free (min clearance %4)\nPredicted duration: %5 "
           "s\n"
           "Speed: %6 % (cap %7 %)\nJoint limits: OK (%8)\nMax joint step: %9°\n\nThe path itself is not "
           "sent now: once the arm stands at its start you are asked again.\n\nKeep a hand on the emergency "
           "stop. HALT stops the arm at once.")
            .arg(away, QString::number(ap.waypoints.size()), targetName(from))
            .arg(a.minClearance, 0, 'g', 3)
            .arg(ap.seconds, 0, 'f', 1)
            .arg(ap.speedPct)
            .arg(profile().speedCapPct)
            .arg(QString::fromStdString(profile().name))
            .arg(ap.maxStepDeg, 0, 'f', 3);
    return m_confirm && m_confirm(question);
}

void SerialPanel::clearApproach() {
    const bool had = m_approach.path.has_value();
    m_approach.path.reset();
    m_approach.rows.clear();
    m_approach.leadsTo = -1;
    if (had) emit approachPlanned({});
}

void SerialPanel::confirmAndStart(int from, const QString& warning) {
    if (!m_prepared || !isConnected()) return;
    const PreparedPath& p = *m_prepared;
    QString summary =
        tr("Send %1 to the robot?\n\nWaypoints: %2 (from waypoint %3)\nPredicted duration: %4 s\n"
           "Speed: %5 % (cap %6 %)\nJoint limits: OK (%7)\nMax joint step: %8°")
            .arg(m_scenario ? QString::fromStdString(m_scenario->name) : tr("the path"))
            .arg(p.waypoints.size())
            .arg(from)
            .arg(p.seconds - (from > 0 ? p.seconds - p.remainingSeconds(from - 1) : 0), 0, 'f', 1)
            .arg(p.speedPct)
            .arg(profile().speedCapPct)
            .arg(QString::fromStdString(profile().name))
            .arg(p.maxStepDeg, 0, 'f', 3);
    if (!warning.isEmpty()) summary += tr("\n\nWARNING: %1").arg(warning);
    summary += tr("\n\nKeep a hand on the emergency stop. HALT stops the arm at once.");
    if (!m_confirm || !m_confirm(summary)) {
        setStatus(tr("Not sent: the send was cancelled"), true);
        updateEnabled();
        return;
    }
    m_path.outcome->clear();
    m_path.progress->setRange(0, static_cast<int>(p.waypoints.size()));
    m_path.progress->setValue(from);
    m_transferFrom = from;
    m_session->start(p, from, !warning.isEmpty() && m_path.approach->isChecked());
    updateEnabled();
}

void SerialPanel::sendPath() {
    requestSend(0);
}

void SerialPanel::resumePath() {
    if (m_resumeFrom < 0) return;
    requestSend(m_resumeFrom);
}

int SerialPanel::transferTotal() const {
    const PreparedPath* p = m_session->transferPath();
    return p ? static_cast<int>(p->waypoints.size()) : 0;
}

QString SerialPanel::transferWhat() const {
    return m_approach.sending ? tr("approach") : tr("path");
}

void SerialPanel::onTransferStarted(int /*from*/, int total) {
    if (!m_approach.sending && m_transferFrom > 0) {
        setStatus(tr("Resumed after a failure: from waypoint %1 of %2").arg(m_transferFrom + 1).arg(total),
                  true);
    } else {
        setStatus(tr("Sending the %1: %2 waypoints").arg(transferWhat()).arg(total), false);
    }
    updateEnabled();
}

void SerialPanel::onProgress(int acked, int total, double elapsedS, double remainingS) {
    m_path.progress->setRange(0, total);
    m_path.progress->setValue(acked);
    m_path.progressText->setText(tr("waypoint %1/%2 · elapsed %3 s · remaining %4 s")
                                     .arg(acked)
                                     .arg(total)
                                     .arg(elapsedS, 0, 'f', 1)
                                     .arg(remainingS, 0, 'f', 1));
}

void SerialPanel::onTransferFinished(bool ok, const QString& msg, int last) {
    const int total = transferTotal();
    if (ok) {
        setStatus(m_approach.sending
                      ? tr("Approach done: the arm is at %1").arg(targetName(m_approach.leadsTo))
                      : tr("Done: the arm is at the goal (%1 waypoints)").arg(total),
                  true);
    } else if (m_session->transferState() == Sender::State::Failed) {  // a halt was said already
        setStatus(tr("Stopped at waypoint %1 of %2 (%3)").arg(last + 1).arg(total).arg(transferWhat()), true);
    }
    // "last acknowledged waypoint -1" only says that nothing of this transfer was acknowledged.
    QString shown = msg;
    if (last < 0)
        shown.remove(QRegularExpression(QStringLiteral("; last acknowledged waypoint -1( of \\d+)?")));
    if (m_approach.sending) return onApproachFinished(ok, shown);
    m_resumeFrom = ok ? -1 : last + 1;
    m_path.outcome->setText(ok ? tr("Done: %1").arg(shown)
                               : tr("Stopped: %1. Resume sends from waypoint %2.").arg(shown).arg(last + 1));
    log(ok ? QStringLiteral("info") : QStringLiteral("err"), m_path.outcome->text());
    emit transferFinished(ok, msg);
    updateEnabled();
    if (isConnected()) queryState();
}

void SerialPanel::onApproachFinished(bool ok, const QString& shown) {
    m_approach.sending = false;
    const int from = m_approach.leadsTo;
    clearApproach();
    if (!ok) {
        m_path.outcome->setText(tr("The approach stopped: %1. The path was not sent; Send path… plans a new "
                                   "approach from where the arm stands.")
                                    .arg(shown));
        log(QStringLiteral("err"), m_path.outcome->text());
        updateEnabled();
        if (isConnected()) queryState();
        return;
    }
    log(QStringLiteral("info"), tr("approach done; asking to send the path"));
    QTimer::singleShot(0, this, [this, from] { requestSend(from); });  // pose again, then its confirmation
    updateEnabled();
}

void SerialPanel::updateEnabled() {
    const bool connected = isConnected();
    const bool sending = m_session->transferState() == Sender::State::Running;
    const bool paused = m_session->transferState() == Sender::State::Paused;
    const bool lineClosed = m_session->connection() == RobotSession::Connection::Closed;
    const bool busy = sending || paused || m_pendingSend || m_approach.planning;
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
    m_path.send->setEnabled(connected && !busy && m_prepared.has_value());
    m_path.speed->setEnabled(!busy);
    m_path.approach->setEnabled(!busy);
    m_path.pause->setEnabled(sending);
    m_path.resume->setEnabled(paused);
    m_path.abort->setEnabled(sending || paused);
    m_path.resumeFailed->setEnabled(connected && !busy && m_prepared.has_value() && m_resumeFrom > 0);
    m_console.commandLine->setEnabled(connected && !sending);
    m_path.exportRapl3->setEnabled(m_prepared.has_value());
}

QString SerialPanel::exportRapl3(const QString& path) {
    if (!m_prepared) return m_prepareError;
    const std::string scenario = m_scenario ? m_scenario->name : std::string("path");
    const std::string text = rapl3Program(profile(), *m_prepared, {scenario + " (studio)", profile().name});
    return QString::fromStdString(io::saveBytes(QByteArray::fromStdString(text), path));
}

void SerialPanel::exportRapl3Dialog() {
    const QString path = QFileDialog::getSaveFileName(
        this, tr("Export RAPL-3 program"), QStringLiteral("path.r3"), tr("RAPL-3 programs (*.r3)"));
    if (path.isEmpty()) return;
    const QString err = exportRapl3(path);
    if (!err.isEmpty()) QMessageBox::warning(this, tr("Export RAPL-3"), err);
}

void SerialPanel::saveTransferLog() {
    const QString path =
        QFileDialog::getSaveFileName(this, tr("Save transfer log"), QStringLiteral("transfer.log"));
    if (path.isEmpty()) return;
    const std::string err = io::saveBytes(m_consoleLines.join(QLatin1Char('\n')).toUtf8() + '\n', path);
    if (!err.empty()) {
        log(QStringLiteral("err"), QString::fromStdString(err));
        QMessageBox::warning(this, tr("Save transfer log"), QString::fromStdString(err));
    }
}

void SerialPanel::loadProfileFile() {
    const QString path = QFileDialog::getOpenFileName(this, tr("Robot profile"), {}, tr("Profiles (*.json)"));
    if (path.isEmpty()) return;
    const ProfileLoad l = robot::loadProfile(path);
    if (!l.ok()) {
        QMessageBox::warning(this, tr("Robot profile"), QString::fromStdString(l.error));
        return;
    }
    setProfile(*l.profile);
}

void SerialPanel::editProfile() {
    QDialog dlg(this);
    dlg.setWindowTitle(tr("Robot profile"));
    auto* lay = new QVBoxLayout(&dlg);
    auto* text = new QPlainTextEdit(&dlg);
    text->setFont(QFont(QStringLiteral("monospace")));
    text->setPlainText(QString::fromUtf8(profileJson(profile())));
    auto* err = new QLabel(&dlg);
    err->setStyleSheet(QStringLiteral("color: #c62828"));
    auto* buttons = new QDialogButtonBox(QDialogButtonBox::Ok | QDialogButtonBox::Cancel, &dlg);
    lay->addWidget(text, 1);
    lay->addWidget(err);
    lay->addWidget(buttons);
    dlg.resize(560, 640);
    std::optional<RobotProfile> edited;
    connect(buttons, &QDialogButtonBox::accepted, &dlg, [&] {
        const ProfileLoad l = parseProfile(text->toPlainText().toUtf8(), "profile");
        if (!l.ok()) {
            err->setText(QString::fromStdString(l.error));  // names the field; the dialog stays open
            return;
        }
        edited = l.profile;
        dlg.accept();
    });
    connect(buttons, &QDialogButtonBox::rejected, &dlg, &QDialog::reject);
    if (dlg.exec() == QDialog::Accepted && edited) setProfile(*edited);
}

}  // namespace hppm::ui
