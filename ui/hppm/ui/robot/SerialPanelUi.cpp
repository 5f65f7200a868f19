// The robot dock's boxes (connection, robot, path, console) and its file dialogs (RAPL-3 export, transfer
// log, robot profile).
#include <QCheckBox>
#include <QComboBox>
#include <QDialog>
#include <QDialogButtonBox>
#include <QDir>
#include <QFileDialog>
#include <QGridLayout>
#include <QGroupBox>
#include <QHBoxLayout>
#include <QLabel>
#include <QLineEdit>
#include <QMessageBox>
#include <QPlainTextEdit>
#include <QProgressBar>
#include <QPushButton>
#include <QScrollArea>
#include <QShortcut>
#include <QSpinBox>
#include <QSplitter>
#include <QVBoxLayout>

#include "hppm/io/ProfileJson.h"
#include "hppm/io/Save.h"
#include "hppm/robot/Rapl3.h"
#include "hppm/serial/RobotSession.h"
#include "hppm/serial/TransferWorkflow.h"
#include "hppm/ui/robot/SerialPanel.h"

namespace hppm::ui {

using namespace hppm::robot;

void SerialPanel::buildUi() {
    // Two bars that never scroll away (the connection with HALT; the transfer with Send, Move to start and
    // the progress), then the details beside the console, so HALT, Send, the progress and the console are on
    // screen whenever the dock is, even 230 px tall.
    auto* body = new QWidget(this);
    auto* top = new QVBoxLayout(body);
    top->setContentsMargins(4, 2, 4, 2);
    top->setSpacing(3);
    top->addLayout(buildConnectionBar(body));
    top->addLayout(buildTransferBar(body));
    m_path.status = new QLabel(tr("No transfer"), body);
    m_path.status->setObjectName(QStringLiteral("transferStatus"));
    m_path.status->setStyleSheet(QStringLiteral("font-weight: bold"));
    m_path.status->setTextInteractionFlags(Qt::TextSelectableByMouse);
    // One line, elided by the layout, full text in the tooltip: the bars below never move.
    m_path.status->setSizePolicy(QSizePolicy::Ignored, QSizePolicy::Fixed);
    connect(m_workflow.get(), &TransferWorkflow::statusChanged, m_path.status, &QLabel::setToolTip);
    top->addWidget(m_path.status);
    auto* split = new QSplitter(Qt::Horizontal, body);
    split->setObjectName(QStringLiteral("robotSplit"));
    split->setChildrenCollapsible(false);
    auto* details = new QWidget(split);
    auto* dl = new QVBoxLayout(details);
    dl->setContentsMargins(0, 0, 0, 0);
    dl->addWidget(buildStateBox(details));
    dl->addWidget(buildPathBox(details));
    dl->addWidget(buildConnectionBox(details));
    dl->addStretch(1);
    auto* scroll = new QScrollArea(split);
    scroll->setObjectName(QStringLiteral("robotDetails"));
    scroll->setWidget(details);
    scroll->setWidgetResizable(true);
    scroll->setFrameShape(QFrame::NoFrame);
    // The details follow the column's width (their labels wrap); they scroll up and down only, so no line
    // is ever cut on the right.
    scroll->setHorizontalScrollBarPolicy(Qt::ScrollBarAlwaysOff);
    split->addWidget(scroll);
    split->addWidget(buildConsole(split));
    split->setStretchFactor(0, 1);
    split->setStretchFactor(1, 1);
    split->setSizes({460, 460});
    top->addWidget(split, 1);
    setWidget(body);
    updateEnabled();
}

QHBoxLayout* SerialPanel::buildConnectionBar(QWidget* body) {
    auto* row = new QHBoxLayout;
    m_conn.port = new QComboBox(body);
    m_conn.port->setObjectName(QStringLiteral("port"));
    // Editable: any device path can be typed, e.g. the symlink `hppm sim --link PATH` keeps.
    m_conn.port->setEditable(true);
    m_conn.port->setInsertPolicy(QComboBox::NoInsert);
    m_conn.port->setMinimumContentsLength(16);
    m_conn.port->setSizeAdjustPolicy(QComboBox::AdjustToMinimumContentsLengthWithIcon);
    m_conn.port->lineEdit()->setPlaceholderText(tr("device path, e.g. /dev/ttyUSB0 or /tmp/robot"));
    m_conn.port->setToolTip(tr("Pick a port or type any device path; symbolic links are followed"));
    m_conn.refresh = new QPushButton(tr("Refresh"), body);
    m_conn.refresh->setObjectName(QStringLiteral("refresh"));
    m_conn.refresh->setToolTip(tr("List the serial ports again"));
    m_conn.connect = new QPushButton(tr("Connect"), body);
    m_conn.connect->setObjectName(QStringLiteral("connect"));
    // As wide for "Disconnect" as for "Connect": the bar does not shift.
    m_conn.connect->setMinimumWidth(m_conn.connect->fontMetrics().horizontalAdvance(tr("Disconnect")) + 24);
    m_robot.halt = new QPushButton(tr("HALT"), body);
    m_robot.halt->setObjectName(QStringLiteral("halt"));
    m_robot.halt->setStyleSheet(QStringLiteral(
        "QPushButton:enabled { background: #c62828; color: white; font-weight: bold; padding: 2px 14px; }"));
    m_robot.halt->setToolTip(
        tr("Sends Ctrl-Z at once, ahead of anything queued (Esc while the dock has the "
           "focus)"));
    auto* haltKey = new QShortcut(QKeySequence(Qt::Key_Escape), this, this, &SerialPanel::halt,
                                  Qt::WidgetWithChildrenShortcut);
    Q_UNUSED(haltKey)
    row->addWidget(new QLabel(tr("Port"), body));
    row->addWidget(m_conn.port, 1);
    row->addWidget(m_conn.refresh);
    row->addWidget(m_conn.connect);
    row->addSpacing(12);
    row->addWidget(m_robot.halt);
    connect(m_conn.refresh, &QPushButton::clicked, this, &SerialPanel::refreshPorts);
    connect(m_conn.connect, &QPushButton::clicked, this,
            [this] { isConnected() ? disconnectRobot() : connectRobot(); });
    connect(m_robot.halt, &QPushButton::clicked, this, &SerialPanel::halt);
    return row;
}

QHBoxLayout* SerialPanel::buildTransferBar(QWidget* body) {
    auto* row = new QHBoxLayout;
    m_path.send = new QPushButton(tr("Send path…"), body);
    m_path.send->setObjectName(QStringLiteral("send"));
    m_path.moveToStart = new QPushButton(tr("Move to start…"), body);
    m_path.moveToStart->setObjectName(QStringLiteral("moveToStart"));
    m_path.moveToStart->setToolTip(
        tr("Plan a collision-free approach from the arm's pose to the path's start (the path's planner and "
           "verifier) and send it after your confirmation; the path itself is not sent"));
    m_path.pause = new QPushButton(tr("Pause"), body);
    m_path.resume = new QPushButton(tr("Resume"), body);
    m_path.abort = new QPushButton(tr("Abort"), body);
    m_path.speed = new QSpinBox(body);
    m_path.speed->setObjectName(QStringLiteral("speed"));
    m_path.speed->setSuffix(QStringLiteral(" %"));
    m_path.speed->setToolTip(tr("Speed of the transfer; the profile's cap is the largest value"));
    m_path.progress = new QProgressBar(body);
    m_path.progress->setObjectName(QStringLiteral("progress"));
    m_path.progress->setFormat(tr("no transfer"));  // "%v/%m" once one starts
    m_path.progress->setRange(0, 1);
    m_path.progress->setValue(0);
    m_path.progress->setMinimumWidth(120);
    for (QPushButton* b : {m_path.send, m_path.moveToStart, m_path.pause, m_path.resume, m_path.abort})
        row->addWidget(b);
    row->addWidget(new QLabel(tr("Speed"), body));
    row->addWidget(m_path.speed);
    row->addWidget(m_path.progress, 1);
    connect(m_path.send, &QPushButton::clicked, this, &SerialPanel::sendPath);
    connect(m_path.moveToStart, &QPushButton::clicked, this, &SerialPanel::moveToStart);
    connect(m_path.pause, &QPushButton::clicked, this, [this] { m_session->pause(); });
    connect(m_path.resume, &QPushButton::clicked, this, [this] { m_session->resume(); });
    connect(m_path.abort, &QPushButton::clicked, this, [this] { m_session->halt(); });
    return row;
}

QWidget* SerialPanel::buildConsole(QWidget* parent) {
    auto* box = new QWidget(parent);
    auto* lay = new QVBoxLayout(box);
    lay->setContentsMargins(0, 0, 0, 0);
    m_console.view = new QPlainTextEdit(box);
    m_console.view->setObjectName(QStringLiteral("console"));
    m_console.view->setReadOnly(true);
    m_console.view->setMaximumBlockCount(20000);
    m_console.view->setFont(QFont(QStringLiteral("monospace")));
    m_console.view->setMinimumHeight(3 * m_console.view->fontMetrics().lineSpacing() + 8);
    lay->addWidget(m_console.view, 1);
    auto* cmdRow = new QHBoxLayout;
    m_console.commandLine = new QLineEdit(box);
    m_console.commandLine->setObjectName(QStringLiteral("commandLine"));
    m_console.commandLine->setPlaceholderText(tr("command, e.g. w, status, speed 10, jointto 2 45"));
    auto* sendCmd = new QPushButton(tr("Send"), box);
    cmdRow->addWidget(m_console.commandLine, 1);
    cmdRow->addWidget(sendCmd);
    lay->addLayout(cmdRow);
    auto submit = [this] {
        const QString line = m_console.commandLine->text().trimmed();
        if (line.isEmpty()) return;
        m_console.commandLine->clear();
        sendManual(line);
    };
    connect(m_console.commandLine, &QLineEdit::returnPressed, this, submit);
    connect(sendCmd, &QPushButton::clicked, this, submit);
    return box;
}

QWidget* SerialPanel::buildConnectionBox(QWidget* body) {
    auto* conn = new QGroupBox(tr("Serial settings and profile"), body);
    auto* cl = new QGridLayout(conn);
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
    m_conn.profile = new QLabel(conn);
    m_conn.profile->setObjectName(QStringLiteral("profileName"));
    m_conn.profile->setWordWrap(true);  // a long profile name wraps instead of widening the column
    auto* loadProfile = new QPushButton(tr("Profile…"), conn);
    auto* editProfileButton = new QPushButton(tr("Edit…"), conn);
    cl->addWidget(m_conn.portError, 0, 0, 1, 4);
    cl->addWidget(new QLabel(tr("Baud"), conn), 1, 0);
    cl->addWidget(m_conn.baud, 1, 1);
    cl->addWidget(new QLabel(tr("Parity"), conn), 1, 2);
    cl->addWidget(m_conn.parity, 1, 3);
    cl->addWidget(new QLabel(tr("Stop"), conn), 2, 0);
    cl->addWidget(m_conn.stop, 2, 1);
    cl->addWidget(new QLabel(tr("Flow"), conn), 2, 2);
    cl->addWidget(m_conn.flow, 2, 3);
    cl->addWidget(m_conn.profile, 3, 0, 1, 4);
    auto* profileButtons = new QHBoxLayout;
    profileButtons->addWidget(loadProfile);
    profileButtons->addWidget(editProfileButton);
    profileButtons->addStretch(1);
    cl->addLayout(profileButtons, 4, 0, 1, 4);
    connect(loadProfile, &QPushButton::clicked, this, &SerialPanel::loadProfileFile);
    connect(editProfileButton, &QPushButton::clicked, this, &SerialPanel::editProfile);
    return conn;
}

QWidget* SerialPanel::buildStateBox(QWidget* body) {
    auto* state = new QGroupBox(tr("Robot"), body);
    auto* sl = new QGridLayout(state);
    m_robot.joints = new QLabel(tr("joints: unknown"), state);
    m_robot.joints->setObjectName(QStringLiteral("robotJoints"));
    m_robot.joints->setTextInteractionFlags(Qt::TextSelectableByMouse);
    m_robot.joints->setWordWrap(true);
    m_robot.state = new QLabel(tr("state: unknown"), state);
    m_robot.state->setObjectName(QStringLiteral("robotState"));
    m_robot.state->setWordWrap(true);
    m_robot.warning = new QLabel(state);
    m_robot.warning->setObjectName(QStringLiteral("robotWarning"));
    m_robot.warning->setWordWrap(true);
    m_robot.warning->setStyleSheet(QStringLiteral("color: #c62828; font-weight: bold"));
    m_robot.warning->hide();
    m_robot.home = new QPushButton(tr("Home"), state);
    m_robot.ready = new QPushButton(tr("Ready"), state);
    m_robot.readPose = new QPushButton(tr("Read pose"), state);
    m_robot.teachStart = new QPushButton(tr("Teach start"), state);
    m_robot.teachGoal = new QPushButton(tr("Teach goal"), state);
    m_robot.teachStart->setToolTip(
        tr("Read the arm's pose and make it the scenario's start (one undo step)"));
    m_robot.teachGoal->setToolTip(tr("Read the arm's pose and make it the scenario's goal (one undo step)"));
    sl->addWidget(m_robot.joints, 0, 0, 1, 3);
    sl->addWidget(m_robot.state, 1, 0, 1, 3);
    sl->addWidget(m_robot.warning, 2, 0, 1, 3);
    sl->addWidget(m_robot.home, 3, 0);
    sl->addWidget(m_robot.ready, 3, 1);
    sl->addWidget(m_robot.readPose, 3, 2);
    sl->addWidget(m_robot.teachStart, 4, 0);
    sl->addWidget(m_robot.teachGoal, 4, 1);
    connect(m_robot.home, &QPushButton::clicked, this, [this] { sendManual(QStringLiteral("home")); });
    connect(m_robot.ready, &QPushButton::clicked, this, [this] { sendManual(QStringLiteral("ready")); });
    connect(m_robot.readPose, &QPushButton::clicked, this, &SerialPanel::queryState);
    connect(m_robot.teachStart, &QPushButton::clicked, this, [this] { teach(false); });
    connect(m_robot.teachGoal, &QPushButton::clicked, this, [this] { teach(true); });
    return state;
}

QWidget* SerialPanel::buildPathBox(QWidget* body) {
    auto* path = new QGroupBox(tr("Path"), body);
    auto* pl = new QGridLayout(path);
    m_path.summary = new QLabel(tr("no planned path"), path);
    m_path.summary->setObjectName(QStringLiteral("pathSummary"));
    m_path.summary->setWordWrap(true);
    m_path.approach = new QCheckBox(tr("Allow an unplanned first move (once)"), path);
    m_path.approach->setToolTip(tr(
        "For the next send only: when the arm is not at the path's start (or the resume waypoint), move it "
        "there in one straight joint move that is not checked for collisions, instead of planning an "
        "approach. It unticks itself once used."));
    m_path.approach->setObjectName(QStringLiteral("approach"));
    m_path.resumeFailed = new QPushButton(tr("Resume after failure…"), path);
    m_path.progressText = new QLabel(path);
    m_path.progressText->setObjectName(QStringLiteral("progressText"));
    m_path.outcome = new QLabel(path);
    m_path.outcome->setObjectName(QStringLiteral("transferOutcome"));
    m_path.outcome->setWordWrap(true);
    m_path.outcome->setTextInteractionFlags(Qt::TextSelectableByMouse);
    auto* saveLog = new QPushButton(tr("Save transfer log…"), path);
    m_path.exportRapl3 = new QPushButton(tr("Export RAPL-3…"), path);
    auto* applyLimits = new QPushButton(tr("Apply limits to the scene"), path);
    applyLimits->setObjectName(QStringLiteral("applyLimits"));
    applyLimits->setToolTip(
        tr("Put this profile's joint limits on the scenario's links (one undo step): the plan then stays "
           "within them and the robot does not refuse it for a limit"));
    pl->addWidget(m_path.summary, 0, 0, 1, 2);
    pl->addWidget(m_path.approach, 1, 0, 1, 2);
    pl->addWidget(m_path.progressText, 2, 0, 1, 2);
    pl->addWidget(m_path.outcome, 3, 0, 1, 2);
    pl->addWidget(m_path.resumeFailed, 4, 0);
    pl->addWidget(saveLog, 4, 1);
    pl->addWidget(m_path.exportRapl3, 5, 0);
    pl->addWidget(applyLimits, 5, 1);
    connect(applyLimits, &QPushButton::clicked, this, &SerialPanel::applyLimitsRequested);
    connect(m_path.resumeFailed, &QPushButton::clicked, this, &SerialPanel::resumePath);
    connect(saveLog, &QPushButton::clicked, this, &SerialPanel::saveTransferLog);
    connect(m_path.exportRapl3, &QPushButton::clicked, this, &SerialPanel::exportRapl3Dialog);
    return path;
}

QString SerialPanel::exportRapl3(const QString& path) {
    const std::optional<PreparedPath>& prepared = m_workflow->prepared();
    if (!prepared) return m_workflow->prepareError();
    const std::string scenario = m_scenario ? m_scenario->name : std::string("path");
    const std::string text = rapl3Program(profile(), *prepared, {scenario + " (studio)", profile().name});
    if (const std::string err = io::saveBytes(QByteArray::fromStdString(text), path); !err.empty())
        return QString::fromStdString(err);
    // Said where the user looks: the console, the path box and (exported()) the status bar.
    const PreparedPath& p = *prepared;
    const QString done =
        tr("Wrote %1: a RAPL-3 program of %2 moves at %3 % (predicted %4 s). It is not compiled "
           "yet: r3c on the controller compiles it.")
            .arg(QDir::toNativeSeparators(path))
            .arg(p.waypoints.size())
            .arg(p.speedPct)
            .arg(p.seconds, 0, 'f', 1);
    log(QStringLiteral("info"), done);
    m_path.outcome->setText(done);
    emit exported(done);
    return {};
}

void SerialPanel::exportRapl3Dialog() {
    const QString path = QFileDialog::getSaveFileName(
        this, tr("Export RAPL-3 program"), QStringLiteral("path.r3"), tr("RAPL-3 programs (*.r3)"));
    if (path.isEmpty()) return;
    const QString err = exportRapl3(path);
    if (!err.isEmpty()) {
        QMessageBox::warning(this, tr("Export RAPL-3 program"), err);
        return;
    }
    auto* box = new QMessageBox(QMessageBox::Information, tr("RAPL-3 program written"),
                                m_path.outcome->text(), QMessageBox::Ok, this);
    box->setAttribute(Qt::WA_DeleteOnClose);
    box->open();  // not modal: nothing waits on it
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
