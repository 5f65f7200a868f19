#pragma once
// The byte pipe under the robot link: a real serial port, the in-process simulator, or a mock in tests.
// Asynchronous; everything it reports arrives as signals on the thread that owns the transport.

#include <QByteArray>
#include <QObject>
#include <QString>

namespace hppm::robot {

class Transport : public QObject {
    Q_OBJECT
public:
    using QObject::QObject;
    ~Transport() override = default;

    /// Starts opening; emits opened() or failed().
    virtual void open() = 0;
    /// Closes; emits closed("") when it was open.
    virtual void close() = 0;
    /// Queues bytes for the robot (ignored when not open).
    virtual void write(const QByteArray& bytes) = 0;
    virtual bool isOpen() const = 0;
    /// What the user sees in the console ("/dev/ttyUSB0", "Simulated robot").
    virtual QString name() const = 0;

signals:
    void opened();
    void received(const QByteArray& bytes);
    /// The line closed: `reason` is empty for close(), else the hang-up or error.
    void closed(const QString& reason);
    /// Opening failed.
    void failed(const QString& message);
};

}  // namespace hppm::robot
