#pragma once
// Runs the auto-tuner (hppm::tune::autoTune) on a worker thread for the studio. Progress reaches the GUI
// thread throttled (a few snapshots per second, the newest wins); Cancel stops the run through its StopFn.

#include <QElapsedTimer>
#include <QFutureWatcher>
#include <QMutex>
#include <QObject>
#include <QThreadPool>
#include <QTimer>
#include <atomic>
#include <memory>
#include <optional>

#include "hppm/tune/AutoTune.h"

Q_DECLARE_METATYPE(hppm::tune::TuneProgress)
Q_DECLARE_METATYPE(hppm::tune::TuneResult)

namespace hppm::ui {

/// One auto-tune run at a time on its own worker thread. Only the GUI thread emits the signals.
class TuneController : public QObject {
    Q_OBJECT
public:
    explicit TuneController(QObject* parent = nullptr);
    ~TuneController() override;  // cancels a running job and waits for it

    /// Starts tuning a copy of `s`. Returns false (and starts nothing) while a run is busy. With
    /// `reportPlanes` (the Auto-tune dialog's live view) the progress carries each plane's raster.
    bool start(const Scenario& s, const tune::TuneOptions& o, bool reportPlanes = true);
    /// Asks the running job to stop (its StopFn returns true); finished() follows with cancelled = true.
    void cancel();
    bool busy() const { return m_running; }
    /// Milliseconds between progress signals at most (default 250: four per second).
    void setProgressInterval(int ms) { m_timer.setInterval(ms); }
    /// Blocks until no job runs (shutdown and tests).
    void waitForIdle();

signals:
    /// The newest progress of the running job (throttled; not every report of the tuner arrives).
    void progressed(const hppm::tune::TuneProgress& p);
    /// The run ended: `result.ok` on success; `cancelled` when cancel() stopped it (then result.ok is false).
    void finished(const hppm::tune::TuneResult& result, bool cancelled);

private:
    void deliverProgress();
    void onFinished();

    QThreadPool m_pool;
    QFutureWatcher<tune::TuneResult> m_watcher;
    QTimer m_timer;
    std::shared_ptr<std::atomic<bool>> m_stop;
    bool m_running = false;
    // Written by the worker, read by the GUI thread's timer.
    struct Mailbox {
        QMutex mutex;
        std::optional<tune::TuneProgress> latest;
        bool keepChannel = false;  // the pending snapshot shows a connected plane: a later one keeps it
    };
    std::shared_ptr<Mailbox> m_mail;
};

}  // namespace hppm::ui
