// End to end over a real pseudo-terminal: `hppm sim` (QProcess) serves the simulated controller, `hppm send`
// drives it through QSerialPort. The simulator's executed-command log is the ground truth.

#include <fcntl.h>
#include <stdlib.h>
#include <unistd.h>

#include <QProcess>
#include <QRegularExpression>
#include <QTemporaryDir>
#include <QtTest>

#include "../TestUtil.h"
#include "hppm/io/ProfileJson.h"
#include "hppm/method/Planner.h"
#include "hppm/robot/JointPath.h"
#include "hppm/robot/Protocol.h"

using namespace hppm;

class TestRobotE2e : public QObject {
    Q_OBJECT
    QTemporaryDir m_dir;
    QStringList m_expected;  // the ma lines case1 must produce, in order
    QString m_goal;

    struct Sim {
        QProcess proc;
        QString link, log;
    };
    // Starts `hppm sim` with a symlink and a log; returns once it serves.
    void startSim(Sim& s, const QString& tag, const QStringList& extra) {
        s.link = m_dir.filePath(tag + ".pty");
        s.log = m_dir.filePath(tag + ".log");
        s.proc.start(QStringLiteral(HPPM_CLI),
                     QStringList{"sim", "--time-scale", "0.01", "--link", s.link, "--log", s.log} + extra);
        QVERIFY(s.proc.waitForStarted(10000));
        QVERIFY(s.proc.waitForReadyRead(10000));
        QVERIFY(QString::fromUtf8(s.proc.readLine()).startsWith("serving /dev/"));
    }
    static void stopSim(Sim& s) {
        s.proc.terminate();
        if (!s.proc.waitForFinished(5000)) s.proc.kill();
    }
    struct Run {
        int code;
        QString out;
    };
    static Run send(const QStringList& args) {
        QProcess p;
        p.setProcessChannelMode(QProcess::MergedChannels);
        p.start(QStringLiteral(HPPM_CLI), QStringList{"send"} + args);
        if (!p.waitForFinished(120000)) qFatal("hppm send did not finish");
        return {p.exitCode(), QString::fromUtf8(p.readAll())};
    }
    static QStringList maLines(const QString& logPath) {
        QFile f(logPath);
        if (!f.open(QIODevice::ReadOnly)) return {};
        QStringList out;
        for (const QByteArray& l : f.readAll().split('\n')) {
            if (l.startsWith("ma ")) out << QString::fromUtf8(l);
        }
        return out;
    }
    static int lastAcked(const QString& out) {
        const auto m = QRegularExpression(QStringLiteral("last acknowledged waypoint (-?\\d+)")).match(out);
        return m.hasMatch() ? m.captured(1).toInt() : -99;
    }

private slots:
    void initTestCase() {
        // `hppm send case1` plans within the (built-in) profile's joint limits.
        Scenario s = test::builtin("case1");
        QCOMPARE(robot::applyProfileLimits(robot::defaultProfile(), s.arm), std::string());
        const PlanResult r = plan(s);
        QVERIFY(r.ok());
        const robot::RobotProfile p = robot::defaultProfile();
        const auto pr = robot::preparePath(p, r.path, p.defaultSpeedPct);
        QVERIFY(pr.ok());
        for (const auto& j : pr.path->waypoints) m_expected << QString::fromStdString(robot::formatMa(j));
        m_goal = QString::fromStdString(robot::formatMa(robot::mapToJoints(p, s.goal)));
        QVERIFY(m_expected.size() > 100);
    }

    void send_case1_logEndsAtGoal_everyWaypointInOrder() {
        Sim sim;
        startSim(sim, "clean", {});
        const QString xfer = m_dir.filePath("clean.xfer");
        const Run r = send({"case1", "--port", sim.link, "--approach", "--log", xfer});
        stopSim(sim);
        QVERIFY2(r.code == 0, qPrintable(r.out));
        QVERIFY(r.out.contains("done: sent 147 waypoints") || r.out.contains("done: sent"));
        const QStringList got = maLines(sim.log);
        QCOMPARE(got, m_expected);  // every waypoint, in order, none skipped or repeated
        QCOMPARE(got.last(), m_goal);
        QFile x(xfer);
        QVERIFY(x.open(QIODevice::ReadOnly));
        const QByteArray log = x.readAll();
        QCOMPARE(log.count("tx ma "), qsizetype(m_expected.size()));
        qInfo("clean send: %lld ma commands executed, goal %s", qsizetype(got.size()),
              qPrintable(got.last()));
    }

    void hangup_reportsLastAcked_andResumeCompletes_noneLostOrDoubled() {
        Sim sim;
        startSim(sim, "drop", {"--drop-after", "60"});
        const Run first = send({"case1", "--port", sim.link, "--approach"});
        QVERIFY2(first.code == 1, qPrintable(first.out));
        QVERIFY2(first.out.contains("disconnected"), qPrintable(first.out));
        // Issue #26: a hang-up read "Inappropriate ioctl for device"; it names the cause now.
        QVERIFY2(first.out.contains("the line was hung up") && !first.out.contains("ioctl"),
                 qPrintable(first.out));
        // 60 commands = echo on, status, speed, w, then 56 ma: waypoints 0..55 acknowledged.
        const int last = lastAcked(first.out);
        QCOMPARE(last, 55);
        QCOMPARE(maLines(sim.log), m_expected.mid(0, last + 1));
        // The simulator comes back on a new pty behind the same symlink; resume from the next waypoint.
        QTRY_VERIFY_WITH_TIMEOUT(
            sim.proc.readAllStandardOutput().contains("serving") || QFileInfo(sim.link).exists(), 5000);
        Run second;
        for (int attempt = 0; attempt < 20; ++attempt) {  // the new device appears 200 ms after the hang-up
            second = send({"case1", "--port", sim.link, "--from", QString::number(last + 1)});
            if (second.code != 2) break;
            QTest::qWait(100);
        }
        stopSim(sim);
        QVERIFY2(second.code == 0, qPrintable(second.out));
        QCOMPARE(maLines(sim.log), m_expected);
        qInfo("hang-up: last acknowledged %d, resumed %lld waypoints, total %lld executed", last,
              qsizetype(m_expected.size() - last - 1), qsizetype(maLines(sim.log).size()));
    }

    void errorReply_stopsTheSend() {
        Sim sim;
        startSim(sim, "fail", {"--fail-command", "10"});
        const Run r = send({"case1", "--port", sim.link, "--approach"});
        stopSim(sim);
        QCOMPARE(r.code, 1);
        QVERIFY2(r.out.contains("Servo error on axis 2 (simulated fault)"), qPrintable(r.out));
        QCOMPARE(lastAcked(r.out), 8);  // the 10th motion command is waypoint 9
        QCOMPARE(maLines(sim.log), m_expected.mid(0, 9));
        // Power failure after 5 motion commands: the 6th (waypoint 5) raises the controller's exception.
        Sim off;
        startSim(off, "power", {"--power-off-after", "5"});
        const Run p = send({"case1", "--port", off.link, "--approach"});
        stopSim(off);
        QCOMPARE(p.code, 1);
        QVERIFY2(p.out.contains("Arm power is OFF"), qPrintable(p.out));
        QCOMPARE(lastAcked(p.out), 4);
        QCOMPARE(maLines(off.log), m_expected.mid(0, 5));
    }

    void garbage_doesNotDesync() {
        Sim sim;
        startSim(sim, "noise", {"--garbage-rate", "0.05", "--delay-ms", "2"});
        const Run r = send({"case1", "--port", sim.link, "--approach"});
        stopSim(sim);
        QVERIFY2(r.code == 0, qPrintable(r.out));
        QCOMPARE(maLines(sim.log), m_expected);
    }

    // The sender's own limit check is the second line of defence: a path planned without the profile's
    // limits (a CSV sent --unverified) that leaves them is refused before anything is sent. The scenario
    // itself is planned within them: it goes or the planner says why, never a limit refusal.
    void limitViolation_isRefusedBeforeAnythingIsSent() {
        robot::RobotProfile p = robot::defaultProfile();
        p.axes[2].minDeg = -100;  // case1's elbow passes -108 deg mid-path
        const QString prof = m_dir.filePath("tight.json");
        QFile f(prof);
        QVERIFY(f.open(QIODevice::WriteOnly));
        f.write(robot::profileJson(p));
        f.close();
        const QString csv = m_dir.filePath("free.csv");
        QProcess pl;
        pl.start(QStringLiteral(HPPM_CLI), {"plan", "case1", "--out", csv, "--quiet"});
        QVERIFY(pl.waitForFinished(60000));
        QCOMPARE(pl.exitCode(), 0);
        Sim sim;
        startSim(sim, "limit", {});
        const Run r = send({csv, "--unverified", "--port", sim.link, "--profile", prof, "--approach"});
        const Run within = send({"case1", "--dry-run", "--profile", prof});
        QTest::qWait(100);
        stopSim(sim);
        QCOMPARE(r.code, 2);
        QVERIFY2(r.out.contains("refused, nothing sent") && r.out.contains("axis 3 (elbow)") &&
                     r.out.contains("waypoint "),
                 qPrintable(r.out));
        QCOMPARE(QFileInfo(sim.log).size(), qint64(0));  // the simulator executed nothing
        // Never refused for a limit: it goes, or the planner says why (refused as any failed plan is).
        QVERIFY2(!within.out.contains("joint limit") && !within.out.contains("axis 3"),
                 qPrintable(within.out));
        QVERIFY2(within.code == 0 || within.out.contains("planning case1 failed"), qPrintable(within.out));
        // A path CSV verified against its scenario is verified within the profile's limits.
        const Run csvIn = send({csv, "--dry-run", "--scenario", "case1", "--profile", prof});
        QCOMPARE(csvIn.code, 2);  // refused by a check, nothing sent
        QVERIFY2(csvIn.out.contains("outside a joint limit") && csvIn.out.contains("joint L2 at its minimum"),
                 qPrintable(csvIn.out));
        const Run fast = send({"case1", "--port", sim.link, "--speed", "90"});
        QCOMPARE(fast.code, 2);
        QVERIFY(fast.out.contains("speed cap"));
    }

    void export_rapl3_writesTheProgram_andRefusesBadInput() {
        const QString out = m_dir.filePath("case1.r3");
        QProcess p;
        p.start(QStringLiteral(HPPM_CLI), {"export", "case1", "--rapl3", out});
        QVERIFY(p.waitForFinished(60000));
        QCOMPARE(p.exitCode(), 0);
        QFile f(out);
        QVERIFY(f.open(QIODevice::ReadOnly));
        const QByteArray text = f.readAll();
        QVERIFY(text.startsWith(";; hppm-studio RAPL-3 export"));
        QCOMPARE(text.count("joint_to_motor(jt, pos)"), qsizetype(m_expected.size()));
        QProcess q;
        q.start(QStringLiteral(HPPM_CLI), {"export", "case1", "--rapl3", out, "--speed", "99"});
        QVERIFY(q.waitForFinished(60000));
        QCOMPARE(q.exitCode(), 2);
        QVERIFY(q.readAllStandardError().contains("speed cap"));
    }

    void pathCsv_isVerifiedAgainstItsScenario_beforeSending() {
        const QString csv = m_dir.filePath("c1.csv");
        QProcess pl;
        pl.start(QStringLiteral(HPPM_CLI),
                 {"plan", "case1", "--paper", "--out", csv, "--quiet"});  // 147 rows
        QVERIFY(pl.waitForFinished(60000));
        QCOMPARE(pl.exitCode(), 0);
        QCOMPARE(send({csv, "--dry-run"}).code, 2);  // neither --scenario nor --unverified
        const Run ok = send({csv, "--dry-run", "--scenario", "case1"});
        QCOMPARE(ok.code, 0);
        QVERIFY(ok.out.contains("verified against Case study 1") && ok.out.contains("147 waypoints"));
        // The same path without its last rows does not reach the goal: refused.
        QFile f(csv);
        QVERIFY(f.open(QIODevice::ReadOnly));
        QList<QByteArray> lines = f.readAll().split('\n');
        f.close();
        const QString cut = m_dir.filePath("cut.csv");
        QFile g(cut);
        QVERIFY(g.open(QIODevice::WriteOnly));
        g.write(lines.mid(0, 60).join('\n'));
        g.close();
        const Run bad = send({cut, "--port", "/dev/null", "--scenario", "case1"});
        QCOMPARE(bad.code, 2);  // refused by a check, nothing sent: exit 2, as documented
        QVERIFY2(bad.out.contains("refused, nothing sent") && bad.out.contains("does not verify"),
                 qPrintable(bad.out));
    }

    void notAtStart_withoutApproach_sendsNoMove() {
        Sim sim;
        startSim(sim, "start", {});
        const Run r = send({"case1", "--port", sim.link});
        const Run resume = send({"case1", "--port", sim.link, "--from", "41"});
        stopSim(sim);
        // Issue #26: these refusals exited 1; nothing was sent, so the documented code is 2.
        QCOMPARE(r.code, 2);
        QVERIFY2(r.out.contains("hppm: not sent: the arm is") && r.out.contains("away from waypoint 0") &&
                     r.out.contains("nothing was sent"),
                 qPrintable(r.out));
        QCOMPARE(resume.code, 2);
        QVERIFY2(resume.out.contains("away from waypoint 40 (the last acknowledged"), qPrintable(resume.out));
        QVERIFY(maLines(sim.log).isEmpty());
    }

    // Issue #26: `--from 41 --approach` refused with "67.520 deg away from waypoint 40" but, allowed, sent
    // waypoint 41 first. The approach goes to waypoint 40 (the last acknowledged) and the output says so.
    void resumeWithApproach_goesBackToTheLastAckedWaypoint_first() {
        Sim sim;
        startSim(sim, "resume", {});
        const Run r = send({"case1", "--port", sim.link, "--from", "41", "--approach"});
        stopSim(sim);
        QVERIFY2(r.code == 0, qPrintable(r.out));
        QVERIFY2(
            r.out.contains("approach: the arm is ") &&
                r.out.contains(" deg away from waypoint 40 (the last acknowledged); it moves back there "
                               "first in one unplanned joint move, then the path resumes with waypoint 41"),
            qPrintable(r.out));
        QCOMPARE(maLines(sim.log), m_expected.mid(40));  // 40 first, then 41 .. the goal, each once
        QVERIFY2(r.out.contains(QStringLiteral("done: sent waypoint 40 again as the approach, then waypoints "
                                               "41..%1; the arm is at the goal")
                                    .arg(m_expected.size() - 1)),
                 qPrintable(r.out));
    }

    // Issue #26: a port that is not a tty and a silent port are named as such; nothing is sent (exit 2).
    void badAndSilentPorts_areNamed_exit2() {
        const Run null = send({"case1", "--port", "/dev/null"});
        QCOMPARE(null.code, 2);
        QVERIFY2(null.out.contains("--port: /dev/null is a character device but not a serial device (not a "
                                   "terminal)") &&
                     !null.out.contains("ioctl"),
                 qPrintable(null.out));
        const QString plain = m_dir.filePath("plain.txt");
        QFile f(plain);
        QVERIFY(f.open(QIODevice::WriteOnly));
        f.close();
        const Run file = send({"case1", "--port", plain});
        QCOMPARE(file.code, 2);
        QVERIFY2(file.out.contains(plain + " is a regular file, not a serial device"), qPrintable(file.out));
        // A pseudo-terminal nobody answers on: the first command times out with nothing received.
        const int master = ::posix_openpt(O_RDWR | O_NOCTTY);
        QVERIFY(master >= 0 && ::grantpt(master) == 0 && ::unlockpt(master) == 0);
        const QString device = QString::fromLocal8Bit(::ptsname(master));
        const Run silent = send({"case1", "--port", device});
        ::close(master);
        QCOMPARE(silent.code, 2);
        QVERIFY2(silent.out.contains("the robot does not answer on " + device) &&
                     silent.out.contains("nothing was received") && silent.out.contains("nothing was sent") &&
                     !silent.out.contains("waypoint -1"),
                 qPrintable(silent.out));
    }
};

QTEST_GUILESS_MAIN(TestRobotE2e)
#include "tst_robot_e2e.moc"
