#include "hppm/ui/PlanController.h"

#include <QtConcurrent/QtConcurrentRun>
#include <algorithm>
#include <chrono>
#include <string>

#include "hppm/geometry/TipGoal.h"

namespace hppm::ui {

const char* earlyStopName(EarlyStop e) {
    switch (e) {
        case EarlyStop::StepCap:
            return "step_cap";
        case EarlyStop::TimeCap:
            return "time_cap";
        case EarlyStop::None:
            break;
    }
    return "none";
}

PlanController::PlanController(QObject* parent) : QObject(parent) {
    qRegisterMetaType<hppm::PlanResult>();
    m_pool.setMaxThreadCount(1);
    m_clock.start();
    connect(&m_watcher, &QFutureWatcher<Outcome>::finished, this, &PlanController::onFinished);
}

PlanController::~PlanController() {
    cancel();
    waitForIdle();
}

PlanController::Job PlanController::makeJob(const Scenario& s, const PlanOverrides& o, PlanMode mode) {
    Job job{s, o, ++m_latest, mode, 0, 0};
    if (mode == PlanMode::Interactive) {
        // A preview: a failed attempt is drawn, not exported, so its (long) verification is skipped; and a
        // branch that needs several times the spheres of the last good run is taken as lost.
        job.overrides.verifyFailed = false;
        const int full = o.maxSteps.value_or(s.planner.maxSteps);
        if (m_lastGoodSteps > 0) {
            const int cap = kInteractiveStepFactor * m_lastGoodSteps + kInteractiveStepSlack;
            if (cap < full) {
                job.overrides.maxSteps = cap;
                job.stepCap = cap;
                job.stepBase = m_lastGoodSteps;
            }
        }
    }
    return job;
}

quint64 PlanController::request(const Scenario& s, const PlanOverrides& o, PlanMode mode) {
    Job job = makeJob(s, o, mode);
    m_requestNs[job.id] = m_clock.nsecsElapsed();
    if (m_running) {
        m_stop->store(true);  // its result would be stale: stop it at its next step
        m_pending = std::move(job);
    } else {
        start(std::move(job));
    }
    return m_latest;
}

void PlanController::cancel() {
    m_pending.reset();
    if (m_running) m_stop->store(true);
    ++m_latest;  // nothing outstanding is the newest any more
}

double PlanController::msSinceRequest(quint64 id) const {
    const auto it = m_requestNs.find(id);
    return it == m_requestNs.end() ? 0.0 : static_cast<double>(m_clock.nsecsElapsed() - it->second) * 1e-6;
}

void PlanController::waitForIdle() {
    m_pool.waitForDone();
    m_watcher.waitForFinished();
}

void PlanController::start(Job job) {
    m_stop = std::make_shared<std::atomic<bool>>(false);
    m_running = true;
    m_run = {job.id, job.mode, job.stepCap, job.stepBase, m_timeCapMs};
    emit planStarted(job.id);
    const bool capped = job.mode == PlanMode::Interactive;
    const auto limit = std::chrono::duration<double, std::milli>(m_run.timeCapMs);
    m_watcher.setFuture(QtConcurrent::run(&m_pool, [job = std::move(job), stop = m_stop, capped, limit]() {
        Outcome out;
        const auto t0 = std::chrono::steady_clock::now();
        auto stopFn = [&] {
            if (stop->load(std::memory_order_relaxed)) return true;
            if (capped && std::chrono::steady_clock::now() - t0 > limit) {
                out.timeCapped = true;
                return true;
            }
            return false;
        };
        // A tip target without a valid pose (the document holds the pose to draw) is refused, not planned to.
        const auto tip = job.scenario.hasTipTargets()
                             ? checkTipTargets(job.scenario, Validity::forScenario(job.scenario))
                             : std::nullopt;
        if (tip) {
            out.result.status = Status::InvalidInput;
            out.result.reason = tip->text();
            return out;
        }
        out.result = hppm::plan(job.scenario, job.overrides, stopFn);
        // Capped only if the run did end on the stop (the cap may trip just as the run ends anyway).
        out.timeCapped = out.timeCapped && out.result.status == Status::Cancelled;
        return out;
    }));
}

EarlyStop PlanController::nameEarlyStop(PlanResult& r, bool timeCapped) const {
    if (m_run.mode != PlanMode::Interactive) return EarlyStop::None;
    const char* tail = "; the full run follows when the drag ends";
    if (timeCapped) {
        r.reason = "interactive stop (" + std::string(earlyStopName(EarlyStop::TimeCap)) +
                   "): still tracking after " + std::to_string(static_cast<int>(m_run.timeCapMs)) +
                   " ms, at " + std::to_string(r.totals.steps) + " spheres" + tail;
        return EarlyStop::TimeCap;
    }
    if (m_run.stepCap > 0 && r.status == Status::MaxSteps) {
        r.reason = "interactive stop (" + std::string(earlyStopName(EarlyStop::StepCap)) +
                   "): the branch looks lost after " + std::to_string(m_run.stepCap) +
                   " spheres in a segment (" + std::to_string(kInteractiveStepFactor) +
                   " x the last good run's " + std::to_string(m_run.stepBase) + " + " +
                   std::to_string(kInteractiveStepSlack) + ")" + tail;
        return EarlyStop::StepCap;
    }
    return EarlyStop::None;
}

void PlanController::onFinished() {
    m_running = false;
    const quint64 id = m_run.id;
    const bool cancelled = m_stop->load();
    Outcome out = m_watcher.result();
    if (m_pending) {
        Job next = std::move(*m_pending);
        m_pending.reset();
        start(std::move(next));
    }
    // Forget request times of everything older than the result (they can no longer be emitted).
    m_requestNs.erase(m_requestNs.begin(), m_requestNs.lower_bound(id));
    if (cancelled || id != m_latest) {  // superseded: never paired with the newer scenario
        ++m_dropped;
        return;
    }
    PlanResult& r = out.result;
    if (r.ok()) m_lastGoodSteps = r.totals.steps;
    m_lastMode = m_run.mode;
    m_lastEarlyStop = nameEarlyStop(r, out.timeCapped);
    emit planFinished(r, id);
    m_requestNs.erase(id);
}

}  // namespace hppm::ui
