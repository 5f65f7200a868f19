// The main window's menus, toolbars and the animation bar.
#include <Eigen/Core>
#include <QActionGroup>
#include <QApplication>
#include <QClipboard>
#include <QComboBox>
#include <QDockWidget>
#include <QFileDialog>
#include <QLabel>
#include <QMenuBar>
#include <QMessageBox>
#include <QSettings>
#include <QSlider>
#include <QTextDocumentFragment>
#include <QToolBar>
#include <QUndoStack>
#include <cmath>
#include <utility>
#include <vector>

#include "hppm/io/Builtins.h"
#include "hppm/io/ScenarioJson.h"
#include "hppm/ui/Animation.h"
#include "hppm/ui/GuideWindow.h"
#include "hppm/ui/MainWindow.h"
#include "hppm/ui/PlotPanel.h"
#include "hppm/ui/ScenarioDocument.h"
#include "hppm/ui/WorkspaceView.h"

namespace hppm::ui {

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
    buildTools(edit, tb);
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
        // A new arm is a real one: its links may not pass through each other (arm.self_collision; a file
        // without the key keeps the paper's model, where they may).
        s.arm = Arm(Vec2::Zero(), {Link{"L1", 1.5, -1}, Link{"L2", 1.0, 0}, Link{"L3", 0.5, 1}}, true);
        // Nearly stretched out along +x, then nearly straight up; the elbow slightly bent downwards in both:
        // both poses well inside the CataLyst-5's limits (shoulder 0..110, elbow -130..0, wrist -110..110
        // deg, relative angles), so Apply the robot's joint limits keeps them valid.
        constexpr double kDeg = M_PI / 180;
        s.start = Vec::Zero(3);
        s.start << 5 * kDeg, -5 * kDeg, -5 * kDeg;  // relative 5, -10, 0
        s.goal = Vec::Zero(3);
        s.goal << 95 * kDeg, 85 * kDeg, 85 * kDeg;  // relative 95, -10, 0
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
        // By name, with what is in it: "Case study 2 — 6 links, 3 obstacles"; the id in the tooltip.
        QString text = n;
        if (const io::ScenarioLoad l = io::loadScenario(n, false); l.ok()) {
            text = tr("%1 — %2 links, %3 obstacles")
                       .arg(QString::fromStdString(l.scenario->name))
                       .arg(l.scenario->dof())
                       .arg(l.scenario->obstacles.size());
        }
        QAction* a = examples->addAction(text, this, [this, n] {
            if (maybeDiscard()) openFile(n);
        });
        a->setToolTip(tr("The built-in scenario '%1' (hppm-studio %1, hppm cat %1)").arg(n));
    }
    examples->setToolTipsVisible(true);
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

void MainWindow::buildTools(QMenu* edit, QToolBar* tb) {
    auto* tools = new QActionGroup(this);
    QAction* tSel = tools->addAction(tr("Select / move"));
    QAction* tCircle = tools->addAction(tr("Add circle"));
    QAction* tSuper = tools->addAction(tr("Add superellipse"));
    QAction* tWall = tools->addAction(tr("Add wall"));
    QAction* tPolygon = tools->addAction(tr("Add polygon"));
    for (QAction* a : tools->actions()) a->setCheckable(true);
    tSel->setChecked(true);
    tSel->setToolTip(
        tr("Drag obstacles to move them, handles to resize or turn them, joints to pose the arm; drag empty "
           "space to pan"));
    tCircle->setToolTip(tr("Drag from the centre outwards to add a circle (C; a click adds one)"));
    tSuper->setToolTip(
        tr("Drag from the centre to a corner to add a superellipse (E; a click adds one; a high exponent "
           "makes a box, the round handle turns it)"));
    tWall->setToolTip(tr("Drag from one end to the other to add a wall (W; its side handle sets the width)"));
    tPolygon->setToolTip(
        tr("Click the corners of a convex polygon (G); a double click, Enter or a click on the first corner "
           "closes it, Esc drops it"));
    // One-letter shortcuts while the workspace has the focus only: elsewhere an 'e' is typed (1e-7), a 'c'
    // searches a table.
    tSel->setShortcut(QKeySequence(Qt::Key_S));
    tCircle->setShortcut(QKeySequence(Qt::Key_C));
    tSuper->setShortcut(QKeySequence(Qt::Key_E));
    tWall->setShortcut(QKeySequence(Qt::Key_W));
    tPolygon->setShortcut(QKeySequence(Qt::Key_G));
    for (QAction* a : tools->actions()) {
        a->setShortcutContext(Qt::WidgetWithChildrenShortcut);
        m_workspace->addAction(a);
    }
    const std::vector<std::pair<QAction*, WorkspaceView::Tool>> byTool{
        {tSel, WorkspaceView::Tool::Select},
        {tCircle, WorkspaceView::Tool::AddCircle},
        {tSuper, WorkspaceView::Tool::AddSuperellipse},
        {tWall, WorkspaceView::Tool::AddWall},
        {tPolygon, WorkspaceView::Tool::AddPolygon},
    };
    for (const auto& [action, tool] : byTool)
        connect(action, &QAction::triggered, this, [this, t = tool] { m_workspace->setTool(t); });
    connect(m_workspace, &WorkspaceView::toolChanged, this, [byTool](WorkspaceView::Tool t) {
        for (const auto& [action, tool] : byTool) {
            if (tool == t) action->setChecked(true);
        }
    });
    tb->addSeparator();
    tb->addActions(tools->actions());
    // The same tools in the Edit menu, and the links, which the Properties dock also edits.
    edit->addSeparator();
    edit->addActions(tools->actions());
    edit->addSeparator();
    QAction* addLink = edit->addAction(tr("Add a &link at the tip"), this,
                                       [this] { m_doc->addLink(m_doc->scenario().dof() - 1, 0.5); });
    addLink->setShortcut(QKeySequence(Qt::CTRL | Qt::SHIFT | Qt::Key_L));
    addLink->setToolTip(tr("A new link of length 0.5 at the arm's tip, straight on in every pose"));
    edit->addAction(tr("Remove the &last link"), this, [this] {
        if (m_doc->scenario().dof() > 1) m_doc->removeLink(m_doc->scenario().dof() - 1);
    });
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
    // A button with an icon that stays pressed while on, not a word beside the speed box.
    QAction* aLoop = play->addAction(icon(QStyle::SP_BrowserReload), tr("Loop"));
    aLoop->setObjectName(QStringLiteral("loopAction"));
    aLoop->setCheckable(true);
    aLoop->setShortcut(QKeySequence(Qt::Key_L));
    aLoop->setShortcutContext(Qt::WidgetWithChildrenShortcut);
    aLoop->setToolTip(tr("Loop: play from the start again at the end (L)"));
    m_workspace->addAction(aLoop);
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
    QAction* guide = help->addAction(tr("&User guide"), this, [this] { showGuide(this); });
    guide->setObjectName(QStringLiteral("guideAction"));
    guide->setShortcut(QKeySequence::HelpContents);
    help->addAction(tr("&Robot guide (sending a path)"), this,
                    [this] { showGuide(this, QStringLiteral("robot.md")); });
    QAction* keys = help->addAction(tr("&Keyboard shortcuts"), this, [this] {
        auto* box = new QMessageBox(QMessageBox::NoIcon, tr("Keyboard shortcuts"), shortcutsText(),
                                    QMessageBox::Close, this);
        box->setTextFormat(Qt::RichText);
        box->setAttribute(Qt::WA_DeleteOnClose);
        box->open();
    });
    keys->setShortcut(QKeySequence(Qt::CTRL | Qt::Key_Slash));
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

}  // namespace hppm::ui
