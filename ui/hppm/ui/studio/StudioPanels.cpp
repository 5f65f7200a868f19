#include "hppm/ui/studio/StudioPanels.h"

#include <QDockWidget>
#include <QGuiApplication>
#include <QMenu>
#include <QScreen>
#include <QStatusBar>
#include <QTimer>
#include <memory>

#include "hppm/robot/PathTiming.h"
#include "hppm/ui/Animation.h"
#include "hppm/ui/MainWindow.h"
#include "hppm/ui/PlanController.h"
#include "hppm/ui/PlanHistory.h"
#include "hppm/ui/ScenarioDocument.h"
#include "hppm/ui/WorkspaceView.h"
#include "hppm/ui/cspace/CSpaceView.h"
#include "hppm/ui/robot/SerialPanel.h"
#include "hppm/ui/tune/StudioTuner.h"

namespace hppm::ui {

namespace {
constexpr int kGridDelayMs = 30;
}

StudioPanels attachStudioPanels(MainWindow& w) {
    StudioPanels p;
    auto* dock = new QDockWidget(QObject::tr("C-space"), &w);
    dock->setObjectName(QStringLiteral("cspaceDock"));
    p.cspace = new CSpaceView(dock);
    dock->setWidget(p.cspace);
    w.addPanel(dock, Qt::RightDockWidgetArea);

    ScenarioDocument* doc = w.document();
    CSpaceView* cs = p.cspace;
    cs->setScenario(doc->scenario());
    // Off the critical path: an edit only stops the running grid pass (the cores go to the planner); the grid
    // of the new scenario is computed, coarse then refined, once its path is drawn. The newest result pairs
    // with the document's scenario (PlanController drops superseded results).
    auto scenarioChanged = std::make_shared<bool>(true);
    QObject::connect(doc, &ScenarioDocument::changed, cs, [cs, scenarioChanged] {
        *scenarioChanged = true;
        cs->suspend();
    });
    MainWindow* win = &w;
    // The grid starts kGridDelayMs after the path is drawn, when no newer edit came meanwhile: a burst of
    // edits (a spin box held, keys) does not start grids that the next edit cancels at once.
    auto* gridTimer = new QTimer(cs);
    gridTimer->setSingleShot(true);
    gridTimer->setInterval(kGridDelayMs);
    QObject::connect(gridTimer, &QTimer::timeout, cs, [win, doc, cs, scenarioChanged] {
        // Still the newest? During a drag the grid waits for the release's full run (its replot would slow
        // the path down).
        if (win->shownRequest() != win->planController()->latestRequest() || win->isInteractive()) return;
        cs->setInputs(doc->scenario(), win->lastResult(), *scenarioChanged);
        *scenarioChanged = false;
    });
    QObject::connect(doc, &ScenarioDocument::changed, gridTimer, &QTimer::stop);
    QObject::connect(&w, &MainWindow::pathDrawn, gridTimer, [win, gridTimer](quint64 id) {
        if (id == win->planController()->latestRequest()) gridTimer->start();
    });
    QObject::connect(w.animation(), &Animation::frameChanged, cs, &CSpaceView::setFrame);
    WorkspaceView* ws = w.workspace();
    QObject::connect(cs, &CSpaceView::hovered, ws, [ws](const hppm::Vec& pose) {
        if (pose.size() == 0) {
            ws->clearGhostPose();
        } else {
            ws->setGhostPose(pose);
        }
    });
    QObject::connect(cs, &CSpaceView::cellClicked, doc, [doc](const hppm::Vec& pose) {
        hppm::Scenario s = doc->scenario();
        if (pose.size() != s.dof()) return;
        s.via.push_back(pose);
        doc->edit(s, QObject::tr("Add via pose from C-space"));
    });

    // The robot panel: it always sends the path of the scenario on screen.
    p.robot = new SerialPanel(&w);
    p.robot->setObjectName(QStringLiteral("robotDock"));
    w.addPanel(p.robot, Qt::BottomDockWidgetArea);
    // The robot panel shares the plots' place as a tab (its bars with HALT and Send never scroll away).
    if (auto* plots = w.findChild<QDockWidget*>(QStringLiteral("plotsDock"))) {
        w.tabifyDockWidget(plots, p.robot);
        plots->raise();
    }
    // On a short screen (a laptop) the C-space view shares the right column with the parameters as a tab:
    // stacked, each would be too short to use.
    // (Not offscreen: headless screenshots keep one layout whatever the virtual screen.)
    const QScreen* screen = w.screen();
    const QString platform = QGuiApplication::platformName();
    const bool real = platform != QLatin1String("offscreen") && platform != QLatin1String("minimal");
    if (real && screen && screen->availableGeometry().height() < 900) {
        if (auto* params = w.findChild<QDockWidget*>(QStringLiteral("parametersDock"))) {
            w.tabifyDockWidget(params, dock);
            params->raise();
        }
    } else if (real) {
        w.resizeDocks({dock}, {560}, Qt::Horizontal);  // room for the plane picture beside the workspace
        // And most of the column's height: the parameters scroll, the plane needs room to be read.
        if (auto* params = w.findChild<QDockWidget*>(QStringLiteral("parametersDock")))
            w.resizeDocks({params, dock}, {40, 60}, Qt::Vertical);
    }
    SerialPanel* rp = p.robot;
    // The panel follows the plan history (a new result, or nothing after File > New), after the path is
    // drawn: mapping the path for the robot is not on the way to the screen.
    PlanHistory* history = w.history();
    QObject::connect(
        history, &PlanHistory::changed, rp,
        [doc, rp, history] { rp->setPlan(doc->scenario(), history->latest()); }, Qt::QueuedConnection);
    // The planned approach and the live robot pose are drawn in the workspace (empty = withdrawn /
    // disconnected).
    WorkspaceView* view = w.workspace();
    QObject::connect(rp, &SerialPanel::approachPlanned, view, [view](const std::vector<hppm::Vec>& rows) {
        view->setOverlay(WorkspaceView::Overlay::Approach, rows);
    });
    QObject::connect(rp, &SerialPanel::robotPoseChanged, view, &WorkspaceView::setRobotPose);
    QObject::connect(rp, &SerialPanel::teachRequested, doc, [doc](const hppm::Vec& pose, bool asGoal) {
        if (pose.size() == doc->scenario().dof())
            doc->setPose(asGoal ? PoseKind::Goal : PoseKind::Start, pose);
    });
    QObject::connect(w.exportMenu()->addAction(QObject::tr("Path as a RAPL-3 program…")), &QAction::triggered,
                     rp, &SerialPanel::exportRapl3Dialog);
    QObject::connect(rp, &SerialPanel::exported, &w,
                     [&w](const QString& m) { w.statusBar()->showMessage(m, 10000); });
    // 1x playback and the plots' seconds axis: the robot's time as the panel's profile moves the path, at the
    // speed the panel would send it; a new speed or profile re-times them.
    w.setRowTimer(
        [rp](const std::vector<hppm::Vec>& rows) {
            return robot::pathRowTimes(rp->profile(), rows, rp->speedPct());
        },
        QObject::tr("the robot panel's profile at its speed"));
    QObject::connect(rp, &SerialPanel::pathPrepared, &w, &MainWindow::retimePlayback);
    p.tuner = new StudioTuner(w, p.cspace);
    w.setAutoTuneAction(p.tuner->action());  // the Result box offers it when a plan fails
    return p;
}

}  // namespace hppm::ui
