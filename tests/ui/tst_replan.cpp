// The re-plan dispatch as the studio runs it: a superseded result is dropped (never paired with a newer
// scenario), the C-space grid follows the drawn path (coarse, then refined), and a slider drag re-plans as
// capped interactive previews with a full run on release. No timing is asserted.

#include <qcustomplot.h>

#include <QSignalSpy>
#include <QSlider>
#include <QtTest>

#include "hppm/ui/MainWindow.h"
#include "hppm/ui/ParameterPanel.h"
#include "hppm/ui/PlanController.h"
#include "hppm/ui/PlotPanel.h"
#include "hppm/ui/RepulsionSlider.h"
#include "hppm/ui/ScenarioDocument.h"
#include "hppm/ui/WorkspaceView.h"
#include "hppm/ui/cspace/CSpaceView.h"
#include "hppm/ui/studio/StudioPanels.h"

using namespace hppm;
using hppm::ui::MainWindow;

class TestReplan : public QObject {
    Q_OBJECT
    std::unique_ptr<MainWindow> m_w;

    void openAndPlan(const char* name) {
        m_w = std::make_unique<MainWindow>(nullptr, false);
        m_w->setConfirmDiscard(false);
        QCOMPARE(m_w->openFile(QString::fromLatin1(name)), QString());
        QSignalSpy shown(m_w.get(), &MainWindow::planShown);
        m_w->show();
        QTRY_VERIFY_WITH_TIMEOUT(
            !shown.isEmpty() && m_w->shownRequest() == m_w->planController()->latestRequest(), 30000);
        m_w->planController()->waitForIdle();
        QCoreApplication::processEvents();
    }

private slots:
    void cleanup() { m_w.reset(); }

    void staleResult_isDropped_theWindowDrawsOnlyTheNewest() {
        openAndPlan("case2");
        ui::ScenarioDocument* doc = m_w->document();
        ui::PlanController* pc = m_w->planController();
        const double p0 = doc->scenario().obstacles[0].repulsion;
        QSignalSpy finished(pc, &ui::PlanController::planFinished);
        QSignalSpy drawn(m_w.get(), &MainWindow::pathDrawn);
        const int droppedBefore = pc->droppedResults();
        // Edit A: case2 fails there. Its run finishes on the worker before the GUI thread looks...
        QVERIFY(doc->setRepulsion(0, p0 * 300));
        const quint64 a = pc->latestRequest();
        pc->waitForIdle();
        QVERIFY(!plan(doc->scenario()).ok());
        // ... and edit B arrives first: A's result must not be drawn with B's scenario.
        QVERIFY(doc->setRepulsion(0, p0 * 1.01));
        const quint64 b = pc->latestRequest();
        QVERIFY(b > a);
        QTRY_VERIFY_WITH_TIMEOUT(!drawn.isEmpty(), 30000);
        pc->waitForIdle();
        QTest::qWait(50);
        QCOMPARE(finished.count(), 1);
        QCOMPARE(finished.at(0).at(1).value<quint64>(), b);  // the result carries its request's id
        QCOMPARE(drawn.count(), 1);
        QCOMPARE(drawn.at(0).at(0).value<quint64>(), b);
        QCOMPARE(m_w->shownRequest(), b);
        QCOMPARE(pc->droppedResults(), droppedBefore + 1);
        const PlanResult direct = plan(doc->scenario());
        QVERIFY(direct.ok());
        QCOMPARE(m_w->lastResult().status, direct.status);
        QCOMPARE(m_w->lastResult().path.size(), direct.path.size());
        QVERIFY(m_w->lastResult().path.back() == direct.path.back());
        QVERIFY(!m_w->workspace()->resultStale());
    }

    void cspaceGrid_arrivesAfterThePath_coarseThenFine() {
        openAndPlan("case2");
        const ui::StudioPanels p = ui::attachStudioPanels(*m_w);
        ui::CSpaceView* cs = p.cspace;
        QSignalSpy scene(cs, &ui::CSpaceView::sceneShown);
        // Settle: the first plan's refined grid.
        QTRY_VERIFY_WITH_TIMEOUT(!scene.isEmpty() && scene.last().at(0).toBool() && !cs->isComputing(),
                                 60000);
        QStringList log;
        std::vector<int> sides;
        QObject::connect(m_w.get(), &MainWindow::pathDrawn, cs, [&] { log << QStringLiteral("path"); });
        QObject::connect(cs, &ui::CSpaceView::sceneShown, m_w.get(), [&](bool refined) {
            log << (refined ? QStringLiteral("fine") : QStringLiteral("coarse"));
            sides.push_back(cs->scene()->grid.spec.nx);
        });
        ui::ScenarioDocument* doc = m_w->document();
        QVERIFY(doc->setRepulsion(0, doc->scenario().obstacles[0].repulsion * 1.02));
        QVERIFY(cs->isSuspended());  // the edit stopped the grid: nothing competes with the planner
        QVERIFY(!cs->isComputing() || cs->isSuspended());
        QTRY_VERIFY_WITH_TIMEOUT(log.contains(QStringLiteral("fine")) && !cs->isComputing(), 60000);
        QCOMPARE(log,
                 (QStringList{QStringLiteral("path"), QStringLiteral("coarse"), QStringLiteral("fine")}));
        QCOMPARE(sides.front(), ui::kCoarseNodes);
        QCOMPARE(sides.back(), 256);
        // The refined scene holds the new plan's path.
        QVERIFY(!cs->scene()->path.empty());

        // Redraw only what changed: the same scenario and the same path again compute nothing.
        log.clear();
        cs->setInputs(doc->scenario(), m_w->lastResult(), false);
        QVERIFY(!cs->isComputing());
        QTest::qWait(100);
        QVERIFY(log.isEmpty());
        // The plots keep their data when a re-plan gives the same path (a release re-plan, say).
        QCustomPlot* joints = m_w->plotPanel()->plot(0);
        QVERIFY(joints->graphCount() > 0);
        joints->graph(0)->setName(QStringLiteral("kept"));  // a rebuild would name it after its link again
        QSignalSpy shown(m_w.get(), &MainWindow::planShown);
        m_w->planController()->request(doc->scenario());
        QTRY_VERIFY_WITH_TIMEOUT(!shown.isEmpty(), 30000);
        QCOMPARE(joints->graph(0)->name(), QStringLiteral("kept"));
        // A different path rebuilds them.
        shown.clear();
        QVERIFY(doc->setRepulsion(0, doc->scenario().obstacles[0].repulsion * 1.05));
        QTRY_VERIFY_WITH_TIMEOUT(!shown.isEmpty(), 30000);
        QVERIFY(joints->graph(0)->name() != QStringLiteral("kept"));
    }

    void sliderDrag_stopsEarlyWithANamedReason_andTheReleaseRunsInFull() {
        openAndPlan("case2");
        ui::ScenarioDocument* doc = m_w->document();
        ui::PlanController* pc = m_w->planController();
        {
            // The paper's fixed radius: there the failing region's full run goes to max_steps, the long
            // failure a drag must cut short (the adaptive default leaves this one sooner, below lambda = 0).
            PlannerSettings fixed = doc->scenario().planner;
            fixed.adaptiveRadius = false;
            QSignalSpy shown(m_w.get(), &MainWindow::planShown);
            QVERIFY(doc->setPlanner(fixed, QStringLiteral("fixed radius")));
            QTRY_VERIFY_WITH_TIMEOUT(!shown.isEmpty() && m_w->shownRequest() == pc->latestRequest(), 30000);
            pc->waitForIdle();
            QCoreApplication::processEvents();
        }
        QSlider* slider = m_w->parameterPanel()->repulsionSlider(0);  // C1
        QVERIFY(slider);
        const double p0 = doc->scenario().obstacles[0].repulsion;
        const int target = ui::repulsionToSlider(p0 * 300);
        {
            Scenario s = doc->scenario();
            s.obstacles[0].repulsion = ui::sliderToRepulsion(target);
            const PlanResult full = plan(s);
            QCOMPARE(full.status, Status::MaxSteps);  // a failing region: the full run goes to max_steps
        }
        const int undoBefore = doc->undoStack()->count();
        QSignalSpy drawn(m_w.get(), &MainWindow::pathDrawn);
        slider->setSliderDown(true);  // press
        QVERIFY(m_w->isInteractive());
        // Drag: P x 300 is beyond the slider's window (one decade either side), so hold it at the end until
        // the window has moved on, then go to the target.
        for (int guard = 0; guard < 400 && !(slider->value() == target && target < slider->maximum() - 1);
             ++guard) {
            slider->setValue(std::clamp(target, slider->minimum(), slider->maximum()));
            if (slider->value() != target || target >= slider->maximum() - 1)
                QTest::qWait(ui::RepulsionSlider::kEdgeMs + 5);
        }
        QCOMPARE(slider->value(), target);
        QTRY_VERIFY_WITH_TIMEOUT(
            !drawn.isEmpty() && drawn.last().at(0).value<quint64>() == pc->latestRequest(), 30000);
        QCOMPARE(pc->lastMode(), ui::PlanMode::Interactive);
        QVERIFY(pc->lastEarlyStop() != ui::EarlyStop::None);
        const PlanResult& preview = m_w->lastResult();
        QVERIFY2(preview.reason.rfind("interactive stop (", 0) == 0, preview.reason.c_str());
        QVERIFY(preview.reason.find(ui::earlyStopName(pc->lastEarlyStop())) != std::string::npos);
        QVERIFY(preview.status == Status::MaxSteps || preview.status == Status::Cancelled);
        QVERIFY(preview.totals.steps < doc->scenario().planner.maxSteps);
        QVERIFY(m_w->lastVerified());  // the last verified path is kept, drawn as a ghost
        QVERIFY(m_w->workspace()->resultStale());

        drawn.clear();
        slider->setSliderDown(false);  // release: the full run of the same scenario
        QVERIFY(!m_w->isInteractive());
        QTRY_VERIFY_WITH_TIMEOUT(
            !drawn.isEmpty() && drawn.last().at(0).value<quint64>() == pc->latestRequest(), 60000);
        QCOMPARE(pc->lastMode(), ui::PlanMode::Full);
        QCOMPARE(pc->lastEarlyStop(), ui::EarlyStop::None);
        const PlanResult direct = plan(doc->scenario());
        QCOMPARE(m_w->lastResult().status, direct.status);
        QCOMPARE(m_w->lastResult().totals.steps, doc->scenario().planner.maxSteps);
        QCOMPARE(m_w->lastResult().reason, direct.reason);
        QCOMPARE(doc->undoStack()->count(), undoBefore + 1);  // the drag is one undo step
    }
};

QTEST_MAIN(TestReplan)
#include "tst_replan.moc"
