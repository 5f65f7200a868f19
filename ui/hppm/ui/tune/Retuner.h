#pragma once
// The studio's incremental re-tune: when an edit of the scene (an obstacle dragged, a pose moved) breaks a
// plan that verified, the last good settings are re-tuned on a worker thread, starting from them and their
// plane (tune::TuneOptions::hint), and a success is applied as one undo step ("Re-tune"). An edit of the
// planner settings themselves (a P slider, the aux rows) is the user tuning by hand: it is left alone.

#include <QElapsedTimer>
#include <QObject>
#include <optional>

#include "hppm/tune/AutoTune.h"

namespace hppm::ui {

class MainWindow;
class TuneController;

class Retuner : public QObject {
    Q_OBJECT
public:
    explicit Retuner(MainWindow& w);
    ~Retuner() override;

    /// On by default (Plan > Re-tune after edits).
    bool enabled() const { return m_enabled; }
    void setEnabled(bool on);
    /// The budget of one re-tune (default 2 s): beyond it, Plan > Auto-tune searches longer.
    void setBudgetSeconds(double s) { m_budget = s; }
    bool busy() const;
    /// Stops a running re-tune (nothing is applied).
    void cancel();
    /// The settings of the last plan that verified (what a re-tune starts from), if any.
    const std::optional<tune::TuneHint>& lastGood() const { return m_good; }
    /// The last re-tune's result (its stage table, log and reason).
    const tune::TuneResult& lastResult() const { return m_last; }

signals:
    /// A re-tune started for the scene on screen.
    void started();
    /// A re-tune ended: applied (one undo step) or not, with the tuner's reason; `ms` = its wall time.
    void finished(bool applied, const QString& reason, double ms);

private:
    void onPlanShown();
    void onTuned(const tune::TuneResult& r, bool cancelled);

    MainWindow& m_w;
    TuneController* m_ctl;
    bool m_enabled = true;
    double m_budget = 2;
    std::optional<tune::TuneHint> m_good;
    std::optional<Scenario> m_input;  // the scene being re-tuned (the document must still hold it)
    tune::TuneResult m_last;
    QElapsedTimer m_clock;
};

/// The settings of a scenario a re-tune starts from (its aux rows as the planner uses them).
tune::TuneHint settingsHint(const Scenario& s);
/// Whether s has exactly these planner settings (so an edit that broke its plan changed the scene, not them).
bool hasSettings(const Scenario& s, const tune::TuneHint& h);

}  // namespace hppm::ui
