// TransferWorkflow without a widget: the send at the start (one confirmation, the whole path), Move to start
// (the planned approach alone, verified, then the path after its own confirmation), the one-shot unplanned
// first move, and the one "is the arm at the start?" rule shared with the sender.

#include <QSignalSpy>
#include <QtTest>

#include "../TestUtil.h"
#include "../support/SimLines.h"
#include "hppm/geometry/Verifier.h"
#include "hppm/method/Planner.h"
#include "hppm/robot/Protocol.h"
#include "hppm/serial/RobotSession.h"
#include "hppm/serial/SimTransport.h"
#include "hppm/serial/TransferWorkflow.h"

using namespace hppm;
using namespace hppm::robot;

Q_DECLARE_METATYPE(std::vector<hppm::Vec>)

namespace {
using test::maOf;
SimOptions fast() {
    SimOptions o;
    o.timeScale = 0.002;
    return o;
}
}  // namespace

class TestTransferWorkflow : public QObject {
    Q_OBJECT
    Scenario m_s;
    PlanResult m_plan;

    // A session on a new in-process simulator, its arm at `at`, and a workflow with case1's plan.
    struct Rig {
        RobotSession session{defaultProfile()};
        TransferWorkflow flow{&session};
        QStringList asked;
        bool answer = true;
        SimRobot& robot() { return session.simulator()->session().robot(); }
    };
    void open(Rig& r) {
        QSignalSpy up(&r.session, &RobotSession::connected);
        r.session.open(std::make_unique<SimTransport>(defaultProfile(), fast()));
        QTRY_COMPARE_WITH_TIMEOUT(up.count(), 1, 5000);
        r.flow.setConfirmHandler([&r](const QString& q) {
            r.asked << q;
            return r.answer;
        });
        r.flow.setPlan(m_s, m_plan.path);
        QVERIFY(r.flow.prepared());
    }
    // Waits until the workflow is idle again (no pose read, approach or transfer pending).
    static void settle(Rig& r) {
        QTest::qWait(20);
        QTRY_VERIFY_WITH_TIMEOUT(!r.flow.busy(), 30000);
    }

private slots:
    void initTestCase() {
        qRegisterMetaType<std::vector<hppm::Vec>>();
        m_s = test::builtin("case1");
        m_plan = plan(m_s);
        QVERIFY(m_plan.ok());
    }

    void theStartRule_isTheSendersOwn() {
        PreparedPath p = *preparePath(defaultProfile(), m_plan.path, 20).path;
        Joints at = p.waypoints.front();
        QVERIFY(checkTransferStart(p, 0, at).atStart());
        at[1] += kAtWaypointDeg * 0.99;
        QVERIFY(checkTransferStart(p, 0, at).atStart());
        at[1] += kAtWaypointDeg * 0.02;
        QVERIFY(!checkTransferStart(p, 0, at).atStart());
        // Resuming after waypoint 9: anywhere on the unacknowledged move to 10 counts.
        const StartCheck resume = checkTransferStart(p, 10, p.waypoints[10]);
        QCOMPARE(resume.waypoint, 9);
        QVERIFY(resume.atStart());
        QCOMPARE(resume.toleranceDeg, p.maxStepDeg + kAtWaypointDeg);
    }

    void atTheStart_oneConfirmation_thenTheWholePath() {
        Rig r;
        open(r);
        const PreparedPath p = *r.flow.prepared();
        r.robot().place(p.waypoints.front());
        QSignalSpy done(&r.flow, &TransferWorkflow::transferFinished);
        r.flow.send();
        QVERIFY(done.wait(30000));
        QVERIFY2(done[0][0].toBool(), qPrintable(done[0][1].toString()));
        QCOMPARE(r.asked.size(), 1);
        QVERIFY(!r.asked[0].contains("approach"));
        QCOMPARE(maOf(r.robot()).size(), qsizetype(p.waypoints.size()));
        // One "Done", with what was predicted beside what it took.
        QVERIFY2(r.flow.status().startsWith("Done: the arm is at the goal") &&
                     r.flow.status().contains(QString("predicted %1 s").arg(p.seconds, 0, 'f', 1)),
                 qPrintable(r.flow.status()));
        QVERIFY2(r.flow.outcome().isEmpty(), qPrintable(r.flow.outcome()));
    }

    void moveToStart_sendsTheVerifiedApproachOnly_thenSendNeedsNoApproach() {
        Rig r;
        open(r);
        const PreparedPath p = *r.flow.prepared();
        const Joints away = p.waypoints[p.waypoints.size() / 2];
        r.robot().place(away);
        QSignalSpy approach(&r.flow, &TransferWorkflow::approachPlanned);
        QSignalSpy done(&r.flow, &TransferWorkflow::transferFinished);
        r.flow.moveToStart();
        QTRY_COMPARE_WITH_TIMEOUT(r.asked.size(), 1, 20000);
        QVERIFY2(r.asked[0].contains("Send a planned approach first?") &&
                     r.asked[0].contains("Only the approach is sent"),
                 qPrintable(r.asked[0]));
        settle(r);
        QCOMPARE(done.count(), 0);  // the approach is not the path
        QVERIFY(!r.flow.sendingApproach());
        const std::vector<Vec> rows = approach[0][0].value<std::vector<Vec>>();
        VerifyOptions vo;
        vo.margin = m_s.planner.safetyMargin;
        vo.endpointTolerance = 1e-4;
        const Vec from = jointsToLinkAngles(defaultProfile(), away, m_s.dof());
        QVERIFY(verifyPath(m_s.arm, m_s.obstacles, rows, &from, &m_s.start, vo).ok);
        QVERIFY(r.flow.status().startsWith("Approach done: the arm is at the path's start"));
        const int approachMoves = int(maOf(r.robot()).size());
        QVERIFY(approachMoves > 2);
        QVERIFY(checkTransferStart(p, 0, r.robot().position(1e9)).atStart());

        r.flow.send();  // at the start now: the path's own confirmation, no approach
        QVERIFY(done.wait(30000));
        QVERIFY(done[0][0].toBool());
        QCOMPARE(r.asked.size(), 2);
        QVERIFY(!r.asked[1].contains("approach"));
        QCOMPARE(maOf(r.robot()).size(), qsizetype(approachMoves + int(p.waypoints.size())));
    }

    void moveToStart_atTheStart_movesNothing() {
        Rig r;
        open(r);
        r.robot().place(r.flow.prepared()->waypoints.front());
        r.flow.moveToStart();
        QTRY_VERIFY_WITH_TIMEOUT(r.flow.status().contains("nothing to move"), 10000);
        QVERIFY(r.asked.isEmpty());
        QVERIFY(maOf(r.robot()).isEmpty());
    }

    void unplannedFirstMove_isAllowedOnce() {
        Rig r;
        open(r);
        const PreparedPath p = *r.flow.prepared();
        r.robot().place(p.waypoints[p.waypoints.size() / 2]);
        QSignalSpy allowed(&r.flow, &TransferWorkflow::unplannedFirstMoveAllowedChanged);
        r.flow.setUnplannedFirstMoveAllowed(true);
        r.answer = false;  // declined: the allowance stays for the next try
        r.flow.send();
        QTRY_COMPARE_WITH_TIMEOUT(r.asked.size(), 1, 10000);
        QVERIFY(r.asked[0].contains("WARNING") && r.asked[0].contains("NOT checked for collisions"));
        settle(r);
        QVERIFY(r.flow.unplannedFirstMoveAllowed());
        r.answer = true;
        QSignalSpy done(&r.flow, &TransferWorkflow::transferFinished);
        r.flow.send();
        QVERIFY(done.wait(30000));
        QVERIFY(done[0][0].toBool());
        QVERIFY(!r.flow.unplannedFirstMoveAllowed());  // used once, then off
        QCOMPARE(allowed.count(), 2);
        QCOMPARE(allowed[1][0].toBool(), false);
        // The next send from elsewhere plans an approach again.
        r.robot().place(p.waypoints[p.waypoints.size() / 2]);
        r.answer = false;
        r.flow.send();
        QTRY_COMPARE_WITH_TIMEOUT(r.asked.size(), 3, 20000);
        QVERIFY2(r.asked[2].contains("Send a planned approach first?") && !r.asked[2].contains("WARNING"),
                 qPrintable(r.asked[2]));
        settle(r);
    }
};

QTEST_GUILESS_MAIN(TestTransferWorkflow)
#include "tst_transfer_workflow.moc"
