// The studio's model layer: document edits and undo, IK, the repulsion slider scale, animation, re-planning.

#include <QCheckBox>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QSignalSpy>
#include <QSpinBox>
#include <QTemporaryDir>
#include <QtTest>
#include <type_traits>

#include "../TestUtil.h"
#include "hppm/io/SafeWrite.h"
#include "hppm/model/Ik.h"
#include "hppm/ui/Animation.h"
#include "hppm/ui/ParameterPanel.h"
#include "hppm/ui/PlanController.h"
#include "hppm/ui/ScenarioDocument.h"

using namespace hppm;
using namespace hppm::ui;

class TestUiDocument : public QObject {
    Q_OBJECT
private slots:
    void loadBuiltin_data() {
        QTest::addColumn<QString>("name");
        for (const QString& n : io::builtinScenarioNames()) QTest::newRow(qPrintable(n)) << n;
    }
    void loadBuiltin() {
        QFETCH(QString, name);
        ScenarioDocument doc;
        QSignalSpy changed(&doc, &ScenarioDocument::changed);
        QCOMPARE(doc.load(name), QString());
        QCOMPARE(changed.count(), 1);
        QVERIFY(io::identical(doc.scenario(), test::builtin(qPrintable(name))));
        QVERIFY(!doc.isModified());
        QCOMPARE(doc.undoStack()->count(), 0);
        QCOMPARE(doc.displayName(), name);
        QVERIFY(doc.filePath().isEmpty());  // a built-in has no file: Save asks for one
    }

    void undoRedo_restoresExactValues() {
        ScenarioDocument doc;
        QVERIFY(doc.load(QStringLiteral("case2")).isEmpty());
        const Scenario before = doc.scenario();
        QVERIFY(doc.setRepulsion(1, -0.8123456789));
        QVERIFY(doc.moveObstacle(0, Vec2(4.1, 6.4)));
        Vec g = before.goal;
        g[3] += 0.1;
        QVERIFY(doc.setPose(PoseKind::Goal, g));
        const Scenario after = doc.scenario();
        QVERIFY(doc.isModified());
        QCOMPARE(doc.undoStack()->count(), 3);
        QCOMPARE(after.obstacles[1].repulsion, -0.8123456789);
        doc.undoStack()->undo();
        doc.undoStack()->undo();
        doc.undoStack()->undo();
        QVERIFY(io::identical(doc.scenario(), before));
        QVERIFY(!doc.isModified());
        doc.undoStack()->redo();
        doc.undoStack()->redo();
        doc.undoStack()->redo();
        QVERIFY(io::identical(doc.scenario(), after));
    }

    void dragWithOneKey_isOneUndoStep() {
        ScenarioDocument doc;
        QVERIFY(doc.load(QStringLiteral("case1")).isEmpty());
        const Vec2 c0 = doc.scenario().obstacles[0].center;
        const int key = doc.newMergeKey();
        for (int i = 1; i <= 10; ++i) QVERIFY(doc.moveObstacle(0, c0 + Vec2(0.01 * i, 0), key));
        QCOMPARE(doc.undoStack()->count(), 1);
        QCOMPARE(doc.scenario().obstacles[0].center.x(), c0.x() + 0.1);
        // A second drag is a second step.
        const int key2 = doc.newMergeKey();
        QVERIFY(doc.moveObstacle(0, c0 + Vec2(0, 0.5), key2));
        QVERIFY(doc.moveObstacle(0, c0 + Vec2(0, 0.6), key2));
        QCOMPARE(doc.undoStack()->count(), 2);
        doc.undoStack()->undo();
        doc.undoStack()->undo();
        QCOMPARE(doc.scenario().obstacles[0].center, c0);
    }

    void noOpEdit_pushesNothing() {
        ScenarioDocument doc;
        QVERIFY(doc.load(QStringLiteral("case1")).isEmpty());
        QSignalSpy changed(&doc, &ScenarioDocument::changed);
        QVERIFY(doc.setRepulsion(0, doc.scenario().obstacles[0].repulsion));
        QVERIFY(doc.edit(doc.scenario(), QStringLiteral("same")));
        QCOMPARE(doc.undoStack()->count(), 0);
        QCOMPARE(changed.count(), 0);
        QVERIFY(!doc.isModified());
    }

    void invalidEdit_isRefusedAndNamesTheField() {
        ScenarioDocument doc;
        QVERIFY(doc.load(QStringLiteral("case1")).isEmpty());
        const Scenario before = doc.scenario();
        Obstacle o = before.obstacles[0];
        o.radius = -1;
        QVERIFY(!doc.setObstacle(0, o, QStringLiteral("bad")));
        QVERIFY2(doc.lastError().contains(QStringLiteral("radius")), qPrintable(doc.lastError()));
        QVERIFY(io::identical(doc.scenario(), before));
        QCOMPARE(doc.undoStack()->count(), 0);
    }

    void addAndRemoveLink_resizesPoses() {
        ScenarioDocument doc;
        QVERIFY(doc.load(QStringLiteral("case1")).isEmpty());
        QVERIFY(doc.addLink(2, 0.5));
        const Scenario& s = doc.scenario();
        QCOMPARE(s.dof(), 4);
        QCOMPARE(s.start.size(), 4);
        QCOMPARE(s.start[3], s.start[2]);  // continues straight
        QCOMPARE(static_cast<int>(s.planner.pointsPerLink.size()), 4);
        QVERIFY(!s.planner.aux.has_value());
        QVERIFY(!validateStructure(s).has_value());
        QVERIFY(doc.removeLink(1));
        QCOMPARE(doc.scenario().dof(), 3);
        QCOMPARE(doc.scenario().arm.link(1).parent, 0);  // L3 now hangs on L1
        doc.undoStack()->undo();
        doc.undoStack()->undo();
        QVERIFY(io::identical(doc.scenario(), test::builtin("case1")));
    }

    void saveAndLoad_roundTrip() {
        QTemporaryDir dir;
        ScenarioDocument doc;
        QVERIFY(doc.load(QStringLiteral("case2")).isEmpty());
        QVERIFY(doc.setRepulsion(0, -0.000234567));
        const QString path = dir.filePath(QStringLiteral("c2.json"));
        QCOMPARE(doc.saveAs(path), QString());
        QVERIFY(!doc.isModified());
        QCOMPARE(doc.displayName(), QStringLiteral("c2.json"));
        ScenarioDocument other;
        QCOMPARE(other.load(path), QString());
        QVERIFY(io::identical(other.scenario(), doc.scenario()));
        QCOMPARE(other.filePath(), QFileInfo(path).absoluteFilePath());
    }

    void saveOnAFullDisk_reportsTheDisk_staysModified_andKeepsFileAndBackup() {
        // Issue #26: Save on a full disk said "Saved" and left the file and its backup empty.
        QTemporaryDir dir;
        const QString path = dir.filePath(QStringLiteral("arm.json"));
        ScenarioDocument doc;
        QVERIFY(doc.load(QStringLiteral("case2")).isEmpty());
        QCOMPARE(doc.saveAs(path), QString());
        QVERIFY(doc.setRepulsion(0, -0.0005));
        QCOMPARE(doc.saveAs(path), QString());  // now arm.json.bak holds the first version
        QFile f(path), b(path + QStringLiteral(".bak"));
        QVERIFY(f.open(QIODevice::ReadOnly) && b.open(QIODevice::ReadOnly));
        const QByteArray file = f.readAll(), backup = b.readAll();
        f.close();
        b.close();
        QVERIFY(doc.setRepulsion(0, -0.0007));
        QSignalSpy title(&doc, &ScenarioDocument::titleChanged);
        QString err;
        for (const io::fault::Step step : {io::fault::Step::Write, io::fault::Step::Sync}) {
            io::fault::inject(io::fault::Injection{step, ENOSPC, 0});
            err = doc.saveAs(path);
            io::fault::inject(std::nullopt);
            QVERIFY2(err.contains(QStringLiteral("the disk is full (No space left on device)")),
                     qPrintable(err));
            QVERIFY(err.contains(path));
            QVERIFY(doc.isModified());  // the title keeps its '*'
            QCOMPARE(title.count(), 0);
            QVERIFY(f.open(QIODevice::ReadOnly) && b.open(QIODevice::ReadOnly));
            QCOMPARE(f.readAll(), file);
            QCOMPARE(b.readAll(), backup);
            f.close();
            b.close();
        }
    }

    void brokenFile_leavesScenarioUntouched_data() {
        QTest::addColumn<QByteArray>("text");
        QTest::addColumn<QString>("mentions");
        QTest::newRow("not json") << QByteArray("{ this is not json") << QString();
        QTest::newRow("negative length")
            << QByteArray(R"({"format":"hppm-scenario","version":1,"name":"x","arm":{"base":[0,0],)"
                          R"("links":[{"name":"L1","length":-1}]},"start":[0],"goal":[1],"obstacles":[]})")
            << QStringLiteral("length");
    }
    void brokenFile_leavesScenarioUntouched() {
        QFETCH(QByteArray, text);
        QFETCH(QString, mentions);
        QTemporaryDir dir;
        const QString path = dir.filePath(QStringLiteral("bad.json"));
        QFile f(path);
        QVERIFY(f.open(QIODevice::WriteOnly));
        f.write(text);
        f.close();
        ScenarioDocument doc;
        QVERIFY(doc.load(QStringLiteral("case1")).isEmpty());
        QVERIFY(doc.setRepulsion(0, -0.2));
        const Scenario before = doc.scenario();
        QSignalSpy changed(&doc, &ScenarioDocument::changed);
        const QString err = doc.load(path);
        QVERIFY(!err.isEmpty());
        QVERIFY2(err.contains(QStringLiteral("bad.json")), qPrintable(err));
        if (!mentions.isEmpty()) QVERIFY2(err.contains(mentions), qPrintable(err));
        QCOMPARE(changed.count(), 0);
        QVERIFY(io::identical(doc.scenario(), before));
        QVERIFY(doc.isModified());
        QCOMPARE(doc.undoStack()->count(), 1);
    }

    void repulsionSlider_isSignedLogScale() {
        QCOMPARE(repulsionToSlider(0), 0);
        QCOMPARE(sliderToRepulsion(0), 0.0);
        QCOMPARE(repulsionToSlider(1e3), 1000);
        QCOMPARE(repulsionToSlider(-1e3), -1000);
        QCOMPARE(repulsionToSlider(1e-7), 1);  // the smallest non-zero magnitude stays off the centre
        QCOMPARE(sliderToRepulsion(1000), 1000.0);
        QCOMPARE(sliderToRepulsion(-1), -1e-7);
        for (double p : {1e-7, 2e-4, -2e-4, 0.1, -0.8, 450.0, -63.0}) {
            const double back = sliderToRepulsion(repulsionToSlider(p));
            QVERIFY2(std::abs(back - p) <= 0.013 * std::abs(p),
                     qPrintable(QString::number(back)));  // 1 tick = 2.3 %
            QCOMPARE(back > 0, p > 0);
        }
        for (int s = -999; s < 1000; ++s) QVERIFY(sliderToRepulsion(s) <= sliderToRepulsion(s + 1));
    }

    // The Planner panel is the settings table's: one editor per setting of the file (named by its key) with
    // the table's range, showing the scenario's value; an edit changes that one value, as one undo step. A
    // value outside an editor's old range (a safety margin of 150 showed as the old cap of 100) survives an
    // edit of another setting, and what the editors cannot enter validate() refuses too.
    void parameterPanel_isTheSettingsTable_andEditsOneValue() {
        ScenarioDocument doc;
        Scenario s = test::builtin("case1");
        s.planner.safetyMargin = 150;  // valid structure (the poses then collide, which an editor may show)
        doc.reset(s, QString());
        ParameterPanel panel(&doc);
        int editors = 0;
        forEachFileSetting([&](const auto& row) {
            using T = typename std::decay_t<decltype(row)>::Type;
            QWidget* w = panel.settingEditor(row.key);
            QVERIFY2(w, row.key);
            QCOMPARE(w->toolTip(), QString::fromUtf8(row.help));
            ++editors;
            const T& value = doc.scenario().planner.*row.member;
            if constexpr (std::is_same_v<T, double>) {
                auto* b = qobject_cast<QDoubleSpinBox*>(w);
                QVERIFY2(b, row.key);
                QCOMPARE(b->maximum(), row.rule.hi);
                QVERIFY(row.rule.openLo ? b->minimum() > row.rule.lo : b->minimum() == row.rule.lo);
                QCOMPARE(b->value(), value);
            } else if constexpr (std::is_same_v<T, int>) {
                auto* b = qobject_cast<QSpinBox*>(w);
                QVERIFY2(b, row.key);
                QCOMPARE(b->minimum(), row.rule.lo);
                QCOMPARE(b->maximum(), row.rule.hi);
                QCOMPARE(b->value(), value);
            } else if constexpr (std::is_same_v<T, bool>) {
                auto* b = qobject_cast<QCheckBox*>(w);
                QVERIFY2(b, row.key);
                QCOMPARE(b->isChecked(), value);
            } else {
                QVERIFY2(qobject_cast<QComboBox*>(w), row.key);
            }
        });
        QCOMPARE(editors, 10);  // the file's 10 one-value settings, sphere_radius .. limit_repulsion
        QVERIFY(!panel.settingEditor("aux") && !panel.settingEditor("goalTolerance"));

        const int before = doc.undoStack()->count();
        panel.radiusSpin()->setValue(0.03);
        QCOMPARE(doc.scenario().planner.sphereRadius, 0.03);
        QCOMPARE(doc.scenario().planner.safetyMargin, 150.0);
        QCOMPARE(doc.undoStack()->count(), before + 1);
        auto* tracker = qobject_cast<QComboBox*>(panel.settingEditor("tracker"));
        tracker->setCurrentIndex(2);
        QVERIFY(doc.scenario().planner.tracking == Tracking::FullNewton);
        QCOMPARE(doc.scenario().planner.safetyMargin, 150.0);
        doc.undoStack()->undo();
        QVERIFY(doc.scenario().planner.tracking == Tracking::Plane);
        QCOMPARE(tracker->currentIndex(), 0);

        auto* crossings = qobject_cast<QSpinBox*>(panel.settingEditor("max_crossings"));
        QCOMPARE(crossings->maximum(), Limits::kMaxCrossings);
        PlannerSettings p = doc.scenario().planner;
        p.maxCrossings = 5000;
        QVERIFY(!doc.setPlanner(p, QStringLiteral("too many")));
        QVERIFY2(doc.lastError().contains(QStringLiteral("planner.max_crossings: must be <= 1000")),
                 qPrintable(doc.lastError()));
    }

    void ik_dragTip_reachesTargetAndKeepsLengths() {
        const Scenario s = test::builtin("case1");
        const Vec2 target(1.5, 2.0);
        const Vec w = dragTipIk(s.arm, s.start, 2, target, 60);
        QVERIFY((linkTips(s.arm, w)[2] - target).norm() < 1e-4);
        // Dragging L2's tip moves L1 and L2 only in the chain; L3 turns rigidly with its ancestors.
        const Vec w2 = dragTipIk(s.arm, s.start, 1, Vec2(2.0, 2.0), 60);
        QVERIFY((linkTips(s.arm, w2)[1] - Vec2(2.0, 2.0)).norm() < 1e-4);
        QCOMPARE(endEffectorLink(s.arm), 2);
        const Scenario c2 = test::builtin("case2");
        QCOMPARE(endEffectorLink(c2.arm), 5);  // the gripper sits on L6
        QVERIFY(isFinger(c2.arm, 6) && isFinger(c2.arm, 7) && !isFinger(c2.arm, 5));
    }

    void animation_stepsStopsAndLoops() {
        Animation a;
        QSignalSpy frames(&a, &Animation::frameChanged);
        a.setFrameCount(5);
        QCOMPARE(a.frame(), 0);
        a.stepForward();
        a.stepForward();
        QCOMPARE(a.frame(), 2);
        a.setFrame(99);
        QCOMPARE(a.frame(), 4);
        a.stepForward();
        QCOMPARE(a.frame(), 4);
        a.stop();
        QCOMPARE(a.frame(), 0);
        a.stepBack();
        QCOMPARE(a.frame(), 0);
        a.setSpeed(3);
        a.setLoop(true);
        a.play();
        QVERIFY(a.isPlaying());
        QTRY_VERIFY_WITH_TIMEOUT(frames.count() >= 8, 5000);
        a.pause();
        QVERIFY(!a.isPlaying());
        a.setFrameCount(3);  // a shorter path clamps the frame
        QVERIFY(a.frame() <= 2);
    }

    void planController_newestRequestWins() {
        PlanController pc;
        QSignalSpy done(&pc, &PlanController::planFinished);
        Scenario s = test::builtin("case2");
        quint64 last = 0;
        for (int i = 0; i < 4; ++i) {
            s.obstacles[1].repulsion = -0.8 * (1.0 + 0.01 * i);
            last = pc.request(s);
        }
        QTRY_COMPARE_WITH_TIMEOUT(done.count(), 1, 30000);
        pc.waitForIdle();
        QCoreApplication::processEvents();
        QCOMPARE(done.count(), 1);
        QCOMPARE(done.at(0).at(1).value<quint64>(), last);
        const auto r = done.at(0).at(0).value<PlanResult>();
        const PlanResult direct = plan(s);
        QCOMPARE(r.status, direct.status);
        QCOMPARE(r.path.size(), direct.path.size());
        QVERIFY(r.path.back() == direct.path.back());
    }

    void planController_dropsAStaleResult_neverPairedWithANewerScenario() {
        PlanController pc;
        QSignalSpy done(&pc, &PlanController::planFinished);
        Scenario a = test::builtin("case2");
        const quint64 first = pc.request(a);
        // The first run finishes on the worker while the GUI thread does not look: its result is ready but
        // not yet delivered when the newer request is made.
        pc.waitForIdle();
        Scenario b = a;
        b.obstacles[0].repulsion *= 100;  // a scenario whose plan differs (case2 fails there)
        const quint64 second = pc.request(b);
        QVERIFY(second > first);
        QTRY_COMPARE_WITH_TIMEOUT(done.count(), 1, 30000);
        pc.waitForIdle();
        QCoreApplication::processEvents();
        QCOMPARE(done.count(), 1);  // the first result was dropped, not emitted late
        QCOMPARE(done.at(0).at(1).value<quint64>(), second);
        QCOMPARE(pc.latestRequest(), second);
        QVERIFY(pc.droppedResults() >= 1);
        const auto r = done.at(0).at(0).value<PlanResult>();
        const PlanResult direct = plan(b);
        QCOMPARE(r.status, direct.status);
        QVERIFY(r.status != plan(a).status);  // the two scenarios' results are told apart
        QCOMPARE(r.path.size(), direct.path.size());
    }

    void planController_interactiveRunStopsEarly_withANamedReason() {
        PlanController pc;
        QSignalSpy done(&pc, &PlanController::planFinished);
        Scenario s = test::builtin("case2");
        // The paper's fixed radius: there a lost branch runs to max_steps, the long failure an interactive
        // run must cut short (the adaptive default leaves this one sooner, below lambda = 0).
        s.planner.adaptiveRadius = false;
        // The step cap is what this test is about: a wall-time cap far above any run's time, so that a loaded
        // machine (or a sanitizer build) cannot cut the good run short. The time cap has its own test below.
        pc.setInteractiveTimeCapMs(600000);
        pc.request(s, {}, PlanMode::Interactive);  // a good run: it sets the step cap's base
        QTRY_COMPARE_WITH_TIMEOUT(done.count(), 1, 30000);
        QVERIFY(done.at(0).at(0).value<PlanResult>().ok());
        QCOMPARE(pc.lastEarlyStop(), EarlyStop::None);
        const int good = pc.lastGoodSteps();
        QVERIFY(good > 0);
        s.obstacles[0].repulsion *= 100;  // the branch is lost: a full run goes to max_steps (20000)
        pc.request(s, {}, PlanMode::Interactive);
        QTRY_COMPARE_WITH_TIMEOUT(done.count(), 2, 30000);
        const auto r = done.at(1).at(0).value<PlanResult>();
        QCOMPARE(pc.lastEarlyStop(), EarlyStop::StepCap);
        QCOMPARE(pc.lastMode(), PlanMode::Interactive);
        QVERIFY2(QString::fromStdString(r.reason).startsWith(QStringLiteral("interactive stop (step_cap)")),
                 r.reason.c_str());
        QCOMPARE(r.status, Status::MaxSteps);
        QCOMPARE(r.totals.steps, kInteractiveStepFactor * good + kInteractiveStepSlack);
        QVERIFY(r.verify.reason.empty() && !r.verify.ok);  // a preview's failed attempt is not verified
        // The same scenario in full runs to the scenario's own limit.
        pc.request(s);
        QTRY_COMPARE_WITH_TIMEOUT(done.count(), 3, 60000);
        const auto full = done.at(2).at(0).value<PlanResult>();
        QCOMPARE(pc.lastEarlyStop(), EarlyStop::None);
        QCOMPARE(full.status, Status::MaxSteps);
        QCOMPARE(full.totals.steps, s.planner.maxSteps);
    }

    void planController_interactiveTimeCap_stopsALongRun_andNamesIt() {
        PlanController pc;
        QSignalSpy done(&pc, &PlanController::planFinished);
        Scenario s = test::builtin("case2");
        s.planner.adaptiveRadius = false;
        s.obstacles[0].repulsion *= 100;  // the lost branch: a full run tracks 20000 spheres
        // No good run before it, so there is no step cap: only the wall-time cap can stop it. A cap of 1 ms
        // is far below the run's time on any machine (the full run below takes well over 10 ms even
        // unloaded).
        pc.setInteractiveTimeCapMs(1);
        pc.request(s, {}, PlanMode::Interactive);
        QTRY_COMPARE_WITH_TIMEOUT(done.count(), 1, 60000);
        const auto r = done.at(0).at(0).value<PlanResult>();
        QCOMPARE(pc.lastEarlyStop(), EarlyStop::TimeCap);
        QCOMPARE(r.status, Status::Cancelled);
        QVERIFY2(QString::fromStdString(r.reason).startsWith(QStringLiteral("interactive stop (time_cap)")),
                 r.reason.c_str());
        QVERIFY2(r.reason.find("after 1 ms") != std::string::npos, r.reason.c_str());
        QVERIFY(r.totals.steps < s.planner.maxSteps);
        // A full run is never time-capped, whatever the interactive cap.
        pc.request(s);
        QTRY_COMPARE_WITH_TIMEOUT(done.count(), 2, 60000);
        QCOMPARE(pc.lastEarlyStop(), EarlyStop::None);
        QCOMPARE(done.at(1).at(0).value<PlanResult>().status, Status::MaxSteps);
    }
};

QTEST_MAIN(TestUiDocument)
#include "tst_ui_document.moc"
