#pragma once
// Runs the planner on a worker thread; the newest request wins and stale runs are cancelled.

#include <QElapsedTimer>
#include <QFutureWatcher>
#include <QObject>
#include <QThreadPool>
#include <atomic>
#include <memory>
#include <optional>

#include "hppm/Planner.h"

Q_DECLARE_METATYPE(hppm::PlanResult)

namespace hppm::ui {

/// Plans on one worker thread. request() cancels the running job through its StopFn (an atomic flag) and
/// queues the new one; requests that arrive while a job is being cancelled replace each other, so a burst of
/// slider moves costs at most one cancelled run plus the newest. Only the newest request's result is emitted.
class PlanController : public QObject {
    Q_OBJECT
public:
    explicit PlanController(QObject* parent = nullptr);
    ~PlanController() override;

    /// Starts (or queues) a plan of `s`. Returns the request's id (increasing from 1).
    quint64 request(const Scenario& s, const PlanOverrides& o = {});
    /// Cancels the running job and drops a queued one (no planFinished is emitted for them).
    void cancel();
    bool busy() const { return m_running; }
    quint64 latestRequest() const { return m_latest; }
    /// Milliseconds from the newest finished request to its result arriving on the GUI thread.
    double lastLatencyMs() const { return m_lastLatencyMs; }
    /// Milliseconds since request `id` was made, when it is the newest one (for "result drawn" timing).
    double msSinceRequest() const;
    /// Blocks until no job runs (for shutdown and tests).
    void waitForIdle();

signals:
    /// The newest request's result (on the GUI thread).
    void planFinished(const hppm::PlanResult& result, quint64 requestId);
    /// A run started on the worker (the UI shows "planning...").
    void planStarted(quint64 requestId);

private:
    struct Job {
        Scenario scenario;
        PlanOverrides overrides;
        quint64 id = 0;
    };
    void start(Job job);
    void onFinished();

    QThreadPool m_pool;
    QFutureWatcher<PlanResult> m_watcher;
    std::shared_ptr<std::atomic<bool>> m_stop;
    std::optional<Job> m_pending;
    bool m_running = false;
    quint64 m_runningId = 0;
    quint64 m_latest = 0;
    QElapsedTimer m_requestClock;
    double m_lastLatencyMs = 0;
};

}  // namespace hppm::ui
