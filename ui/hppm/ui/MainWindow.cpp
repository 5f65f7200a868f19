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
#include <QTextDocumentFragment>
#include <QTimer>
#include <QToolBar>
#include <QUndoStack>
#include <QVBoxLayout>
#include <cmath>

#include "hppm/geometry/Validity.h"
#include "hppm/io/Builtins.h"
#include "hppm/io/PathCsv.h"
#include "hppm/io/Save.h"
#include "hppm/ui/Animation.h"
#include "hppm/ui/ParameterPanel.h"
#include "hppm/ui/PictureSave.h"
#include "hppm/ui/PlanController.h"
#include "hppm/ui/PlanExplain.h"
#include "hppm/ui/PlotPanel.h"
#include "hppm/ui/PropertyPanel.h"
#include "hppm/ui/ScenarioDocument.h"
#include "hppm/ui/WorkspaceView.h"

namespace hppm::ui {

namespace {
constexpr int kMaxRecent = 8;

QString suffixOf(const QString& path) {
    return QFileInfo(path).suffix().toLower();
}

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
    m_verified.reset();
    m_plan->resetHistory();
    m_hasResult = false;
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
      m_useSettings(useSettings) {
    setCentralWidget(m_workspace);
    setAcceptDrops(true);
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
        finishShow(m_shownRequest);
    });
    connect(m_doc, &ScenarioDocument::changed, this, &MainWindow::requestPlan);
    connect(m_doc, &ScenarioDocument::titleChanged, this, &MainWindow::updateTitle);
    connect(m_plan, &PlanController::planFinished, this, &MainWindow::onPlanFinished);
    connect(m_plan, &PlanController::planStarted, this, [this] { m_statusResult->setText(tr("Planning…")); });
    connect(m_anim, &Animation::frameChanged, this, &MainWindow::onFrame);
    connect(m_plots, &PlotPanel::frameRequested, m_anim, &Animation::setFrame);
    connect(m_workspace, &WorkspaceView::selectionChanged, m_props, &PropertyPanel::setObstacle);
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
    m_resultLabel = new QLabel(tr("Planning…"), resultBox);
    m_resultLabel->setWordWrap(true);
    m_resultLabel->setTextInteractionFlags(Qt::TextSelectableByMouse);
    m_resultLabel->setMinimumWidth(280);
    rl->addWidget(m_resultLabel);
    m_autoTuneButton = new QPushButton(tr("Auto-tune"), resultBox);
    m_autoTuneButton->setObjectName(QStringLiteral("resultAutoTune"));
    m_autoTuneButton->setToolTip(
        tr("Search repulsion values and aux rows that make this scene plan (Plan > "
           "Auto-tune)"));
    m_autoTuneButton->setVisible(false);
    connect(m_autoTuneButton, &QPushButton::clicked, this, [this] {
        if (m_autoTuneAction && m_autoTuneAction->isEnabled()) m_autoTuneAction->trigger();
    });
    rl->addWidget(m_autoTuneButton, 0, Qt::AlignLeft);
    return resultBox;
}

void MainWindow::buildActions() {
    auto* file = menuBar()->addMenu(tr("&File"));
    auto* edit = menuBar()->addMenu(tr("&Edit"));
    auto* planMenu = menuBar()->addMenu(tr("&Plan"));
    planMenu->setObjectName(QStringLiteral("planMenu"));
    m_viewMenu = menuBar()->addMenu(tr("&View"));
    auto* play = menuBar()->addMenu(tr("&Play"));
    auto* tb = addToolBar(tr("Main"));
    tb->setObjectName(QStringLiteral("mainToolBar"));
    tb->setToolButtonStyle(Qt::ToolButtonTextBesideIcon);
    tb->setIconSize(QSize(16, 16));
    buildFileMenu(file, tb);
    buildEditMenu(edit, tb);
    buildTools(tb);
    buildViewMenu(tb);
    buildPlanMenu(planMenu);
    buildAnimationBar(play);
    buildHelpMenu();
}

void MainWindow::buildFileMenu(QMenu* file, QToolBar* tb) {
    QAction* aNew = file->addAction(icon(QStyle::SP_FileIcon), tr("&New"), this, [this] {
        if (!maybeDiscard()) return;
        Scenario s;
        s.name = "untitled";
        s.arm = Arm(Vec2::Zero(), {Link{"L1", 1.5, -1}, Link{"L2", 1.0, 0}, Link{"L3", 0.5, 1}});
        s.start = Vec::Zero(3);
        s.goal = Vec::Constant(3, M_PI / 2);
        s.planner.pointsPerLink = {5, 5, 5};
        m_workspace->setSelectedObstacle(-1);
        m_doc->reset(s, QString());
        forgetResults();
        m_workspace->fitToView();
    });
    aNew->setShortcut(QKeySequence::New);
    QAction* aOpen = file->addAction(icon(QStyle::SP_DialogOpenButton), tr("&Open…"), this, [this] {
        if (!maybeDiscard()) return;
        const QString f = QFileDialog::getOpenFileName(this, tr("Open scenario"), m_lastDir,
                                                       tr("Scenarios (*.json);;All files (*)"));
        if (!f.isEmpty()) openFile(f);
    });
    aOpen->setShortcut(QKeySequence::Open);
    auto* examples = file->addMenu(tr("E&xamples"));
    for (const QString& n : io::builtinScenarioNames()) {
        examples->addAction(n, this, [this, n] {
            if (maybeDiscard()) openFile(n);
        });
    }
    m_recentMenu = file->addMenu(tr("Open &Recent"));
    file->addSeparator();
    QAction* aSave =
        file->addAction(icon(QStyle::SP_DialogSaveButton), tr("&Save"), this, [this] { saveFile(false); });
    aSave->setShortcut(QKeySequence::Save);
    QAction* aSaveAs = file->addAction(tr("Save &As…"), this, [this] { saveFile(true); });
    // QKeySequence::SaveAs is empty on some desktops: the usual chord, always.
    aSaveAs->setShortcut(QKeySequence(Qt::CTRL | Qt::SHIFT | Qt::Key_S));
    auto* exp = file->addMenu(tr("&Export"));
    exp->setObjectName(QStringLiteral("exportMenu"));
    m_exportMenu = exp;
    exp->addAction(tr("Workspace as PNG/PDF/SVG…"), this, [this] { exportDialog(0); });
    exp->addAction(tr("Current plot as PNG/PDF/SVG…"), this, [this] { exportDialog(1); });
    exp->addAction(tr("Path as CSV…"), this, [this] { exportDialog(2); });
    file->addSeparator();
    QAction* aQuit = file->addAction(tr("&Quit"), this, &QWidget::close);
    aQuit->setShortcut(QKeySequence::Quit);
    tb->addAction(aNew);
    tb->addAction(aOpen);
    tb->addAction(aSave);
}

void MainWindow::buildEditMenu(QMenu* edit, QToolBar* tb) {
    QAction* aUndo = m_doc->undoStack()->createUndoAction(this, tr("&Undo"));
    aUndo->setShortcut(QKeySequence::Undo);
    QAction* aRedo = m_doc->undoStack()->createRedoAction(this, tr("&Redo"));
    aRedo->setShortcut(QKeySequence::Redo);
    edit->addAction(aUndo);
    edit->addAction(aRedo);
    // The toolbar's Undo/Redo keep a short fixed text (the toolbar never shifts); the tooltip says what.
    tb->addSeparator();
    tb->addAction(stableUndoAction(aUndo, icon(QStyle::SP_ArrowBack), tr("Undo")));
    tb->addAction(stableUndoAction(aRedo, icon(QStyle::SP_ArrowForward), tr("Redo")));
    edit->addSeparator();
    QAction* aDup = edit->addAction(tr("&Duplicate obstacle"), this, [this] {
        if (m_doc->duplicateObstacle(m_workspace->selectedObstacle())) {
            m_workspace->setSelectedObstacle(static_cast<int>(m_doc->scenario().obstacles.size()) - 1);
        }
    });
    aDup->setShortcut(QKeySequence(Qt::CTRL | Qt::Key_D));
    QAction* aDel = edit->addAction(tr("De&lete obstacle"), this, [this] {
        const int i = m_workspace->selectedObstacle();
        m_workspace->setSelectedObstacle(-1);
        m_doc->removeObstacle(i);
    });
    aDel->setShortcut(QKeySequence::Delete);
    aDel->setShortcutContext(Qt::WidgetWithChildrenShortcut);  // not while typing in a spin box
    m_workspace->addAction(aDel);
    edit->addSeparator();
    edit->addAction(tr("Add &via pose at the current frame"), this, [this] {
        Scenario s = m_doc->scenario();
        const PlanResult& r = m_workspace->result();
        const int f = m_workspace->frame();
        if (f < 0 || f >= static_cast<int>(r.path.size()) || r.path[static_cast<size_t>(f)].size() != s.dof())
            return;
        s.via.push_back(r.path[static_cast<size_t>(f)]);
        m_doc->edit(s, tr("Add via pose"));
    });
    edit->addAction(tr("Remove all via poses"), this, [this] {
        Scenario s = m_doc->scenario();
        if (s.via.empty()) return;
        s.via.clear();
        m_doc->edit(s, tr("Remove via poses"));
    });
    edit->addSeparator();
    edit->addAction(tr("&Copy result summary"), this, [this] {
        QApplication::clipboard()->setText(QTextDocumentFragment::fromHtml(resultSummary()).toPlainText());
    });
}

QAction* MainWindow::stableUndoAction(QAction* stackAction, const QIcon& ic, const QString& shortText) {
    auto* a = new QAction(ic, shortText, this);
    a->setObjectName(shortText == tr("Undo") ? QStringLiteral("toolbarUndo") : QStringLiteral("toolbarRedo"));
    auto sync = [a, stackAction] {
        a->setEnabled(stackAction->isEnabled());
        // The stack's text ("Undo Repulsion of C1") without the menu's mnemonic.
        a->setToolTip(stackAction->text().remove(QLatin1Char('&')));
    };
    connect(stackAction, &QAction::changed, a, sync);
    connect(a, &QAction::triggered, stackAction, &QAction::trigger);
    sync();
    return a;
}

void MainWindow::buildTools(QToolBar* tb) {
    auto* tools = new QActionGroup(this);
    QAction* tSel = tools->addAction(tr("Select / move"));
    QAction* tCircle = tools->addAction(tr("Add circle"));
    QAction* tSuper = tools->addAction(tr("Add superellipse"));
    for (QAction* a : tools->actions()) a->setCheckable(true);
    tSel->setChecked(true);
    tSel->setToolTip(
        tr("Drag obstacles to move them, handles to resize, joints to pose the arm; drag empty "
           "space to pan"));
    tCircle->setToolTip(tr("Drag from the centre outwards to add a circle"));
    tSuper->setToolTip(tr("Drag from the centre to a corner to add a superellipse"));
    connect(tSel, &QAction::triggered, this, [this] { m_workspace->setTool(WorkspaceView::Tool::Select); });
    connect(tCircle, &QAction::triggered, this,
            [this] { m_workspace->setTool(WorkspaceView::Tool::AddCircle); });
    connect(tSuper, &QAction::triggered, this,
            [this] { m_workspace->setTool(WorkspaceView::Tool::AddSuperellipse); });
    connect(m_workspace, &WorkspaceView::toolChanged, this, [tSel, tCircle, tSuper](WorkspaceView::Tool t) {
        (t == WorkspaceView::Tool::Select      ? tSel
         : t == WorkspaceView::Tool::AddCircle ? tCircle
                                               : tSuper)
            ->setChecked(true);
    });
    tb->addSeparator();
    tb->addActions(tools->actions());
}

void MainWindow::buildViewMenu(QToolBar* tb) {
    QAction* aFit = m_viewMenu->addAction(tr("&Fit to view"), m_workspace, &WorkspaceView::fitToView);
    aFit->setShortcut(QKeySequence(Qt::CTRL | Qt::Key_0));
    QAction* aSing = m_viewMenu->addAction(tr("&Singular points"));
    aSing->setCheckable(true);
    aSing->setChecked(true);
    connect(aSing, &QAction::toggled, m_workspace, &WorkspaceView::setShowSingularPoints);
    QAction* aTrail = m_viewMenu->addAction(tr("Ghost &trail"));
    aTrail->setCheckable(true);
    aTrail->setChecked(true);
    connect(aTrail, &QAction::toggled, m_workspace, &WorkspaceView::setShowTrail);
    QAction* aLegend = m_viewMenu->addAction(tr("&Legend"));
    aLegend->setObjectName(QStringLiteral("legendAction"));
    aLegend->setCheckable(true);
    aLegend->setChecked(true);
    aLegend->setShortcut(QKeySequence(Qt::CTRL | Qt::Key_L));
    aLegend->setToolTip(tr("Show or hide the workspace legend (drag it to move it to another corner)"));
    connect(aLegend, &QAction::toggled, m_workspace, &WorkspaceView::setShowLegend);
    m_viewMenu->addSeparator();
    for (QDockWidget* d : findChildren<QDockWidget*>()) m_viewMenu->addAction(d->toggleViewAction());
    tb->addSeparator();
    tb->addAction(aFit);
    tb->addAction(aSing);
    tb->addAction(aLegend);
}

void MainWindow::buildPlanMenu(QMenu* plan) {
    m_paperMode = plan->addAction(tr("&Paper mode (fixed radius)"));
    m_paperMode->setObjectName(QStringLiteral("paperModeAction"));
    m_paperMode->setCheckable(true);
    m_paperMode->setToolTip(tr(
        "Plan with the paper's fixed sphere radius (planner.sphere_radius) instead of the adaptive radius: "
        "Case 1 takes 146 spheres, Case 2 325. The scenario is not changed."));
    if (m_useSettings) m_paperMode->setChecked(QSettings().value(QStringLiteral("paperMode")).toBool());
    connect(m_paperMode, &QAction::toggled, this, [this](bool on) {
        if (m_useSettings) QSettings().setValue(QStringLiteral("paperMode"), on);
        requestPlan();
    });
    plan->addSeparator();
}

void MainWindow::buildAnimationBar(QMenu* play) {
    // Animation controls: always shown (not movable, not floatable, not hideable), above the status bar.
    auto* at = new QToolBar(tr("Animation"), this);
    at->setObjectName(QStringLiteral("animationToolBar"));
    at->setMovable(false);
    at->setFloatable(false);
    at->toggleViewAction()->setVisible(false);
    at->setToolButtonStyle(Qt::ToolButtonTextBesideIcon);
    at->setIconSize(QSize(16, 16));
    addToolBar(Qt::BottomToolBarArea, at);
    m_playAction =
        play->addAction(icon(QStyle::SP_MediaPlay), tr("Play / pause"), m_anim, &Animation::togglePlay);
    m_playAction->setShortcut(QKeySequence(Qt::Key_Space));
    QAction* aStop = play->addAction(icon(QStyle::SP_MediaStop), tr("Stop"), m_anim, &Animation::stop);
    QAction* aBack =
        play->addAction(icon(QStyle::SP_MediaSeekBackward), tr("Step back"), m_anim, &Animation::stepBack);
    aBack->setShortcut(QKeySequence(Qt::Key_Left));
    QAction* aFwd = play->addAction(icon(QStyle::SP_MediaSeekForward), tr("Step forward"), m_anim,
                                    &Animation::stepForward);
    aFwd->setShortcut(QKeySequence(Qt::Key_Right));
    QAction* aLoop = play->addAction(tr("Loop"));
    aLoop->setCheckable(true);
    connect(aLoop, &QAction::toggled, m_anim, &Animation::setLoop);
    // Space and the arrows drive the animation while the workspace or the plots have the focus; elsewhere
    // they keep their usual meaning (moving in a table, pressing a button, stepping a slider).
    for (QAction* a : {m_playAction, aBack, aFwd}) {
        a->setShortcutContext(Qt::WidgetWithChildrenShortcut);
        m_workspace->addAction(a);
        m_plots->addAction(a);
    }
    connect(m_anim, &Animation::playingChanged, this, [this](bool on) {
        m_playAction->setText(on ? tr("Pause") : tr("Play"));
        m_playAction->setIcon(icon(on ? QStyle::SP_MediaPause : QStyle::SP_MediaPlay));
    });
    m_playAction->setText(tr("Play"));
    at->addAction(aStop);
    at->addAction(aBack);
    at->addAction(m_playAction);
    at->addAction(aFwd);
    // The play button keeps its width between "Play" and "Pause".
    if (QWidget* b = at->widgetForAction(m_playAction)) {
        b->setMinimumWidth(b->fontMetrics().horizontalAdvance(tr("Pause")) + 40);
    }
    m_timeline = new QSlider(Qt::Horizontal, at);
    m_timeline->setMinimumWidth(240);
    m_timeline->setToolTip(tr("Timeline: drag to scrub along the path"));
    at->addWidget(m_timeline);
    m_frameLabel = new QLabel(QStringLiteral(" 0 / 0 "), at);
    // Wide enough for " 9999 / 9999 · 99.9 / 99.9 s ": the toolbar does not shift while playing.
    m_frameLabel->setMinimumWidth(
        m_frameLabel->fontMetrics().horizontalAdvance(QStringLiteral(" 9999 / 9999 · 99.9 / 99.9 s ")) + 8);
    at->addWidget(m_frameLabel);
    auto* speed = new QComboBox(at);
    speed->setObjectName(QStringLiteral("playbackSpeed"));
    m_speedBox = speed;
    const double speeds[] = {0.25, 0.5, 1, 2, 4, 8};
    for (double sp : speeds) speed->addItem(QStringLiteral("%1×").arg(sp), sp);
    speed->setCurrentIndex(2);
    speed->setToolTip(tr("Playback speed: 1× is one path row per frame (60 rows/s)"));
    connect(speed, &QComboBox::currentIndexChanged, this,
            [this, speed](int i) { m_anim->setSpeed(speed->itemData(i).toDouble()); });
    at->addWidget(speed);
    at->addAction(aLoop);
    connect(m_timeline, &QSlider::valueChanged, m_anim, &Animation::setFrame);
    connect(m_anim, &Animation::frameCountChanged, this,
            [this](int n) { m_timeline->setRange(0, std::max(0, n - 1)); });
}

void MainWindow::buildHelpMenu() {
    auto* help = menuBar()->addMenu(tr("&Help"));
    help->setObjectName(QStringLiteral("helpMenu"));
    QAction* keys = help->addAction(tr("&Keyboard shortcuts"), this, [this] {
        auto* box = new QMessageBox(QMessageBox::NoIcon, tr("Keyboard shortcuts"), shortcutsText(),
                                    QMessageBox::Close, this);
        box->setTextFormat(Qt::RichText);
        box->setAttribute(Qt::WA_DeleteOnClose);
        box->open();
    });
    keys->setShortcut(QKeySequence::HelpContents);
    help->addAction(tr("&About HPPM Studio"), this, [this] {
        auto* box = new QMessageBox(QMessageBox::Information, tr("About HPPM Studio"), aboutText(),
                                    QMessageBox::Close, this);
        box->setTextFormat(Qt::RichText);
        box->setAttribute(Qt::WA_DeleteOnClose);
        box->open();
    });
    help->addAction(tr("About &Qt"), qApp, &QApplication::aboutQt);
}

QString MainWindow::shortcutsText() const {
    QString t = QStringLiteral("<table>");
    for (const QAction* a : findChildren<QAction*>()) {
        if (a->shortcut().isEmpty() || a->text().isEmpty()) continue;
        t += QStringLiteral("<tr><td><b>%1</b></td><td>&nbsp;&nbsp;%2</td></tr>")
                 .arg(a->shortcut().toString(QKeySequence::NativeText).toHtmlEscaped(),
                      a->text().remove(QLatin1Char('&')).toHtmlEscaped());
    }
    t += QStringLiteral("</table><p>") +
         tr("Space and the arrow keys play and step the animation while the workspace or the plots have "
            "the focus. Drag the workspace legend to move it to another corner.") +
         QStringLiteral("</p>");
    return t;
}

QString MainWindow::aboutText() const {
    return tr("<b>HPPM Studio</b> %1<br>Collision-free path planning for planar arms by homotopy "
              "continuation (HPPM-PRA).<br><br>Qt %2 (built with %3)<br>Eigen %4.%5.%6")
        .arg(QApplication::applicationVersion().isEmpty() ? tr("(development build)")
                                                          : QApplication::applicationVersion(),
             QString::fromLatin1(qVersion()), QStringLiteral(QT_VERSION_STR))
        .arg(EIGEN_WORLD_VERSION)
        .arg(EIGEN_MAJOR_VERSION)
        .arg(EIGEN_MINOR_VERSION);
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
    m_autoTuneButton->setVisible(a && m_hasResult && !m_result.ok());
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
    PlanOverrides o;
    if (m_paperMode && m_paperMode->isChecked()) setPaperMode(o);
    m_plan->request(m_doc->scenario(), o, m_interactive ? PlanMode::Interactive : PlanMode::Full);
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
    m_deferPlots = true;  // the plots' cursor moves with their data in finishShow
    drawPath(r);
    m_deferPlots = false;
    holdWorkspace(false);
    const qint64 paintStart = drawClock.nsecsElapsed();
    m_workspace->repaint();  // draw now, so the latency below is request -> result on screen
    m_lastPaintMs = static_cast<double>(drawClock.nsecsElapsed() - paintStart) * 1e-6;
    m_shownRequest = id;
    m_shownLatencyMs = m_plan->msSinceRequest(id);
    m_firstPlanShown = true;
    m_lastDrawMs = static_cast<double>(drawClock.nsecsElapsed()) * 1e-6;
    // Queued before pathDrawn's listeners queue their own work: the plots come first.
    QMetaObject::invokeMethod(
        this, [this, id] { finishShow(id); }, Qt::QueuedConnection);
    emit pathDrawn(id, m_shownLatencyMs);
}

void MainWindow::drawPath(const hppm::PlanResult& r) {
    m_result = r;
    m_hasResult = true;
    m_linkNames.clear();
    for (const Link& l : m_doc->scenario().arm.links()) m_linkNames.push_back(l.name);
    // A kept path of another arm (a link added or removed since) cannot be drawn or exported.
    if (m_verified && !m_verified->path.empty() && m_verified->path.front().size() != m_doc->scenario().dof())
        m_verified.reset();
    bool framed = false;  // showPlayablePath shows the current frame (timePlayback): once is enough
    if (r.ok()) {
        m_verified = r;
        m_workspace->clearFailedAttempt();
        m_workspace->setResultStale(false);
        showPlayablePath(*m_verified);
        framed = true;
    } else {
        // The failed attempt is drawn, dashed, next to the last verified path (a ghost), which the animation
        // and the exports keep using. Nothing to keep: the attempt alone, not playable.
        m_workspace->setFailedAttempt(r);
        if (m_verified) {
            m_workspace->setResultStale(true);
            if (!m_workspace->hasResult()) {
                showPlayablePath(*m_verified);
                framed = true;
            }
        } else {
            m_workspace->clearResult();
            m_workspace->setFailedAttempt(r);
            m_anim->setFrameCount(0);
        }
    }
    if (!framed) onFrame(m_anim->frame());
}

bool MainWindow::PlottedKey::same(const PlanResult* shown, bool isStale, const PlanResult* failed,
                                  const std::vector<std::string>& linkNames) const {
    auto eq = [](const std::vector<Vec>& a, const PlanResult* r) {
        const std::vector<Vec> none;
        const std::vector<Vec>& b = r ? r->path : none;
        if (a.size() != b.size()) return false;
        for (size_t i = 0; i < a.size(); ++i)
            if (a[i].size() != b[i].size() || a[i] != b[i]) return false;
        return true;
    };
    return valid && stale == isStale && names == linkNames && hasShown == (shown != nullptr) &&
           hasFailed == (failed != nullptr) && eq(shownPath, shown) && eq(failedPath, failed);
}

void MainWindow::updatePlots() {
    const PlanResult* shown = m_verified ? &*m_verified : nullptr;
    const bool stale = !m_result.ok();
    const PlanResult* failed = m_result.ok() ? nullptr : &m_result;
    if (!m_plotted.same(shown, stale, failed, m_linkNames)) {  // their data only when a path changed
        m_plots->setResults(shown, stale, failed, m_linkNames);
        m_plotted = {true,
                     stale,
                     shown != nullptr,
                     failed != nullptr,
                     shown ? shown->path : std::vector<Vec>{},
                     failed ? failed->path : std::vector<Vec>{},
                     m_linkNames};
    }
    if (m_plots->cursorFrame() != m_anim->frame()) m_plots->setCursorFrame(m_anim->frame());
}

void MainWindow::finishShow(quint64 id) {
    if (id != m_shownRequest || !m_hasResult) return;  // a newer result was drawn meanwhile: it finishes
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
    const PlanResult& r = m_result;
    updatePlots();
    const PlanExplanation e = explainPlan(m_doc->scenario(), r);
    m_statusResult->setText(r.ok() ? QStringLiteral("%1: %2").arg(QString::fromLatin1(statusName(r.status)),
                                                                  QString::fromStdString(r.reason))
                                   : e.what);
    m_resultLabel->setText(resultSummary());
    m_autoTuneButton->setVisible(m_autoTuneAction && e.offerAutoTune);
    m_lastFinishMs = static_cast<double>(clock.nsecsElapsed()) * 1e-6;
    emit planShown(id, m_shownLatencyMs);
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
    const PlanResult* played = m_verified ? &*m_verified : nullptr;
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

QString MainWindow::failureSummary() const {
    const PlanResult& r = m_result;
    const PlanExplanation e = explainPlan(m_doc->scenario(), r);
    QString t = QStringLiteral("<b style='color:#b00000'>%1</b><br>").arg(tr("The plan failed"));
    t += e.what.toHtmlEscaped() + QStringLiteral("<br>");
    if (!e.next.isEmpty()) t += QStringLiteral("<b>%1</b> %2<br>").arg(tr("Next:"), e.next.toHtmlEscaped());
    t += m_verified ? tr("<i>Shown faded: the last verified path (it plays and exports); dashed: the failed "
                         "attempt.</i><br>")
                    : tr("<i>Dashed: the failed attempt (no verified path yet to play or export).</i><br>");
    t +=
        QStringLiteral("<span style='color:#707070'>%1: %2<br>")
            .arg(QString::fromLatin1(statusName(r.status)), QString::fromStdString(r.reason).toHtmlEscaped());
    t += tr("Spheres: %1 (rejected %2, guard %3) &nbsp; rows: %4 &nbsp; plan time: %5 ms</span>")
             .arg(r.totals.steps)
             .arg(r.totals.rejected)
             .arg(r.totals.guardRejections)
             .arg(r.path.size())
             .arg(r.seconds * 1e3, 0, 'f', 2);
    return t;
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
    if (!m_hasResult) return tr("No result yet.");
    if (!m_result.ok()) return failureSummary();
    const PlanResult& r = m_result;
    QString t;
    const bool ok = r.ok();
    t += QStringLiteral("<b style='color:%1'>%2</b><br>")
             .arg(ok ? QStringLiteral("#107010") : QStringLiteral("#b00000"),
                  QString::fromLatin1(statusName(r.status)).toHtmlEscaped());
    t += QString::fromStdString(r.reason).toHtmlEscaped() + QStringLiteral("<br>");
    t += tr("Spheres: %1 (rejected %2, guard %3)<br>")
             .arg(r.totals.steps)
             .arg(r.totals.rejected)
             .arg(r.totals.guardRejections);
    t += tr("λ = 1 crossings: %1 &nbsp; rows: %2<br>").arg(r.crossings).arg(r.path.size());
    // The first plan after opening also pays for the window's first layout and paint: not a re-plan figure.
    t += m_firstPlanShown ? tr("Plan time: %1 ms &nbsp; request → drawn: %2 ms<br>")
                                .arg(r.seconds * 1e3, 0, 'f', 2)
                                .arg(m_shownLatencyMs, 0, 'f', 1)
                          : tr("Plan time: %1 ms<br>").arg(r.seconds * 1e3, 0, 'f', 2);
    if (std::isfinite(r.verify.minClearance.clearance) && r.verify.minClearance.link >= 0) {
        t += tr("Min exact clearance: %1 at %2<br>")
                 .arg(r.verify.minClearance.clearance, 0, 'g', 4)
                 .arg(QString::fromStdString(m_doc->validity().describe(r.verify.minClearance))
                          .toHtmlEscaped());
    }
    // Before the verifier ran (row -1) there is no step to report.
    t += r.verify.maxJointStepRow < 0 ? tr("Max joint step: —")
                                      : tr("Max joint step: %1 rad (row %2)")
                                            .arg(r.verify.maxJointStep, 0, 'g', 4)
                                            .arg(r.verify.maxJointStepRow);
    return t;
}

void MainWindow::updateTitle() {
    setWindowTitle(QStringLiteral("%1[*] — HPPM Studio").arg(m_doc->displayName()));
    setWindowModified(m_doc->isModified());
}

bool MainWindow::maybeDiscard() {
    if (!m_confirmDiscard || !m_doc->isModified()) return true;
    const auto b = QMessageBox::question(this, tr("Unsaved changes"),
                                         tr("%1 has unsaved changes. Save them?").arg(m_doc->displayName()),
                                         QMessageBox::Save | QMessageBox::Discard | QMessageBox::Cancel);
    if (b == QMessageBox::Cancel) return false;
    if (b == QMessageBox::Save) {
        saveFile(false);
        return !m_doc->isModified();
    }
    return true;
}

QString MainWindow::openFile(const QString& pathOrName) {
    const QString err = m_doc->load(pathOrName);
    if (!err.isEmpty()) {
        m_statusResult->setText(tr("Could not open: %1").arg(err));
        if (isVisible()) {
            auto* box = new QMessageBox(QMessageBox::Warning, tr("Could not open scenario"), err,
                                        QMessageBox::Ok, this);
            box->setAttribute(Qt::WA_DeleteOnClose);
            box->open();  // non-modal: the caller (and tests) never block on it
        }
        return err;
    }
    forgetResults();
    m_workspace->setSelectedObstacle(-1);
    m_workspace->fitToView();
    if (QFileInfo::exists(pathOrName)) {
        m_lastDir = QFileInfo(pathOrName).absolutePath();
        addRecent(QFileInfo(pathOrName).absoluteFilePath());
    }
    return {};
}

void MainWindow::saveFile(bool askPath) {
    QString path = m_doc->filePath();
    if (askPath || path.isEmpty()) {
        path = QFileDialog::getSaveFileName(this, tr("Save scenario"), m_lastDir, tr("Scenarios (*.json)"));
        if (path.isEmpty()) return;
        if (suffixOf(path).isEmpty()) path += QStringLiteral(".json");
    }
    const QString err = m_doc->saveAs(path);
    if (!err.isEmpty()) {
        QMessageBox::warning(this, tr("Could not save"), err);
        return;
    }
    m_lastDir = QFileInfo(path).absolutePath();
    addRecent(m_doc->filePath());
    m_statusResult->setText(tr("Saved %1").arg(path));
}

void MainWindow::addRecent(const QString& path) {
    m_recent.removeAll(path);
    m_recent.prepend(path);
    while (m_recent.size() > kMaxRecent) m_recent.removeLast();
    rebuildRecentMenu();
    if (m_useSettings) {
        QSettings st;
        st.setValue(QStringLiteral("recentFiles"), m_recent);
        st.setValue(QStringLiteral("lastDir"), m_lastDir);
    }
}

void MainWindow::rebuildRecentMenu() {
    m_recentMenu->clear();
    for (const QString& f : m_recent) {
        m_recentMenu->addAction(f, this, [this, f] {
            if (maybeDiscard()) openFile(f);
        });
    }
    m_recentMenu->setEnabled(!m_recent.isEmpty());
}

QString MainWindow::exportWorkspace(const QString& path) {
    const QString suf = suffixOf(path);
    const QSize sz = m_workspace->size();
    std::string err;
    auto paint = [&](QPaintDevice& d) {
        QPainter p;
        if (!p.begin(&d)) return false;
        m_workspace->paintScene(p, sz);
        return true;
    };
    if (suf == QLatin1String("png")) {
        err = savePng(m_workspace->grab().toImage(), path);
    } else if (suf == QLatin1String("pdf")) {
        err = savePdf(path, sz, paint);
    } else if (suf == QLatin1String("svg")) {
        err = saveSvg(path, sz, tr("HPPM Studio workspace"), paint);
    } else {
        return tr("%1: unknown image type '%2' (use .png, .pdf or .svg)").arg(path, suf);
    }
    return QString::fromStdString(err);
}

QString MainWindow::exportPlot(const QString& path) {
    QCustomPlot* plot = m_plots->currentPlot();
    const QString suf = suffixOf(path);
    const int w = std::max(400, plot->width()), h = std::max(250, plot->height());
    std::string err;
    auto paint = [&](QPaintDevice& d) {
        QCPPainter p;
        if (!p.begin(&d)) return false;
        p.setMode(QCPPainter::pmVectorized);
        p.setMode(QCPPainter::pmNoCaching);
        plot->toPainter(&p, w, h);
        return true;
    };
    if (suf == QLatin1String("png")) {
        err = savePng(plot->toPixmap(w, h).toImage(), path);
    } else if (suf == QLatin1String("pdf")) {
        err = savePdf(path, QSize(w, h), paint);
    } else if (suf == QLatin1String("svg")) {
        err = saveSvg(path, QSize(w, h), {}, paint);
    } else {
        return tr("%1: unknown image type '%2' (use .png, .pdf or .svg)").arg(path, suf);
    }
    return QString::fromStdString(err);
}

const hppm::PlanResult* MainWindow::exportedPath() const {
    if (m_verified) return &*m_verified;
    return m_hasResult && !m_result.path.empty() ? &m_result : nullptr;
}

QString MainWindow::exportWarning() const {
    if (!m_hasResult) return {};
    if (!m_verified && !m_result.path.empty())
        return tr(
            "This path is a failed attempt: it was not verified and does not reach the goal safely. "
            "Do not send it to a robot.");
    if (m_verified && !m_result.ok())
        return tr(
            "The current scene's plan failed: the path exported is the last verified one, planned "
            "before your latest changes. It may not be safe in the scene as it is now.");
    return {};
}

QString MainWindow::exportPathCsv(const QString& path) {
    const PlanResult* r = exportedPath();
    if (!r) return tr("there is no path to export yet");
    return QString::fromStdString(
        io::saveBytes(io::pathCsv(m_doc->scenario().arm, r->path, r->lambda), path));
}

QString MainWindow::withFilterSuffix(const QString& path, const QString& selectedFilter) {
    if (!QFileInfo(path).suffix().isEmpty()) return path;
    // "PNG (*.png)" -> ".png": a name typed without an extension gets the chosen type's.
    const qsizetype star = selectedFilter.indexOf(QStringLiteral("*."));
    if (star < 0) return path;
    const qsizetype end = selectedFilter.indexOf(QRegularExpression(QStringLiteral("[ );]")), star);
    return path + selectedFilter.mid(star + 1, end < 0 ? -1 : end - star - 1);
}

void MainWindow::exportDialog(int what) {
    const QString filter = what == 2 ? tr("CSV (*.csv)") : tr("PNG (*.png);;PDF (*.pdf);;SVG (*.svg)");
    QString selected;
    QString path = QFileDialog::getSaveFileName(this, tr("Export"), m_lastDir, filter, &selected);
    if (path.isEmpty()) return;
    path = withFilterSuffix(path, selected.isEmpty() ? filter : selected);
    const QString warning = what == 2 ? exportWarning() : QString();
    if (!warning.isEmpty() && QMessageBox::warning(this, tr("Export an unverified path?"), warning,
                                                   QMessageBox::Save | QMessageBox::Cancel,
                                                   QMessageBox::Cancel) != QMessageBox::Save)
        return;
    const QString err = what == 0   ? exportWorkspace(path)
                        : what == 1 ? exportPlot(path)
                                    : exportPathCsv(path);
    if (!err.isEmpty()) {
        QMessageBox::warning(this, tr("Export failed"), err);
    } else {
        m_statusResult->setText(warning.isEmpty()
                                    ? tr("Exported %1").arg(path)
                                    : tr("Exported %1 (not verified for this scene)").arg(path));
    }
}

void MainWindow::closeEvent(QCloseEvent* e) {
    if (!maybeDiscard()) {
        e->ignore();
        return;
    }
    if (m_useSettings) {
        QSettings st;
        st.setValue(QStringLiteral("geometry"), saveGeometry());
        st.setValue(QStringLiteral("windowState"), saveState());
        st.setValue(QStringLiteral("lastDir"), m_lastDir);
    }
    m_anim->pause();
    m_plan->cancel();
    emit closeAccepted();
    e->accept();
}

void MainWindow::dragEnterEvent(QDragEnterEvent* e) {
    const auto urls = e->mimeData()->urls();
    if (!urls.isEmpty() && urls.first().isLocalFile()) e->acceptProposedAction();
}

void MainWindow::dropEvent(QDropEvent* e) {
    const auto urls = e->mimeData()->urls();
    if (urls.isEmpty() || !urls.first().isLocalFile()) return;
    if (maybeDiscard()) openFile(urls.first().toLocalFile());
    e->acceptProposedAction();
}

}  // namespace hppm::ui
