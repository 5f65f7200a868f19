#include "hppm/ui/studio/StudioPanels.h"

#include <QAction>
#include <QDockWidget>
#include <QGuiApplication>
#include <QMenu>
#include <QScreen>
#include <QStatusBar>
#include <QTimer>
#include <cmath>
#include <memory>

#include "hppm/robot/JointPath.h"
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

QString degrees(double rad) {
    return QString::number(std::round(rad * 180.0 / M_PI * 10) / 10, 'g', 4);
}

// Plan > Apply the robot's joint limits / Remove the joint limits, and the robot dock's button.
void addLimitActions(MainWindow& w, SerialPanel* rp) {
    ScenarioDocument* doc = w.document();
    auto* plan = w.findChild<QMenu*>(QStringLiteral("planMenu"));
    auto* apply = new QAction(QObject::tr("Apply the &robot's joint limits"), &w);
    apply->setObjectName(QStringLiteral("applyRobotLimits"));
    apply->setToolTip(QObject::tr(
        "Put the robot panel's profile's joint limits on the scenario's links (one undo step): the plan "
        "stays within them, and the robot does not refuse it for a limit"));
    auto* remove = new QAction(QObject::tr("Remove the joint &limits"), &w);
    remove->setObjectName(QStringLiteral("removeJointLimits"));
    remove->setToolTip(QObject::tr("Let every joint of the scenario's arm turn freely (one undo step)"));
    if (plan) {
        plan->addAction(apply);
        plan->addAction(remove);
        plan->addSeparator();
    }
    QObject::connect(apply, &QAction::triggered, &w, [&w, doc, rp] {
        w.statusBar()->showMessage(applyRobotLimits(*doc, rp->profile()), 15000);
    });
    QObject::connect(rp, &SerialPanel::applyLimitsRequested, apply, &QAction::trigger);
    QObject::connect(remove, &QAction::triggered, doc, [doc] {
        Scenario s = doc->scenario();
        std::vector<Link> links = s.arm.links();
        for (Link& l : links) l.limits.reset();
        s.arm = s.arm.withLinks(std::move(links));  // keeps the self-collision rule
        doc->edit(s, QObject::tr("Remove the joint limits"));
    });
    auto enable = [doc, remove] { remove->setEnabled(doc->scenario().arm.hasLimits()); };
    QObject::connect(doc, &ScenarioDocument::changed, remove, enable);
    enable();
}

// The C-space dock follows the document and the plan results; hovering shows a ghost pose, a click adds a
// via.
void wireCSpace(MainWindow& w, CSpaceView* cspace) {
    ScenarioDocument* doc = w.document();
    CSpaceView* cs = cspace;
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
}

// Where the docks go: the robot panel tabbed with the plots; on a short screen the C-space view tabbed with
// the parameters.
void arrangeDocks(MainWindow& w, SerialPanel* robotDock, QDockWidget* dock) {
    // The robot panel shares the plots' place as a tab (its bars with HALT and Send never scroll away).
    if (auto* plots = w.findChild<QDockWidget*>(QStringLiteral("plotsDock"))) {
        w.tabifyDockWidget(plots, robotDock);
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
}

// The robot panel follows the plan history and draws its approach and pose in the workspace; Teach sets a
// pose; RAPL-3 export; the playback timed as the robot would move.
void wireRobot(MainWindow& w, SerialPanel* rp) {
    ScenarioDocument* doc = w.document();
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
}

}  // namespace

QString applyRobotLimits(ScenarioDocument& doc, const robot::RobotProfile& profile) {
    Scenario s = doc.scenario();
    const QString name = QString::fromStdString(profile.name);
    if (const std::string why = robot::applyProfileLimits(profile, s.arm); !why.empty())
        return QObject::tr("The joint limits of %1 do not fit this arm: %2")
            .arg(name, QString::fromStdString(why));
    QStringList ranges;
    for (const Link& l : s.arm.links()) {
        if (l.limits) {
            ranges << QObject::tr("%1 %2…%3°")
                          .arg(QString::fromStdString(l.name), degrees(l.limits->lo), degrees(l.limits->hi));
        }
    }
    if (ranges.isEmpty())
        return QObject::tr("%1 drives none of this arm's links: no limits to apply").arg(name);
    QString text;
    bool same = true;
    for (int k = 0; k < s.dof(); ++k)
        same = same && s.arm.link(k).limits == doc.scenario().arm.link(k).limits;
    if (same) {
        text = QObject::tr("Already within the joint limits of %1: %2")
                   .arg(name, ranges.join(QStringLiteral(", ")));
    } else if (doc.edit(s, QObject::tr("Apply the joint limits of %1").arg(name))) {
        text = QObject::tr("Joint limits of %1: %2").arg(name, ranges.join(QStringLiteral(", ")));
    } else {
        return doc.lastError();
    }
    if (const auto issue = validateScenario(s))
        text += QObject::tr(" — %1: move it inside the limits").arg(QString::fromStdString(issue->text()));
    return text;
}

StudioPanels attachStudioPanels(MainWindow& w) {
    StudioPanels p;
    auto* dock = new QDockWidget(QObject::tr("C-space"), &w);
    dock->setObjectName(QStringLiteral("cspaceDock"));
    p.cspace = new CSpaceView(dock);
    dock->setWidget(p.cspace);
    w.addPanel(dock, Qt::RightDockWidgetArea);
    wireCSpace(w, p.cspace);

    // The robot panel: it always sends the path of the scenario on screen.
    p.robot = new SerialPanel(&w);
    p.robot->setObjectName(QStringLiteral("robotDock"));
    w.addPanel(p.robot, Qt::BottomDockWidgetArea);
    arrangeDocks(w, p.robot, dock);
    wireRobot(w, p.robot);
    addLimitActions(w, p.robot);
    p.tuner = new StudioTuner(w, p.cspace);
    w.setAutoTuneAction(p.tuner->action());  // the Result box offers it when a plan fails
    return p;
}

}  // namespace hppm::ui
