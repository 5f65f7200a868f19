#pragma once
// The auto-tune progress dialog: stage, planes screened / connected, candidates tracked, the plane being
// screened, elapsed time against the budget, the seed, and Cancel. Window-modal (the scenario must not change
// while it is tuned) but never blocking: open() it, the event loop keeps running.

#include <QDialog>
#include <QElapsedTimer>

#include "hppm/tune/AutoTune.h"

class QLabel;
class QProgressBar;
class QPushButton;
class QTimer;

namespace hppm::ui {

class AutoTuneDialog : public QDialog {
    Q_OBJECT
public:
    /// budgetSeconds and seed are shown as given (the options of the run).
    AutoTuneDialog(double budgetSeconds, quint64 seed, QWidget* parent = nullptr);

    /// Shows the newest progress of the run.
    void setProgress(const hppm::tune::TuneProgress& p);
    QPushButton* cancelButton() const { return m_cancel; }
    QString stageText() const;
    QString countsText() const;

signals:
    /// Cancel was pressed (or the dialog closed with Escape / the title bar): stop the run.
    void cancelRequested();

protected:
    void reject() override;  // Escape and the close button cancel the run; the dialog closes when it ends

private:
    void tick();

    double m_budget;
    QElapsedTimer m_clock;
    QTimer* m_timer;
    QLabel* m_stage;
    QLabel* m_counts;
    QLabel* m_plane;
    QLabel* m_time;
    QProgressBar* m_bar;
    QPushButton* m_cancel;
};

}  // namespace hppm::ui
