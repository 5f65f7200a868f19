// The studio and tip targets (issue #20): the workspace's context menu makes the goal a tip target; dragging
// its marker moves the target, the goal pose is solved again by the IK and the plan re-run as it moves, one
// undo step per drag; the result box says which pose was chosen; a target out of reach is drawn and refused,
// and the file keeps the target.

#include <QMenu>
#include <QSignalSpy>
#include <QTemporaryDir>
#include <QtTest>

#include "hppm/geometry/TipGoal.h"
#include "hppm/io/ScenarioJson.h"
#include "hppm/model/Ik.h"
#include "hppm/ui/MainWindow.h"
#include "hppm/ui/PlanController.h"
#include "hppm/ui/ScenarioDocument.h"
#include "hppm/ui/WorkspaceView.h"

using namespace hppm;
using namespace hppm::ui;

namespace {
QPoint px(const WorkspaceView* v, const Vec2& p) {
    return v->toScreen(p).toPoint();
}

bool trigger(QMenu* m, const QString& prefix) {
    bool found = false;
    for (QAction* a : m->actions()) {
        if (!found && a->text().startsWith(prefix)) {
            a->trigger();
            found = true;
        }
    }
    delete m;
    return found;
}

// The goal's tip target (a default one when there is none: the callers check goalTip() first).
TipTarget target(const Scenario& s) {
    const TipTarget* t = s.goalTip();
    return t ? *t : TipTarget{};
}

Vec2 goalTipOf(const Scenario& s) {
    return linkTips(s.arm, s.goal)[static_cast<size_t>(targetLink(s.arm, target(s)))];
}
}  // namespace

class TestTipTargetUi : public QObject {
    Q_OBJECT
    std::unique_ptr<MainWindow> m_w;

    void openAndPlan() {
        m_w = std::make_unique<MainWindow>(nullptr, false);
        m_w->setConfirmDiscard(false);
        QSignalSpy shown(m_w.get(), &MainWindow::planShown);
        m_w->show();
        QVERIFY(QTest::qWaitForWindowExposed(m_w.get()));
        QTRY_VERIFY_WITH_TIMEOUT(shown.count() >= 1, 30000);
        settle();
    }
    void settle() {
        m_w->planController()->waitForIdle();
        QCoreApplication::processEvents();
        m_w->planController()->waitForIdle();
        QCoreApplication::processEvents();
    }

private slots:
    void cleanup() { m_w.reset(); }

    void contextMenu_makesTheGoalATipTarget_andAPoseAgain() {
        openAndPlan();
        WorkspaceView* v = m_w->workspace();
        ScenarioDocument* doc = m_w->document();
        const Scenario before = doc->scenario();
        const Vec2 tip = linkTips(before.arm, before.goal).back();
        const int undo = doc->undoStack()->count();
        QVERIFY(trigger(v->contextMenu(QPointF(5, 5)), QStringLiteral("Make the goal a tip target")));
        const Scenario& s = doc->scenario();
        QVERIFY(s.goalTip());
        QVERIFY((target(s).tip - tip).norm() < 1e-12);
        QVERIFY((goalTipOf(s) - tip).norm() < 1e-9);  // the IK's pose reaches it
        QCOMPARE(doc->undoStack()->count(), undo + 1);
        QVERIFY(trigger(v->contextMenu(QPointF(5, 5)), QStringLiteral("Keep the goal's heading")));
        QVERIFY(target(doc->scenario()).heading);
        QVERIFY(trigger(v->contextMenu(QPointF(5, 5)), QStringLiteral("Make the goal a pose again")));
        QVERIFY(!doc->scenario().goalTip());
        QCOMPARE(doc->undoStack()->count(), undo + 3);
        doc->undoStack()->undo();
        doc->undoStack()->undo();
        QVERIFY(doc->scenario().goalTip() && !target(doc->scenario()).heading);
    }

    void dragTheTarget_resolvesThePose_replansLive_oneUndoStep() {
        openAndPlan();
        WorkspaceView* v = m_w->workspace();
        ScenarioDocument* doc = m_w->document();
        QVERIFY(trigger(v->contextMenu(QPointF(5, 5)), QStringLiteral("Make the goal a tip target")));
        settle();
        const Scenario before = doc->scenario();
        QVERIFY(before.goalTip());
        const Vec2 from = target(before).tip, to = from + Vec2(-0.2, 0.0);  // case1: (2.5, 3.5) to (2.3, 3.5)
        const int undo = doc->undoStack()->count();
        QSignalSpy requested(m_w.get(), &MainWindow::planShown);
        QTest::mousePress(v, Qt::LeftButton, {}, px(v, from));
        for (int i = 1; i <= 5; ++i) {
            QTest::mouseMove(v, px(v, from + 0.2 * i * (to - from)));
            QCoreApplication::processEvents();
        }
        QTest::mouseRelease(v, Qt::LeftButton, {}, px(v, to));
        const Scenario& s = doc->scenario();
        QVERIFY(s.goalTip());
        QVERIFY((target(s).tip - to).norm() < 2.0 / v->viewScale());
        QVERIFY((goalTipOf(s) - target(s).tip).norm() < 1e-9);
        const auto issue = checkTipTargets(s, Validity::forScenario(s));
        QVERIFY2(!issue, issue ? issue->text().c_str() : "");
        QCOMPARE(doc->undoStack()->count(), undo + 1);  // five moves, one drag, one step
        QTRY_VERIFY_WITH_TIMEOUT(requested.count() >= 1, 30000);
        settle();
        // The result box says which pose the IK chose for the target as it is now (planned or not).
        const QString line = QString::fromStdString(describeTipChoice(s, s.via.size())).toHtmlEscaped();
        QVERIFY(line.startsWith(QStringLiteral("goal: tip of L3 at [2.")));
        QVERIFY2(m_w->resultSummary().contains(QStringLiteral("Tip target: ") + line),
                 qPrintable(m_w->resultSummary()));
        QVERIFY(m_w->lastResult().status != Status::InvalidInput);  // planned (to the IK's pose)
        doc->undoStack()->undo();
        QVERIFY(io::identical(doc->scenario(), before));
    }

    void aTargetOutOfReach_isDrawnAndRefused_andSaved() {
        openAndPlan();
        WorkspaceView* v = m_w->workspace();
        ScenarioDocument* doc = m_w->document();
        QVERIFY(trigger(v->contextMenu(QPointF(5, 5)), QStringLiteral("Make the goal a tip target")));
        settle();
        QVERIFY(doc->scenario().goalTip());
        TipTarget far = target(doc->scenario());
        far.tip = Vec2(9, 0);
        QVERIFY(doc->setTipTarget(doc->scenario().via.size(), far, QStringLiteral("far")));
        QTRY_VERIFY_WITH_TIMEOUT(m_w->lastResult().status == Status::InvalidInput &&
                                     m_w->lastResult().reason.find("goal.tip: [9, 0] is out of reach") == 0,
                                 30000);
        QCOMPARE(doc->scenario().goal.size(), 3);  // the pose that points at it is drawn
        QTemporaryDir dir;
        const QString path = dir.filePath(QStringLiteral("far.json"));
        QCOMPARE(doc->saveAs(path), QString());
        QFile f(path);
        QVERIFY(f.open(QIODevice::ReadOnly));
        QVERIFY(f.readAll().contains("\"goal\": {\"tip\": [9, 0]}"));
        QVERIFY(!io::loadScenario(path).ok());        // a plan refuses it (exit 2 on the command line)
        QVERIFY(io::loadScenario(path, false).ok());  // and an editor opens it
    }
};

QTEST_MAIN(TestTipTargetUi)
#include "tst_tip_target_ui.moc"
