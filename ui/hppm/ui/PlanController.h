#pragma once
// Runs the planner on a worker thread; the newest request wins and stale runs are cancelled.

#include <QElapsedTimer>
#include <QFutureWatcher>
#include <QObject>
#include <QThreadPool>
#include <atomic>
#include <map>
#include <memory>
#include <optional>

#include "hppm/Planner.h"

Q_DECLARE_METATYPE(hppm::PlanResult)

namespace hppm::ui {

/// Plans on one worker thread. A request made while a job runs is queued (replacing any queued one), so a
/// burst of changes costs at most the running job plus the newest. The running job is cancelled through its
/// StopFn (an atomic flag) when it is young (it has run less than half as long as the last completed plan):
/// then the newest result comes soonest. An old job is nearly done and is let finish; its result is emitted
/// too, so that during a continuous slider drag the path keeps following instead of every run being
/// cancelled. The newest request's result is always the last one emitted.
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
    /// Milliseconds since request `id` was made (0 for unknown ids): request -> now, for latency figures.
    double msSinceRequest(quint64 id) const;
    /// false: every new request cancels the running job (no stale result is ever emitted). Default true.
    void setFinishOldRuns(bool on) { m_finishOldRuns = on; }
    /// Blocks until no job runs (for shutdown and tests).
    void waitForIdle();

signals:
    /// A finished, not cancelled result (on the GUI thread). requestId == latestRequest() for the newest.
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
    QElapsedTimer m_clock;  // monotonic, started once
    qint64 m_runStartNs = 0;
    bool m_finishOldRuns = true;
    double m_lastRunMs = 0;                 // wall time of the last completed (not cancelled) run
    std::map<quint64, qint64> m_requestNs;  // request time of the ids still in flight
};

}  // namespace hppm::ui
