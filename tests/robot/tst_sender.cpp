// RobotLink and Sender against the in-memory mock and the in-process simulator.

#include <QSignalSpy>
#include <QtTest>

#include "../TestUtil.h"
#include "MockTransport.h"
#include "hppm/method/Planner.h"
#include "hppm/serial/Sender.h"
#include "hppm/serial/SimTransport.h"

using namespace hppm;
using namespace hppm::robot;

namespace {
std::vector<std::string> maOf(const SimRobot& r) {
    std::vector<std::string> out;
    for (const std::string& l : r.executed()) {
        if (l.rfind("ma ", 0) == 0) out.push_back(l);
    }
    return out;
}
std::vector<std::string> expectedMa(const PreparedPath& p) {
    std::vector<std::string> out;
    for (const Joints& j : p.waypoints) out.push_back(formatMa(j));
    return out;
}
}  // namespace

class TestSender : public QObject {
    Q_OBJECT
    PreparedPath m_case1;

    static SimOptions fast() {
        SimOptions o;
        o.timeScale = 0.002;
        return o;
    }

private slots:
    void initTestCase() {
        const Scenario s = test::builtin("case1");
        const PlanResult r = plan(s);
        QVERIFY(r.ok());
        const auto pr = preparePath(defaultProfile(), r.path, 20);
        QVERIFY(pr.ok());
        m_case1 = *pr.path;
    }

    void halt_goesOutAheadOfTheQueue() {
        MockTransport t;
        RobotLink link(&t);
        QSignalSpy done(&link, &RobotLink::commandFinished);
        t.open();
        link.command("w", 1000);
        link.command("status", 1000);
        link.command("speed 20", 1000);
        QCOMPARE(t.writtenData(), QByteArray("w\r"));  // one command at a time
        link.halt();
        QCOMPARE(t.writtenData(), QByteArray("w\r\x1a"));
        QCOMPARE(done.count(), 2);  // the queued ones are not sent
        QCOMPARE(done[0][2].toString(), QStringLiteral("halted (not sent)"));
        t.feedReceived("w\r\n^Z detected - halting robot...\r\nhalted\r\n$ ");
        QCOMPARE(done.count(), 3);
        QCOMPARE(done[2][0].toString(), QStringLiteral("w"));
        QVERIFY(done[2][2].toString().startsWith("^Z detected"));
        QCOMPARE(t.writtenData(), QByteArray("w\r\x1a"));
    }

    void command_timesOut_withoutAPrompt() {
        MockTransport t;
        RobotLink link(&t);
        QSignalSpy done(&link, &RobotLink::commandFinished);
        t.open();
        link.command("w", 30);
        t.feedReceived("w\r\n");  // echo, but the prompt never comes
        QVERIFY(done.wait(5000));
        QVERIFY(done[0][2].toString().startsWith("timeout"));
        QVERIFY(link.idle());
    }

    void disconnect_failsOutstandingAndQueued() {
        MockTransport t;
        RobotLink link(&t);
        QSignalSpy done(&link, &RobotLink::commandFinished);
        t.open();
        link.command("ready", 1000);
        link.command("w", 1000);
        t.injectDisconnect("cable pulled");
        QCOMPARE(done.count(), 2);
        QVERIFY(done[0][2].toString().contains("cable pulled"));
        link.command("w", 1000);
        QCOMPARE(done.last()[2].toString(), QStringLiteral("not connected"));
    }

    void sender_refusesLimitViolationAndSpeedCap_sendingNothing() {
        MockTransport t;
        RobotLink link(&t);
        Sender s(&link, defaultProfile());
        QSignalSpy fin(&s, &Sender::finished);
        t.open();
        PreparedPath bad = m_case1;
        bad.waypoints[5][1] = 150;  // shoulder far above its limit, as a corrupted or hand-made path might be
        s.start(bad);
        QCOMPARE(fin.count(), 1);
        QVERIFY(!fin[0][0].toBool());
        QVERIFY2(fin[0][1].toString().contains("waypoint 5: axis 2 (shoulder)"),
                 qPrintable(fin[0][1].toString()));
        PreparedPath fastPath = m_case1;
        fastPath.speedPct = 80;
        s.start(fastPath);
        QCOMPARE(fin.count(), 2);
        QVERIFY(fin[1][1].toString().contains("cap"));
        QVERIFY(t.writtenData().isEmpty());
    }

    void sender_case1_inProcess_everyWaypointInOrder() {
        SimTransport t(defaultProfile(), fast());
        t.session().robot().place(m_case1.waypoints.front());
        RobotLink link(&t);
        Sender s(&link, defaultProfile());
        QSignalSpy fin(&s, &Sender::finished);
        QSignalSpy prog(&s, &Sender::progress);
        t.open();
        s.start(m_case1);
        QVERIFY(fin.wait(30000));
        QVERIFY2(fin[0][0].toBool(), qPrintable(fin[0][1].toString()));
        QCOMPARE(maOf(t.session().robot()), expectedMa(m_case1));
        QCOMPARE(prog.count(), int(m_case1.waypoints.size()));
        QCOMPARE(prog.last()[0].toInt(), int(m_case1.waypoints.size()));
        QVERIFY(s.transferLog().size() > 2 * int(m_case1.waypoints.size()));
    }

    void sender_notHomed_orNotAtStart_sendsNoMove() {
        SimOptions o = fast();
        o.homed = false;
        SimTransport t(defaultProfile(), o);
        RobotLink link(&t);
        Sender s(&link, defaultProfile());
        QSignalSpy fin(&s, &Sender::finished);
        t.open();
        s.start(m_case1, 0, true);
        QVERIFY(fin.wait(5000));
        QVERIFY(fin[0][1].toString().contains("not homed"));
        SimTransport u(defaultProfile(), fast());  // homed, but at the ready pose
        RobotLink link2(&u);
        Sender s2(&link2, defaultProfile());
        QSignalSpy fin2(&s2, &Sender::finished);
        u.open();
        s2.start(m_case1);
        QVERIFY(fin2.wait(5000));
        QVERIFY(fin2[0][1].toString().contains("away from waypoint 0"));
        QVERIFY(maOf(t.session().robot()).empty() && maOf(u.session().robot()).empty());
    }

    void hangup_thenResume_noWaypointLostOrDoubled() {
        SimOptions o = fast();
        o.dropAfter = 30;
        SimTransport t(defaultProfile(), o);
        t.session().robot().place(m_case1.waypoints.front());
        RobotLink link(&t);
        Sender s(&link, defaultProfile());
        QSignalSpy fin(&s, &Sender::finished);
        t.open();
        s.start(m_case1);
        QVERIFY(fin.wait(30000));
        QVERIFY(!fin[0][0].toBool());
        const int last = fin[0][2].toInt();
        QCOMPARE(last, 25);  // 30 commands: echo on, status, speed, w, ma 0..25
        QVERIFY(fin[0][1].toString().contains("last acknowledged waypoint 25"));
        QVERIFY(!t.isOpen());
        t.open();
        s.start(m_case1, last + 1);
        QVERIFY(fin.wait(30000));
        QVERIFY2(fin[1][0].toBool(), qPrintable(fin[1][1].toString()));
        QCOMPARE(maOf(t.session().robot()), expectedMa(m_case1));
    }

    // Regression (found by hppm serial-soak): a move that stalled past its timeout was still executed by
    // the robot; the resume sent it again, so the executed log held that waypoint twice.
    void timeout_thenResume_doesNotResendTheReachedWaypoint() {
        RobotProfile host = defaultProfile();
        host.timeoutMarginS = 0.3;  // short host timeouts keep the test quick
        SimOptions o = fast();
        o.slowCommand = 11;  // the move to waypoint 10
        o.slowSeconds = 1.0;
        SimTransport t(defaultProfile(), o);
        t.session().robot().place(m_case1.waypoints.front());
        RobotLink link(&t);
        Sender s(&link, host);
        QSignalSpy fin(&s, &Sender::finished);
        t.open();
        s.start(m_case1);
        QVERIFY(fin.wait(30000));
        QVERIFY(!fin[0][0].toBool());
        QVERIFY2(fin[0][1].toString().contains("timeout"), qPrintable(fin[0][1].toString()));
        QCOMPARE(fin[0][2].toInt(), 9);  // waypoint 10's prompt never came in time
        QTRY_VERIFY_WITH_TIMEOUT(!t.session().robot().busy(), 10000);
        QCOMPARE(maOf(t.session().robot()).size(), size_t(11));  // ... but the robot did execute it
        s.start(m_case1, 10);
        QVERIFY(fin.wait(30000));
        QVERIFY2(fin[1][0].toBool(), qPrintable(fin[1][1].toString()));
        QCOMPARE(maOf(t.session().robot()), expectedMa(m_case1));
        QVERIFY(s.transferLog().join('\n').contains("waypoint 10 was reached before the stop"));
    }

    // `hppm send --from` resumes in a new process: a fresh Sender must not resend the reached move either.
    void timeout_thenResumeByAFreshSender_doesNotResend() {
        RobotProfile host = defaultProfile();
        host.timeoutMarginS = 0.3;
        SimOptions o = fast();
        o.slowCommand = 21;  // the move to waypoint 20
        o.slowSeconds = 1.0;
        SimTransport t(defaultProfile(), o);
        t.session().robot().place(m_case1.waypoints.front());
        RobotLink link(&t);
        int last = -2;
        {
            Sender s(&link, host);
            QSignalSpy fin(&s, &Sender::finished);
            t.open();
            s.start(m_case1);
            QVERIFY(fin.wait(30000));
            last = fin[0][2].toInt();
        }
        QCOMPARE(last, 19);
        QTRY_VERIFY_WITH_TIMEOUT(!t.session().robot().busy(), 10000);
        Sender fresh(&link, host);
        QSignalSpy fin(&fresh, &Sender::finished);
        fresh.start(m_case1, last + 1);
        QVERIFY(fin.wait(30000));
        QVERIFY2(fin[0][0].toBool(), qPrintable(fin[0][1].toString()));
        QCOMPARE(maOf(t.session().robot()), expectedMa(m_case1));
    }

    // The unknown move stays unknown through a resume that is cut off in its set-up (found by the soak:
    // a hang-up during `status` after a timeout), and the next resume still does not send it twice.
    void timeout_thenCutResume_thenResume_sendsNothingTwice() {
        RobotProfile host = defaultProfile();
        host.timeoutMarginS = 0.3;
        SimOptions o = fast();
        o.slowCommand = 11;
        o.slowSeconds = 1.0;
        SimTransport t(defaultProfile(), o);
        SimRobot& robot = t.session().robot();
        robot.place(m_case1.waypoints.front());
        RobotLink link(&t);
        Sender s(&link, host);
        QSignalSpy fin(&s, &Sender::finished);
        t.open();
        s.start(m_case1);
        QVERIFY(fin.wait(30000));
        QCOMPARE(fin[0][2].toInt(), 9);
        QTRY_VERIFY_WITH_TIMEOUT(!robot.busy(), 10000);
        SimOptions cut = robot.options();
        cut.dropAfter = robot.commandCount() + 1;  // `echo on` passes, `status` finds the line cut
        robot.setOptions(cut);
        s.start(m_case1, 10);
        QVERIFY(fin.wait(30000));
        QVERIFY2(fin[1][1].toString().contains("'status': disconnected"), qPrintable(fin[1][1].toString()));
        QCOMPARE(fin[1][2].toInt(), 9);
        QVERIFY(!t.isOpen());
        t.open();
        s.start(m_case1, 10);
        QVERIFY(fin.wait(30000));
        QVERIFY2(fin[2][0].toBool(), qPrintable(fin[2][1].toString()));
        QCOMPARE(maOf(robot), expectedMa(m_case1));
    }

    // An error reply means the move was not executed: the resume sends it (the arm is still before it).
    void errorReply_thenResume_sendsTheRefusedWaypoint() {
        SimOptions o = fast();
        o.failCommand = 6;  // the move to waypoint 5
        SimTransport t(defaultProfile(), o);
        t.session().robot().place(m_case1.waypoints.front());
        RobotLink link(&t);
        Sender s(&link, defaultProfile());
        QSignalSpy fin(&s, &Sender::finished);
        t.open();
        s.start(m_case1);
        QVERIFY(fin.wait(30000));
        QCOMPARE(fin[0][2].toInt(), 4);
        QVERIFY(fin[0][1].toString().contains("Servo error"));
        QCOMPARE(maOf(t.session().robot()).size(), size_t(5));
        s.start(m_case1, 5);
        QVERIFY(fin.wait(30000));
        QVERIFY2(fin[1][0].toBool(), qPrintable(fin[1][1].toString()));
        QCOMPARE(maOf(t.session().robot()), expectedMa(m_case1));
    }

    void pause_thenResume_completes() {
        SimTransport t(defaultProfile(), fast());
        t.session().robot().place(m_case1.waypoints.front());
        RobotLink link(&t);
        Sender s(&link, defaultProfile());
        QSignalSpy fin(&s, &Sender::finished);
        QSignalSpy st(&s, &Sender::stateChanged);
        connect(&s, &Sender::progress, &s, [&s](int acked) {
            if (acked == 10) s.pause();
        });
        t.open();
        s.start(m_case1);
        QTRY_COMPARE_WITH_TIMEOUT(s.state(), Sender::State::Paused, 10000);
        QCOMPARE(s.lastAcked(), 9);  // paused right after the 10th acknowledgement: nothing more was sent
        QTest::qWait(50);
        QCOMPARE(s.lastAcked(), 9);
        QCOMPARE(maOf(t.session().robot()).size(), size_t(10));
        s.resume();
        QVERIFY(fin.wait(30000));
        QVERIFY(fin[0][0].toBool());
        QCOMPARE(maOf(t.session().robot()), expectedMa(m_case1));
    }

    // Issue #26: `--from 41 --approach` with the arm at its ready pose said "67.520 deg away from waypoint
    // 40" and then sent waypoint 41 first: the arm went straight from ready to 41, skipping the verified move
    // 40 -> 41. The approach must go to the last acknowledged waypoint, and the sender must say so.
    void resumeWithApproach_movesBackToTheLastAckedWaypointFirst() {
        SimTransport t(defaultProfile(), fast());  // at the ready pose, far from the path
        RobotLink link(&t);
        Sender s(&link, defaultProfile());
        QSignalSpy fin(&s, &Sender::finished);
        QSignalSpy notes(&s, &Sender::notice);
        QSignalSpy prog(&s, &Sender::progress);
        t.open();
        const int from = 41;
        s.start(m_case1, from, true);
        QVERIFY(fin.wait(30000));
        QVERIFY2(fin[0][0].toBool(), qPrintable(fin[0][1].toString()));
        QCOMPARE(s.outcome(), Sender::Outcome::Done);
        const std::vector<std::string> all = expectedMa(m_case1);
        const std::vector<std::string> want(all.begin() + (from - 1), all.end());  // 40, 41, ..., the goal
        QCOMPARE(maOf(t.session().robot()), want);
        QCOMPARE(notes.count(), 1);
        const QString note = notes[0][0].toString();
        QVERIFY2(note.contains("away from waypoint 40 (the last acknowledged)") &&
                     note.contains("then the path resumes with waypoint 41"),
                 qPrintable(note));
        QVERIFY(s.transferLog().join('\n').contains(note));
        // Progress never counts past what was acknowledged: the approach ends at 41 of N (waypoint 40).
        QCOMPARE(prog[0][0].toInt(), from);
        QCOMPARE(prog.last()[0].toInt(), int(all.size()));
    }

    // The same at the start: the approach goes to waypoint 0 and the whole path follows, each waypoint once.
    void approachAtTheStart_sendsEveryWaypointOnce_andSaysSo() {
        SimTransport t(defaultProfile(), fast());
        RobotLink link(&t);
        Sender s(&link, defaultProfile());
        QSignalSpy fin(&s, &Sender::finished);
        QSignalSpy notes(&s, &Sender::notice);
        t.open();
        s.start(m_case1, 0, true);
        QVERIFY(fin.wait(30000));
        QVERIFY2(fin[0][0].toBool(), qPrintable(fin[0][1].toString()));
        QCOMPARE(maOf(t.session().robot()), expectedMa(m_case1));
        QCOMPARE(notes.count(), 1);
        QVERIFY2(notes[0][0].toString().contains("from the path's start (waypoint 0)"),
                 qPrintable(notes[0][0].toString()));
    }

    // A stop during the resume's approach move: the next resume approaches again (it does not count the
    // unfinished approach as waypoint 40, nor send 41 from wherever the arm was cut off).
    void resumeApproachCutOff_thenResume_endsWithTheRestOnce() {
        SimOptions o = fast();
        o.dropAfter = 4;  // echo on, status, speed, w pass; the line drops when the approach move arrives
        SimTransport t(defaultProfile(), o);
        RobotLink link(&t);
        Sender s(&link, defaultProfile());
        QSignalSpy fin(&s, &Sender::finished);
        t.open();
        s.start(m_case1, 41, true);
        QVERIFY(fin.wait(30000));
        QVERIFY(!fin[0][0].toBool());
        QCOMPARE(fin[0][2].toInt(), 40);
        QCOMPARE(s.outcome(), Sender::Outcome::Stopped);  // a motion command went out
        QVERIFY(maOf(t.session().robot()).empty());       // ... but the robot never executed it
        t.open();
        s.start(m_case1, 41, true);
        QVERIFY(fin.wait(30000));
        QVERIFY2(fin[1][0].toBool(), qPrintable(fin[1][1].toString()));
        const std::vector<std::string> all = expectedMa(m_case1);
        QCOMPARE(maOf(t.session().robot()), std::vector<std::string>(all.begin() + 40, all.end()));
    }

    // Refusals say that nothing was sent (never "last acknowledged waypoint -1") and report NothingSent,
    // which `hppm send` turns into exit 2.
    void refusals_sayNothingWasSent_andReportNothingSent() {
        SimTransport t(defaultProfile(), fast());  // at ready: not at the start
        RobotLink link(&t);
        Sender s(&link, defaultProfile());
        QSignalSpy fin(&s, &Sender::finished);
        t.open();
        s.start(m_case1);
        QVERIFY(fin.wait(5000));
        QString m = fin[0][1].toString();
        QVERIFY2(m.contains("away from waypoint 0 (the path's start)") && m.contains("nothing was sent"),
                 qPrintable(m));
        QVERIFY2(!m.contains("waypoint -1"), qPrintable(m));
        QCOMPARE(s.outcome(), Sender::Outcome::NothingSent);
        QVERIFY(!s.motionSent());
        s.start(m_case1, 41);
        QVERIFY(fin.wait(5000));
        m = fin[1][1].toString();
        QVERIFY2(m.contains("away from waypoint 40 (the last acknowledged, where the resume starts)") &&
                     m.contains("nothing was sent; last acknowledged waypoint 40 of"),
                 qPrintable(m));
        QCOMPARE(s.outcome(), Sender::Outcome::NothingSent);
        QVERIFY(maOf(t.session().robot()).empty());
    }

    // Issue #26: a silent port said "'echo on': timeout: no prompt within 2000 ms; last acknowledged
    // waypoint -1". Nothing came back at all: say that no robot answers, and what to check.
    void silentPort_saysTheRobotDoesNotAnswer() {
        RobotProfile host = defaultProfile();
        host.timeoutMarginS = 0.05;
        MockTransport t;
        RobotLink link(&t);
        Sender s(&link, host);
        QSignalSpy fin(&s, &Sender::finished);
        t.open();
        s.start(m_case1);
        QVERIFY(fin.wait(5000));
        const QString m = fin[0][1].toString();
        QVERIFY2(
            m.contains("the robot does not answer on mock: nothing was received in reply to 'echo on'") &&
                m.contains("57600 baud, 8N1") && m.endsWith("; nothing was sent"),
            qPrintable(m));
        QCOMPARE(s.outcome(), Sender::Outcome::NothingSent);
        // Line noise only (a wrong baud rate): the link's timeout says so.
        QSignalSpy done(&link, &RobotLink::commandFinished);
        link.command("w", 50);
        t.feedReceived(QByteArray("\x86\x9f\x01\xfe", 4));
        QVERIFY(done.wait(5000));
        QVERIFY2(done.last()[2].toString().contains("only line noise was received: 4 unreadable bytes"),
                 qPrintable(done.last()[2].toString()));
    }

    void abort_haltsAMovingSimulatedArm_withinOnePoll() {
        SimTransport t(defaultProfile(), {});  // real time: a long move
        RobotLink link(&t);
        Sender s(&link, defaultProfile());
        PreparedPath longMove;
        longMove.speedPct = 5;
        longMove.waypoints = {defaultProfile().readyDeg, Joints{0, 20, -20, 0, 0}};
        longMove.moveSeconds = {0, 7};
        t.open();
        s.start(longMove);
        // The move to waypoint 0 (where the arm is) only settles: wait for the long move itself.
        QTRY_VERIFY_WITH_TIMEOUT(
            t.session().robot().moving() && t.session().robot().position(t.session().now())[1] < 89.99,
            10000);
        QTest::qWait(2 * SimSession::kPollMs);
        s.abort();
        // Ctrl-Z reached the controller synchronously: stopped before the next poll ran.
        QVERIFY(!t.session().robot().moving());
        const Joints at = t.session().robot().position(t.session().now());
        QVERIFY(at[1] < 90 && at[1] > 20);
        QCOMPARE(s.state(), Sender::State::Aborted);
    }
};

QTEST_GUILESS_MAIN(TestSender)
#include "tst_sender.moc"
