// The studio's journey on a real X server (Xvfb + openbox, run by scripts/journey.sh): every input is a real
// X event from xdotool (pointer moves, clicks, drags, wheel ticks, keys), the window is maximized by the
// window manager at the screen's size; the test reads the outcome from the widgets and the document.
//   1. A scene from scratch with the mouse: File > New, two obstacles drawn with the Add tools, the
//      goal's tip dragged; every step one undo step.
//   2. Make it fail (a repulsion typed into its box) and recover with the Result box's Auto-tune.
//   3. A fourth link and the robot's joint limits from the robot dock: the plan stays within them and the
//      robot accepts it. Back to three links (the robot drives three), the limits from the Plan menu;
//      Connect, Move to start (the planned approach, confirmed), Send path: no limit refusal.
//   4. Scroll every dock with the wheel over each of its controls: no value changes (no undo step, no robot
//      setting, no combo box index).
// JOURNEY_SHOTS=DIR writes a screenshot of the screen after each step (import -window root).

#include <QAbstractSlider>
#include <QAbstractSpinBox>
#include <QApplication>
#include <QComboBox>
#include <QDockWidget>
#include <QElapsedTimer>
#include <QMenu>
#include <QMenuBar>
#include <QMessageBox>
#include <QPlainTextEdit>
#include <QProcess>
#include <QProgressBar>
#include <QPushButton>
#include <QScreen>
#include <QScrollArea>
#include <QScrollBar>
#include <QSpinBox>
#include <QTabBar>
#include <QToolBar>
#include <QUndoStack>
#include <QtTest>

#include "hppm/io/ScenarioJson.h"
#include "hppm/model/Ik.h"
#include "hppm/serial/RobotSession.h"
#include "hppm/serial/SimTransport.h"
#include "hppm/serial/TransferWorkflow.h"
#include "hppm/ui/MainWindow.h"
#include "hppm/ui/ParameterPanel.h"
#include "hppm/ui/PlanController.h"
#include "hppm/ui/PlanHistory.h"
#include "hppm/ui/ScenarioDocument.h"
#include "hppm/ui/WorkspaceView.h"
#include "hppm/ui/robot/SerialPanel.h"
#include "hppm/ui/studio/StudioPanels.h"
#include "hppm/ui/tune/StudioTuner.h"

using namespace hppm;

namespace {

QElapsedTimer g_clock;

void step(const QString& what) {
    qInfo("[%6.1f s] %s", static_cast<double>(g_clock.elapsed()) / 1000.0, qPrintable(what));
}

// One xdotool command; the X server delivers its events, Qt then processes them.
void xdo(const QStringList& args) {
    const int rc = QProcess::execute(QStringLiteral("xdotool"), args);
    QVERIFY2(rc == 0, qPrintable(QStringLiteral("xdotool %1 exited %2").arg(args.join(' ')).arg(rc)));
    QTest::qWait(40);
}

QPoint globalCentre(const QWidget* w) {
    return w->mapToGlobal(w->rect().center());
}

void moveTo(const QPoint& p) {
    xdo({QStringLiteral("mousemove"), QString::number(p.x()), QString::number(p.y())});
}

void click(const QWidget* w) {
    moveTo(globalCentre(w));
    xdo({QStringLiteral("click"), QStringLiteral("1")});
}

void drag(const QPoint& from, const QPoint& to) {
    moveTo(from);
    xdo({QStringLiteral("mousedown"), QStringLiteral("1")});
    for (int k = 1; k <= 6; ++k) moveTo(from + (to - from) * k / 6);
    xdo({QStringLiteral("mouseup"), QStringLiteral("1")});
}

void keys(const QString& k) {
    xdo({QStringLiteral("key"), QStringLiteral("--clearmodifiers"), k});
}

void type(const QString& text) {
    xdo({QStringLiteral("type"), QStringLiteral("--delay"), QStringLiteral("20"), text});
}

void shot(const QString& name) {
    const QString dir = qEnvironmentVariable("JOURNEY_SHOTS");
    if (dir.isEmpty()) return;
    QTest::qWait(300);
    QProcess::execute(QStringLiteral("import"), {QStringLiteral("-window"), QStringLiteral("root"),
                                                 dir + QLatin1Char('/') + name + ".png"});
}

// The first line where two JSON texts differ, with the lines before it (which field it is).
QString firstDifference(const QByteArray& a, const QByteArray& b) {
    const QList<QByteArray> la = a.split('\n'), lb = b.split('\n');
    for (qsizetype i = 0; i < std::min(la.size(), lb.size()); ++i) {
        if (la[i] != lb[i]) {
            QStringList context;
            for (qsizetype k = std::max<qsizetype>(0, i - 6); k < i; ++k)
                context << QString::fromUtf8(la[k]).trimmed();
            return context.join(' ') + QStringLiteral(" | was ") + QString::fromUtf8(la[i]).trimmed() +
                   QStringLiteral(" now ") + QString::fromUtf8(lb[i]).trimmed();
        }
    }
    return QStringLiteral("(a different length)");
}

// Is the widget on screen and not covered by its scroll area's edges?
bool shown(const QWidget* w) {
    if (!w || !w->isVisible() || w->visibleRegion().isEmpty()) return false;
    const QRect onScreen(w->mapToGlobal(QPoint(0, 0)), w->size());
    return w->screen()->geometry().contains(onScreen.center()) &&
           w->window()->frameGeometry().contains(onScreen.center());
}

}  // namespace

class TestJourney : public QObject {
    Q_OBJECT
    std::unique_ptr<ui::MainWindow> m_w;
    ui::StudioPanels m_p;

    ui::ScenarioDocument* doc() const { return m_w->document(); }
    QPoint toGlobal(const Vec2& world) const {
        return m_w->workspace()->mapToGlobal(m_w->workspace()->toScreen(world).toPoint());
    }
    void waitPlanned() {
        QTRY_VERIFY_WITH_TIMEOUT(m_w->history()->hasResult() &&
                                     m_w->shownRequest() == m_w->planController()->latestRequest() &&
                                     !m_w->planController()->busy(),
                                 30000);
        QTest::qWait(100);
    }
    QWidget* toolButton(const QString& text) const {
        for (QToolBar* tb : m_w->findChildren<QToolBar*>()) {
            for (QAction* a : tb->actions()) {
                if (a->text() == text) return tb->widgetForAction(a);
            }
        }
        return nullptr;
    }
    void raiseDock(const QString& name) {
        auto* dock = m_w->findChild<QDockWidget*>(name);
        QVERIFY2(dock, qPrintable(name));
        dock->show();
        dock->raise();
        QTest::qWait(150);
    }

private slots:
    void initTestCase() {
        g_clock.start();
        QVERIFY2(QGuiApplication::platformName() == QLatin1String("xcb"), "needs a real X server (xcb)");
        QVERIFY2(QProcess::execute(QStringLiteral("xdotool"), {QStringLiteral("version")}) == 0,
                 "needs xdotool");
        m_w = std::make_unique<ui::MainWindow>(nullptr, true);  // the real first start: maximized on a laptop
        m_w->setConfirmDiscard(false);
        m_p = ui::attachStudioPanels(*m_w);
        m_p.robot->setSimulatorOptions([] {
            robot::SimOptions o;
            o.timeScale = 0.05;  // 20 x the arm's speed: the journey stays short
            return o;
        }());
        m_w->show();
        QVERIFY(QTest::qWaitForWindowExposed(m_w.get(), 30000));  // a loaded machine is slow
        QTest::qWait(800);                                        // the window manager maximizes it
        const QRect screen = m_w->screen()->geometry();
        step(QStringLiteral("screen %1x%2, window %3x%4")
                 .arg(screen.width())
                 .arg(screen.height())
                 .arg(m_w->width())
                 .arg(m_w->height()));
        waitPlanned();
    }

    void buildASceneFromScratch_withTheMouse() {
        click(m_w->workspace());
        keys(QStringLiteral("ctrl+n"));
        QTRY_COMPARE(QString::fromStdString(doc()->scenario().name), QStringLiteral("untitled"));
        QVERIFY(doc()->scenario().obstacles.empty());
        waitPlanned();
        m_w->workspace()->fitToView();
        QTest::qWait(100);
        // A circle: the Add circle tool, a drag from its centre outwards.
        click(toolButton(QStringLiteral("Add circle")));
        drag(toGlobal(Vec2(2.0, 2.0)), toGlobal(Vec2(2.4, 2.0)));
        QTRY_COMPARE(doc()->scenario().obstacles.size(), size_t(1));
        const Obstacle c = doc()->scenario().obstacles[0];
        QVERIFY2(
            c.shape == Shape::Circle && (c.center - Vec2(2.0, 2.0)).norm() < 0.05 &&
                std::abs(c.radius - 0.4) < 0.05,
            qPrintable(
                QStringLiteral("circle at %1,%2 r %3").arg(c.center.x()).arg(c.center.y()).arg(c.radius)));
        // A superellipse, with the keyboard's tool shortcut (E) and a drag to its corner.
        click(m_w->workspace());
        keys(QStringLiteral("e"));
        QVERIFY2(m_w->workspace()->rect().contains(m_w->workspace()->toScreen(Vec2(-0.9, 2.0)).toPoint()),
                 "the superellipse's place is off the view");
        drag(toGlobal(Vec2(-0.9, 2.0)), toGlobal(Vec2(-0.6, 2.3)));
        QTRY_COMPARE(doc()->scenario().obstacles.size(), size_t(2));
        QCOMPARE(doc()->scenario().obstacles[1].shape, Shape::Superellipse);
        // The goal's tip dragged a little (inverse kinematics): one undo step for the whole drag.
        const int before = doc()->undoStack()->count();
        const Scenario s = doc()->scenario();
        const Vec2 tip = linkTips(s.arm, s.goal).back();
        drag(toGlobal(tip), toGlobal(tip + Vec2(-0.25, -0.05)));
        QTRY_COMPARE(doc()->undoStack()->count(), before + 1);
        QVERIFY((linkTips(doc()->scenario().arm, doc()->scenario().goal).back() - tip).norm() > 0.1);
        waitPlanned();
        step(QStringLiteral("built: %1 obstacles, plan %2")
                 .arg(doc()->scenario().obstacles.size())
                 .arg(QString::fromLatin1(statusName(m_w->lastResult().status))));
        shot(QStringLiteral("journey-1-scene"));
    }

    // Where the parameters dock's controls are on screen (global top-left of each slider, box and button):
    // a result must never move them (issue #23 item 4: a click would land between widgets).
    QList<QPoint> parameterControls() const {
        QList<QPoint> at;
        auto* dock = m_w->findChild<QDockWidget*>(QStringLiteral("parametersDock"));
        for (QWidget* w : dock->findChildren<QWidget*>()) {
            if ((qobject_cast<QAbstractSlider*>(w) && !qobject_cast<QScrollBar*>(w)) ||
                qobject_cast<QAbstractSpinBox*>(w) || qobject_cast<QPushButton*>(w) ||
                qobject_cast<QComboBox*>(w))
                if (w->isVisible()) at << w->mapToGlobal(QPoint(0, 0));
        }
        return at;
    }

    void makeItFail_andRecoverWithAutoTune() {
        raiseDock(QStringLiteral("parametersDock"));
        const QList<QPoint> controls = parameterControls();
        QVERIFY(controls.size() > 8);
        ui::ParameterPanel* pp = m_w->parameterPanel();
        QAbstractSpinBox* box = pp->repulsionSpin(0);
        QVERIFY(box);
        // A value typed as a user would: the field reads 1e3 and keeps it.
        click(box);
        keys(QStringLiteral("ctrl+a"));
        type(QStringLiteral("1e3"));
        keys(QStringLiteral("Return"));
        QTRY_COMPARE(doc()->scenario().obstacles[0].repulsion, 1e3);
        waitPlanned();
        QVERIFY2(!m_w->lastResult().ok(), "a repulsion of 1e3 on the circle should not plan");
        QPushButton* tune = m_w->autoTuneButton();
        QTRY_VERIFY(tune->isVisible() && tune->isEnabled());
        // The failure's long advice and the Auto-tune button moved nothing (the button is an extra control).
        QList<QPoint> failed = parameterControls();
        failed.removeOne(tune->mapToGlobal(QPoint(0, 0)));
        QCOMPARE(failed, controls);
        shot(QStringLiteral("journey-2-failed"));
        QSignalSpy tuned(m_p.tuner, &ui::StudioTuner::tuneFinished);
        click(tune);
        QTRY_VERIFY_WITH_TIMEOUT(tuned.count() > 0, 120000);  // a fast tune ends before the click returns
        QVERIFY2(tuned[0][0].toBool(), qPrintable(tuned[0][2].toString()));
        waitPlanned();
        QVERIFY(m_w->lastResult().ok());
        QCOMPARE(parameterControls(), controls);
        step(QStringLiteral("Auto-tune recovered: %1").arg(QString::fromStdString(m_w->lastResult().reason)));
        shot(QStringLiteral("journey-2-tuned"));
    }

    // The plan of the scene on screen, with the Result box's Auto-tune when it does not plan as it is.
    void planOrAutoTune(const QString& what) {
        waitPlanned();
        if (m_w->lastResult().ok()) return;
        step(QStringLiteral("%1: %2; Auto-tune")
                 .arg(what, QString::fromLatin1(statusName(m_w->lastResult().status))));
        raiseDock(QStringLiteral("parametersDock"));
        QPushButton* tune = m_w->autoTuneButton();
        QTRY_VERIFY(tune->isVisible() && tune->isEnabled());
        QSignalSpy tuned(m_p.tuner, &ui::StudioTuner::tuneFinished);
        click(tune);
        QTRY_VERIFY_WITH_TIMEOUT(tuned.count() > 0, 120000);  // a fast tune ends before the click returns
        QVERIFY2(tuned[0][0].toBool(), qPrintable(tuned[0][2].toString()));
        waitPlanned();
        raiseDock(QStringLiteral("robotDock"));
    }

    // The verified path stays inside the CataLyst-5's ranges (relative angles of links 1-3, plain
    // arithmetic on the numbers of the robot's data sheet), and the robot dock accepts it.
    void withinTheCatalystsLimits() {
        QVERIFY2(m_w->lastResult().ok(), m_w->lastResult().reason.c_str());
        const double lo[3] = {0, -130, -110}, hi[3] = {110, 0, 110};
        for (const Vec& row : m_w->lastResult().path) {
            for (int k = 0; k < 3; ++k) {
                const double rel = (row[k] - (k > 0 ? row[k - 1] : 0.0)) * 180 / M_PI;
                QVERIFY2(rel > lo[k] && rel < hi[k],
                         qPrintable(QStringLiteral("L%1 at %2 deg").arg(k + 1).arg(rel)));
            }
        }
        QTRY_VERIFY2(m_p.robot->preparedPath().has_value(),
                     qPrintable(m_p.robot->workflow()->prepareError()));
    }

    void withinTheRobotsLimits_sentWithMoveToStart() {
        raiseDock(QStringLiteral("robotDock"));
        ui::SerialPanel* rp = m_p.robot;
        QStringList asked;
        rp->setConfirmHandler([&asked](const QString& q) {
            asked << q;
            return true;
        });
        // A fourth link from the Edit menu's key (the workspace has the focus).
        click(toolButton(QStringLiteral("Select / move")));
        click(m_w->workspace());
        const int undo = doc()->undoStack()->count();
        keys(QStringLiteral("ctrl+shift+l"));
        QTRY_COMPARE(doc()->scenario().dof(), 4);
        waitPlanned();
        step(QStringLiteral("4 links, free joints: %1; the robot: %2")
                 .arg(QString::fromLatin1(statusName(m_w->lastResult().status)),
                      rp->preparedPath() ? QStringLiteral("accepted") : rp->workflow()->prepareError()));
        // The robot's joint limits on the scene, from the robot dock's button: one undo step, a new plan.
        auto* apply = rp->findChild<QPushButton*>(QStringLiteral("applyLimits"));
        QVERIFY(apply);
        rp->findChild<QScrollArea*>(QStringLiteral("robotDetails"))->ensureWidgetVisible(apply);
        QTest::qWait(100);
        QVERIFY(shown(apply));
        click(apply);
        QTRY_VERIFY(doc()->scenario().arm.hasLimits());
        QCOMPARE(doc()->undoStack()->count(), undo + 2);
        planOrAutoTune(QStringLiteral("4 links within the limits"));
        withinTheCatalystsLimits();
        step(QStringLiteral("4 links within the robot's limits: %1; the robot: %2")
                 .arg(QString::fromStdString(m_w->lastResult().reason), rp->pathSummary()));
        shot(QStringLiteral("journey-3-limits-4links"));
        // The profile drives three planar links: the fourth one's pose is not known to the robot, so no
        // approach can be planned for it. Back to three links (Ctrl+Z until the link is gone), and the
        // limits again, from the Plan menu with the mouse this time.
        while (doc()->scenario().dof() == 4) keys(QStringLiteral("ctrl+z"));
        QTRY_VERIFY(!doc()->scenario().arm.hasLimits());
        QAction* menuApply = m_w->findChild<QAction*>(QStringLiteral("applyRobotLimits"));
        auto* plan = m_w->findChild<QMenu*>(QStringLiteral("planMenu"));
        QVERIFY(menuApply && plan);
        QMenuBar* bar = m_w->menuBar();
        moveTo(bar->mapToGlobal(bar->actionGeometry(plan->menuAction()).center()));
        xdo({QStringLiteral("click"), QStringLiteral("1")});
        QTRY_VERIFY(plan->isVisible());
        moveTo(plan->mapToGlobal(plan->actionGeometry(menuApply).center()));
        xdo({QStringLiteral("click"), QStringLiteral("1")});
        QTRY_VERIFY(doc()->scenario().arm.hasLimits());
        planOrAutoTune(QStringLiteral("3 links within the limits"));
        withinTheCatalystsLimits();
        step(QStringLiteral("3 links within the robot's limits: %1; the robot: %2")
                 .arg(QString::fromStdString(m_w->lastResult().reason), rp->pathSummary()));
        shot(QStringLiteral("journey-3-limits"));
        click(rp->findChild<QPushButton*>(QStringLiteral("connect")));
        QTRY_VERIFY_WITH_TIMEOUT(rp->isConnected(), 10000);
        // HALT, Send, the progress and the console are on screen whenever connected.
        for (const char* name : {"halt", "send", "moveToStart", "progress", "console"})
            QVERIFY2(shown(rp->findChild<QWidget*>(QString::fromLatin1(name))), name);
        shot(QStringLiteral("journey-3-connected"));
        // The simulated arm stands at Ready, not at the path's start: Move to start plans the approach
        // (within the limits) and sends it after one confirmation; then Send the path after the second.
        click(rp->findChild<QPushButton*>(QStringLiteral("moveToStart")));
        QTRY_VERIFY_WITH_TIMEOUT(rp->transferStatus().startsWith(QStringLiteral("Approach done")) ||
                                     rp->transferStatus().startsWith(QStringLiteral("Not sent")),
                                 60000);
        QVERIFY2(rp->transferStatus().startsWith(QStringLiteral("Approach done")),
                 qPrintable(rp->transferStatus() + QStringLiteral(" / ") + rp->workflow()->outcome()));
        QCOMPARE(asked.size(), 1);
        QVERIFY(asked[0].contains(QStringLiteral("Send a planned approach first?")));
        QSignalSpy done(rp, &ui::SerialPanel::transferFinished);
        click(rp->findChild<QPushButton*>(QStringLiteral("send")));
        QVERIFY(done.wait(120000));
        QVERIFY2(done[0][0].toBool(), qPrintable(done[0][1].toString()));
        QCOMPARE(asked.size(), 2);  // the path's own confirmation; no approach needed now
        QVERIFY(!asked[1].contains(QStringLiteral("approach")));
        QVERIFY(!rp->consoleLines().join('\n').contains(QStringLiteral("joint limit")));
        step(rp->transferStatus());
        shot(QStringLiteral("journey-3-sent"));
    }

    void scrollEveryDock_withTheWheel_changesNothing() {
        const QByteArray before = io::toJson(doc()->scenario());
        const int undo = doc()->undoStack()->count();
        const int speed = m_p.robot->speedPct();
        click(toolButton(QStringLiteral("Select / move")));  // a click on the workspace adds nothing
        click(m_w->workspace());                             // no control has the focus
        int ticks = 0;
        for (QDockWidget* dock : m_w->findChildren<QDockWidget*>()) {
            dock->show();
            dock->raise();
            QTest::qWait(150);
            QList<QWidget*> controls;
            for (QWidget* w : dock->findChildren<QWidget*>()) {
                const bool value = (qobject_cast<QAbstractSpinBox*>(w) || qobject_cast<QComboBox*>(w) ||
                                    (qobject_cast<QAbstractSlider*>(w) && !qobject_cast<QScrollBar*>(w)));
                if (value && shown(w)) controls << w;
            }
            std::vector<int> indices;
            for (QWidget* w : controls)
                if (auto* c = qobject_cast<QComboBox*>(w)) indices.push_back(c->currentIndex());
            for (QWidget* w : controls) {
                moveTo(globalCentre(w));
                for (const char* button : {"4", "4", "5", "5", "5"}) {
                    xdo({QStringLiteral("click"), QString::fromLatin1(button)});
                    ++ticks;
                }
            }
            size_t k = 0;
            for (QWidget* w : controls) {
                if (auto* c = qobject_cast<QComboBox*>(w)) {
                    QCOMPARE(c->currentIndex(), indices[k++]);
                }
            }
            step(QStringLiteral("%1: %2 controls under the wheel")
                     .arg(dock->objectName())
                     .arg(controls.size()));
        }
        // The robot's speed with the focus in its box: still not by the wheel.
        auto* speedBox = m_p.robot->findChild<QSpinBox*>(QStringLiteral("speed"));
        raiseDock(QStringLiteral("robotDock"));
        click(speedBox);
        for (int i = 0; i < 3; ++i) xdo({QStringLiteral("click"), QStringLiteral("4")});
        waitPlanned();
        QVERIFY2(io::toJson(doc()->scenario()) == before,
                 qPrintable(QStringLiteral("the scene changed: ") +
                            firstDifference(before, io::toJson(doc()->scenario()))));
        QCOMPARE(doc()->undoStack()->count(), undo);
        QCOMPARE(m_p.robot->speedPct(), speed);
        step(QStringLiteral(
                 "%1 wheel ticks over the docks' controls: the scene, the undo stack and the robot's speed "
                 "unchanged")
                 .arg(ticks));
    }

    void cleanupTestCase() {
        if (m_p.robot) m_p.robot->disconnectRobot();
        m_w.reset();
    }
};

QTEST_MAIN(TestJourney)
#include "tst_journey.moc"
