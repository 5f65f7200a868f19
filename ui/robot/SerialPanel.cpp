#include "SerialPanel.h"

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
#include "hppm/robot/Approach.h"
#include "hppm/robot/ProfileJson.h"
#include "hppm/robot/Protocol.h"
#include "hppm/robot/Rapl3.h"
#include "hppm/robot/RobotLink.h"
#include "hppm/robot/SerialTransport.h"
#include "hppm/robot/SimTransport.h"

namespace hppm::ui {

using namespace hppm::robot;

namespace {
constexpr int kStateTimeoutMs = 3000;
constexpr double kAtStartDeg = 0.05;  // the sender's own tolerance for "the arm is at the start"
QString deg(double v) {
    return QString::number(v, 'f', 3);
}
}  // namespace

QString SerialPanel::simulatedPortName() {
    return QStringLiteral("Simulated robot");
}

SerialPanel::SerialPanel(QWidget* parent) : QDockWidget(tr("Robot"), parent), m_profile(defaultProfile()) {
    setObjectName(QStringLiteral("SerialPanel"));
    m_confirm = [this](const QString& summary) {
        return QMessageBox::question(this, tr("Send path to the robot?"), summary,
                                     QMessageBox::Yes | QMessageBox::Cancel,
                                     QMessageBox::Cancel) == QMessageBox::Yes;
    };
    buildUi();
    refreshPorts();
    setProfile(m_profile);
}

SerialPanel::~SerialPanel() {
    // The sender and link refer to the transport: drop them first.
    m_sender.reset();
    m_link.reset();
}

void SerialPanel::buildUi() {
    auto* body = new QWidget(this);
    auto* top = new QVBoxLayout(body);
    top->addWidget(buildConnectionBox(body));
    top->addWidget(buildStateBox(body));
    top->addWidget(buildPathBox(body));

    m_console = new QPlainTextEdit(body);
    m_console->setObjectName(QStringLiteral("console"));
    m_console->setReadOnly(true);
    m_console->setMaximumBlockCount(20000);
    m_console->setFont(QFont(QStringLiteral("monospace")));
    top->addWidget(m_console, 1);
    auto* cmdRow = new QHBoxLayout;
    m_commandLine = new QLineEdit(body);
    m_commandLine->setPlaceholderText(tr("command, e.g. w, status, speed 10, jointto 2 45"));
    auto* sendCmd = new QPushButton(tr("Send"), body);
    cmdRow->addWidget(m_commandLine, 1);
    cmdRow->addWidget(sendCmd);
    top->addLayout(cmdRow);
    setWidget(body);

    auto submit = [this] {
        const QString line = m_commandLine->text().trimmed();
        if (line.isEmpty()) return;
        m_commandLine->clear();
        sendManual(line);
    };
    connect(m_commandLine, &QLineEdit::returnPressed, this, submit);
    connect(sendCmd, &QPushButton::clicked, this, submit);
    updateEnabled();
}

QWidget* SerialPanel::buildConnectionBox(QWidget* body) {
    auto* conn = new QGroupBox(tr("Connection"), body);
    auto* cl = new QGridLayout(conn);
    m_port = new QComboBox(conn);
    m_port->setObjectName(QStringLiteral("port"));
    // Editable: any device path can be typed, e.g. the symlink `hppm sim --link PATH` keeps.
    m_port->setEditable(true);
    m_port->setInsertPolicy(QComboBox::NoInsert);
    m_port->lineEdit()->setPlaceholderText(tr("device path, e.g. /dev/ttyUSB0 or /tmp/robot"));
    m_port->setToolTip(tr("Pick a port or type any device path; symbolic links are followed"));
    m_refresh = new QPushButton(tr("Refresh"), conn);
    m_refresh->setObjectName(QStringLiteral("refresh"));
    m_refresh->setToolTip(tr("List the serial ports again"));
    m_portError = new QLabel(conn);
    m_portError->setObjectName(QStringLiteral("portError"));
    m_portError->setWordWrap(true);
    m_portError->setStyleSheet(QStringLiteral("color: #c62828"));
    m_portError->hide();
    m_baud = new QComboBox(conn);
    for (const int b : {9600, 19200, 38400, 57600, 115200}) m_baud->addItem(QString::number(b), b);
    m_parity = new QComboBox(conn);
    m_parity->addItem(tr("None"), QStringLiteral("N"));
    m_parity->addItem(tr("Even"), QStringLiteral("E"));
    m_parity->addItem(tr("Odd"), QStringLiteral("O"));
    m_stop = new QComboBox(conn);
    m_stop->addItem(QStringLiteral("1"), 1);
    m_stop->addItem(QStringLiteral("2"), 2);
    m_flow = new QComboBox(conn);
    m_flow->addItem(tr("None"), QStringLiteral("none"));
    m_flow->addItem(tr("RTS/CTS"), QStringLiteral("hardware"));
    m_flow->addItem(tr("XON/XOFF"), QStringLiteral("software"));
    m_connect = new QPushButton(tr("Connect"), conn);
    m_connect->setObjectName(QStringLiteral("connect"));
    m_profileLabel = new QLabel(conn);
    auto* loadProfile = new QPushButton(tr("Profile…"), conn);
    auto* editProfileButton = new QPushButton(tr("Edit…"), conn);
    cl->addWidget(new QLabel(tr("Port"), conn), 0, 0);
    cl->addWidget(m_port, 0, 1, 1, 3);
    cl->addWidget(m_refresh, 0, 4);
    cl->addWidget(m_portError, 4, 0, 1, 5);
    cl->addWidget(new QLabel(tr("Baud"), conn), 1, 0);
    cl->addWidget(m_baud, 1, 1);
    cl->addWidget(new QLabel(tr("Parity"), conn), 1, 2);
    cl->addWidget(m_parity, 1, 3);
    cl->addWidget(new QLabel(tr("Stop"), conn), 2, 0);
    cl->addWidget(m_stop, 2, 1);
    cl->addWidget(new QLabel(tr("Flow"), conn), 2, 2);
    cl->addWidget(m_flow, 2, 3);
    cl->addWidget(m_connect, 1, 4, 2, 1);
    cl->addWidget(m_profileLabel, 3, 0, 1, 3);
    cl->addWidget(loadProfile, 3, 3);
    cl->addWidget(editProfileButton, 3, 4);

    connect(m_refresh, &QPushButton::clicked, this, &SerialPanel::refreshPorts);
    connect(m_connect, &QPushButton::clicked, this,
            [this] { isConnected() ? disconnectRobot() : connectRobot(); });
    connect(loadProfile, &QPushButton::clicked, this, &SerialPanel::loadProfileFile);
    connect(editProfileButton, &QPushButton::clicked, this, &SerialPanel::editProfile);
    return conn;
}

QWidget* SerialPanel::buildStateBox(QWidget* body) {
    auto* state = new QGroupBox(tr("Robot"), body);
    auto* sl = new QGridLayout(state);
    m_joints = new QLabel(tr("joints: unknown"), state);
    m_joints->setTextInteractionFlags(Qt::TextSelectableByMouse);
    m_state = new QLabel(tr("state: unknown"), state);
    m_home = new QPushButton(tr("Home"), state);
    m_ready = new QPushButton(tr("Ready"), state);
    m_haltButton = new QPushButton(tr("HALT"), state);
    m_haltButton->setObjectName(QStringLiteral("halt"));
    m_haltButton->setStyleSheet(
        QStringLiteral("QPushButton:enabled { background: #c62828; color: white; font-weight: bold; }"));
    m_haltButton->setToolTip(tr("Sends Ctrl-Z at once, ahead of anything queued"));
    m_readPose = new QPushButton(tr("Read pose"), state);
    m_teachStart = new QPushButton(tr("Teach start"), state);
    m_teachGoal = new QPushButton(tr("Teach goal"), state);
    sl->addWidget(m_joints, 0, 0, 1, 4);
    sl->addWidget(m_state, 1, 0, 1, 4);
    sl->addWidget(m_home, 2, 0);
    sl->addWidget(m_ready, 2, 1);
    sl->addWidget(m_readPose, 2, 2);
    sl->addWidget(m_haltButton, 2, 3, 2, 1);
    sl->addWidget(m_teachStart, 3, 0);
    sl->addWidget(m_teachGoal, 3, 1);

    connect(m_home, &QPushButton::clicked, this, [this] { sendManual(QStringLiteral("home")); });
    connect(m_ready, &QPushButton::clicked, this, [this] { sendManual(QStringLiteral("ready")); });
    connect(m_haltButton, &QPushButton::clicked, this, &SerialPanel::halt);
    connect(m_readPose, &QPushButton::clicked, this, &SerialPanel::queryState);
    connect(m_teachStart, &QPushButton::clicked, this, [this] { teach(false); });
    connect(m_teachGoal, &QPushButton::clicked, this, [this] { teach(true); });
    return state;
}

QWidget* SerialPanel::buildPathBox(QWidget* body) {
    auto* path = new QGroupBox(tr("Path"), body);
    auto* pl = new QGridLayout(path);
    m_summary = new QLabel(tr("no planned path"), path);
    m_summary->setWordWrap(true);
    m_speed = new QSpinBox(path);
    m_speed->setSuffix(QStringLiteral(" %"));
    m_approach = new QCheckBox(tr("Allow an unplanned first move (no planned approach)"), path);
    m_approach->setToolTip(
        tr("When the arm is not at the path's start (or the resume waypoint), move it there in one straight "
           "joint move that is not checked for collisions, instead of planning an approach"));
    m_approach->setObjectName(QStringLiteral("approach"));
    m_send = new QPushButton(tr("Send path…"), path);
    m_send->setObjectName(QStringLiteral("send"));
    m_pause = new QPushButton(tr("Pause"), path);
    m_resumeButton = new QPushButton(tr("Resume"), path);
    m_abort = new QPushButton(tr("Abort"), path);
    m_resumeFailed = new QPushButton(tr("Resume after failure…"), path);
    m_progress = new QProgressBar(path);
    m_progress->setFormat(QStringLiteral("%v/%m"));
    m_progress->setValue(0);
    m_progressText = new QLabel(path);
    m_status = new QLabel(tr("No transfer"), path);
    m_status->setObjectName(QStringLiteral("transferStatus"));
    m_status->setWordWrap(true);
    m_status->setStyleSheet(QStringLiteral("font-weight: bold"));
    m_outcome = new QLabel(path);
    m_outcome->setWordWrap(true);
    m_outcome->setTextInteractionFlags(Qt::TextSelectableByMouse);
    auto* saveLog = new QPushButton(tr("Save transfer log…"), path);
    m_export = new QPushButton(tr("Export RAPL-3…"), path);
    pl->addWidget(m_summary, 0, 0, 1, 4);
    pl->addWidget(new QLabel(tr("Speed"), path), 1, 0);
    pl->addWidget(m_speed, 1, 1);
    pl->addWidget(m_approach, 1, 2, 1, 2);
    pl->addWidget(m_send, 2, 0);
    pl->addWidget(m_pause, 2, 1);
    pl->addWidget(m_resumeButton, 2, 2);
    pl->addWidget(m_abort, 2, 3);
    pl->addWidget(m_progress, 3, 0, 1, 4);
    pl->addWidget(m_status, 4, 0, 1, 4);
    pl->addWidget(m_progressText, 5, 0, 1, 4);
    pl->addWidget(m_outcome, 6, 0, 1, 4);
    pl->addWidget(m_resumeFailed, 7, 0, 1, 2);
    pl->addWidget(saveLog, 7, 2, 1, 2);
    pl->addWidget(m_export, 8, 0, 1, 2);

    connect(m_speed, &QSpinBox::valueChanged, this, [this] { prepare(); });
    connect(m_send, &QPushButton::clicked, this, &SerialPanel::sendPath);
    connect(m_pause, &QPushButton::clicked, this, [this] {
        if (m_sender) m_sender->pause();
    });
    connect(m_resumeButton, &QPushButton::clicked, this, [this] {
        if (m_sender) m_sender->resume();
    });
    connect(m_abort, &QPushButton::clicked, this, [this] {
        if (m_sender) m_sender->abort();
    });
    connect(m_resumeFailed, &QPushButton::clicked, this, &SerialPanel::resumePath);
    connect(saveLog, &QPushButton::clicked, this, &SerialPanel::saveTransferLog);
    connect(m_export, &QPushButton::clicked, this, &SerialPanel::exportRapl3Dialog);
    return path;
}

void SerialPanel::refreshPorts() {
    const QString current = m_port->currentText();
    m_port->clear();
    m_port->addItem(simulatedPortName());
    for (const QSerialPortInfo& info : QSerialPortInfo::availablePorts()) {
        const QString desc =
            info.description().isEmpty() ? QString() : QStringLiteral(" — ") + info.description();
        m_port->addItem(info.systemLocation() + desc, info.systemLocation());
    }
    const int i = m_port->findText(current);
    if (i >= 0) {
        m_port->setCurrentIndex(i);
    } else if (!current.isEmpty()) {
        m_port->setEditText(current);  // a typed path survives a refresh
    }
}

QString SerialPanel::portText() const {
    const QString text = m_port->currentText().trimmed();
    const int i = m_port->findText(text);
    const QString listed = i >= 0 ? m_port->itemData(i).toString() : QString();
    return listed.isEmpty() ? text : listed;
}

void SerialPanel::showPortError(const QString& message) {
    m_portError->setText(message);
    m_portError->setVisible(!message.isEmpty());
    if (!message.isEmpty()) log(QStringLiteral("err"), tr("cannot connect: %1").arg(message));
}

void SerialPanel::setProfile(const RobotProfile& p) {
    if (isConnected()) disconnectRobot();
    m_profile = p;
    m_sim.reset();  // the simulated robot takes the new profile at the next connect
    m_profileLabel->setText(tr("Profile: %1").arg(QString::fromStdString(p.name)));
    m_baud->setCurrentIndex(std::max(0, m_baud->findData(p.serial.baud)));
    m_parity->setCurrentIndex(std::max(0, m_parity->findData(QString(QLatin1Char(p.serial.parity)))));
    m_stop->setCurrentIndex(std::max(0, m_stop->findData(p.serial.stopBits)));
    m_flow->setCurrentIndex(std::max(0, m_flow->findData(QString::fromStdString(p.serial.flow))));
    m_speed->setRange(1,
                      p.speedCapPct);  // the cap is the spin box's maximum: a higher speed cannot be entered
    m_speed->setValue(p.defaultSpeedPct);
    prepare();
}

void SerialPanel::setSimulatorOptions(const SimOptions& o) {
    m_simOptions = o;
    if (!isConnected()) m_sim.reset();
}

void SerialPanel::setConfirmHandler(std::function<bool(const QString&)> confirm) {
    m_confirm = std::move(confirm);
}

bool SerialPanel::isConnected() const {
    return m_transport && m_transport->isOpen();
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
    QScrollBar* bar = m_console->verticalScrollBar();
    const bool follow = bar->value() >= bar->maximum();
    m_console->appendPlainText(line);
    if (follow) bar->setValue(bar->maximum());
}

bool SerialPanel::openTransport() {
    const QString port = portText();
    if (port == simulatedPortName()) {
        if (!m_sim) m_sim = std::make_unique<SimTransport>(m_profile, m_simOptions);
        m_transport = m_sim.get();
        return true;
    }
    QString error;
    const QString dev = resolvePortDevice(port, &error);
    if (dev.isEmpty()) {
        showPortError(error);
        return false;
    }
    if (dev != port) log(QStringLiteral("info"), tr("%1 is %2").arg(port, dev));
    SerialSettings s = m_profile.serial;
    s.baud = m_baud->currentData().toInt();
    s.parity = m_parity->currentData().toString().toLatin1().at(0);
    s.stopBits = m_stop->currentData().toInt();
    s.flow = m_flow->currentData().toString().toStdString();
    m_serial = std::make_unique<SerialTransport>(dev, s);
    m_transport = m_serial.get();
    return true;
}

void SerialPanel::connectRobot() {
    if (m_transport) return;
    showPortError(QString());
    if (!openTransport()) return;
    m_link = std::make_unique<RobotLink>(m_transport);
    m_sender = std::make_unique<Sender>(m_link.get(), m_profile);
    connect(m_link.get(), &RobotLink::traffic, this, &SerialPanel::log);
    connect(m_link.get(), &RobotLink::commandFinished, this, &SerialPanel::onCommandFinished);
    connect(m_transport, &Transport::opened, this, [this] {
        log(QStringLiteral("info"), tr("connected to %1").arg(m_transport->name()));
        m_connect->setText(tr("Disconnect"));
        emit connectedChanged(true);
        updateEnabled();
        queryState();
    });
    connect(m_transport, &Transport::failed, this, [this](const QString& m) {
        showPortError(m);
        onTransportClosed(m);
    });
    connect(m_transport, &Transport::closed, this, &SerialPanel::onTransportClosed);
    connect(m_sender.get(), &Sender::progress, this, [this](int acked, int total, double el, double rem) {
        m_progress->setRange(0, total);
        m_progress->setValue(acked);
        m_progressText->setText(tr("waypoint %1/%2 · elapsed %3 s · remaining %4 s")
                                    .arg(acked)
                                    .arg(total)
                                    .arg(el, 0, 'f', 1)
                                    .arg(rem, 0, 'f', 1));
        // The arm stands at the waypoint it just acknowledged: that is its live pose between reads.
        if (m_sender && acked > 0 && acked <= static_cast<int>(m_sender->path().waypoints.size())) {
            showRobotPose(m_sender->path().waypoints[static_cast<size_t>(acked - 1)]);
        }
    });
    connect(m_sender.get(), &Sender::stateChanged, this, &SerialPanel::onSenderState);
    connect(m_sender.get(), &Sender::finished, this, &SerialPanel::onSenderFinished);
    m_transport->open();
}

void SerialPanel::onTransportClosed(const QString& reason) {
    if (!m_transport) return;
    log(QStringLiteral("info"), reason.isEmpty() ? tr("disconnected") : tr("disconnected: %1").arg(reason));
    // The sender has reported its failure through the link already; keep the resume point. The
    // close can arrive from inside the link's own signal chain (a command finishing with the
    // line's death), so the link and the sender are deleted once control is back in the event
    // loop, and stop talking to us now.
    if (m_link && m_sender) m_link->disconnect(m_sender.get());
    if (m_sender) {
        m_sender->disconnect(this);
        m_sender.release()->deleteLater();
    }
    if (m_link) {
        m_link->disconnect(this);
        m_link.release()->deleteLater();
    }
    m_transport = nullptr;
    ++m_connection;
    m_pendingSend.reset();
    m_senderState = Sender::State::Idle;  // the next connection has a new sender
    if (m_sendingApproach) {
        m_sendingApproach = false;
        clearApproach();
    }
    if (m_serial) m_serial.release()->deleteLater();  // the close came from its own signal
    m_connect->setText(tr("Connect"));
    emit connectedChanged(false);
    emit robotPoseChanged(Vec());  // no live pose while disconnected
    updateEnabled();
}

void SerialPanel::disconnectRobot() {
    if (!m_transport) return;
    if (m_sender &&
        (m_sender->state() == Sender::State::Running || m_sender->state() == Sender::State::Paused)) {
        m_sender->abort();
    }
    if (m_transport->isOpen()) {
        m_transport->close();
    } else {
        onTransportClosed(QString());
    }
}

void SerialPanel::halt() {
    if (!m_link) return;
    if (m_sender &&
        (m_sender->state() == Sender::State::Running || m_sender->state() == Sender::State::Paused)) {
        m_sender->abort();  // halts and ends the transfer
    } else {
        m_link->halt();
    }
}

void SerialPanel::queryState() {
    if (!m_link || !isConnected()) return;
    m_link->command(QStringLiteral("w"), kStateTimeoutMs);
    m_link->command(QStringLiteral("status"), kStateTimeoutMs);
}

QString SerialPanel::refuseManual(const QString& line) const {
    const ParsedCommand pc = parseCommandLine(line.toStdString());
    if (!pc.ok() || !pc.spec) return {};  // the robot answers those with its own error
    if (pc.name == "speed" && !pc.numbers.empty() && pc.numbers[0] > m_profile.speedCapPct) {
        return tr("speed %1 is above the profile's cap of %2 %")
            .arg(pc.numbers[0])
            .arg(m_profile.speedCapPct);
    }
    if (pc.name != "ma" && pc.name != "joint" && pc.name != "jointto") return {};
    Joints target{};
    if (pc.name == "ma") {
        for (size_t i = 0; i < kAxes; ++i) target[i] = pc.numbers[i];
    } else {
        if (!m_lastPose) return tr("the current pose is unknown: press Read pose first");
        target = *m_lastPose;
        const auto ax = static_cast<size_t>(pc.numbers[0]) - 1;
        target[ax] = pc.name == "joint" ? target[ax] + pc.numbers[1] : pc.numbers[1];
    }
    if (const auto v = checkLimits(m_profile, {target})) {
        return tr("outside the profile's joint limits: %1").arg(QString::fromStdString(v->text(m_profile)));
    }
    return {};
}

void SerialPanel::sendManual(const QString& line) {
    if (!m_link || !isConnected()) {
        log(QStringLiteral("err"), tr("not connected"));
        return;
    }
    if (m_sender && m_sender->state() == Sender::State::Running) {
        log(QStringLiteral("err"), tr("a path is being sent; only Halt is available"));
        return;
    }
    if (const QString why = refuseManual(line); !why.isEmpty()) {
        log(QStringLiteral("err"), tr("not sent: %1").arg(why));
        return;
    }
    const ParsedCommand pc = parseCommandLine(line.toStdString());
    // A motion may take long: allow the slowest axis a full turn at 1 %.
    const int timeout = pc.spec && pc.spec->motion ? 600000 : kStateTimeoutMs;
    m_link->command(line, timeout);
    if (pc.spec && pc.spec->motion) queryState();
}

void SerialPanel::onCommandFinished(const QString& line, const QStringList& reply, const QString& error) {
    if (line == QLatin1String("w") && m_pendingSend && m_pendingSkip > 0) {
        --m_pendingSkip;  // a read queued before the send was asked for: possibly stale
    } else if (line == QLatin1String("w") && m_pendingSend) {
        const int from = *std::exchange(m_pendingSend, std::nullopt);
        Joints at{};
        bool parsed = false;
        for (const QString& r : reply) parsed = parsed || parseJointsLine(r.toStdString(), at);
        if (!error.isEmpty() || !parsed) {
            refuseSend(tr("cannot read the arm's pose (%1); nothing was sent")
                           .arg(error.isEmpty() ? tr("no JOINTS line in the reply to 'w'") : error));
        } else {
            // Not from inside the link's signal: the confirmation is a modal dialog.
            QTimer::singleShot(0, this, [this, from, at] { checkPoseThenConfirm(from, at); });
        }
    }
    if (!error.isEmpty()) return;  // logged by the link
    if (line == QLatin1String("w")) {
        for (const QString& r : reply) {
            Joints j{};
            if (!parseJointsLine(r.toStdString(), j)) continue;
            m_lastPose = j;
            showRobotPose(j);
            QStringList parts;
            for (size_t i = 0; i < kAxes; ++i) {
                parts << QStringLiteral("%1 %2°").arg(QString::fromStdString(m_profile.axes[i].name),
                                                      deg(j[i]));
            }
            m_joints->setText(parts.join(QStringLiteral(" · ")));
            if (m_pendingTeach && m_scenario) {
                m_pendingTeach = false;
                emit teachRequested(jointsToLinkAngles(m_profile, j, m_scenario->dof()), m_pendingTeachGoal);
            }
        }
    } else if (line == QLatin1String("status")) {
        m_state->setText(reply.join(QStringLiteral(" · ")));
    }
}

void SerialPanel::showRobotPose(const Joints& j) {
    if (m_scenario && approachObstacle(m_profile, j, m_scenario->dof()).empty()) {
        emit robotPoseChanged(jointsToLinkAngles(m_profile, j, m_scenario->dof()));
    }
}

void SerialPanel::teach(bool asGoal) {
    if (!m_link || !m_scenario) return;
    m_pendingTeach = true;
    m_pendingTeachGoal = asGoal;
    m_link->command(QStringLiteral("w"), kStateTimeoutMs);
}

void SerialPanel::setPlan(const hppm::Scenario& scenario, const hppm::PlanResult& result) {
    m_scenario = scenario;
    m_rows = result.ok() ? result.path : std::vector<Vec>{};
    m_resumeFrom = -1;
    m_outcome->clear();
    prepare();
}

void SerialPanel::prepare() {
    ++m_planGeneration;  // an approach planned for the previous path no longer applies
    if (!m_sendingApproach) clearApproach();
    m_prepared.reset();
    m_prepareError.clear();
    if (m_rows.empty()) {
        m_prepareError = m_scenario ? tr("the scenario has no verified path") : tr("no planned path");
    } else {
        const PrepareResult pr = preparePath(m_profile, m_rows, m_speed->value());
        if (pr.ok()) {
            m_prepared = pr.path;
        } else {
            m_prepareError = tr("refused: %1").arg(QString::fromStdString(pr.error));
        }
    }
    if (m_summary) m_summary->setText(pathSummary());
    updateEnabled();
    emit pathPrepared();
}

int SerialPanel::speedPct() const {
    return m_speed->value();
}

QString SerialPanel::transferStatus() const {
    return m_status->text();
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
        .arg(m_profile.speedCapPct)
        .arg(p.maxStepDeg, 0, 'f', 3);
}

QString SerialPanel::targetName(int from) const {
    return from == 0 ? tr("the path's start (waypoint 0)")
                     : tr("the resume waypoint %1 (the last acknowledged)").arg(from - 1);
}

void SerialPanel::setStatus(const QString& text, bool toLog) {
    m_status->setText(text);
    if (toLog) log(QStringLiteral("info"), text);
}

void SerialPanel::refuseSend(const QString& message) {
    m_outcome->setText(tr("Not sent: %1").arg(message));
    setStatus(tr("Not sent"), false);
    log(QStringLiteral("err"), m_outcome->text());
    updateEnabled();
}

void SerialPanel::requestSend(int from) {
    if (!m_prepared || !m_sender || !m_link || !isConnected() || m_pendingSend || m_planningApproach) return;
    if (m_sender->state() == Sender::State::Running || m_sender->state() == Sender::State::Paused) return;
    // Where is the arm now? The pose read at connect may be stale (a pendant, another program).
    m_pendingSend = from;
    m_pendingSkip = m_link->outstanding(QStringLiteral("w"));  // earlier reads answer first: not ours
    m_outcome->clear();
    setStatus(tr("Reading the arm's pose before asking to send…"), false);
    m_link->command(QStringLiteral("w"), kStateTimeoutMs);
    updateEnabled();
}

void SerialPanel::checkPoseThenConfirm(int from, const Joints& at) {
    if (!m_prepared || !m_sender || !isConnected()) {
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
    if (m_approach->isChecked()) {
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
                           : jointsToLinkAngles(m_profile, p.waypoints[t], m_scenario->dof());
    m_planningApproach = true;
    setStatus(tr("Planning an approach from the arm's pose to %1…").arg(targetName(from)), false);
    updateEnabled();
    const int generation = m_planGeneration;
    const int connection = m_connection;
    auto* watcher = new QFutureWatcher<ApproachPlan>(this);
    connect(
        watcher, &QFutureWatcherBase::finished, this, [this, watcher, from, away, generation, connection] {
            watcher->deleteLater();
            m_planningApproach = false;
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
        QtConcurrent::run([s = *m_scenario, prof = m_profile, at, target, tj = p.waypoints[t],
                           speed = p.speedPct] { return planApproach(s, prof, at, target, tj, speed); }));
}

void SerialPanel::onApproachPlanned(int from, const QString& away, const ApproachPlan& a) {
    if (!isConnected() || !m_sender) return refuseSend(tr("disconnected while the approach was planned"));
    if (!a.ok()) {
        return refuseSend(away + tr(" No verified approach: %1. Move the arm to %2 (Ready, Home or a manual "
                                    "command), or tick \"Allow an unplanned first move\".")
                                     .arg(QString::fromStdString(a.error), targetName(from)));
    }
    m_approachPath = a.path;
    m_approachRows = a.rows;
    m_approachFor = from;
    emit approachPlanned(m_approachRows);
    const PreparedPath& ap = *a.path;
    const QString what =
        tr("Planned approach: %1 waypoints from the arm's pose to %2, verified collision-free "
           "(min clearance %3), %4 s at %5 %")
            .arg(ap.waypoints.size())
            .arg(targetName(from))
            .arg(a.minClearance, 0, 'g', 3)
            .arg(ap.seconds, 0, 'f', 1)
            .arg(ap.speedPct);
    m_outcome->setText(away + QLatin1Char(' ') + what);
    log(QStringLiteral("info"), what);
    const QString question =
        tr("%1\n\nSend a planned approach first?\n\nApproach: %2 waypoints from the arm's pose "
           "to %3, "
           "planned "
           "with the path's planner and verified collision-free (min clearance %4)\nPredicted "
           "duration: %5 "
           "s\n"
           "Speed: %6 % (cap %7 %)\nJoint limits: OK (%8)\nMax joint step: %9°\n\nThe path "
           "itself is not "
           "sent now: once the arm stands at its start you are asked again.\n\nKeep a hand on "
           "the emergency "
           "stop. HALT stops the arm at once.")
            .arg(away, QString::number(ap.waypoints.size()), targetName(from))
            .arg(a.minClearance, 0, 'g', 3)
            .arg(ap.seconds, 0, 'f', 1)
            .arg(ap.speedPct)
            .arg(m_profile.speedCapPct)
            .arg(QString::fromStdString(m_profile.name))
            .arg(ap.maxStepDeg, 0, 'f', 3);
    if (!m_confirm || !m_confirm(question)) {
        clearApproach();
        return refuseSend(away + tr(" The planned approach was declined."));
    }
    m_sendingApproach = true;
    m_progress->setRange(0, static_cast<int>(ap.waypoints.size()));
    m_progress->setValue(0);
    log(QStringLiteral("info"), tr("sending the planned approach (%1 waypoints)").arg(ap.waypoints.size()));
    m_sender->start(ap, 0,
                    false);  // the arm must stand at the approach's first waypoint, its pose
    updateEnabled();
}

void SerialPanel::clearApproach() {
    const bool had = m_approachPath.has_value();
    m_approachPath.reset();
    m_approachRows.clear();
    m_approachFor = -1;
    if (had) emit approachPlanned({});
}

void SerialPanel::confirmAndStart(int from, const QString& warning) {
    if (!m_prepared || !m_sender || !isConnected()) return;
    const PreparedPath& p = *m_prepared;
    QString summary =
        tr("Send %1 to the robot?\n\nWaypoints: %2 (from waypoint %3)\nPredicted duration: %4 s\n"
           "Speed: %5 % (cap %6 %)\nJoint limits: OK (%7)\nMax joint step: %8°")
            .arg(m_scenario ? QString::fromStdString(m_scenario->name) : tr("the path"))
            .arg(p.waypoints.size())
            .arg(from)
            .arg(p.seconds - (from > 0 ? p.seconds - p.remainingSeconds(from - 1) : 0), 0, 'f', 1)
            .arg(p.speedPct)
            .arg(m_profile.speedCapPct)
            .arg(QString::fromStdString(m_profile.name))
            .arg(p.maxStepDeg, 0, 'f', 3);
    if (!warning.isEmpty()) summary += tr("\n\nWARNING: %1").arg(warning);
    summary += tr("\n\nKeep a hand on the emergency stop. HALT stops the arm at once.");
    if (!m_confirm || !m_confirm(summary)) {
        setStatus(tr("Not sent: the send was cancelled"), true);
        updateEnabled();
        return;
    }
    m_outcome->clear();
    m_progress->setRange(0, static_cast<int>(p.waypoints.size()));
    m_progress->setValue(from);
    m_transferFrom = from;
    m_sender->start(p, from, !warning.isEmpty() && m_approach->isChecked());
    updateEnabled();
}

void SerialPanel::sendPath() {
    requestSend(0);
}

void SerialPanel::resumePath() {
    if (m_resumeFrom < 0) return;
    requestSend(m_resumeFrom);
}

void SerialPanel::onSenderState(Sender::State state) {
    const Sender::State before = std::exchange(m_senderState, state);
    const int done = m_sender ? m_sender->lastAcked() + 1 : 0;
    const int total = m_sender ? m_sender->total() : 0;
    const QString what = m_sendingApproach ? tr("approach") : tr("path");
    switch (state) {
        case Sender::State::Running:
            if (before == Sender::State::Paused) {
                setStatus(tr("Resumed (%1): from waypoint %2 of %3").arg(what).arg(done + 1).arg(total),
                          true);
            } else if (!m_sendingApproach && m_transferFrom > 0) {
                setStatus(
                    tr("Resumed after a failure: from waypoint %1 of %2").arg(m_transferFrom + 1).arg(total),
                    true);
            } else {
                setStatus(tr("Sending the %1: %2 waypoints").arg(what).arg(total), false);
            }
            break;
        case Sender::State::Paused:
            setStatus(tr("Paused at waypoint %1 of %2 (%3)").arg(done).arg(total).arg(what), true);
            break;
        case Sender::State::Aborted:
            setStatus(
                tr("Halted at waypoint %1 of %2 (%3, aborted by the user)").arg(done).arg(total).arg(what),
                true);
            break;
        case Sender::State::Failed:
            setStatus(tr("Stopped at waypoint %1 of %2 (%3)").arg(done).arg(total).arg(what), true);
            break;
        case Sender::State::Done:
            setStatus(m_sendingApproach ? tr("Approach done: the arm is at %1").arg(targetName(m_approachFor))
                                        : tr("Done: the arm is at the goal (%1 waypoints)").arg(total),
                      true);
            break;
        case Sender::State::Idle:
            break;
    }
    updateEnabled();
}

void SerialPanel::onSenderFinished(bool ok, const QString& msg, int last) {
    // "last acknowledged waypoint -1" only says that nothing of this transfer was acknowledged.
    QString shown = msg;
    if (last < 0)
        shown.remove(QRegularExpression(QStringLiteral("; last acknowledged waypoint -1( of \\d+)?")));
    if (m_sendingApproach) {
        m_sendingApproach = false;
        const int from = m_approachFor;
        clearApproach();
        if (!ok) {
            m_outcome->setText(tr("The approach stopped: %1. The path was not sent; Send path… plans a new "
                                  "approach from where the arm stands.")
                                   .arg(shown));
            log(QStringLiteral("err"), m_outcome->text());
            updateEnabled();
            if (isConnected()) queryState();
            return;
        }
        log(QStringLiteral("info"), tr("approach done; asking to send the path"));
        QTimer::singleShot(0, this,
                           [this, from] { requestSend(from); });  // pose again, then its confirmation
        updateEnabled();
        return;
    }
    m_resumeFrom = ok ? -1 : last + 1;
    m_outcome->setText(ok ? tr("Done: %1").arg(shown)
                          : tr("Stopped: %1. Resume sends from waypoint %2.").arg(shown).arg(last + 1));
    log(ok ? QStringLiteral("info") : QStringLiteral("err"), m_outcome->text());
    emit transferFinished(ok, msg);
    updateEnabled();
    if (isConnected()) queryState();
}

void SerialPanel::updateEnabled() {
    const bool connected = isConnected();
    const bool sending = m_sender && m_sender->state() == Sender::State::Running;
    const bool paused = m_sender && m_sender->state() == Sender::State::Paused;
    const bool busy = sending || paused || m_pendingSend || m_planningApproach;
    m_port->setEnabled(!m_transport);
    m_refresh->setEnabled(!m_transport);
    for (QWidget* w : {static_cast<QWidget*>(m_baud), static_cast<QWidget*>(m_parity),
                       static_cast<QWidget*>(m_stop), static_cast<QWidget*>(m_flow)}) {
        w->setEnabled(!m_transport);
    }
    m_haltButton->setEnabled(connected);  // Halt is always available while connected
    for (QPushButton* b : {m_home, m_ready, m_readPose}) b->setEnabled(connected && !busy);
    m_teachStart->setEnabled(connected && !busy && m_scenario.has_value());
    m_teachGoal->setEnabled(connected && !busy && m_scenario.has_value());
    m_send->setEnabled(connected && !busy && m_prepared.has_value());
    m_speed->setEnabled(!busy);
    m_approach->setEnabled(!busy);
    m_pause->setEnabled(sending);
    m_resumeButton->setEnabled(paused);
    m_abort->setEnabled(sending || paused);
    m_resumeFailed->setEnabled(connected && !busy && m_prepared.has_value() && m_resumeFrom > 0);
    m_commandLine->setEnabled(connected && !sending);
    m_export->setEnabled(m_prepared.has_value());
}

QString SerialPanel::exportRapl3(const QString& path) {
    if (!m_prepared) return m_prepareError;
    const std::string scenario = m_scenario ? m_scenario->name : std::string("path");
    const std::string text = rapl3Program(m_profile, *m_prepared, {scenario + " (studio)", m_profile.name});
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
    QFile f(path);
    if (!f.open(QIODevice::WriteOnly | QIODevice::Text)) {
        log(QStringLiteral("err"), tr("cannot write %1: %2").arg(path, f.errorString()));
        return;
    }
    f.write(m_consoleLines.join(QLatin1Char('\n')).toUtf8() + '\n');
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
    text->setPlainText(QString::fromUtf8(profileJson(m_profile)));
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
