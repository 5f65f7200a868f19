#include "hppm/ui/tune/StudioTuner.h"

#include <QAction>
#include <QDialog>
#include <QDialogButtonBox>
#include <QDoubleSpinBox>
#include <QFormLayout>
#include <QLabel>
#include <QMenu>
#include <QMenuBar>
#include <QMessageBox>
#include <QSpinBox>
#include <QStatusBar>
#include <QToolBar>
#include <algorithm>
#include <limits>

#include "hppm/io/ScenarioJson.h"
#include "hppm/tune/Guide.h"
#include "hppm/ui/MainWindow.h"
#include "hppm/ui/ParameterPanel.h"
#include "hppm/ui/ScenarioDocument.h"
#include "hppm/ui/WorkspaceView.h"
#include "hppm/ui/cspace/CSpaceView.h"
#include "hppm/ui/tune/AutoTuneDialog.h"
#include "hppm/ui/tune/Retuner.h"
#include "hppm/ui/tune/TuneController.h"

namespace hppm::ui {

CSpaceScene tuneCandidateScene(const Scenario& s, const tune::TuneProgress& p) {
    CSpaceScene sc;
    if (!p.raster) return sc;
    const tune::PlaneRaster& r = *p.raster;
    sc.request.plane = true;
    sc.request.layers = kLayerMask;
    sc.grid.spec = tune::planeSpec(r);
    sc.grid.layers = kLayerMask;
    sc.grid.mask.assign(r.blocked.begin(), r.blocked.end());  // same row-major order: k * ns + i
    sc.rowsDone = r.nl;
    // w(s, lambda) = start + s d + lambda (goal - start): the tuner's plane (d orthogonal to start - goal),
    // through the start and goal of the segment or piece being tuned.
    const Vec& a = p.planeStart.size() == s.dof() ? p.planeStart : s.start;
    const Vec& b = p.planeGoal.size() == s.dof() ? p.planeGoal : s.goal;
    sc.slice.origin = a;
    sc.slice.ux = p.direction;
    sc.slice.uy = b - a;
    if (p.channel && p.channel->size() == sc.grid.mask.size()) {
        sc.channel.assign(p.channel->begin(), p.channel->end());
    }
    if (!p.targetPath.empty()) {
        std::vector<Vec2> line;
        for (const auto& [x, y] : p.targetPath) line.emplace_back(x, y);
        sc.targetPath.push_back(std::move(line));
    }
    if (p.guide && p.direction.size() == s.dof()) {  // the guide path projected onto the plane
        std::vector<Vec2> line;
        for (const Vec& w : *p.guide) {
            const auto [gs, gl] = tune::planeCoordinates(a, b, p.direction, w);
            line.emplace_back(gs, gl);
        }
        sc.path.push_back(std::move(line));
    }
    sc.start = Vec2(0, 0);
    sc.goal = Vec2(0, 1);
    sc.planeLines = true;
    sc.xLabel = QStringLiteral("s (rad, along d)");
    sc.yLabel = QStringLiteral("λ");
    sc.title = QStringLiteral("Auto-tune — candidate plane #%1").arg(p.plane);
    sc.note = p.connected ? (p.targetPath.empty() ? QStringLiteral("connects: finding the channel")
                                                  : QStringLiteral("connects: fitting P to the target path"))
                          : QStringLiteral("start, goal not connected: next plane");
    return sc;
}

StudioTuner::StudioTuner(MainWindow& w, CSpaceView* cspace)
    : QObject(&w), m_w(w), m_cspace(cspace), m_ctl(new TuneController(this)) {
    m_action = new QAction(tr("Auto-&tune"), this);
    m_action->setShortcut(QKeySequence(Qt::CTRL | Qt::Key_T));
    m_action->setObjectName(QStringLiteral("autoTuneAction"));
    m_settings = new QAction(tr("Auto-tune &settings…"), this);
    m_settings->setObjectName(QStringLiteral("autoTuneSettingsAction"));
    connect(m_action, &QAction::triggered, this, &StudioTuner::run);
    connect(m_settings, &QAction::triggered, this, &StudioTuner::editSettings);

    // The window's Plan menu (before View; made here when the window has none); the action also goes on the
    // main toolbar.
    auto* plan = w.findChild<QMenu*>(QStringLiteral("planMenu"));
    if (!plan) {
        plan = new QMenu(tr("&Plan"), &w);
        plan->setObjectName(QStringLiteral("planMenu"));
        QAction* before = nullptr;
        for (QAction* a : w.menuBar()->actions()) {
            if (a->menu() && a->text() == tr("&View")) before = a;
        }
        w.menuBar()->insertMenu(before, plan);
    }
    plan->addAction(m_action);
    plan->addAction(m_settings);
    m_retuner = new Retuner(w);
    m_retuneAction = new QAction(tr("&Re-tune after edits"), this);
    m_retuneAction->setObjectName(QStringLiteral("retuneAction"));
    m_retuneAction->setCheckable(true);
    m_retuneAction->setChecked(m_retuner->enabled());
    m_retuneAction->setToolTip(
        tr("When an edit of the scene breaks a plan that verified, re-tune from the last good settings (one "
           "undo step)"));
    connect(m_retuneAction, &QAction::toggled, m_retuner, &Retuner::setEnabled);
    plan->addAction(m_retuneAction);
    if (auto* tb = w.findChild<QToolBar*>(QStringLiteral("mainToolBar"))) {
        tb->addSeparator();
        tb->addAction(m_action);
    }

    connect(m_ctl, &TuneController::progressed, this, &StudioTuner::onProgress);
    connect(m_ctl, &TuneController::finished, this, &StudioTuner::onFinished);
    connect(w.document(), &ScenarioDocument::changed, this, &StudioTuner::updateEnabled);
    updateEnabled();
}

StudioTuner::~StudioTuner() {
    m_ctl->disconnect(this);  // a job winding down must not call back into a half-destroyed tuner
    m_ctl->cancel();
    m_ctl->waitForIdle();
}

AutoTuneDialog* StudioTuner::dialog() const {
    return m_dialog;
}

QMessageBox* StudioTuner::messageBox() const {
    return m_box;
}

QString StudioTuner::blocker() const {
    if (m_ctl->busy()) return tr("Auto-tune is already running.");
    return {};
}

void StudioTuner::updateEnabled() {
    const QString why = blocker();
    m_action->setEnabled(why.isEmpty());
    m_action->setToolTip(why.isEmpty() ? tr("Find aux rows, repulsion P and points per link that reach the "
                                            "goal along a verified path (one undo step)")
                                       : why);
    m_action->setStatusTip(m_action->toolTip());
}

bool StudioTuner::run() {
    if (const QString why = blocker(); !why.isEmpty()) {
        m_w.statusBar()->showMessage(why, 10000);
        return false;
    }
    if (QMessageBox* old = m_box.data()) old->close();
    const Scenario& s = m_w.document()->scenario();
    tune::TuneOptions o;
    o.budgetSeconds = m_budget;
    o.seed = m_seed;
    if (ParameterPanel* pp = m_w.parameterPanel()) o.lockRepulsion = pp->repulsionLocks();
    o.lockRepulsion.resize(s.obstacles.size(), false);
    m_input = s;
    m_retuner->cancel();  // one tuner at a time
    if (!m_ctl->start(s, o)) return false;
    updateEnabled();
    auto* dlg = new AutoTuneDialog(m_budget, m_seed, &m_w);
    dlg->setAttribute(Qt::WA_DeleteOnClose);
    connect(dlg, &AutoTuneDialog::cancelRequested, this, &StudioTuner::cancel);
    m_dialog = dlg;
    dlg->open();
    // Over the workspace's lower left, so that the C-space dock (the plane being screened) stays visible.
    if (QWidget* ws = m_w.centralWidget()) {
        const QPoint corner = ws->mapToGlobal(QPoint(16, std::max(16, ws->height() - dlg->height() - 16)));
        dlg->move(corner);
    }
    m_w.statusBar()->showMessage(tr("Auto-tuning…"));
    return true;
}

void StudioTuner::cancel() {
    m_ctl->cancel();
}

void StudioTuner::onProgress(const tune::TuneProgress& p) {
    if (AutoTuneDialog* d = m_dialog.data()) d->setProgress(p);
    if (p.guide &&
        p.guide.get() != m_shownGuide) {  // the guide path, in the workspace as soon as it is found
        m_shownGuide = p.guide.get();
        m_w.workspace()->setOverlay(WorkspaceView::Overlay::Guide, *p.guide);
    }
    // Redraw the plane only when the picture changes (a new plane, its channel, its target path): the
    // counters update four times a second, and a large raster costs the GUI thread tens of ms.
    const OverlayKey key{p.raster.get(), p.channel.get(), p.targetPath.size()};
    if (CSpaceView* v = m_cspace.data(); v && p.raster && m_input && key != m_overlayKey) {
        m_overlayKey = key;
        v->showOverlay(tuneCandidateScene(*m_input, p));
    }
}

void StudioTuner::onFinished(const tune::TuneResult& r, bool cancelled) {
    if (AutoTuneDialog* d = m_dialog.data()) {
        m_dialog = nullptr;
        d->accept();  // not close(): a close event asks reject(), i.e. Cancel
        d->deleteLater();
    }
    if (CSpaceView* v = m_cspace.data()) v->clearOverlay();
    ScenarioDocument* doc = m_w.document();
    bool ok = r.ok && !cancelled;
    QString reason = QString::fromStdString(r.reason);
    // The dialog is window-modal, so the scenario cannot have changed; if it did anyway, do not overwrite it.
    if (ok && !(m_input && io::identical(*m_input, doc->scenario()))) {
        ok = false;
        reason = tr("the scenario changed while it was tuned; the result was not applied");
    }
    if (ok && !doc->edit(r.scenario, tr("Auto-tune"))) {
        ok = false;
        reason = tr("the tuned scenario was refused: %1").arg(doc->lastError());
    }
    m_input.reset();
    m_overlayKey = {};
    m_shownGuide = nullptr;
    updateEnabled();
    // The guide path stays drawn after a success, with the via poses it gave, until the next edit.
    WorkspaceView* ws = m_w.workspace();
    ws->setOverlay(WorkspaceView::Overlay::Guide, ok ? r.guide : std::vector<Vec>{});
    if (ok && !r.guide.empty()) {
        connect(
            doc, &ScenarioDocument::changed, ws, [ws] { ws->setOverlay(WorkspaceView::Overlay::Guide, {}); },
            Qt::SingleShotConnection);
    }
    if (ok) {
        m_w.statusBar()->showMessage(
            tr("Auto-tune: %1 (Edit > Undo restores the previous settings)").arg(reason), 20000);
    } else {
        m_w.statusBar()->showMessage(
            tr("Auto-tune %1: %2").arg(cancelled ? tr("cancelled") : tr("failed"), reason), 20000);
        QStringList log;
        for (const std::string& l : r.log) log << QString::fromStdString(l);
        auto* box = new QMessageBox(cancelled ? QMessageBox::Information : QMessageBox::Warning,
                                    cancelled ? tr("Auto-tune cancelled") : tr("Auto-tune found nothing"),
                                    tr("Nothing was changed.\n\n%1").arg(reason), QMessageBox::Ok, &m_w);
        if (!cancelled && r.reason.rfind("no verified setting", 0) == 0) {
            box->setInformativeText(
                tr("A larger time budget or another seed may find one (Plan > Auto-tune settings…); locked "
                   "P values also narrow the search."));
        }
        box->setDetailedText(log.isEmpty() ? tr("(no log)") : log.join(QLatin1Char('\n')));
        box->setAttribute(Qt::WA_DeleteOnClose);
        m_box = box;
        box->open();  // non-modal for the caller: nothing blocks on it
    }
    emit tuneFinished(ok, cancelled, reason);
}

void StudioTuner::editSettings() {
    auto* dlg = new QDialog(&m_w);
    dlg->setWindowTitle(tr("Auto-tune settings"));
    dlg->setAttribute(Qt::WA_DeleteOnClose);
    auto* form = new QFormLayout(dlg);
    auto* budget = new QDoubleSpinBox(dlg);
    budget->setRange(1, 3600);
    budget->setDecimals(0);
    budget->setSuffix(tr(" s"));
    budget->setValue(m_budget);
    budget->setToolTip(tr("Wall time the search may take before it gives up"));
    auto* seed = new QSpinBox(dlg);
    seed->setRange(0, std::numeric_limits<int>::max());
    seed->setValue(static_cast<int>(std::min<quint64>(m_seed, std::numeric_limits<int>::max())));
    seed->setToolTip(tr("Seed of the random plane directions: the same seed gives the same result"));
    form->addRow(tr("Time budget"), budget);
    form->addRow(tr("Seed"), seed);
    form->addRow(
        new QLabel(tr("Check \"lock\" next to an obstacle's P in the Parameters dock to keep it."), dlg));
    auto* bb = new QDialogButtonBox(QDialogButtonBox::Ok | QDialogButtonBox::Cancel, dlg);
    form->addRow(bb);
    connect(bb, &QDialogButtonBox::accepted, dlg, &QDialog::accept);
    connect(bb, &QDialogButtonBox::rejected, dlg, &QDialog::reject);
    connect(dlg, &QDialog::accepted, this, [this, budget, seed] {
        m_budget = budget->value();
        m_seed = static_cast<quint64>(seed->value());
    });
    dlg->open();
}

}  // namespace hppm::ui
