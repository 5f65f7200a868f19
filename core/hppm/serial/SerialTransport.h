#pragma once
// A real serial port (QSerialPort) owned by a worker on its own thread, so a slow or stuck port never
// blocks the caller; the transport forwards calls and signals across the thread boundary.

#include <QThread>

#include "hppm/robot/RobotProfile.h"
#include "hppm/serial/Transport.h"

namespace hppm::robot {

class SerialWorker;

/// The device a port name typed by the user refers to. A bare name ("ttyUSB0") means /dev/ttyUSB0; a
/// symbolic link (the path `hppm sim --link` keeps) is resolved to its target. Returns "" with `error` set,
/// naming the path, when it is empty, does not exist, is a dangling link or is not a character device.
QString resolvePortDevice(const QString& typed, QString* error);

/// Why `device` cannot be a serial port, in words ("does not exist", "is a regular file, not a serial
/// device", "is a character device but not a serial device (not a terminal)"); "" when it may be one.
QString whyNotASerialPort(const QString& device);

class SerialTransport : public Transport {
    Q_OBJECT
public:
    SerialTransport(QString port, SerialSettings settings, QObject* parent = nullptr);
    ~SerialTransport() override;
    void open() override;
    void close() override;
    void write(const QByteArray& bytes) override;
    bool isOpen() const override { return m_open; }
    QString name() const override { return m_port; }

private:
    QString m_port;
    SerialSettings m_settings;
    QThread m_thread;
    SerialWorker* m_worker = nullptr;  // lives on m_thread, deleted there
    bool m_open = false;
};

}  // namespace hppm::robot
