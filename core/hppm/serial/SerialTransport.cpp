#include "hppm/serial/SerialTransport.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <QFile>
#include <QFileInfo>
#include <QSerialPort>
#include <cerrno>
#include <cstring>

namespace hppm::robot {

QString whyNotASerialPort(const QString& device) {
    const QByteArray path = QFile::encodeName(device);
    struct stat st {};
    if (::stat(path.constData(), &st) != 0) {
        return errno == ENOENT ? QStringLiteral("does not exist")
                               : QString::fromLocal8Bit(std::strerror(errno));
    }
    if (S_ISDIR(st.st_mode)) return QStringLiteral("is a folder, not a serial device");
    if (S_ISREG(st.st_mode)) return QStringLiteral("is a regular file, not a serial device");
    if (!S_ISCHR(st.st_mode)) return QStringLiteral("is not a serial device (not a character device)");
    // A character device that is no terminal (/dev/null, /dev/zero) has no line settings: Qt's open fails
    // with "Inappropriate ioctl for device".
    const int fd = ::open(path.constData(), O_RDONLY | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
    if (fd < 0) return {};  // the open that follows reports why
    const bool tty = ::isatty(fd) == 1;
    ::close(fd);
    return tty ? QString() : QStringLiteral("is a character device but not a serial device (not a terminal)");
}

QString resolvePortDevice(const QString& typed, QString* error) {
    auto refuse = [&](const QString& why) {
        if (error) *error = QStringLiteral("port: ") + why;
        return QString();
    };
    const QString name = typed.trimmed();
    if (name.isEmpty()) return refuse(QStringLiteral("empty; enter a device path such as /dev/ttyUSB0"));
    const QString path = name.contains(QLatin1Char('/')) ? name : QStringLiteral("/dev/") + name;
    const QFileInfo fi(path);
    if (fi.isSymLink() && !fi.exists()) {
        return refuse(QStringLiteral("%1 is a symbolic link to %2, which does not exist")
                          .arg(path, fi.symLinkTarget()));
    }
    if (!fi.exists()) return refuse(QStringLiteral("%1 does not exist").arg(path));
    const QString device = fi.canonicalFilePath();
    if (const QString why = whyNotASerialPort(device); !why.isEmpty()) {
        const QString shown = device == path ? path : QStringLiteral("%1 (-> %2)").arg(path, device);
        return refuse(QStringLiteral("%1 %2").arg(shown, why));
    }
    return device;
}

// Owns the QSerialPort; every slot runs on the transport's thread.
class SerialWorker : public QObject {
    Q_OBJECT
public:
    SerialWorker(QString port, SerialSettings s) : m_name(std::move(port)), m_settings(std::move(s)) {}

public slots:
    void doOpen() {
        if (!m_port) {
            m_port = new QSerialPort(this);
            connect(m_port, &QSerialPort::readyRead, this, [this] { emit received(m_port->readAll()); });
            connect(m_port, &QSerialPort::errorOccurred, this, &SerialWorker::onError);
        }
        m_port->setPortName(m_name);
        m_port->setBaudRate(m_settings.baud);
        m_port->setDataBits(m_settings.dataBits == 7 ? QSerialPort::Data7 : QSerialPort::Data8);
        m_port->setParity(m_settings.parity == 'E'   ? QSerialPort::EvenParity
                          : m_settings.parity == 'O' ? QSerialPort::OddParity
                                                     : QSerialPort::NoParity);
        m_port->setStopBits(m_settings.stopBits == 2 ? QSerialPort::TwoStop : QSerialPort::OneStop);
        m_port->setFlowControl(m_settings.flow == "hardware"   ? QSerialPort::HardwareControl
                               : m_settings.flow == "software" ? QSerialPort::SoftwareControl
                                                               : QSerialPort::NoFlowControl);
        if (!m_port->open(QIODevice::ReadWrite)) {
            emit failed(m_name + QStringLiteral(": ") + openFailure());
            return;
        }
        emit opened();
    }
    void doClose() {
        if (m_port && m_port->isOpen()) {
            m_port->close();
            emit closed(QString());
        }
    }
    void doWrite(const QByteArray& b) {
        if (m_port && m_port->isOpen()) m_port->write(b);
    }

signals:
    void opened();
    void received(const QByteArray& bytes);
    void closed(const QString& reason);
    void failed(const QString& message);

private:
    // As QSerialPort does: a bare name is a device in /dev.
    QString devicePath() const {
        return m_name.contains(QLatin1Char('/')) ? m_name : QStringLiteral("/dev/") + m_name;
    }

    // Why the open failed, in words (Qt's errno text is misleading here: "Inappropriate ioctl for device"
    // for a file that is not a terminal).
    QString openFailure() const {
        const QString device = devicePath();
        if (const QString why = whyNotASerialPort(device); !why.isEmpty()) return why;
        const QString qt = m_port->errorString();
        switch (m_port->error()) {
            case QSerialPort::DeviceNotFoundError:
                return QStringLiteral("does not exist");
            case QSerialPort::PermissionError:
                if (::access(QFile::encodeName(device).constData(), R_OK | W_OK) != 0) {
                    return QStringLiteral(
                        "permission denied: this user may not open it (on Debian, add the user to the "
                        "'dialout' group and log in again)");
                }
                return QStringLiteral("in use by another program (%1)").arg(qt);
            case QSerialPort::OpenError:
                return QStringLiteral("already open");
            default:
                return qt.isEmpty() ? QStringLiteral("cannot be opened") : qt;
        }
    }

    void onError(QSerialPort::SerialPortError e) {
        if (e == QSerialPort::NoError || e == QSerialPort::TimeoutError || !m_port->isOpen()) return;
        // Any other error on an open port ends the session. A hang-up reads as ResourceError or, when the
        // read found the end of the line, ReadError, with whatever errno was left over ("Inappropriate ioctl
        // for device"): name the cause instead.
        const QString qt = m_port->errorString();
        m_port->close();
        QString why;
        if (e == QSerialPort::ResourceError || e == QSerialPort::ReadError) {
            why = QFileInfo::exists(devicePath())
                      ? QStringLiteral(
                            "the line was hung up: the other end closed it (the controller switched off or "
                            "reset, the cable pulled, or the program serving the port ended)")
                      : QStringLiteral(
                            "the line was hung up: the device %1 is gone (unplugged, or the program serving "
                            "it ended)")
                            .arg(devicePath());
        } else {
            why = QStringLiteral("serial port error: %1").arg(qt.isEmpty() ? QStringLiteral("unknown") : qt);
        }
        emit closed(why);
    }

    QString m_name;
    SerialSettings m_settings;
    QSerialPort* m_port = nullptr;
};

SerialTransport::SerialTransport(QString port, SerialSettings settings, QObject* parent)
    : Transport(parent), m_port(std::move(port)), m_settings(std::move(settings)) {
    m_worker = new SerialWorker(m_port, m_settings);
    m_worker->moveToThread(&m_thread);
    connect(&m_thread, &QThread::finished, m_worker, &QObject::deleteLater);
    connect(m_worker, &SerialWorker::opened, this, [this] {
        m_open = true;
        emit opened();
    });
    connect(m_worker, &SerialWorker::received, this, &Transport::received);
    connect(m_worker, &SerialWorker::closed, this, [this](const QString& r) {
        m_open = false;
        emit closed(r);
    });
    connect(m_worker, &SerialWorker::failed, this, &Transport::failed);
    m_thread.setObjectName(QStringLiteral("serial ") + m_port);
    m_thread.start();
}

SerialTransport::~SerialTransport() {
    QMetaObject::invokeMethod(m_worker, "doClose", Qt::BlockingQueuedConnection);
    m_thread.quit();
    m_thread.wait();
}

void SerialTransport::open() {
    QMetaObject::invokeMethod(m_worker, "doOpen", Qt::QueuedConnection);
}

void SerialTransport::close() {
    QMetaObject::invokeMethod(m_worker, "doClose", Qt::QueuedConnection);
}

void SerialTransport::write(const QByteArray& bytes) {
    QMetaObject::invokeMethod(m_worker, "doWrite", Qt::QueuedConnection, Q_ARG(QByteArray, bytes));
}

}  // namespace hppm::robot

#include "SerialTransport.moc"
