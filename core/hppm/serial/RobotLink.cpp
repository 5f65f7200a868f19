#include "hppm/serial/RobotLink.h"

#include <stdexcept>

namespace hppm::robot {

RobotLink::RobotLink(Transport* transport, QObject* parent) : QObject(parent), m_transport(transport) {
    m_timeout.setSingleShot(true);
    connect(&m_timeout, &QTimer::timeout, this, [this] { finish(timeoutWords()); });
    connect(m_transport, &Transport::opened, this, [this] { m_rxSinceOpen = 0; });
    connect(m_transport, &Transport::received, this, &RobotLink::onReceived);
    connect(m_transport, &Transport::closed, this, &RobotLink::onClosed);
}

void RobotLink::command(const QString& line, int timeoutMs, bool echo) {
    m_queue.push_back({line, timeoutMs, echo});
    if (!m_active) sendNext();
}

void RobotLink::sendNext() {
    while (!m_active && !m_queue.empty()) {
        const Pending p = m_queue.front();
        m_queue.pop_front();
        if (!m_transport->isOpen()) {
            emit commandFinished(p.line, {}, QStringLiteral("not connected"));
            continue;
        }
        std::string bytes;
        try {
            bytes = encodeCommand(p.line.toStdString());
        } catch (const std::invalid_argument& e) {
            emit commandFinished(p.line, {}, QString::fromUtf8(e.what()));
            continue;
        }
        m_active = true;
        m_exchange.begin(p.line.toStdString(), p.echo);
        m_decoder.setPending(p.line.toStdString());
        m_activeTimeoutMs = p.timeoutMs;
        m_rxActive = 0;
        m_droppedAtStart = m_decoder.droppedBytes();
        m_lineSeen = false;
        m_timeout.start(p.timeoutMs);
        emit traffic(QStringLiteral("tx"), p.line);
        m_transport->write(QByteArray::fromStdString(bytes));
    }
}

QString RobotLink::timeoutWords() const {
    const QString base = QStringLiteral("timeout: no prompt within %1 ms").arg(m_activeTimeoutMs);
    if (m_rxActive == 0) return base + QStringLiteral(" (nothing was received)");
    const long noise = m_decoder.droppedBytes() - m_droppedAtStart;
    if (!m_lineSeen && noise > 0) {
        return base + QStringLiteral(
                          " (only line noise was received: %1 unreadable bytes; is the baud rate "
                          "right?)")
                          .arg(noise);
    }
    return base;
}

void RobotLink::finish(const QString& error) {
    if (!m_active) return;
    m_timeout.stop();
    m_active = false;
    const QString line = QString::fromStdString(m_exchange.line());
    QStringList reply;
    for (const std::string& r : m_exchange.reply()) reply << QString::fromStdString(r);
    m_exchange.clear();
    m_decoder.setPending({});
    emit commandFinished(line, reply, error);
    sendNext();
}

int RobotLink::outstanding(const QString& line) const {
    int n = m_active && QString::fromStdString(m_exchange.line()) == line ? 1 : 0;
    for (const Pending& p : m_queue) n += p.line == line ? 1 : 0;
    return n;
}

void RobotLink::halt() {
    // Ctrl-Z goes out before anything else; what was waiting is not sent.
    const std::deque<Pending> dropped = std::exchange(m_queue, {});
    if (m_transport->isOpen()) m_transport->write(QByteArray(1, kHaltByte));
    emit traffic(QStringLiteral("tx"), QStringLiteral("^Z (halt)"));
    for (const Pending& p : dropped) emit commandFinished(p.line, {}, QStringLiteral("halted (not sent)"));
}

void RobotLink::clearQueue() {
    m_queue.clear();
}

void RobotLink::onReceived(const QByteArray& bytes) {
    m_rxSinceOpen += bytes.size();
    if (m_active) m_rxActive += bytes.size();
    std::vector<Event> events;
    m_decoder.feed(std::string_view(bytes.constData(), static_cast<size_t>(bytes.size())), events);
    for (const Event& e : events) {
        if (m_active && e.kind != Event::Kind::Noise) m_lineSeen = true;
        if (e.kind != Event::Kind::Prompt) {
            emit traffic(e.kind == Event::Kind::Error   ? QStringLiteral("err")
                         : e.kind == Event::Kind::Noise ? QStringLiteral("noise")
                         : e.kind == Event::Kind::Echo  ? QStringLiteral("echo")
                                                        : QStringLiteral("rx"),
                         QString::fromStdString(e.text));
        }
        if (m_active && m_exchange.onEvent(e)) {
            finish(m_exchange.state() == Exchange::State::Failed ? QString::fromStdString(m_exchange.error())
                                                                 : QString());
        }
    }
}

void RobotLink::onClosed(const QString& reason) {
    const QString why =
        reason.isEmpty() ? QStringLiteral("disconnected") : QStringLiteral("disconnected: ") + reason;
    emit traffic(QStringLiteral("info"), why);
    m_decoder.reset();
    const std::deque<Pending> dropped = std::exchange(m_queue, {});
    finish(why);
    for (const Pending& p : dropped) emit commandFinished(p.line, {}, why);
}

}  // namespace hppm::robot
