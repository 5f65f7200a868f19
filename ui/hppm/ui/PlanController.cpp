#include "hppm/ui/PlanController.h"

#include <QtConcurrent/QtConcurrentRun>

namespace hppm::ui {

PlanController::PlanController(QObject* parent) : QObject(parent) {
    qRegisterMetaType<hppm::PlanResult>();
    m_pool.setMaxThreadCount(1);
    m_clock.start();
    connect(&m_watcher, &QFutureWatcher<PlanResult>::finished, this, &PlanController::onFinished);
}

PlanController::~PlanController() {
    cancel();
    waitForIdle();
}

quint64 PlanController::request(const Scenario& s, const PlanOverrides& o) {
    Job job{s, o, ++m_latest};
    m_requestNs[job.id] = m_clock.nsecsElapsed();
    if (m_running) {
        const double runningMs = static_cast<double>(m_clock.nsecsElapsed() - m_runStartNs) * 1e-6;
        if (!m_finishOldRuns || m_lastRunMs <= 0 || runningMs < 0.5 * m_lastRunMs) m_stop->store(true);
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
    m_runningId = job.id;
    m_runStartNs = m_clock.nsecsElapsed();
    auto stop = m_stop;
    emit planStarted(job.id);
    m_watcher.setFuture(QtConcurrent::run(&m_pool, [job = std::move(job), stop]() {
        return hppm::plan(job.scenario, job.overrides,
                          [stop] { return stop->load(std::memory_order_relaxed); });
    }));
}

void PlanController::onFinished() {
    m_running = false;
    const quint64 id = m_runningId;
    const bool cancelled = m_stop->load();
    PlanResult r = m_watcher.result();
    if (!cancelled) m_lastRunMs = r.seconds * 1e3;  // worker time, not when the GUI thread got round to it
    if (m_pending) {
        Job next = std::move(*m_pending);
        m_pending.reset();
        start(std::move(next));
    }
    // Forget request times of everything older than the result (they can no longer be emitted).
    m_requestNs.erase(m_requestNs.begin(), m_requestNs.lower_bound(id));
    if (cancelled || id > m_latest) return;
    emit planFinished(r, id);
    if (id == m_latest) m_requestNs.erase(id);
}

}  // namespace hppm::ui
