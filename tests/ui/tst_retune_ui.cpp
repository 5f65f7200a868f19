// The studio's incremental re-tune (Retuner): an edit of the scene that breaks a verified plan is re-tuned
// from the last good settings and applied as one undo step; an edit of the settings themselves is left alone.

#include <QSignalSpy>
#include <QUndoStack>
#include <QtTest>
#include <cmath>

#include "../TestUtil.h"
#include "hppm/geometry/Validity.h"
#include "hppm/io/ScenarioJson.h"
#include "hppm/ui/MainWindow.h"
#include "hppm/ui/PlanController.h"
#include "hppm/ui/ScenarioDocument.h"
#include "hppm/ui/studio/StudioPanels.h"
#include "hppm/ui/tune/Retuner.h"
#include "hppm/ui/tune/StudioTuner.h"

using namespace hppm;

namespace {

constexpr int kWaitMs = 120000;  // a guard against a hang on a loaded machine, not a speed target

// The first small move of obstacle 0 (in 16 directions, 0.02 then 0.04) that breaks the scene's plan.
std::optional<Scenario> breakingMove(const Scenario& good) {
    for (int k = 0; k < 32; ++k) {
        Scenario e = good;
        const double a = k * 3.14159265358979 / 8;
        e.obstacles[0].center += 0.02 * (1 + k / 16) * Vec2(std::cos(a), std::sin(a));
        if (!validateScenario(e) && !plan(e).ok()) return e;
    }
    return std::nullopt;
}

// Waits until the window has shown the plan of the document's newest request.
bool waitShown(ui::MainWindow& w) {
    return QTest::qWaitFor(
        [&] {
            return w.shownRequest() == w.planController()->latestRequest() && !w.planController()->busy();
        },
        kWaitMs);
}

// A shown studio window with its panels (and so its tuner and re-tuner).
struct Studio {
    ui::MainWindow window{nullptr, false};
    ui::StudioPanels panels;
    Studio() {
        window.setConfirmDiscard(false);
        panels = ui::attachStudioPanels(window);
        window.show();
    }
    // Opens s and waits for its verified plan.
    bool open(const Scenario& s) {
        window.document()->reset(s, QString());
        return waitShown(window) && window.lastResult().ok();
    }
};

}  // namespace

class TestRetuneUi : public QObject {
    Q_OBJECT
private slots:
    void anEditThatBreaksThePlan_isReTuned_asOneUndoStep() {
        const Scenario good = test::builtin("case2");
        Studio st;
        QVERIFY(st.open(good));
        ui::MainWindow& w = st.window;
        ui::ScenarioDocument* doc = w.document();
        ui::Retuner* rt = st.panels.tuner->retuner();
        QVERIFY(rt && rt->enabled());
        // The plan is shown in full (planShown) a turn after it is drawn: then it is the last good one.
        QVERIFY(QTest::qWaitFor([&] { return rt->lastGood().has_value(); }, kWaitMs));
        const auto edited = breakingMove(good);
        QVERIFY2(edited, "no small move of obstacle 0 breaks case 2's plan");
        QSignalSpy started(rt, &ui::Retuner::started);
        QSignalSpy finished(rt, &ui::Retuner::finished);
        QVERIFY(doc->edit(*edited, QStringLiteral("Move obstacle")));
        QVERIFY(finished.wait(kWaitMs));
        QCOMPARE(started.count(), 1);
        QVERIFY2(finished.first().at(0).toBool(), qPrintable(finished.first().at(1).toString()));
        // Applied: the document plans to a verified path, its scene is the edited one, and it is one undo
        // step.
        QVERIFY(waitShown(w));
        QVERIFY(w.lastResult().ok());
        QVERIFY(plan(doc->scenario()).ok());
        QCOMPARE(doc->scenario().obstacles[0].center, edited->obstacles[0].center);
        QCOMPARE(doc->undoStack()->undoText(), QStringLiteral("Re-tune"));
        doc->undoStack()->undo();
        QVERIFY(io::identical(doc->scenario(), *edited));  // the edit, with the old settings
        // Its plan fails again, but an Undo is the user going back: no re-tune undoes the Undo.
        QVERIFY(waitShown(w));
        QVERIFY(!w.lastResult().ok());
        QTest::qWait(50);
        QCOMPARE(started.count(), 1);
        QVERIFY(!rt->busy());
        doc->undoStack()->undo();
        QVERIFY(io::identical(doc->scenario(), good));
    }

    void anEditOfTheSettings_isLeftAlone() {
        Studio st;
        const Scenario good = test::builtin("case2");
        QVERIFY(st.open(good));
        ui::MainWindow& w = st.window;
        ui::ScenarioDocument* doc = w.document();
        // A repulsion value that breaks the plan: the user tuning by hand.
        double broken = 0;
        for (double f : {-1.0, 1e3, -1e3, 1e-6}) {
            Scenario e = good;
            e.obstacles[0].repulsion *= f;
            if (!plan(e).ok()) {
                broken = e.obstacles[0].repulsion;
                break;
            }
        }
        QVERIFY(broken != 0);
        QSignalSpy started(st.panels.tuner->retuner(), &ui::Retuner::started);
        QVERIFY(doc->setRepulsion(0, broken));
        QVERIFY(waitShown(w));
        QVERIFY(!w.lastResult().ok());
        QTest::qWait(50);
        QCOMPARE(started.count(), 0);
        QCOMPARE(doc->scenario().obstacles[0].repulsion, broken);
    }
};

QTEST_MAIN(TestRetuneUi)
#include "tst_retune_ui.moc"
