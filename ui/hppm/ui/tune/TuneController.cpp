#include "hppm/ui/tune/TuneController.h"

#include <QMutexLocker>
#include <QtConcurrent/QtConcurrentRun>

namespace hppm::ui {

TuneController::TuneController(QObject* parent) : QObject(parent) {
    qRegisterMetaType<hppm::tune::TuneProgress>();
    qRegisterMetaType<hppm::tune::TuneResult>();
    m_pool.setMaxThreadCount(1);
    m_timer.setInterval(250);
    connect(&m_timer, &QTimer::timeout, this, &TuneController::deliverProgress);
    connect(&m_watcher, &QFutureWatcher<tune::TuneResult>::finished, this, &TuneController::onFinished);
}

TuneController::~TuneController() {
    if (m_stop) m_stop->store(true);
    waitForIdle();
}

bool TuneController::start(const Scenario& s, const tune::TuneOptions& o, bool reportPlanes) {
    if (m_running) return false;
    m_stop = std::make_shared<std::atomic<bool>>(false);
    m_mail = std::make_shared<Mailbox>();
    m_running = true;
    tune::TuneOptions opt = o;
    opt.reportPlanes = reportPlanes;
    auto stop = m_stop;
    auto mail = m_mail;
    m_timer.start();
    m_watcher.setFuture(QtConcurrent::run(&m_pool, [s, opt, stop, mail]() {
        return tune::autoTune(
            s, opt, [stop] { return stop->load(std::memory_order_relaxed); },
            [mail](const tune::TuneProgress& p) {
                // Only shared pointers and small vectors are copied here: the worker never waits on the GUI.
                QMutexLocker lock(&mail->mutex);
                const bool showsChannel = p.connected && !p.targetPath.empty();
                if (mail->latest && mail->keepChannel && !showsChannel && mail->latest->plane != p.plane) {
                    // Keep the connected plane on screen for one interval; update only the counters.
                    mail->latest->stage = p.stage;
                    mail->latest->planesTried = p.planesTried;
                    mail->latest->planesConnected = p.planesConnected;
                    mail->latest->candidatesTracked = p.candidatesTracked;
                    mail->latest->seconds = p.seconds;
                    return;
                }
                mail->latest = p;
                mail->keepChannel = showsChannel;
            });
    }));
    return true;
}

void TuneController::cancel() {
    if (m_running && m_stop) m_stop->store(true);
}

void TuneController::waitForIdle() {
    m_pool.waitForDone();
    m_watcher.waitForFinished();
}

void TuneController::deliverProgress() {
    if (!m_mail) return;
    std::optional<tune::TuneProgress> p;
    {
        QMutexLocker lock(&m_mail->mutex);
        p.swap(m_mail->latest);
        m_mail->keepChannel = false;
    }
    if (p) emit progressed(*p);
}

void TuneController::onFinished() {
    m_timer.stop();
    deliverProgress();  // the last snapshot before the result
    m_running = false;
    const bool cancelled = m_stop && m_stop->load();
    tune::TuneResult r = m_watcher.result();
    if (cancelled && r.ok) {  // found in the very instant of Cancel: the user asked for nothing to change
        r.ok = false;
        r.reason = "cancelled (a result found at the same moment was discarded)";
    }
    emit finished(r, cancelled);
}

}  // namespace hppm::ui
