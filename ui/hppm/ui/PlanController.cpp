#include "hppm/ui/PlanController.h"

#include <QtConcurrent/QtConcurrentRun>

namespace hppm::ui {

PlanController::PlanController(QObject* parent) : QObject(parent) {
    qRegisterMetaType<hppm::PlanResult>();
    m_pool.setMaxThreadCount(1);
    connect(&m_watcher, &QFutureWatcher<PlanResult>::finished, this, &PlanController::onFinished);
}

PlanController::~PlanController() {
    cancel();
    waitForIdle();
}

quint64 PlanController::request(const Scenario& s, const PlanOverrides& o) {
    Job job{s, o, ++m_latest};
    m_requestClock.start();
    if (m_running) {
        m_stop->store(true);
        m_pending = std::move(job);
    } else {
        start(std::move(job));
    }
    return m_latest;
}

void PlanController::cancel() {
    m_pending.reset();
    if (m_running) m_stop->store(true);
    m_latest = m_latest + 1;  // nothing outstanding is the newest any more
}

double PlanController::msSinceRequest() const {
    return m_requestClock.isValid() ? static_cast<double>(m_requestClock.nsecsElapsed()) * 1e-6 : 0.0;
}

void PlanController::waitForIdle() {
    m_pool.waitForDone();
    m_watcher.waitForFinished();
}

void PlanController::start(Job job) {
    m_stop = std::make_shared<std::atomic<bool>>(false);
    m_running = true;
    m_runningId = job.id;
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
    if (m_pending) {
        Job next = std::move(*m_pending);
        m_pending.reset();
        start(std::move(next));
        return;
    }
    if (id != m_latest) return;
    m_lastLatencyMs = msSinceRequest();
    emit planFinished(m_watcher.result(), id);
}

}  // namespace hppm::ui
