// The robot dock, headless: case1 sent to the in-process simulated robot through the panel, confirmation,
// hang-up and resume, manual command checks, Halt, Teach; the console following new lines; a typed port
// path (the symlink of `hppm sim --link`) and a transfer over that real pseudo-terminal; the not-at-start
// check before the confirmation and the planned approach; the transfer's status (paused, resumed, halted).

#include <QApplication>
#include <QCheckBox>
#include <QComboBox>
#include <QLabel>
#include <QLineEdit>
#include <QPlainTextEdit>
#include <QProcess>
#include <QProgressBar>
#include <QPushButton>
#include <QScrollArea>
#include <QScrollBar>
#include <QSignalSpy>
#include <QtTest>

#include "../TestUtil.h"
#include "../support/SimLines.h"
#include "hppm/geometry/Verifier.h"
#include "hppm/robot/Protocol.h"
#include "hppm/serial/RobotSession.h"
#include "hppm/serial/SimTransport.h"
#include "hppm/ui/robot/SerialPanel.h"

using namespace hppm;
using namespace hppm::robot;

Q_DECLARE_METATYPE(hppm::Vec)
Q_DECLARE_METATYPE(std::vector<hppm::Vec>)

namespace {
using test::maOf;
QStringList maLinesOfFile(const QString& path) {
    QFile f(path);
    if (!f.open(QIODevice::ReadOnly)) return {};
    QStringList out;
    for (const QByteArray& l : f.readAll().split('\n')) {
        if (l.startsWith("ma ")) out << QString::fromUtf8(l);
    }
    return out;
}
// `hppm sim --link PATH` as a separate process, as a user would start it next to the studio.
struct SimProcess {
    QProcess proc;
    QString link, log;
    ~SimProcess() {
        proc.terminate();
        if (!proc.waitForFinished(5000)) proc.kill();
    }
};
Joints asReported(const Joints& j) {  // what `w` reports: three decimals
    Joints r{};
    for (size_t i = 0; i < kAxes; ++i) r[i] = std::round(j[i] * 1000.0) / 1000.0;
    return r;
}
// Types `text` into the editable port field as a user would (select all, type).
void typePort(ui::SerialPanel& p, const QString& text) {
    auto* port = p.findChild<QComboBox*>("port");
    QVERIFY(port && port->isEditable());
    port->lineEdit()->selectAll();
    QTest::keyClick(port->lineEdit(), Qt::Key_Backspace);
    QTest::keyClicks(port->lineEdit(), text);
    QCOMPARE(port->currentText(), text);
}
}  // namespace

class TestSerialPanel : public QObject {
    Q_OBJECT
    Scenario m_s;
    PlanResult m_plan;
    QStringList m_expected;

    static SimOptions fast() {
        SimOptions o;
        o.timeScale = 0.002;
        return o;
    }
    // A panel connected to the in-process simulator, with the arm placed at case1's start.
    void connectSim(ui::SerialPanel& p, const SimOptions& o) {
        p.setSimulatorOptions(o);
        auto* port = p.findChild<QComboBox*>("port");
        QVERIFY(port);
        port->setCurrentText(ui::SerialPanel::simulatedPortName());
        p.connectRobot();
        QTRY_VERIFY_WITH_TIMEOUT(p.isConnected(), 5000);
        QVERIFY(p.simulator());
        p.simulator()->session().robot().place(p.preparedPath()->waypoints.front());
    }

private slots:
    void initTestCase() {
        qRegisterMetaType<hppm::Vec>();
        qRegisterMetaType<std::vector<hppm::Vec>>();
        m_s = test::builtin("case1");
        PlanOverrides paper;  // the paper's 146 spheres: the 147 waypoints the checks below count
        setPaperMode(paper);
        m_plan = plan(m_s, paper);
        QVERIFY(m_plan.ok());
        const auto pr = preparePath(defaultProfile(), m_plan.path, defaultProfile().defaultSpeedPct);
        QVERIFY(pr.ok());
        for (const Joints& j : pr.path->waypoints) m_expected << QString::fromStdString(formatMa(j));
    }

    void sendCase1_toTheSimulatedRobot_afterConfirmation() {
        ui::SerialPanel p;
        p.setPlan(m_s, m_plan);
        QVERIFY2(p.pathSummary().contains("147 waypoints") && p.pathSummary().contains("joint limits OK"),
                 qPrintable(p.pathSummary()));
        connectSim(p, fast());
        QString asked;
        p.setConfirmHandler([&](const QString& s) {
            asked = s;
            return true;
        });
        QSignalSpy done(&p, &ui::SerialPanel::transferFinished);
        auto* send = p.findChild<QPushButton*>("send");
        QVERIFY(send && send->isEnabled());
        send->click();
        QTRY_VERIFY_WITH_TIMEOUT(!asked.isEmpty(), 5000);  // after the pose is read
        QVERIFY(asked.contains("Waypoints: 147") && asked.contains("Speed: 20 %") &&
                asked.contains("Joint limits: OK"));
        QVERIFY(asked.contains("Predicted duration"));
        QVERIFY(done.wait(30000));
        QVERIFY2(done[0][0].toBool(), qPrintable(done[0][1].toString()));
        QCOMPARE(maOf(p.simulator()->session().robot()), m_expected);
        auto* bar = p.findChild<QProgressBar*>();
        QCOMPARE(bar->value(), int(m_expected.size()));
        QCOMPARE(bar->maximum(), int(m_expected.size()));
        QVERIFY(p.consoleLines().size() > m_expected.size());
        qInfo("panel: %lld waypoints executed by the in-process simulator", qsizetype(m_expected.size()));
        // HPPM_PANEL_SHOT=file.png saves what the dock looks like after the send (for a human to look at).
        if (qEnvironmentVariableIsSet("HPPM_PANEL_SHOT")) {
            p.resize(620, 900);
            p.show();
            QTest::qWait(100);
            p.grab().save(qEnvironmentVariable("HPPM_PANEL_SHOT"));
        }
    }

    void exportRapl3_writesTheCheckedPath() {
        ui::SerialPanel p;
        QTemporaryDir dir;
        QVERIFY(!p.exportRapl3(dir.filePath("none.r3")).isEmpty());  // no plan yet
        p.setPlan(m_s, m_plan);
        QSignalSpy said(&p, &ui::SerialPanel::exported);
        QCOMPARE(p.exportRapl3(dir.filePath("c1.r3")), QString());
        // Confirmed where the user looks: the file, the number of moves and the predicted time.
        QCOMPARE(said.count(), 1);
        const QString msg = said[0][0].toString();
        QVERIFY2(msg.contains(QDir::toNativeSeparators(dir.filePath("c1.r3"))) &&
                     msg.contains(QStringLiteral("%1 moves").arg(m_expected.size())) &&
                     msg.contains(QStringLiteral("predicted")),
                 qPrintable(msg));
        QCOMPARE(p.findChild<QLabel*>(QStringLiteral("transferOutcome"))->text(), msg);
        QVERIFY(!p.exportRapl3(dir.filePath("no/such/dir/c1.r3")).isEmpty());
        QCOMPARE(said.count(), 1);  // a failed write says nothing was written
        QFile f(dir.filePath("c1.r3"));
        QVERIFY(f.open(QIODevice::ReadOnly));
        const QByteArray text = f.readAll();
        QVERIFY(text.contains("source scenario: Case study 1 (studio)"));
        QCOMPARE(text.count("joint_to_motor(jt, pos)"), qsizetype(m_expected.size()));
    }

    void declinedConfirmation_sendsNothing() {
        ui::SerialPanel p;
        p.setPlan(m_s, m_plan);
        connectSim(p, fast());
        bool asked = false;
        p.setConfirmHandler([&](const QString&) {
            asked = true;
            return false;
        });
        p.sendPath();
        QTRY_VERIFY2_WITH_TIMEOUT(asked, qPrintable(p.consoleLines().join("\n")), 5000);
        QTest::qWait(50);
        QVERIFY(maOf(p.simulator()->session().robot()).isEmpty());
    }

    void hangup_reportsLastAcked_resumeAfterReconnect_completes() {
        ui::SerialPanel p;
        p.setPlan(m_s, m_plan);
        SimOptions o = fast();
        o.dropAfter = 40;
        connectSim(p, o);
        p.setConfirmHandler([](const QString&) { return true; });
        QSignalSpy done(&p, &ui::SerialPanel::transferFinished);
        p.sendPath();
        QVERIFY(done.wait(30000));
        QVERIFY(!done[0][0].toBool());
        // 40 commands: the queryState after connect (w, status), the panel's own `w` before it asks to send,
        // then the sender's echo on, status, speed, w, and 33 ma: waypoints 0..32 acknowledged.
        QVERIFY2(done[0][1].toString().contains("last acknowledged waypoint 32"),
                 qPrintable(done[0][1].toString()));
        QTRY_VERIFY(!p.isConnected());
        const QStringList partial = maOf(p.simulator()->session().robot());
        QCOMPARE(partial, m_expected.mid(0, 33));
        p.connectRobot();
        QTRY_VERIFY_WITH_TIMEOUT(p.isConnected(), 5000);
        p.resumePath();
        QVERIFY(done.wait(30000));
        QVERIFY2(done[1][0].toBool(), qPrintable(done[1][1].toString()));
        QCOMPARE(maOf(p.simulator()->session().robot()), m_expected);  // none lost, none twice
    }

    void manualCommands_outsideLimitsOrAboveCap_areNotSent() {
        ui::SerialPanel p;
        p.setPlan(m_s, m_plan);
        connectSim(p, fast());
        QTest::qWait(50);
        p.sendManual("ma 0 150 -90 0 0");
        p.sendManual("speed 90");
        p.sendManual("jointto 3 10");
        QTest::qWait(50);
        const QString console = p.consoleLines().join('\n');
        QCOMPARE(console.count("not sent"), 3);
        QVERIFY(p.simulator()->session().robot().executed().empty());
        p.sendManual("jointto 2 45");
        QTRY_VERIFY_WITH_TIMEOUT(!p.simulator()->session().robot().executed().empty(), 5000);
        QCOMPARE(p.simulator()->session().robot().executed().front(), std::string("jointto 2 45"));
    }

    void halt_isEnabledWhileConnected_andStopsTheArm() {
        ui::SerialPanel p;
        p.setPlan(m_s, m_plan);
        connectSim(p, {});  // real time
        auto* halt = p.findChild<QPushButton*>("halt");
        QVERIFY(halt->isEnabled());
        p.sendManual("speed 5");
        p.sendManual("ma 0 100 -100 0 0");
        QTRY_VERIFY_WITH_TIMEOUT(p.simulator()->session().robot().moving(), 5000);
        halt->click();
        QVERIFY(!p.simulator()->session().robot().moving());  // synchronously: before the next poll
        p.disconnectRobot();
        QTRY_VERIFY(!p.isConnected());
        QVERIFY(!halt->isEnabled());
    }

    void teach_emitsTheArmPoseAsLinkAngles() {
        ui::SerialPanel p;
        p.setPlan(m_s, m_plan);
        connectSim(p, fast());
        const Joints at{0, 50, -60, 30, 0};
        p.simulator()->session().robot().place(at);
        QSignalSpy teach(&p, &ui::SerialPanel::teachRequested);
        QTest::qWait(50);
        auto buttons = p.findChildren<QPushButton*>();
        QPushButton* goal = nullptr;
        for (QPushButton* b : buttons) {
            if (b->text() == "Teach goal") goal = b;
        }
        QVERIFY(goal && goal->isEnabled());
        goal->click();
        QTRY_COMPARE_WITH_TIMEOUT(teach.count(), 1, 5000);
        const Vec w = teach[0][0].value<hppm::Vec>();
        QVERIFY(teach[0][1].toBool());
        const Vec want = jointsToLinkAngles(defaultProfile(), at, 3);
        QVERIFY((w - want).lpNorm<Eigen::Infinity>() < 1e-9);
    }

    void console_followsNewLines_unlessTheUserScrolledUp() {
        ui::SerialPanel p;
        p.resize(520, 700);
        p.show();
        QVERIFY(QTest::qWaitForWindowExposed(&p));
        auto* console = p.findChild<QPlainTextEdit*>("console");
        QVERIFY(console);
        QScrollBar* bar = console->verticalScrollBar();
        auto addLines = [&](int n) {
            for (int i = 0; i < n; ++i) p.sendManual("w");  // not connected: one console line each
        };
        addLines(200);
        QVERIFY(bar->maximum() > 50);
        QCOMPARE(bar->value(), bar->maximum());                  // following
        bar->triggerAction(QAbstractSlider::SliderPageStepSub);  // the user scrolls up a page
        const int kept = bar->value();
        QVERIFY(kept < bar->maximum());
        const int maxBefore = bar->maximum();
        addLines(30);
        QVERIFY(bar->maximum() > maxBefore);
        QCOMPARE(bar->value(), kept);                          // stays where the user is reading
        bar->triggerAction(QAbstractSlider::SliderToMaximum);  // back to the bottom: follows again
        addLines(30);
        QCOMPARE(bar->value(), bar->maximum());
        // Also while the dock is hidden (a tabbed dock): the lines are there when it is shown again.
        p.hide();
        addLines(30);
        QCOMPARE(bar->value(), bar->maximum());
    }

    void portField_acceptsTypedPaths_andNamesTheBadOnes() {
        ui::SerialPanel p;
        QTemporaryDir dir;
        auto* error = p.findChild<QLabel*>("portError");
        QVERIFY(error);
        auto tryPort = [&](const QString& path) -> QString {
            typePort(p, path);
            p.connectRobot();
            return p.isConnected() ? QStringLiteral("connected") : error->text();
        };
        const QString missing = dir.filePath("no-such-device");
        QString e = tryPort(missing);
        QVERIFY2(e.contains(missing) && e.contains("does not exist"), qPrintable(e));
        const QString dangling = dir.filePath("dangling");
        QVERIFY(QFile::link(dir.filePath("gone"), dangling));
        e = tryPort(dangling);
        QVERIFY2(e.contains(dangling) && e.contains("symbolic link") && e.contains(dir.filePath("gone")),
                 qPrintable(e));
        QFile plain(dir.filePath("plain.txt"));
        QVERIFY(plain.open(QIODevice::WriteOnly));
        plain.close();
        e = tryPort(plain.fileName());
        QVERIFY2(e.contains(plain.fileName()) && e.contains("not a serial device"), qPrintable(e));
        QVERIFY(p.consoleLines().join('\n').contains(plain.fileName()));
        // Refresh lists the ports again and keeps what was typed.
        auto* refresh = p.findChild<QPushButton*>("refresh");
        QVERIFY(refresh && refresh->isEnabled());
        refresh->click();
        auto* port = p.findChild<QComboBox*>("port");
        QCOMPARE(port->currentText(), plain.fileName());
        QCOMPARE(port->itemText(0), ui::SerialPanel::simulatedPortName());
    }

    void typedSimLinkPath_connects_andTheTransferEndsAtTheMappedGoal() {
        QTemporaryDir dir;
        SimProcess sim;
        sim.link = dir.filePath("robot.pty");
        sim.log = dir.filePath("sim.log");
        sim.proc.start(QStringLiteral(HPPM_CLI),
                       {"sim", "--time-scale", "0.01", "--link", sim.link, "--log", sim.log});
        QVERIFY(sim.proc.waitForStarted(10000));
        QVERIFY(sim.proc.waitForReadyRead(10000));
        const QString serving = QString::fromUtf8(sim.proc.readLine()).trimmed();
        QVERIFY2(serving.startsWith("serving /dev/"), qPrintable(serving));
        QVERIFY(QFileInfo(sim.link).isSymLink());

        ui::SerialPanel p;
        p.setPlan(m_s, m_plan);
        typePort(p, sim.link);
        p.findChild<QPushButton*>("connect")->click();
        QTRY_VERIFY_WITH_TIMEOUT(p.isConnected(), 5000);
        const QString device = serving.mid(QStringLiteral("serving ").size());
        QVERIFY2(p.consoleLines().join('\n').contains(sim.link + " is " + device),
                 qPrintable(p.consoleLines().join('\n')));
        // The simulator starts at the ready pose, not at case1's start: allow the (unplanned) first move.
        p.findChild<QCheckBox*>("approach")->setChecked(true);
        int asked = 0;
        p.setConfirmHandler([&](const QString&) {
            ++asked;
            return true;
        });
        QSignalSpy done(&p, &ui::SerialPanel::transferFinished);
        auto* send = p.findChild<QPushButton*>("send");
        QTRY_VERIFY_WITH_TIMEOUT(send->isEnabled(), 5000);
        send->click();
        QVERIFY(done.wait(60000));
        QVERIFY2(done[0][0].toBool(), qPrintable(done[0][1].toString()));
        QCOMPARE(asked, 1);
        const QStringList got = maLinesOfFile(sim.log);
        QCOMPARE(got.mid(got.size() - m_expected.size()), m_expected);  // the whole path, in order
        const QString goal = QString::fromStdString(formatMa(mapToJoints(defaultProfile(), m_s.goal)));
        QCOMPARE(got.last(), goal);
        qInfo("pty %s -> %s: %lld ma executed, last %s", qPrintable(sim.link), qPrintable(device),
              qsizetype(got.size()), qPrintable(got.last()));
        p.disconnectRobot();
        QTRY_VERIFY(!p.isConnected());
    }

    // The exact verifier on rows from `from` to `to` (link angles), case1's obstacles.
    bool verified(const std::vector<Vec>& rows, const Vec& from, const Vec& to) const {
        VerifyOptions vo;
        vo.margin = m_s.planner.safetyMargin;
        vo.endpointTolerance = 1e-4;
        return verifyPath(m_s.arm, m_s.obstacles, rows, &from, &to, vo).ok;
    }

    void notAtStart_isSaidBeforeAsking_andTheApproachIsSentOnlyAfterItsOwnConfirmation() {
        ui::SerialPanel p;
        p.setPlan(m_s, m_plan);
        connectSim(p, fast());
        const Joints away = asReported(p.preparedPath()->waypoints[70]);
        SimRobot& robot = p.simulator()->session().robot();
        robot.place(away);
        QStringList asked;
        QList<int> executedWhenAsked;
        bool answer = false;
        p.setConfirmHandler([&](const QString& q) {
            asked << q;
            executedWhenAsked << int(maOf(robot).size());
            return answer;
        });
        QSignalSpy approach(&p, &ui::SerialPanel::approachPlanned);
        QSignalSpy done(&p, &ui::SerialPanel::transferFinished);
        p.sendPath();  // declined
        QTRY_COMPARE_WITH_TIMEOUT(asked.size(), 1, 10000);
        QVERIFY2(asked[0].contains("away from the path's start (waypoint 0)"), qPrintable(asked[0]));
        QVERIFY(asked[0].contains("Send a planned approach first?"));
        QVERIFY(asked[0].contains("verified collision-free"));
        QVERIFY(!asked[0].contains("last acknowledged waypoint"));
        QCOMPARE(executedWhenAsked[0], 0);
        QTRY_COMPARE(approach.count(), 2);  // shown, then withdrawn when declined
        const auto rows = approach[0][0].value<std::vector<Vec>>();
        QVERIFY(rows.size() > 2);
        QVERIFY(approach[1][0].value<std::vector<Vec>>().empty());
        QVERIFY(verified(rows, jointsToLinkAngles(defaultProfile(), away, 3), m_s.start));
        QTest::qWait(50);
        QVERIFY(maOf(robot).isEmpty());  // declined: nothing moved
        QVERIFY(p.transferStatus().startsWith("Not sent"));
        QCOMPARE(done.count(), 0);

        answer = true;  // now: the approach, then the path, each after its own confirmation
        p.sendPath();
        QVERIFY(done.wait(30000));
        QVERIFY2(done[0][0].toBool(), qPrintable(done[0][1].toString()));
        QCOMPARE(asked.size(), 3);
        QVERIFY(asked[1].contains("Send a planned approach first?"));
        QCOMPARE(executedWhenAsked[1], 0);
        QVERIFY2(asked[2].contains("Waypoints: 147") && !asked[2].contains("WARNING"), qPrintable(asked[2]));
        const QStringList got = maOf(robot);
        const int approachMoves = int(got.size() - m_expected.size());
        QCOMPARE(executedWhenAsked[2], approachMoves);  // the path was asked for after the approach ended
        QVERIFY(approachMoves > 2);
        QCOMPARE(got.mid(approachMoves), m_expected);
        QCOMPARE(got.last(), QString::fromStdString(formatMa(mapToJoints(defaultProfile(), m_s.goal))));
        QCOMPARE(done.count(), 1);  // the approach is not a path transfer
        qInfo("approach: %d moves from waypoint 70's pose, then the 147 of the path", approachMoves);
    }

    void notAtStart_noApproachPossible_saysWhy_andAsksNothing() {
        ui::SerialPanel p;
        p.setPlan(m_s, m_plan);
        connectSim(p, fast());
        Joints off = p.preparedPath()->waypoints.front();
        off[0] = 10;  // the waist, outside the plane: the planner cannot move it
        p.simulator()->session().robot().place(off);
        bool asked = false;
        p.setConfirmHandler([&](const QString&) {
            asked = true;
            return true;
        });
        p.sendPath();
        QTRY_VERIFY_WITH_TIMEOUT(p.transferStatus().startsWith("Not sent"), 10000);
        const QString console = p.consoleLines().join('\n');
        QVERIFY2(console.contains("The arm is 10.000° away from the path's start (waypoint 0)") &&
                     console.contains("axis 1 (waist)"),
                 qPrintable(console));
        QVERIFY(!asked);
        QVERIFY(maOf(p.simulator()->session().robot()).isEmpty());
    }

    void afterAResume_theWarningNamesTheResumeWaypoint_andTheRestIsSentOnce() {
        ui::SerialPanel p;
        p.setPlan(m_s, m_plan);
        SimOptions o = fast();
        o.dropAfter = 40;
        connectSim(p, o);
        QStringList asked;
        bool answer = true;
        p.setConfirmHandler([&](const QString& q) {
            asked << q;
            return answer;
        });
        QSignalSpy done(&p, &ui::SerialPanel::transferFinished);
        p.sendPath();
        QVERIFY(done.wait(30000));
        QVERIFY(!done[0][0].toBool());
        QTRY_VERIFY(!p.isConnected());
        SimRobot& robot = p.simulator()->session().robot();
        const QStringList partial = maOf(robot);
        QCOMPARE(partial, m_expected.mid(0, 33));
        p.connectRobot();
        QTRY_VERIFY_WITH_TIMEOUT(p.isConnected(), 5000);
        QTest::qWait(50);
        robot.place(asReported(p.preparedPath()->waypoints[100]));  // someone moved the arm meanwhile
        // With the unplanned first move allowed: the warning speaks of the resume waypoint.
        auto* unplanned = p.findChild<QCheckBox*>("approach");
        unplanned->setChecked(true);
        answer = false;
        p.resumePath();
        QTRY_COMPARE_WITH_TIMEOUT(asked.size(), 2, 10000);
        QVERIFY2(asked[1].contains("resume waypoint 32") && asked[1].contains("WARNING") &&
                     !asked[1].contains("path's start"),
                 qPrintable(asked[1]));
        // Planned: the approach goes to the resume waypoint, then the rest is sent, nothing twice.
        unplanned->setChecked(false);
        answer = true;
        p.resumePath();
        QVERIFY(done.wait(30000));
        QVERIFY2(done[1][0].toBool(), qPrintable(done[1][1].toString()));
        QCOMPARE(asked.size(), 4);
        QVERIFY2(asked[2].contains("resume waypoint 32") && !asked[2].contains("path's start"),
                 qPrintable(asked[2]));
        QVERIFY(asked[3].contains("from waypoint 33"));
        const QStringList got = maOf(robot);
        const qsizetype approachMoves = got.size() - m_expected.size();
        QVERIFY(approachMoves > 0);
        QCOMPARE(got.mid(0, 33), m_expected.mid(0, 33));
        QCOMPARE(got.mid(33 + approachMoves), m_expected.mid(33));  // the rest, each once
        QCOMPARE(got[33 + approachMoves - 1], m_expected[32]);      // the approach ends at waypoint 32
    }

    void pausedResumedHalted_areLabelled_andLogged() {
        ui::SerialPanel p;
        p.setPlan(m_s, m_plan);
        SimOptions o;
        o.timeScale = 0.05;
        connectSim(p, o);
        p.setConfirmHandler([](const QString&) { return true; });
        auto* status = p.findChild<QLabel*>("transferStatus");
        QVERIFY(status);
        auto button = [&](const QString& text) {
            for (QPushButton* b : p.findChildren<QPushButton*>()) {
                if (b->text() == text) return b;
            }
            return static_cast<QPushButton*>(nullptr);
        };
        auto* bar = p.findChild<QProgressBar*>();
        p.sendPath();
        QTRY_VERIFY_WITH_TIMEOUT(bar->value() >= 5, 10000);
        button("Pause")->click();
        QTRY_VERIFY_WITH_TIMEOUT(status->text().startsWith("Paused at waypoint"), 5000);
        const int k = p.session()->lastAcked() + 1;
        QCOMPARE(status->text(), QString("Paused at waypoint %1 of 147 (path)").arg(k));
        QTest::qWait(100);
        QCOMPARE(p.session()->lastAcked() + 1, k);  // it stays paused
        button("Resume")->click();
        QCOMPARE(status->text(), QString("Resumed (path): from waypoint %1 of 147").arg(k + 1));
        QTRY_VERIFY_WITH_TIMEOUT(p.session()->lastAcked() + 1 > k + 2, 10000);
        QSignalSpy done(&p, &ui::SerialPanel::transferFinished);
        button("Abort")->click();
        QVERIFY(status->text().startsWith("Halted at waypoint"));
        QVERIFY(status->text().endsWith(" of 147 (path, aborted by the user)"));
        QCOMPARE(done.count(), 1);
        const QString console = p.consoleLines().join('\n');
        for (const QString& want :
             {QString("Paused at waypoint %1 of 147").arg(k),
              QString("Resumed (path): from waypoint %1").arg(k + 1), QString("Halted at waypoint")}) {
            QVERIFY2(console.contains(want), qPrintable(want));
        }
        const QString xfer = p.session()->transferLog().join('\n');
        QVERIFY2(xfer.contains(QString("paused after waypoint %1").arg(k - 1)) &&
                     xfer.contains(QString("resumed after waypoint %1").arg(k - 1)) &&
                     xfer.contains("halted"),
                 qPrintable(xfer));
    }

    void details_fitTheirColumn_atALaptopsWidth() {
        // At 1366x768 the dock is about 840 px wide (the details column half of it): nothing in the details
        // is wider than its column (no horizontal scroll bar, no cut line), even with the longest texts.
        ui::SerialPanel p;
        RobotProfile prof = defaultProfile();
        prof.name = "CRS CataLyst-5 on the lab bench, elbow re-calibrated 2026-12-01 (A255-class defaults)";
        p.setProfile(prof);
        p.setPlan(m_s, m_plan);
        connectSim(p, fast());
        // The arm at Ready collides in case1 (L3 in C1): the long red warning is shown.
        auto* warning = p.findChild<QLabel*>("robotWarning");
        QTRY_VERIFY_WITH_TIMEOUT(!warning->text().isEmpty(), 5000);
        p.resize(840, 230);
        p.show();
        QVERIFY(QTest::qWaitForWindowExposed(&p));
        auto* scroll = p.findChild<QScrollArea*>("robotDetails");
        QVERIFY(scroll && scroll->widget());
        QTRY_VERIFY(warning->isVisible());
        QVERIFY2(scroll->widget()->width() <= scroll->viewport()->width(),
                 qPrintable(QStringLiteral("details %1 px wide in a %2 px column")
                                .arg(scroll->widget()->width())
                                .arg(scroll->viewport()->width())));
        QVERIFY(!scroll->horizontalScrollBar()->isVisible());
        for (const char* name : {"robotWarning", "robotJoints", "robotState", "pathSummary", "profileName"}) {
            auto* l = p.findChild<QLabel*>(name);
            QVERIFY2(l, name);
            const int right = l->mapTo(scroll->viewport(), QPoint(l->width(), 0)).x();
            QVERIFY2(right <= scroll->viewport()->width(), qPrintable(QStringLiteral("%1 ends at %2 of %3 px")
                                                                          .arg(name)
                                                                          .arg(right)
                                                                          .arg(scroll->viewport()->width())));
            // And its text is not cut: wrapped lines fit its height.
            if (l->wordWrap() && !l->text().isEmpty())
                QVERIFY2(l->height() >= l->heightForWidth(l->width()), name);
        }
        p.disconnectRobot();
    }

    void robotPose_isEmittedAfterReads_andAlongTheTransfer_andClearedOnDisconnect() {
        ui::SerialPanel p;
        p.setPlan(m_s, m_plan);
        QSignalSpy pose(&p, &ui::SerialPanel::robotPoseChanged);
        p.setSimulatorOptions(fast());
        p.findChild<QComboBox*>("port")->setCurrentText(ui::SerialPanel::simulatedPortName());
        p.connectRobot();
        QTRY_VERIFY_WITH_TIMEOUT(pose.count() >= 1, 5000);  // the read at connect: the ready pose
        const Vec ready = pose.last()[0].value<hppm::Vec>();
        QVERIFY((ready - jointsToLinkAngles(defaultProfile(), defaultProfile().readyDeg, 3))
                    .lpNorm<Eigen::Infinity>() < 1e-9);
        p.simulator()->session().robot().place(p.preparedPath()->waypoints.front());
        p.setConfirmHandler([](const QString&) { return true; });
        QSignalSpy done(&p, &ui::SerialPanel::transferFinished);
        pose.clear();
        p.sendPath();
        QVERIFY(done.wait(30000));
        QVERIFY(done[0][0].toBool());
        QVERIFY2(pose.count() >= int(m_expected.size()), qPrintable(QString::number(pose.count())));
        QTRY_VERIFY((pose.last()[0].value<hppm::Vec>() - m_s.goal).lpNorm<Eigen::Infinity>() < 1e-4);
        p.disconnectRobot();
        QTRY_VERIFY(!p.isConnected());
        QCOMPARE(pose.last()[0].value<hppm::Vec>().size(), Eigen::Index(0));
    }
};

QTEST_MAIN(TestSerialPanel)
#include "tst_serial_panel.moc"
