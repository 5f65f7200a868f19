#include "hppm/ui/MainWindow.h"

#include <qcustomplot.h>

#include <Eigen/Core>
#include <QActionGroup>
#include <QApplication>
#include <QCheckBox>
#include <QClipboard>
#include <QCloseEvent>
#include <QComboBox>
#include <QDockWidget>
#include <QDragEnterEvent>
#include <QElapsedTimer>
#include <QFileDialog>
#include <QFileInfo>
#include <QGroupBox>
#include <QLabel>
#include <QMenuBar>
#include <QMessageBox>
#include <QMimeData>
#include <QPushButton>
#include <QRegularExpression>
#include <QScreen>
#include <QScrollArea>
#include <QSettings>
#include <QSlider>
#include <QStatusBar>
#include <QTextBrowser>
#include <QTextDocumentFragment>
#include <QTimer>
#include <QToolBar>
#include <QUndoStack>
#include <QVBoxLayout>
#include <cmath>

#include "hppm/io/Builtins.h"
#include "hppm/io/PathCsv.h"
#include "hppm/io/Save.h"
#include "hppm/ui/Animation.h"
#include "hppm/ui/ParameterPanel.h"
#include "hppm/ui/PictureSave.h"
#include "hppm/ui/PlanController.h"
#include "hppm/ui/PlanExplain.h"
#include "hppm/ui/PlanHistory.h"
#include "hppm/ui/PlotPanel.h"
#include "hppm/ui/PropertyPanel.h"
#include "hppm/ui/ResultText.h"
#include "hppm/ui/ScenarioDocument.h"
#include "hppm/ui/WorkspaceView.h"
#include "hppm/ui/widgets/WheelGuard.h"

namespace hppm::ui {

namespace {
// A widget in a frameless scroll area that scrolls vertically (long docks on short screens).
QScrollArea* scrolled(QWidget* inner, QWidget* parent) {
    auto* scroll = new QScrollArea(parent);
    scroll->setWidget(inner);
    scroll->setWidgetResizable(true);
    scroll->setFrameShape(QFrame::NoFrame);
    scroll->setHorizontalScrollBarPolicy(Qt::ScrollBarAlwaysOff);
    return scroll;
}
}  // namespace

bool MainWindow::geometryFits(const QRect& g, const QRect& available) {
    // The frame is not part of g: allow a few pixels on the sides and bottom, none at the top (the title bar
    // must stay reachable).
    const QRect room = available.adjusted(-10, 0, 10, 10);
    return g.isValid() && g.width() <= available.width() && g.height() <= available.height() &&
           room.contains(g);
}

QRect MainWindow::defaultGeometry(const QRect& available) {
    const QSize size(std::min(1600, available.width() * 9 / 10), std::min(1000, available.height() * 9 / 10));
    QRect g(QPoint(0, 0), size);
    g.moveCenter(available.center());
    return g;
}

void MainWindow::applyGeometry(const QByteArray& saved) {
    const QScreen* sc = screen() ? screen() : QGuiApplication::primaryScreen();
    const QRect avail = sc ? sc->availableGeometry() : QRect(0, 0, 1400, 900);
    if (!saved.isEmpty() && restoreGeometry(saved)) {
        // Saved on a larger screen (or another monitor): not restored, the default below fits.
        if (isMaximized() || geometryFits(geometry(), avail)) return;
        setWindowState(windowState() & ~(Qt::WindowMaximized | Qt::WindowFullScreen));
    }
    if (!m_useSettings) {  // tests and headless runs: the fixed size they always had
        resize(1400, 900);
        return;
    }
    const QRect g = defaultGeometry(avail);
    resize(g.size());
    move(g.topLeft());
    // A laptop screen: use all of it.
    if (avail.width() < 1400 || avail.height() < 900) setWindowState(windowState() | Qt::WindowMaximized);
}

QIcon MainWindow::icon(QStyle::StandardPixmap which) const {
    return style()->standardIcon(which, nullptr, this);
}

void MainWindow::forgetResults() {
    // A new scenario: the last verified path belonged to the old one.
    m_history->reset();
    m_plan->resetHistory();
    m_workspace->clearResult();
    m_plots->clear();
    m_plotted = {};
    m_anim->setFrameCount(0);
    m_autoTuneButton->setVisible(false);
    m_resultLabel->setText(tr("Planning…"));
    m_firstPlanShown = false;
}

MainWindow::MainWindow(QWidget* parent, bool useSettings)
    : QMainWindow(parent),
      m_doc(new ScenarioDocument(this)),
      m_plan(new PlanController(this)),
      m_anim(new Animation(this)),
      m_workspace(new WorkspaceView(m_doc, this)),
      m_useSettings(useSettings),
      m_history(new PlanHistory(this)) {
    setCentralWidget(m_workspace);
    setAcceptDrops(true);
    // Scrolling a dock never changes the value under the pointer (only a field the user focused).
    setWheelPolicy(this, WheelPolicy::FocusOnly);
    setDockOptions(QMainWindow::AnimatedDocks | QMainWindow::AllowTabbedDocks);
    buildDocks();
    buildActions();

    m_statusResult = new QLabel(this);
    m_statusCollision = new QLabel(this);
    m_statusCollision->setStyleSheet(QStringLiteral("color: rgb(200,0,0); font-weight: bold"));
    m_statusCursor = new QLabel(this);
    m_statusCursor->setMinimumWidth(150);
    statusBar()->addWidget(m_statusResult, 1);
    statusBar()->addPermanentWidget(m_statusCollision);
    statusBar()->addPermanentWidget(m_statusCursor);

    connect(m_doc, &ScenarioDocument::replaced, this, &MainWindow::forgetResults);
    m_holdTimer = new QTimer(this);
    m_holdTimer->setSingleShot(true);
    m_holdTimer->setInterval(kWorkspaceHoldMs);
    connect(m_holdTimer, &QTimer::timeout, this, [this] { holdWorkspace(false); });
    m_plotsTimer = new QTimer(this);
    m_plotsTimer->setSingleShot(true);
    connect(m_plotsTimer, &QTimer::timeout, this, [this] {
        m_plotsClock.invalidate();
        finishShow(m_history->requestId());
    });
    connect(m_doc, &ScenarioDocument::changed, this, &MainWindow::requestPlan);
    connect(m_doc, &ScenarioDocument::titleChanged, this, &MainWindow::updateTitle);
    connect(m_plan, &PlanController::planFinished, this, &MainWindow::onPlanFinished);
    connect(m_plan, &PlanController::planStarted, this, [this] { m_statusResult->setText(tr("Planning…")); });
    connect(m_anim, &Animation::frameChanged, this, &MainWindow::onFrame);
    connect(m_plots, &PlotPanel::frameRequested, m_anim, &Animation::setFrame);
    connect(m_workspace, &WorkspaceView::selectionChanged, m_props, &PropertyPanel::setObstacle);
    connect(m_workspace, &WorkspaceView::propertiesRequested, this, [this](int obstacle) {
        if (obstacle >= 0) m_props->setObstacle(obstacle);
        if (auto* dock = findChild<QDockWidget*>(QStringLiteral("propertiesDock"))) {
            dock->show();
            dock->raise();
        }
    });
    connect(m_workspace, &WorkspaceView::collisionMessage, m_statusCollision, &QLabel::setText);
    connect(m_workspace, &WorkspaceView::cursorMoved, this, [this](double x, double y) {
        m_statusCursor->setText(QStringLiteral("x %1  y %2").arg(x, 0, 'f', 3).arg(y, 0, 'f', 3));
    });

    QByteArray geometry;
    if (m_useSettings) {
        QSettings st;
        m_recent = st.value(QStringLiteral("recentFiles")).toStringList();
        m_lastDir = st.value(QStringLiteral("lastDir")).toString();
        geometry = st.value(QStringLiteral("geometry")).toByteArray();
        restoreState(st.value(QStringLiteral("windowState")).toByteArray());
    }
    rebuildRecentMenu();
    applyGeometry(geometry);
    m_doc->load(QStringLiteral("case1"));
    m_workspace->fitToView();
    updateTitle();
}

MainWindow::~MainWindow() {
    // The document is a child and outlives this body: none of its signals may reach a half-destroyed window.
    disconnect(m_doc, nullptr, this, nullptr);
    m_plan->cancel();
    m_plan->waitForIdle();
}

void MainWindow::buildDocks() {
    m_params = new ParameterPanel(m_doc, this);
    connect(m_params, &ParameterPanel::sliderDragged, this, &MainWindow::setInteractive);
    auto* side = new QWidget(this);
    auto* sideLay = new QVBoxLayout(side);
    sideLay->setContentsMargins(0, 0, 0, 0);
    sideLay->addWidget(buildResultBox(side));
    sideLay->addWidget(m_params, 1);
    auto* paramDock = new QDockWidget(tr("Parameters"), this);
    paramDock->setObjectName(QStringLiteral("parametersDock"));
    paramDock->setWidget(scrolled(side, this));
    paramDock->widget()->setMinimumWidth(340);
    addDockWidget(Qt::RightDockWidgetArea, paramDock);

    m_props = new PropertyPanel(m_doc, this);
    auto* propDock = new QDockWidget(tr("Properties"), this);
    propDock->setObjectName(QStringLiteral("propertiesDock"));
    propDock->setWidget(scrolled(m_props, this));
    addDockWidget(Qt::RightDockWidgetArea, propDock);
    tabifyDockWidget(paramDock, propDock);
    paramDock->raise();

    m_plots = new PlotPanel(this);
    auto* plotDock = new QDockWidget(tr("Plots"), this);
    plotDock->setObjectName(QStringLiteral("plotsDock"));
    plotDock->setWidget(m_plots);
    addDockWidget(Qt::BottomDockWidgetArea, plotDock);
    // The right column runs from the toolbar down to the animation bar; the bottom docks (plots, robot) sit
    // under the workspace only. Both columns then share the height, and the window fits a 720-px screen.
    setCorner(Qt::TopRightCorner, Qt::RightDockWidgetArea);
    setCorner(Qt::BottomRightCorner, Qt::RightDockWidgetArea);
    resizeDocks({plotDock}, {230}, Qt::Vertical);
    resizeDocks({paramDock}, {380}, Qt::Horizontal);
}

QWidget* MainWindow::buildResultBox(QWidget* parent) {
    auto* resultBox = new QGroupBox(tr("Result"), parent);
    auto* rl = new QVBoxLayout(resultBox);
    // A fixed height (the longest summary: a failure with its advice), scrolled if a text is longer: the
    // controls below never move when a result comes.
    m_resultLabel = new QTextBrowser(resultBox);
    m_resultLabel->setObjectName(QStringLiteral("resultText"));
    m_resultLabel->setFrameShape(QFrame::NoFrame);
    m_resultLabel->viewport()->setAutoFillBackground(false);
    m_resultLabel->setHorizontalScrollBarPolicy(Qt::ScrollBarAlwaysOff);
    m_resultLabel->setOpenLinks(false);
    m_resultLabel->setMinimumWidth(280);
    m_resultLabel->setFixedHeight(9 * fontMetrics().lineSpacing() + 8);
    m_resultLabel->setText(tr("Planning…"));
    rl->addWidget(m_resultLabel);
    m_autoTuneButton = new QPushButton(tr("Auto-tune"), resultBox);
    m_autoTuneButton->setObjectName(QStringLiteral("resultAutoTune"));
    m_autoTuneButton->setToolTip(
        tr("Search repulsion values and aux rows that make this scene plan (Plan > "
           "Auto-tune)"));
    QSizePolicy keep = m_autoTuneButton->sizePolicy();
    keep.setRetainSizeWhenHidden(true);  // its row stays when it is hidden
    m_autoTuneButton->setSizePolicy(keep);
    m_autoTuneButton->setVisible(false);
    connect(m_autoTuneButton, &QPushButton::clicked, this, [this] {
        if (m_autoTuneAction && m_autoTuneAction->isEnabled()) m_autoTuneAction->trigger();
    });
    rl->addWidget(m_autoTuneButton, 0, Qt::AlignLeft);
    return resultBox;
}

void MainWindow::setAutoTuneAction(QAction* a) {
    if (m_autoTuneAction) disconnect(m_autoTuneAction, nullptr, m_autoTuneButton, nullptr);
    m_autoTuneAction = a;
    if (a) {
        // Disabled while a tune runs (or when the scene cannot be tuned): the button follows the action.
        m_autoTuneButton->setEnabled(a->isEnabled());
        connect(a, &QAction::changed, m_autoTuneButton,
                [this, a] { m_autoTuneButton->setEnabled(a->isEnabled()); });
    }
    m_autoTuneButton->setVisible(a && m_history->failedAttempt());
}

void MainWindow::addPanel(QDockWidget* dock, Qt::DockWidgetArea area) {
    if (dock->objectName().isEmpty()) dock->setObjectName(dock->windowTitle());
    addDockWidget(area, dock);
    m_viewMenu->addAction(dock->toggleViewAction());
}

void MainWindow::holdWorkspace(bool hold) {
    // An edit's plan usually arrives within a few ms: the workspace then paints once, with the new scene and
    // its new path, instead of once with the old path and again. kWorkspaceHoldMs bounds the wait (a slow
    // plan still shows the edit right away).
    if (hold == m_workspaceHeld) return;
    m_workspaceHeld = hold;
    m_workspace->setUpdatesEnabled(!hold);
    if (hold) {
        m_holdTimer->start();
    } else {
        m_holdTimer->stop();
    }
}

void MainWindow::requestPlan() {
    holdWorkspace(true);
    m_previewed = m_interactive;
    m_plan->request(m_doc->scenario(), overrides(), m_interactive ? PlanMode::Interactive : PlanMode::Full);
}

void MainWindow::setInteractive(bool on) {
    if (on == m_interactive) return;
    m_interactive = on;
    if (!on && m_previewed) requestPlan();  // the full run of the scenario the drag left
}

void MainWindow::onPlanFinished(const hppm::PlanResult& r, quint64 id) {
    // The path and the workspace first (what "drawn" means in the latency figures); the plots, the labels and
    // the docks that listen to pathDrawn (the C-space grid) follow in a later event-loop turn.
    QElapsedTimer drawClock;
    drawClock.start();
    m_linkNames.clear();
    for (const Link& l : m_doc->scenario().arm.links()) m_linkNames.push_back(l.name);
    m_deferPlots = true;  // the plots' cursor moves with their data in finishShow
    m_history->add(r, id, m_doc->scenario().dof());
    drawPath();
    m_deferPlots = false;
    holdWorkspace(false);
    const qint64 paintStart = drawClock.nsecsElapsed();
    m_workspace->repaint();  // draw now, so the latency below is request -> result on screen
    m_timings.paintMs = static_cast<double>(drawClock.nsecsElapsed() - paintStart) * 1e-6;
    m_timings.request = id;
    m_timings.latencyMs = m_plan->msSinceRequest(id);
    m_firstPlanShown = true;
    m_timings.drawMs = static_cast<double>(drawClock.nsecsElapsed()) * 1e-6;
    // Queued before pathDrawn's listeners queue their own work: the plots come first.
    QMetaObject::invokeMethod(
        this, [this, id] { finishShow(id); }, Qt::QueuedConnection);
    emit pathDrawn(id, m_timings.latencyMs);
}

void MainWindow::drawPath() {
    const PlanHistory& h = *m_history;
    const PlanResult* verified = h.lastVerified();
    bool framed = false;  // showPlayablePath shows the current frame (timePlayback): once is enough
    if (const PlanResult* failed = h.failedAttempt()) {
        // The failed attempt is drawn, dashed, next to the last verified path (a ghost), which the animation
        // and the exports keep using. Nothing to keep: the attempt alone, not playable.
        m_workspace->setFailedAttempt(*failed);
        if (verified) {
            m_workspace->setResultStale(true);
            if (!m_workspace->hasResult()) {
                showPlayablePath(*verified);
                framed = true;
            }
        } else {
            m_workspace->clearResult();
            m_workspace->setFailedAttempt(*failed);
            m_anim->setFrameCount(0);
        }
    } else {
        m_workspace->clearFailedAttempt();
        m_workspace->setResultStale(false);
        showPlayablePath(*verified);
        framed = true;
    }
    if (!framed) onFrame(m_anim->frame());
}

void MainWindow::updatePlots() {
    const PlanHistory& h = *m_history;
    // Their data only when what they show changed (a new verified path or failed attempt, a link's name).
    const PlottedKey now{h.verifiedRevision(), h.failedRevision(), m_linkNames, true};
    if (!(m_plotted == now)) {
        m_plots->setResults(h.lastVerified(), h.stale() || h.failedAttempt(), h.failedAttempt(), m_linkNames);
        m_plotted = now;
    }
    if (m_plots->cursorFrame() != m_anim->frame()) m_plots->setCursorFrame(m_anim->frame());
}

void MainWindow::finishShow(quint64 id) {
    // A newer result was drawn meanwhile: it finishes.
    if (id != m_history->requestId() || !m_history->hasResult()) return;
    // During a drag the plots follow at most every kDragPlotsMs: the path in the workspace keeps the pace.
    if (m_interactive && m_plotsClock.isValid() && m_plotsClock.elapsed() < kDragPlotsMs) {
        if (!m_plotsTimer->isActive())
            m_plotsTimer->start(static_cast<int>(kDragPlotsMs - m_plotsClock.elapsed()));
        return;
    }
    m_plotsTimer->stop();
    m_plotsClock.start();
    QElapsedTimer clock;
    clock.start();
    const PlanResult& r = m_history->latest();
    updatePlots();
    const PlanExplanation e = explainPlan(plannedScenario(), r);
    // A drag's preview that stopped early is no failure: the release plans in full.
    const bool preview =
        !r.ok() && m_plan->lastMode() == PlanMode::Interactive && m_plan->lastEarlyStop() != EarlyStop::None;
    m_statusResult->setText(r.ok() ? QStringLiteral("%1: %2").arg(QString::fromLatin1(statusName(r.status)),
                                                                  QString::fromStdString(r.reason))
                            : preview ? tr("Preview stopped early; release the slider to plan in full")
                                      : e.what);
    m_resultLabel->setText(resultSummary());
    m_autoTuneButton->setVisible(m_autoTuneAction && e.offerAutoTune && !preview);
    m_timings.finishMs = static_cast<double>(clock.nsecsElapsed()) * 1e-6;
    emit planShown(id, m_timings.latencyMs);
}

void MainWindow::showPlayablePath(const hppm::PlanResult& r) {
    m_workspace->setResult(r);
    const int n = static_cast<int>(r.path.size());
    m_anim->setFrameCount(n);
    m_anim->setFrame(n - 1);
    timePlayback();
}

void MainWindow::setRowTimer(RowTimer timer, const QString& what) {
    m_rowTimer = std::move(timer);
    m_rowTimerWhat = what;
    retimePlayback();
}

void MainWindow::retimePlayback() {
    m_plots->setRowTimer(m_rowTimer);  // re-times the seconds axis when it is shown
    timePlayback();
}

void MainWindow::timePlayback() {
    const PlanResult* played = m_history->lastVerified();
    const bool fits = played && static_cast<int>(played->path.size()) == m_anim->frameCount();
    m_anim->setRowTimes(m_rowTimer && fits ? m_rowTimer(played->path) : std::vector<double>{});
    if (m_speedBox) {
        m_speedBox->setToolTip(
            m_anim->isRealTime()
                ? tr("Playback speed: 1× is the robot's own time (%1), %2 s for this path")
                      .arg(m_rowTimerWhat)
                      .arg(m_anim->timeAt(m_anim->frameCount() - 1), 0, 'f', 1)
                : tr("Playback speed: 1× is one path row per frame (60 rows/s)%1")
                      .arg(m_rowTimer ? tr("; the robot profile cannot time this path") : QString()));
    }
    onFrame(m_anim->frame());
}

void MainWindow::onFrame(int f) {
    m_workspace->setFrame(f);
    if (!m_deferPlots) m_plots->setCursorFrame(f);
    {
        const QSignalBlocker b(m_timeline);
        m_timeline->setValue(f);
    }
    const int last = std::max(0, m_anim->frameCount() - 1);
    m_frameLabel->setText(m_anim->isRealTime() ? QStringLiteral(" %1 / %2 · %3 / %4 s ")
                                                     .arg(f)
                                                     .arg(last)
                                                     .arg(m_anim->timeAt(f), 0, 'f', 1)
                                                     .arg(m_anim->timeAt(last), 0, 'f', 1)
                                               : QStringLiteral(" %1 / %2 ").arg(f).arg(last));
}

QString MainWindow::resultSummary() const {
    ResultContext c;
    if (m_firstPlanShown) c.latencyMs = m_timings.latencyMs;
    if (m_plan->lastEarlyStop() != EarlyStop::None && m_plan->lastMode() == PlanMode::Interactive)
        c.previewStop = QString::fromLatin1(earlyStopName(m_plan->lastEarlyStop()));
    return resultSummaryHtml(plannedScenario(), *m_history, c);
}

Scenario MainWindow::plannedScenario() const {
    Scenario s = m_doc->scenario();
    s.planner = applied(s.planner, overrides());
    return s;
}

PlanOverrides MainWindow::overrides() const {
    PlanOverrides o;
    if (m_paperMode && m_paperMode->isChecked()) setPaperMode(o);
    return o;
}

const hppm::PlanResult* MainWindow::lastVerified() const {
    return m_history->lastVerified();
}

const hppm::PlanResult& MainWindow::lastResult() const {
    return m_history->latest();
}

quint64 MainWindow::shownRequest() const {
    return m_history->requestId();
}

}  // namespace hppm::ui
