#include "hppm/serial/PtyServer.h"

#include <fcntl.h>
#include <termios.h>
#include <unistd.h>

#include <QFile>
#include <QTimer>
#include <cerrno>
#include <cstdlib>
#include <cstring>

namespace hppm::robot {

PtyServer::PtyServer(SimSession* session, QString linkPath, QObject* parent)
    : QObject(parent), m_session(session), m_link(std::move(linkPath)) {
    connect(m_session, &SimSession::output, this, &PtyServer::writeOut);
    connect(m_session, &SimSession::hangup, this, &PtyServer::onHangup);
}

PtyServer::~PtyServer() {
    closePty();
    if (!m_link.isEmpty()) QFile::remove(m_link);
}

bool PtyServer::start(QString* error) {
    if (!openPty(error)) return false;
    m_session->sendBanner();
    return true;
}

bool PtyServer::openPty(QString* error) {
    auto sysError = [&](const char* what) {
        if (error)
            *error = QStringLiteral("%1: %2").arg(QLatin1String(what),
                                                  QString::fromLocal8Bit(std::strerror(errno)));
        closePty();
        return false;
    };
    m_master = posix_openpt(O_RDWR | O_NOCTTY);
    if (m_master < 0) return sysError("posix_openpt");
    if (grantpt(m_master) != 0) return sysError("grantpt");
    if (unlockpt(m_master) != 0) return sysError("unlockpt");
    const char* name = ptsname(m_master);
    if (!name) return sysError("ptsname");
    m_device = QString::fromLocal8Bit(name);
    m_slave = ::open(name, O_RDWR | O_NOCTTY);
    if (m_slave < 0) return sysError("open slave");
    // Raw line discipline: no echo or CR/LF translation by the kernel; the simulator does its own echo.
    termios t{};
    if (tcgetattr(m_slave, &t) != 0) return sysError("tcgetattr");
    cfmakeraw(&t);
    cfsetispeed(&t, B57600);
    cfsetospeed(&t, B57600);
    if (tcsetattr(m_slave, TCSANOW, &t) != 0) return sysError("tcsetattr");
    const int flags = fcntl(m_master, F_GETFL);
    if (flags < 0 || fcntl(m_master, F_SETFL, flags | O_NONBLOCK) != 0) return sysError("fcntl");
    m_notifier = std::make_unique<QSocketNotifier>(m_master, QSocketNotifier::Read);
    connect(m_notifier.get(), &QSocketNotifier::activated, this, &PtyServer::onReadable);
    if (!m_link.isEmpty()) {
        QFile::remove(m_link);
        if (!QFile::link(m_device, m_link)) {
            if (error) *error = QStringLiteral("cannot create the symlink %1").arg(m_link);
            closePty();
            return false;
        }
    }
    emit serving(m_device);
    return true;
}

void PtyServer::closePty() {
    m_notifier.reset();
    if (m_slave >= 0) ::close(m_slave);
    if (m_master >= 0) ::close(m_master);
    m_slave = m_master = -1;
    m_backlog.clear();
}

void PtyServer::onReadable() {
    char buf[4096];
    for (;;) {
        const ssize_t n = ::read(m_master, buf, sizeof buf);
        if (n > 0) {
            m_session->input(QByteArray(buf, static_cast<qsizetype>(n)));
            if (m_master < 0) return;  // the input made it hang up
            continue;
        }
        if (n < 0 && errno == EINTR) continue;
        return;  // EAGAIN, or EIO with no client: nothing to read now
    }
}

void PtyServer::writeOut(const QByteArray& bytes) {
    if (m_master < 0) return;
    m_backlog += bytes;
    while (!m_backlog.isEmpty()) {
        const ssize_t n = ::write(m_master, m_backlog.constData(), static_cast<size_t>(m_backlog.size()));
        if (n > 0) {
            m_backlog.remove(0, static_cast<qsizetype>(n));
            continue;
        }
        if (n < 0 && errno == EINTR) continue;
        // Buffer full (no client reading): keep at most 64 KiB, as a real UART would lose the rest.
        if (m_backlog.size() > 65536) m_backlog = m_backlog.right(65536);
        QTimer::singleShot(SimSession::kPollMs, this, [this] { writeOut({}); });
        return;
    }
}

void PtyServer::onHangup() {
    closePty();
    emit hungUp();
    // Like a modem line dropping and coming back: a new device after a short pause.
    QTimer::singleShot(200, this, [this] {
        QString err;
        if (openPty(&err)) {
            m_session->sendBanner();
        } else {
            qWarning("hppm sim: cannot reopen the pty: %s", qPrintable(err));
        }
    });
}

}  // namespace hppm::robot
