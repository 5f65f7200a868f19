#include "hppm/serial/SerialTransport.h"

#include <sys/stat.h>

#include <QFileInfo>
#include <QSerialPort>

namespace hppm::robot {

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
    struct stat st {};
    if (::stat(device.toLocal8Bit().constData(), &st) != 0 || !S_ISCHR(st.st_mode)) {
        const QString shown = device == path ? path : QStringLiteral("%1 (-> %2)").arg(path, device);
        return refuse(QStringLiteral("%1 is not a serial device (not a character device)").arg(shown));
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
            emit failed(m_name + QStringLiteral(": ") + m_port->errorString());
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
    void onError(QSerialPort::SerialPortError e) {
        if (e == QSerialPort::NoError || e == QSerialPort::TimeoutError || !m_port->isOpen()) return;
        // Any other error on an open port (a hang-up reads as ResourceError) ends the session.
        const QString why = m_port->errorString();
        m_port->close();
        emit closed(why.isEmpty() ? QStringLiteral("serial error") : why);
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
