#include "hppm/serial/SimSession.h"

namespace hppm::robot {

SimSession::SimSession(RobotProfile profile, SimOptions options, int delayMs, QObject* parent)
    : QObject(parent), m_robot(std::move(profile), options), m_delayMs(std::max(0, delayMs)) {
    m_clock.start();
    m_timer.setInterval(kPollMs);
    connect(&m_timer, &QTimer::timeout, this, &SimSession::poll);
    m_timer.start();
}

void SimSession::sendBanner() {
    m_pending.emplace_back(now() + m_delayMs * 1e-3, QByteArray::fromStdString(m_robot.banner()));
    poll();
}

void SimSession::input(const QByteArray& bytes) {
    m_robot.feed(std::string_view(bytes.constData(), static_cast<size_t>(bytes.size())), now());
    collect();
    poll();
}

void SimSession::collect() {
    if (m_robot.hangupRequested()) {
        m_robot.clearHangup();
        m_robot.clearInput();
        m_robot.takeOutput();
        m_pending.clear();
        emit hangup();
        return;
    }
    const std::string out = m_robot.takeOutput();
    if (!out.empty()) m_pending.emplace_back(now() + m_delayMs * 1e-3, QByteArray::fromStdString(out));
}

void SimSession::poll() {
    m_robot.tick(now());
    collect();
    const double t = now();
    while (!m_pending.empty() && m_pending.front().first <= t) {
        const QByteArray b = m_pending.front().second;
        m_pending.pop_front();
        emit output(b);
    }
}

}  // namespace hppm::robot
