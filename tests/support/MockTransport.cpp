#include "MockTransport.h"

#include <utility>

namespace hppm::robot {

void MockTransport::open() {
    if (!m_openFailure.isEmpty()) {
        emit failed(std::exchange(m_openFailure, QString()));
        return;
    }
    m_open = true;
    emit opened();
}

void MockTransport::close() {
    if (!m_open) return;
    m_open = false;
    emit closed(QString());
}

void MockTransport::write(const QByteArray& bytes) {
    if (!m_open) return;
    m_written += bytes;
    emit wrote(bytes);
}

QByteArray MockTransport::takeWritten() {
    return std::exchange(m_written, QByteArray());
}

void MockTransport::injectDisconnect(const QString& reason) {
    if (!m_open) return;
    m_open = false;
    emit closed(reason);
}

}  // namespace hppm::robot
