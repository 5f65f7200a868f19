#include "hppm/ui/tune/Retuner.h"

#include <QStatusBar>
#include <QUndoStack>

#include "hppm/io/ScenarioJson.h"
#include "hppm/ui/MainWindow.h"
#include "hppm/ui/PlanController.h"
#include "hppm/ui/ScenarioDocument.h"
#include "hppm/ui/tune/TuneController.h"

namespace hppm::ui {

tune::TuneHint settingsHint(const Scenario& s) {
    tune::TuneHint h;
    h.aux = effectiveAux(s);
    for (const auto& ob : s.obstacles) h.repulsion.push_back(ob.repulsion);
    h.pointsPerLink = s.planner.pointsPerLink;
    return h;
}

bool hasSettings(const Scenario& s, const tune::TuneHint& h) {
    if (s.obstacles.size() != h.repulsion.size() || s.planner.pointsPerLink != h.pointsPerLink) return false;
    for (size_t j = 0; j < s.obstacles.size(); ++j) {
        if (s.obstacles[j].repulsion != h.repulsion[j]) return false;
    }
    const Mat a = effectiveAux(s);
    return a.rows() == h.aux.rows() && a.cols() == h.aux.cols() && (a - h.aux).norm() == 0;
}

Retuner::Retuner(MainWindow& w) : QObject(&w), m_w(w), m_ctl(new TuneController(this)) {
    connect(&w, &MainWindow::planShown, this, &Retuner::onPlanShown);
    connect(m_ctl, &TuneController::finished, this, &Retuner::onTuned);
    // An edit while a re-tune runs makes its result stale: stop it (the edit's own plan decides anew).
    connect(w.document(), &ScenarioDocument::changed, this, [this] {
        if (m_ctl->busy() && m_input && !io::identical(*m_input, m_w.document()->scenario())) m_ctl->cancel();
    });
}

Retuner::~Retuner() {
    m_ctl->disconnect(this);
    m_ctl->cancel();
    m_ctl->waitForIdle();
}

void Retuner::setEnabled(bool on) {
    m_enabled = on;
    if (!on) m_ctl->cancel();
}

void Retuner::cancel() {
    m_ctl->cancel();
}

bool Retuner::busy() const {
    return m_ctl->busy();
}

void Retuner::onPlanShown() {
    // Only the newest full plan of the scene on screen decides (not a drag's preview, not a stale one).
    PlanController* pc = m_w.planController();
    if (m_w.isInteractive() || pc->lastMode() != PlanMode::Full || m_w.shownRequest() != pc->latestRequest())
        return;
    const Scenario& s = m_w.document()->scenario();
    if (m_w.lastResult().ok()) {
        if (s.segmentCount() == 1) m_good = settingsHint(s);
        return;
    }
    // Broken by an edit of the scene (the settings are still the good ones): re-tune from them. Not after an
    // Undo (there is something to redo): that is the user going back, not forward; not when the edit left no
    // path at all (an obstacle on the start or the goal: the plan's input is invalid).
    if (!m_enabled || m_ctl->busy() || !m_good || m_w.lastResult().status == Status::InvalidInput ||
        s.segmentCount() != 1 || m_w.document()->undoStack()->canRedo() ||
        m_good->pointsPerLink.size() != static_cast<size_t>(s.dof()) || !hasSettings(s, *m_good))
        return;
    tune::TuneOptions o;
    o.budgetSeconds = m_budget;
    o.hint = *m_good;
    m_input = s;
    m_clock.start();
    if (!m_ctl->start(s, o, false)) return;
    m_w.statusBar()->showMessage(tr("The edit broke the plan: re-tuning from the last good settings…"));
    emit started();
}

void Retuner::onTuned(const tune::TuneResult& r, bool cancelled) {
    const double ms = static_cast<double>(m_clock.nsecsElapsed()) * 1e-6;
    m_last = r;
    ScenarioDocument* doc = m_w.document();
    bool ok = r.ok && !cancelled && m_input && io::identical(*m_input, doc->scenario());
    QString reason = QString::fromStdString(r.reason);
    if (ok && !doc->edit(r.scenario, tr("Re-tune"))) {
        ok = false;
        reason = doc->lastError();
    }
    m_input.reset();
    if (ok) {
        m_w.statusBar()->showMessage(
            tr("Re-tuned in %1 ms from the last good settings (Edit > Undo restores them)")
                .arg(ms, 0, 'f', 0),
            10000);
    } else if (!cancelled) {
        m_w.statusBar()->showMessage(
            tr("Re-tune found nothing in %1 s (%2); Plan > Auto-tune searches longer")
                .arg(m_budget)
                .arg(reason),
            15000);
    }
    emit finished(ok, reason, ms);
}

}  // namespace hppm::ui
