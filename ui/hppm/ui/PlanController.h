#pragma once
// Runs the planner on a worker thread; the newest request wins, stale runs are cancelled and stale results
// dropped. Interactive requests (a slider drag) stop early when the branch is clearly lost.

#include <QElapsedTimer>
#include <QFutureWatcher>
#include <QObject>
#include <QThreadPool>
#include <atomic>
#include <map>
#include <memory>
#include <optional>

#include "hppm/method/Planner.h"

Q_DECLARE_METATYPE(hppm::PlanResult)

namespace hppm::ui {

/// How a request is run.
enum class PlanMode {
    Full,         // the scenario's settings, verified
    Interactive,  // a preview during a drag: capped (EarlyStop), a failed attempt is not verified
};

/// Why an interactive run ended early (None: it did not, or the run was not interactive).
enum class EarlyStop {
    None,
    StepCap,  // more spheres than kInteractiveStepFactor x the last good run's (+ kInteractiveStepSlack)
    TimeCap,  // still tracking after interactiveTimeCapMs() (default kInteractiveMs) of wall time
};
const char* earlyStopName(EarlyStop e);  // "none", "step_cap", "time_cap"

/// Interactive caps: a run that needs more than this is not a path the user can follow during a drag.
constexpr double kInteractiveMs = 25.0;
constexpr int kInteractiveStepFactor = 3;
constexpr int kInteractiveStepSlack = 100;

/// Plans on one worker thread. Every request gets an id (increasing from 1); its result is emitted with that
/// id, and only while it is the newest request: a result that a newer request has superseded is dropped, so a
/// result is never paired with a newer scenario. A request made while a job runs cancels that job (through
/// its StopFn) and is queued (replacing any queued one), so a burst of changes costs at most the running
/// job's wind-down plus the newest.
class PlanController : public QObject {
    Q_OBJECT
public:
    explicit PlanController(QObject* parent = nullptr);
    ~PlanController() override;

    /// Starts (or queues) a plan of `s`. Returns the request's id.
    quint64 request(const Scenario& s, const PlanOverrides& o = {}, PlanMode mode = PlanMode::Full);
    /// Cancels the running job and drops a queued one (no planFinished is emitted for them).
    void cancel();
    bool busy() const { return m_running; }
    quint64 latestRequest() const { return m_latest; }
    /// Milliseconds since request `id` was made (0 for unknown ids): request -> now, for latency figures.
    double msSinceRequest(quint64 id) const;
    /// How the newest emitted result ended early (EarlyStop::None for a full run or an uncapped one).
    EarlyStop lastEarlyStop() const { return m_lastEarlyStop; }
    PlanMode lastMode() const { return m_lastMode; }
    /// Spheres of the last run that reached the goal (0 before one): the interactive step cap's base.
    int lastGoodSteps() const { return m_lastGoodSteps; }
    /// Forgets the last good run (a new scenario was opened: its step count says nothing about this one).
    void resetHistory() { m_lastGoodSteps = 0; }
    /// The interactive wall-time cap for requests made from now on (default kInteractiveMs). Tests set it so
    /// that what they check does not depend on how loaded the machine is.
    void setInteractiveTimeCapMs(double ms) { m_timeCapMs = ms; }
    double interactiveTimeCapMs() const { return m_timeCapMs; }
    /// Results dropped so far: superseded by a newer request (or cancel()) before they could be emitted.
    int droppedResults() const { return m_dropped; }
    /// Blocks until no job runs (for shutdown and tests).
    void waitForIdle();

signals:
    /// The newest request's result (on the GUI thread); requestId == latestRequest() when it is emitted.
    void planFinished(const hppm::PlanResult& result, quint64 requestId);
    /// A run started on the worker (the UI shows "planning...").
    void planStarted(quint64 requestId);

private:
    struct Job {
        Scenario scenario;
        PlanOverrides overrides;
        quint64 id = 0;
        PlanMode mode = PlanMode::Full;
        int stepCap = 0;   // interactive: the step cap set in overrides.maxSteps (0: none)
        int stepBase = 0;  // the last good run's spheres it was derived from
    };
    struct Outcome {
        PlanResult result;
        bool timeCapped = false;  // the interactive time cap stopped it
    };
    Job makeJob(const Scenario& s, const PlanOverrides& o, PlanMode mode);
    void start(Job job);
    void onFinished();
    EarlyStop nameEarlyStop(PlanResult& r, bool timeCapped) const;

    QThreadPool m_pool;
    QFutureWatcher<Outcome> m_watcher;
    std::shared_ptr<std::atomic<bool>> m_stop;
    std::optional<Job> m_pending;
    struct Running {
        quint64 id = 0;
        PlanMode mode = PlanMode::Full;
        int stepCap = 0, stepBase = 0;
        double timeCapMs = kInteractiveMs;
    } m_run;  // the running (or last) job, without its scenario
    bool m_running = false;
    quint64 m_latest = 0;
    QElapsedTimer m_clock;                  // monotonic, started once
    std::map<quint64, qint64> m_requestNs;  // request time of the ids still in flight
    EarlyStop m_lastEarlyStop = EarlyStop::None;
    PlanMode m_lastMode = PlanMode::Full;
    int m_lastGoodSteps = 0;
    int m_dropped = 0;
    double m_timeCapMs = kInteractiveMs;
};

}  // namespace hppm::ui
