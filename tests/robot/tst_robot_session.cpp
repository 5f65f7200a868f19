// RobotSession: its state and progress signals over the in-process simulator (connect, send, pause, resume,
// halt, a hang-up, resume from the last acknowledged waypoint, finish) and over the mock transport (a failed
// open, refusals that send nothing, the fresh pose read that ignores replies queued before it).

#include <QSignalSpy>
#include <QtTest>

#include "../TestUtil.h"
#include "../support/SimLines.h"
#include "MockTransport.h"
#include "hppm/method/Planner.h"
#include "hppm/robot/Protocol.h"
#include "hppm/serial/RobotSession.h"
#include "hppm/serial/SimTransport.h"

using namespace hppm;
using namespace hppm::robot;

namespace {
using test::maOf;

// Every state signal of a session, in order, as one word and its numbers ("started 0 147", "halted 19").
struct Events {
    QStringList log;
    QList<Joints> measured, acknowledged;
    QString lastError;
    explicit Events(RobotSession& s) {
        QObject::connect(&s, &RobotSession::connected, [this](const QString& n) { log << "connected " + n; });
        QObject::connect(&s, &RobotSession::disconnected,
                         [this](const QString& r) { log << (r.isEmpty() ? "disconnected" : "hung up"); });
        QObject::connect(&s, &RobotSession::connectFailed,
                         [this](const QString&) { log << "connect failed"; });
        QObject::connect(&s, &RobotSession::transferStarted, [this](int from, int total) {
            log << QString("started %1 %2").arg(from).arg(total);
        });
        QObject::connect(&s, &RobotSession::transferPaused,
                         [this](int k) { log << QString("paused %1").arg(k); });
        QObject::connect(&s, &RobotSession::transferResumed,
                         [this](int k) { log << QString("resumed %1").arg(k); });
        QObject::connect(&s, &RobotSession::transferHalted,
                         [this](int k) { log << QString("halted %1").arg(k); });
        QObject::connect(&s, &RobotSession::transferFinished, [this](bool ok, const QString&, int k) {
            log << QString("%1 %2").arg(ok ? "finished" : "stopped").arg(k);
        });
        QObject::connect(&s, &RobotSession::errorOccurred, [this](const QString& m) { lastError = m; });
        QObject::connect(&s, &RobotSession::poseChanged,
                         [this](const Joints& j, bool m) { (m ? measured : acknowledged) << j; });
    }
    QStringList transfer() const {  // without the connection events
        QStringList out;
        for (const QString& e : log) {
            if (!e.startsWith("connected") && e != "disconnected" && e != "hung up") out << e;
        }
        return out;
    }
};
}  // namespace

class TestRobotSession : public QObject {
    Q_OBJECT
    PreparedPath m_case1;
    QStringList m_expected;

    static SimOptions fast() {
        SimOptions o;
        o.timeScale = 0.002;
        return o;
    }
    // A session connected to a new in-process simulator whose arm stands at case1's start.
    void connectSim(RobotSession& s, const SimOptions& o) {
        auto sim = std::make_unique<SimTransport>(defaultProfile(), o);
        sim->session().robot().place(m_case1.waypoints.front());
        QSignalSpy up(&s, &RobotSession::connected);
        s.open(std::move(sim));
        QTRY_COMPARE_WITH_TIMEOUT(up.count(), 1, 5000);
        QVERIFY(s.isConnected());
        QVERIFY(s.simulator());
    }

private slots:
    void initTestCase() {
        const PlanResult r = plan(test::builtin("case1"));
        QVERIFY(r.ok());
        const auto pr = preparePath(defaultProfile(), r.path, 20);
        QVERIFY(pr.ok());
        m_case1 = *pr.path;
        for (const Joints& j : m_case1.waypoints) m_expected << QString::fromStdString(formatMa(j));
    }

    void connect_send_finish_reportsEveryWaypoint() {
        RobotSession s(defaultProfile());
        Events ev(s);
        QCOMPARE(s.connection(), RobotSession::Connection::Closed);
        connectSim(s, fast());
        QCOMPARE(ev.log, QStringList{"connected Simulated robot"});
        QSignalSpy status(&s, &RobotSession::statusRead);
        s.queryState();
        QTRY_COMPARE_WITH_TIMEOUT(status.count(), 1, 5000);
        QVERIFY(status[0][0].toStringList().join(' ').contains("HOMED"));
        QCOMPARE(ev.measured.size(), 1);
        QVERIFY(maxJointDelta(ev.measured[0], m_case1.waypoints.front()) < 0.002);
        QVERIFY(s.lastPose().has_value());

        QSignalSpy progress(&s, &RobotSession::progress);
        QSignalSpy done(&s, &RobotSession::transferFinished);
        QVERIFY(s.start(m_case1));
        QVERIFY(s.transferActive());
        QVERIFY(done.wait(30000));
        const int n = int(m_expected.size());
        QCOMPARE(ev.transfer(),
                 (QStringList{QString("started 0 %1").arg(n), QString("finished %1").arg(n - 1)}));
        QVERIFY2(done[0][1].toString().contains("at the goal"), qPrintable(done[0][1].toString()));
        QCOMPARE(progress.count(), n);
        QCOMPARE(progress.last()[0].toInt(), n);
        QCOMPARE(progress.last()[1].toInt(), n);
        QCOMPARE(ev.acknowledged.size(), n);  // the live pose: each acknowledged waypoint
        QCOMPARE(ev.acknowledged.last(), m_case1.waypoints.back());
        QCOMPARE(s.lastAcked(), n - 1);
        QCOMPARE(maOf(s.simulator()->session().robot()), m_expected);

        s.close();
        QCOMPARE(ev.log.last(), QString("disconnected"));
        QVERIFY(!s.isConnected());
        QVERIFY(s.simulator());  // kept: the arm keeps its pose across a reconnect
        QVERIFY(s.reopen());
        QTRY_VERIFY_WITH_TIMEOUT(s.isConnected(), 5000);
    }

    void pause_resume_halt_thenResumeFromTheLastAck_completes() {
        RobotSession s(defaultProfile());
        Events ev(s);
        connectSim(s, fast());
        // Pause from inside the progress signal of waypoint 4: the sender stops right after it.
        bool pausedOnce = false;
        connect(&s, &RobotSession::progress, this, [&](int acked, int, double, double) {
            if (acked == 5 && !pausedOnce) {
                pausedOnce = true;
                s.pause();
            }
        });
        QVERIFY(s.start(m_case1));
        QTRY_COMPARE_WITH_TIMEOUT(s.transferState(), Sender::State::Paused, 10000);
        QTest::qWait(50);
        QCOMPARE(s.lastAcked(), 4);  // it stays paused
        QCOMPARE(maOf(s.simulator()->session().robot()).size(), 5);
        s.resume();
        QCOMPARE(s.transferState(), Sender::State::Running);
        QTRY_VERIFY_WITH_TIMEOUT(s.lastAcked() >= 20, 10000);
        s.halt();
        const int last = s.lastAcked();
        QCOMPARE(s.transferState(), Sender::State::Aborted);
        QVERIFY(!s.simulator()->session().robot().moving());
        const int n = int(m_expected.size());
        QCOMPARE(ev.transfer(),
                 (QStringList{QString("started 0 %1").arg(n), "paused 4", "resumed 4",
                              QString("halted %1").arg(last), QString("stopped %1").arg(last)}));
        const QString xfer = s.transferLog().join('\n');
        QVERIFY(xfer.contains("paused after waypoint 4") && xfer.contains("resumed after waypoint 4"));

        // The robot answers Ctrl-Z with its own "halted" prompt: let a state query take it (as the panel's
        // does after every transfer) before the resume.
        QSignalSpy status(&s, &RobotSession::statusRead);
        s.queryState();
        QTRY_COMPARE_WITH_TIMEOUT(status.count(), 1, 5000);
        // Resume from the waypoint after the last acknowledged one: the rest is sent and the arm ends at the
        // goal.
        ev.log.clear();
        QSignalSpy done(&s, &RobotSession::transferFinished);
        QVERIFY(s.start(m_case1, last + 1));
        QVERIFY(done.wait(30000));
        QVERIFY2(done[0][0].toBool(), qPrintable(done[0][1].toString()));
        QCOMPARE(ev.transfer(), (QStringList{QString("started %1 %2").arg(last + 1).arg(n),
                                             QString("finished %1").arg(n - 1)}));
        const QStringList got = maOf(s.simulator()->session().robot());
        QCOMPARE(got.mid(0, last + 1), m_expected.mid(0, last + 1));
        // The move halted mid-way may have been executed and is sent again; nothing else twice.
        const QStringList rest = got.mid(last + 1);
        QVERIFY2(rest == m_expected.mid(last + 1) ||
                     rest == QStringList{m_expected[last + 1]} + m_expected.mid(last + 1),
                 qPrintable(rest.mid(0, 3).join(" | ")));
    }

    void hangup_stopsAtTheLastAck_reopenAndResume_sendsEachWaypointOnce() {
        RobotSession s(defaultProfile());
        Events ev(s);
        SimOptions o = fast();
        o.dropAfter = 20;  // echo on, status, speed, w, then 16 moves
        connectSim(s, o);
        QSignalSpy done(&s, &RobotSession::transferFinished);
        QVERIFY(s.start(m_case1));
        QVERIFY(done.wait(30000));
        QTRY_VERIFY(!s.isConnected());
        const int last = done[0][2].toInt();
        QCOMPARE(last, 15);
        QVERIFY2(done[0][1].toString().contains("last acknowledged waypoint 15"),
                 qPrintable(done[0][1].toString()));
        // The transfer's failure comes first, then the line's end; both are errors the user sees.
        const int n = int(m_expected.size());
        QCOMPARE(ev.log, (QStringList{"connected Simulated robot", QString("started 0 %1").arg(n),
                                      "stopped 15", "hung up"}));
        QVERIFY2(ev.lastError.contains("disconnected"), qPrintable(ev.lastError));
        QCOMPARE(maOf(s.simulator()->session().robot()), m_expected.mid(0, 16));
        QVERIFY(!s.start(m_case1, last + 1));  // not connected: refused
        QVERIFY(ev.lastError.contains("not connected"));

        QVERIFY(s.reopen());
        QTRY_VERIFY_WITH_TIMEOUT(s.isConnected(), 5000);
        QVERIFY(s.start(m_case1, last + 1));
        QVERIFY(done.wait(30000));
        QVERIFY2(done[1][0].toBool(), qPrintable(done[1][1].toString()));
        QCOMPARE(ev.log.mid(4), (QStringList{"connected Simulated robot", QString("started 16 %1").arg(n),
                                             QString("finished %1").arg(n - 1)}));
        QCOMPARE(maOf(s.simulator()->session().robot()), m_expected);  // none lost, none twice
    }

    void failedOpen_isReported_andTheSessionStaysClosed() {
        RobotSession s(defaultProfile());
        Events ev(s);
        auto mock = std::make_unique<MockTransport>();
        mock->setOpenFailure("no such port");
        s.open(std::move(mock));
        QCOMPARE(ev.log, QStringList{"connect failed"});
        QVERIFY(ev.lastError.contains("no such port"));
        QCOMPARE(s.connection(), RobotSession::Connection::Closed);
        QVERIFY(s.reopen());  // the failure is not sticky
        QTRY_VERIFY(s.isConnected());
    }

    void refusals_sendNothing() {
        RobotSession s(defaultProfile());
        auto owned = std::make_unique<MockTransport>();
        MockTransport* t = owned.get();
        s.open(std::move(owned));
        QVERIFY(s.isConnected());
        QSignalSpy done(&s, &RobotSession::transferFinished);
        PreparedPath bad = m_case1;
        bad.waypoints[5][1] = 150;  // the shoulder far above its limit
        QVERIFY(s.start(bad));      // the Sender refuses it, naming waypoint and axis
        QCOMPARE(done.count(), 1);
        QVERIFY(!done[0][0].toBool());
        QVERIFY2(done[0][1].toString().contains("waypoint 5: axis 2 (shoulder)"),
                 qPrintable(done[0][1].toString()));
        PreparedPath fastPath = m_case1;
        fastPath.speedPct = 80;  // above the cap of 50 %
        QVERIFY(s.start(fastPath));
        QCOMPARE(done.count(), 2);
        QVERIFY(done[1][1].toString().contains("cap"));
        QVERIFY(
            s.manualCommand("ma 0 150 -90 0 0").startsWith("not sent: outside the profile's joint limits"));
        QVERIFY(s.manualCommand("speed 90").contains("cap"));
        QVERIFY(s.manualCommand("jointto 3 10").contains("pose is unknown"));
        QVERIFY(t->writtenData().isEmpty());
        QCOMPARE(s.manualCommand("speed 10"), QString());
        QCOMPARE(t->writtenData(), QByteArray("speed 10\r"));
    }

    void setProfile_whileConnected_dropsTheOldSender_evenWhenTheLineClosesLate() {
        // A serial port closes on its own thread: closed() arrives later.
        class LateClose : public MockTransport {
        public:
            void close() override {
                QTimer::singleShot(20, this, [this] { injectDisconnect(QString()); });
            }
        };
        RobotSession s(defaultProfile());
        Events ev(s);
        s.open(std::make_unique<LateClose>());
        QVERIFY(s.isConnected());
        RobotProfile slow = defaultProfile();
        slow.speedCapPct = 10;
        s.setProfile(slow);
        QCOMPARE(ev.log, (QStringList{"connected mock", "disconnected"}));
        QVERIFY(!s.isConnected());
        QVERIFY(!s.transport());  // nothing with the old profile is left to reopen
        QVERIFY(!s.reopen());
        QTest::qWait(50);  // the old line's late closed() changes nothing
        QCOMPARE(ev.log.size(), 2);

        auto owned = std::make_unique<MockTransport>();
        MockTransport* t = owned.get();
        s.open(std::move(owned));
        QSignalSpy done(&s, &RobotSession::transferFinished);
        QVERIFY(s.start(m_case1));  // at 20 %, above the new cap
        QCOMPARE(done.count(), 1);
        QVERIFY2(done[0][1].toString().contains("cap of 10 %"), qPrintable(done[0][1].toString()));
        QVERIFY(t->writtenData().isEmpty());
    }

    void freshPose_answersItsOwnRead_notOneQueuedBefore() {
        RobotSession s(defaultProfile());
        auto owned = std::make_unique<MockTransport>();
        MockTransport* t = owned.get();
        s.open(std::move(owned));
        QSignalSpy fresh(&s, &RobotSession::freshPose);
        s.queryState();  // w, status
        QVERIFY(s.readFreshPose());
        QVERIFY(!s.readFreshPose());  // one at a time
        const Joints stale{0, 90, -90, 0, 0}, now{0, 45, -30, 10, 0};
        auto reply = [&](const char* line, const std::string& body) {
            t->feedReceived(QByteArray(line) + "\r\n" + QByteArray::fromStdString(body) + "\r\n$ ");
        };
        reply("w", formatJoints(stale));
        QCOMPARE(fresh.count(), 0);  // the read queued before: not the answer
        QCOMPARE(*s.lastPose(), stale);
        reply("status", "POWER ON");
        reply("w", formatJoints(now));
        QCOMPARE(fresh.count(), 1);
        QCOMPARE(fresh[0][0].value<Joints>(), now);
        QCOMPARE(fresh[0][1].toString(), QString());
        QVERIFY(!s.freshPosePending());
        // A read that fails says why.
        QVERIFY(s.readFreshPose());
        t->injectDisconnect("cable pulled");
        QCOMPARE(fresh.count(), 2);
        QVERIFY2(fresh[1][1].toString().contains("cable pulled"), qPrintable(fresh[1][1].toString()));
    }
};

QTEST_MAIN(TestRobotSession)
#include "tst_robot_session.moc"
