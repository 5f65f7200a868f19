// The studio's Auto-tune: a success is one undo step that undo reverts exactly, Cancel changes nothing,
// locked repulsion values are kept, scenarios with via poses are tuned segment by segment, and the C-space
// dock shows the planes.

#include <qcustomplot.h>

#include <QAction>
#include <QCheckBox>
#include <QElapsedTimer>
#include <QMenu>
#include <QMessageBox>
#include <QPushButton>
#include <QSignalSpy>
#include <QtTest>

#include "../TestUtil.h"
#include "hppm/io/ScenarioJson.h"
#include "hppm/ui/MainWindow.h"
#include "hppm/ui/ParameterPanel.h"
#include "hppm/ui/ScenarioDocument.h"
#include "hppm/ui/WorkspaceView.h"
#include "hppm/ui/cspace/CSpaceView.h"
#include "hppm/ui/studio/StudioPanels.h"
#include "hppm/ui/tune/AutoTuneDialog.h"
#include "hppm/ui/tune/StudioTuner.h"
#include "hppm/ui/tune/TuneController.h"

using namespace hppm;

namespace {
Scenario scrambled(const char* name) {
    Scenario s = test::builtin(name);
    for (auto& o : s.obstacles) o.repulsion = 0.01;
    s.planner.aux.reset();
    return s;
}

// Generous: tuning is deterministic per seed, the limit only guards against a hang on a loaded machine.
constexpr int kWaitMs = 300000;
}  // namespace

class TestTuneUi : public QObject {
    Q_OBJECT
private slots:
    // One run checks the undo step and the lock (tuning is the slow part of this test).
    void scrambledCase1_isOneUndoStep_undoRestoresIt_andKeepsTheLock() {
        ui::MainWindow w(nullptr, false);
        w.setConfirmDiscard(false);
        const ui::StudioPanels p = ui::attachStudioPanels(w);
        QVERIFY(p.tuner);
        w.show();
        ui::ScenarioDocument* doc = w.document();
        Scenario s = scrambled("case1");
        s.obstacles[0].repulsion = test::builtin("case1").obstacles[0].repulsion;  // the user's value: locked
        doc->reset(s, QString());
        QVERIFY(!plan(doc->scenario()).ok());  // the scrambled settings do not reach the goal
        ui::ParameterPanel* pp = w.parameterPanel();
        QVERIFY(pp->lockBox(0));
        pp->lockBox(0)->setChecked(true);
        QCOMPARE(pp->repulsionLocks(), (std::vector<bool>{true, false}));
        const Scenario before = doc->scenario();
        const int steps = doc->undoStack()->count();

        // Record what the C-space dock shows while it works.
        int overlays = 0, withChannel = 0;
        bool sizesAgree = true;
        connect(
            p.tuner->controller(), &ui::TuneController::progressed, this, [&](const tune::TuneProgress& pr) {
                const CSpaceScene* o = p.cspace->overlay();
                if (!o || !pr.raster) return;
                ++overlays;
                // The overlay is exactly the tuner's raster: same cells blocked, the channel only in free
                // cells.
                const auto n = static_cast<size_t>(o->grid.spec.nx) * static_cast<size_t>(o->grid.spec.ny);
                bool same = o->grid.mask.size() == n && pr.raster->blocked.size() == n &&
                            (o->channel.empty() || o->channel.size() == n);
                for (size_t c = 0; same && c < n; ++c) {
                    same = (o->grid.mask[c] != 0) == (pr.raster->blocked[c] != 0) &&
                           !(!o->channel.empty() && o->channel[c] && o->grid.mask[c]);
                }
                sizesAgree = sizesAgree && same;
                if (!o->channel.empty() && !o->targetPath.empty()) {
                    ++withChannel;
                    // Reported, not asserted: the GUI thread's cost of one overlay (scene + replot).
                    const int nx = o->grid.spec.nx, ny = o->grid.spec.ny;
                    QElapsedTimer t;
                    t.start();
                    p.cspace->showOverlay(ui::tuneCandidateScene(before, pr));
                    p.cspace->findChild<QCustomPlot*>()->replot();
                    qInfo("overlay of a %d x %d plane: %lld ms", nx, ny, static_cast<long long>(t.elapsed()));
                }
            });
        QSignalSpy done(p.tuner, &ui::StudioTuner::tuneFinished);
        p.tuner->setSeed(1);
        p.tuner->setBudgetSeconds(600);
        QVERIFY(p.tuner->run());
        QVERIFY(p.tuner->dialog());
        QVERIFY(p.tuner->dialog()->isVisible());
        QVERIFY(!p.tuner->action()->isEnabled());  // one run at a time
        QVERIFY(!p.tuner->run());
        QVERIFY(done.wait(kWaitMs));
        QVERIFY2(done.first().at(0).toBool(), qPrintable(done.first().at(2).toString()));
        QVERIFY(!p.tuner->dialog());  // closed
        QVERIFY(!p.cspace->overlay());
        QVERIFY(p.tuner->action()->isEnabled());
        QVERIFY(overlays > 0);
        QVERIFY(withChannel > 0);  // the connected plane with its channel and target path was drawn
        QVERIFY(sizesAgree);

        // One undo step; the document's plan reaches the goal.
        QCOMPARE(doc->undoStack()->count(), steps + 1);
        const Scenario tuned = doc->scenario();
        QVERIFY(!io::identical(tuned, before));
        QVERIFY(tuned.planner.aux.has_value());
        const PlanResult r = plan(tuned);
        QVERIFY2(r.ok(), r.reason.c_str());
        // Only the tuned settings changed: the geometry and the poses are the user's.
        QVERIFY((tuned.start - before.start).norm() == 0 && (tuned.goal - before.goal).norm() == 0);
        for (size_t j = 0; j < before.obstacles.size(); ++j) {
            QVERIFY((tuned.obstacles[j].center - before.obstacles[j].center).norm() == 0);
        }
        QCOMPARE(tuned.obstacles[0].repulsion,
                 before.obstacles[0].repulsion);  // locked: exactly the user's P
        QVERIFY(tuned.obstacles[1].repulsion != before.obstacles[1].repulsion);  // unlocked: tuned
        QVERIFY(pp->lockBox(0)->isChecked());  // the lock is UI state: it survives the edit
        doc->undoStack()->undo();
        QVERIFY(io::identical(doc->scenario(), before));
        doc->undoStack()->redo();
        QVERIFY(io::identical(doc->scenario(), tuned));
    }

    void cancel_changesNothing() {
        ui::MainWindow w(nullptr, false);
        w.setConfirmDiscard(false);
        const ui::StudioPanels p = ui::attachStudioPanels(w);
        w.show();
        ui::ScenarioDocument* doc = w.document();
        doc->reset(scrambled("case3"), QString());  // hard: it runs for a long time
        const Scenario before = doc->scenario();
        const int steps = doc->undoStack()->count();
        QSignalSpy progress(p.tuner->controller(), &ui::TuneController::progressed);
        QSignalSpy done(p.tuner, &ui::StudioTuner::tuneFinished);
        p.tuner->setBudgetSeconds(3600);
        QVERIFY(p.tuner->run());
        QVERIFY(progress.wait(kWaitMs));  // it is really working
        QVERIFY(p.tuner->dialog());
        {
            const auto pr = progress.first().at(0).value<tune::TuneProgress>();
            QVERIFY(pr.raster);
            QVERIFY(p.cspace->overlay());
            QElapsedTimer t;  // reported, not asserted: the GUI thread's cost of one Case 3 overlay
            t.start();
            p.cspace->showOverlay(ui::tuneCandidateScene(before, pr));
            p.cspace->findChild<QCustomPlot*>()->replot();
            qInfo("overlay of a %d x %d plane: %lld ms", pr.raster->ns, pr.raster->nl,
                  static_cast<long long>(t.elapsed()));
        }
        QElapsedTimer clock;  // reported, not asserted: speed belongs to benchmarks
        clock.start();
        p.tuner->dialog()->cancelButton()->click();
        QVERIFY(!p.tuner->dialog()->cancelButton()->isEnabled());
        QVERIFY(done.wait(kWaitMs));
        qInfo("Cancel -> finished: %lld ms", static_cast<long long>(clock.elapsed()));
        QCOMPARE(done.first().at(0).toBool(), false);  // not applied
        QCOMPARE(done.first().at(1).toBool(), true);   // ended as cancelled
        QVERIFY(done.first().at(2).toString().startsWith(QStringLiteral("cancelled")));
        QVERIFY(io::identical(doc->scenario(), before));
        QCOMPARE(doc->undoStack()->count(), steps);
        QVERIFY(!p.tuner->dialog());
        QVERIFY(!p.cspace->overlay());
        // The message says why and carries the tuner's log.
        QVERIFY(p.tuner->messageBox());
        QVERIFY(p.tuner->messageBox()->text().contains(QStringLiteral("cancelled")));
        QVERIFY(!p.tuner->messageBox()->detailedText().isEmpty());
    }

    void failure_saysWhy_andChangesNothing() {
        ui::MainWindow w(nullptr, false);
        w.setConfirmDiscard(false);
        const ui::StudioPanels p = ui::attachStudioPanels(w);
        ui::ScenarioDocument* doc = w.document();
        // An obstacle on the first link at the start pose: the tuner refuses the scenario at once.
        Scenario s = doc->scenario();
        std::vector<Vec2> bases, tips;
        s.arm.linkEnds(s.start, bases, tips);
        s.obstacles[0].center = 0.5 * (bases[0] + tips[0]);
        QVERIFY(doc->edit(s, QStringLiteral("collide")));
        const Scenario before = doc->scenario();
        const int steps = doc->undoStack()->count();
        QSignalSpy done(p.tuner, &ui::StudioTuner::tuneFinished);
        QVERIFY(p.tuner->run());
        QVERIFY(done.wait(kWaitMs));
        QCOMPARE(done.first().at(0).toBool(), false);
        QCOMPARE(done.first().at(1).toBool(), false);  // failed, not cancelled
        const QString why = done.first().at(2).toString();
        QVERIFY2(why.contains(QStringLiteral("does not validate")), qPrintable(why));
        QVERIFY(io::identical(doc->scenario(), before));
        QCOMPARE(doc->undoStack()->count(), steps);
        QVERIFY(p.tuner->messageBox());
        QVERIFY(p.tuner->messageBox()->text().contains(why));
    }

    void viaScenario_isTunedSegmentBySegment() {
        // A scenario with via poses: the action is enabled, the run tunes each segment (format version 2) and
        // the applied result plans to a verified path; the dialog reports the guide and via counts.
        ui::MainWindow w(nullptr, false);
        w.setConfirmDiscard(false);
        const ui::StudioPanels p = ui::attachStudioPanels(w);
        ui::ScenarioDocument* doc = w.document();
        Scenario s = scrambled("crs-two-goals");
        s.segments.clear();
        s.planner.lambdaMin = 0;  // the old stop rule: with the band, scrambled crs-two-goals plans as it is
        doc->reset(s, QString());
        QVERIFY(!plan(doc->scenario()).ok());
        QVERIFY(p.tuner->action()->isEnabled());
        QVERIFY(p.tuner->blocker().isEmpty());
        QSignalSpy done(p.tuner, &ui::StudioTuner::tuneFinished);
        p.tuner->setSeed(1);
        p.tuner->setBudgetSeconds(600);
        QVERIFY(p.tuner->run());
        QVERIFY(p.tuner->dialog()->countsText().contains(QStringLiteral("via poses inserted")));
        QVERIFY(done.wait(kWaitMs));
        QVERIFY2(done.first().at(0).toBool(), qPrintable(done.first().at(2).toString()));
        const Scenario& t = doc->scenario();
        QVERIFY(t.via.size() >= s.via.size());
        QCOMPARE(t.segments.size(), t.via.size() + 1);
        const PlanResult pr = plan(t);
        QVERIFY2(pr.ok(), pr.reason.c_str());
        doc->undoStack()->undo();
        QVERIFY(io::identical(doc->scenario(), s));
        // The action sits in the Plan menu.
        QMenu* menu = w.findChild<QMenu*>(QStringLiteral("planMenu"));
        QVERIFY(menu);
        QVERIFY(menu->actions().contains(p.tuner->action()));
    }

    void guideAndViaPoses_areDrawnAfterAOneClickTune() {
#ifdef HPPM_SANITIZED
        QSKIP("the sanitizer build has no OMPL, so no guide path");
#endif
        // A scene that no single plane serves: the tuner plans a guide path and inserts via poses; after the
        // result is applied the workspace draws the guide, and the next edit clears it.
        const auto load = io::loadScenario(QStringLiteral(HPPM_FIXTURES "/no-single-plane.json"));
        QVERIFY2(load.ok(), load.error.c_str());
        ui::MainWindow w(nullptr, false);
        w.setConfirmDiscard(false);
        const ui::StudioPanels p = ui::attachStudioPanels(w);
        ui::ScenarioDocument* doc = w.document();
        doc->reset(*load.scenario, QString());
        QSignalSpy done(p.tuner, &ui::StudioTuner::tuneFinished);
        p.tuner->setSeed(1);
        p.tuner->setBudgetSeconds(600);
        QVERIFY(p.tuner->run());
        QVERIFY(done.wait(kWaitMs));
        QVERIFY2(done.first().at(0).toBool(), qPrintable(done.first().at(2).toString()));
        QVERIFY(!doc->scenario().via.empty());
        const auto& guide = w.workspace()->overlay(ui::WorkspaceView::Overlay::Guide);
        QVERIFY(guide.size() >= 3);
        QVERIFY((guide.front() - load.scenario->start).norm() < 1e-12);
        QVERIFY((guide.back() - load.scenario->goal).norm() < 1e-12);
        Scenario moved = doc->scenario();
        moved.obstacles[0].repulsion *= 1.01;
        QVERIFY(doc->edit(moved, QStringLiteral("P")));
        QVERIFY(w.workspace()->overlay(ui::WorkspaceView::Overlay::Guide).empty());
    }

    void locks_followTheirObstacle() {
        ui::ScenarioDocument doc;
        doc.reset(test::builtin("case1"), QString());
        ui::ParameterPanel panel(&doc);
        QSignalSpy changed(&panel, &ui::ParameterPanel::locksChanged);
        panel.setRepulsionLocked(1, true);
        QCOMPARE(changed.count(), 1);
        QCOMPARE(panel.repulsionLocks(), (std::vector<bool>{false, true}));
        // Removing obstacle 0 rebuilds the rows: the lock stays with obstacle C2, now at index 0.
        QVERIFY(doc.removeObstacle(0));
        QCOMPARE(panel.repulsionLocks(), (std::vector<bool>{true}));
        // Locks are not part of the scenario: undo brings C1 back unlocked.
        doc.undoStack()->undo();
        QCOMPARE(panel.repulsionLocks(), (std::vector<bool>{false, true}));
    }
};

QTEST_MAIN(TestTuneUi)
#include "tst_tune_ui.moc"
