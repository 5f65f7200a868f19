#include "hppm/serial/SimTransport.h"

namespace hppm::robot {

SimTransport::SimTransport(RobotProfile profile, SimOptions options, int delayMs, QObject* parent)
    : Transport(parent), m_session(std::make_unique<SimSession>(std::move(profile), options, delayMs)) {
    // Output is delivered from the event loop, as bytes from a wire would be: no re-entrant call chains.
    connect(
        m_session.get(), &SimSession::output, this,
        [this](const QByteArray& b) {
            if (m_open) emit received(b);
        },
        Qt::QueuedConnection);
    connect(m_session.get(), &SimSession::hangup, this, [this] {
        if (!m_open) return;
        m_open = false;
        emit closed(QStringLiteral("the simulated robot hung up"));
    });
}

void SimTransport::open() {
    m_open = true;
    emit opened();
    m_session->sendBanner();
}

void SimTransport::close() {
    if (!m_open) return;
    m_open = false;
    emit closed(QString());
}

void SimTransport::write(const QByteArray& bytes) {
    if (m_open) m_session->input(bytes);
}

}  // namespace hppm::robot
