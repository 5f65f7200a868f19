#pragma once
// The studio's Auto-tune: a Plan menu and toolbar action that tunes the open scenario on a worker thread
// (TuneController), shows AutoTuneDialog and the candidate planes in the C-space dock, honours the
// parameter panel's per-obstacle locks, and applies a success as ONE undoable edit of the document.

#include <QObject>
#include <QPointer>
#include <optional>
#include <tuple>

#include "hppm/scene/CSpaceScene.h"
#include "hppm/tune/AutoTune.h"

class QAction;
class QMessageBox;

namespace hppm::ui {

class MainWindow;
class CSpaceView;
class TuneController;
class AutoTuneDialog;
class Retuner;

/// The live plane picture of a tuner progress report: its raster as the collision mask, the flood-filled
/// channel, the target path, start (0, 0) and goal (0, 1). Needs p.raster (TuneOptions::reportPlanes).
CSpaceScene tuneCandidateScene(const Scenario& s, const tune::TuneProgress& p);

class StudioTuner : public QObject {
    Q_OBJECT
public:
    /// Adds "Plan > Auto-tune" (Ctrl+T) and "Plan > Auto-tune settings…" to `w` and the action to its main
    /// toolbar. `cspace` (may be null) shows the candidate planes while it works.
    StudioTuner(MainWindow& w, CSpaceView* cspace);
    ~StudioTuner() override;

    QAction* action() const { return m_action; }
    QAction* settingsAction() const { return m_settings; }
    /// Plan > Re-tune after edits (checkable, on): the incremental re-tune of a plan an edit broke.
    QAction* retuneAction() const { return m_retuneAction; }
    Retuner* retuner() const { return m_retuner; }
    TuneController* controller() const { return m_ctl; }
    /// The progress dialog of the running job (null when idle).
    AutoTuneDialog* dialog() const;
    /// The message box of the last failure or cancel (null when none is open).
    QMessageBox* messageBox() const;

    double budgetSeconds() const { return m_budget; }
    void setBudgetSeconds(double s) { m_budget = s; }
    quint64 seed() const { return m_seed; }
    void setSeed(quint64 s) { m_seed = s; }

    /// Why the open scenario cannot be tuned ("" if it can): via poses, or a run already busy.
    QString blocker() const;
    /// Tunes the open scenario with the panel's locks, the budget and the seed. Returns false (and says why
    /// in the status bar) when blocker() is not empty.
    bool run();
    /// Stops the running job (as the dialog's Cancel does).
    void cancel();

signals:
    /// The run ended. ok: the tuned scenario is now the document's (one undo step). Otherwise nothing changed
    /// and `reason` says why (the tuner's reason, or "cancelled ...").
    void tuneFinished(bool ok, bool cancelled, const QString& reason);

private:
    void updateEnabled();
    void onProgress(const tune::TuneProgress& p);
    void onFinished(const tune::TuneResult& r, bool cancelled);
    void editSettings();

    MainWindow& m_w;
    QPointer<CSpaceView> m_cspace;
    TuneController* m_ctl;
    QAction* m_action = nullptr;
    QAction* m_settings = nullptr;
    QAction* m_retuneAction = nullptr;
    Retuner* m_retuner = nullptr;
    QPointer<AutoTuneDialog> m_dialog;
    QPointer<QMessageBox> m_box;
    // What the C-space overlay shows now (raster, channel, target path size): unchanged pictures are not
    // redrawn.
    using OverlayKey = std::tuple<const void*, const void*, size_t>;
    const void* m_shownGuide = nullptr;  // the guide path last drawn in the workspace
    OverlayKey m_overlayKey{};
    std::optional<Scenario> m_input;  // the scenario being tuned (the document must still hold it at the end)
    double m_budget = 30;
    quint64 m_seed = 1;
};

}  // namespace hppm::ui
