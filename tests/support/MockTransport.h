#pragma once
// Test support (not in the production library): an in-memory transport for unit tests; records what was
// written, delivers what the test feeds.

#include "hppm/serial/Transport.h"

namespace hppm::robot {

class MockTransport : public Transport {
    Q_OBJECT
public:
    using Transport::Transport;
    void open() override;
    void close() override;
    void write(const QByteArray& bytes) override;
    bool isOpen() const override { return m_open; }
    QString name() const override { return QStringLiteral("mock"); }

    /// Delivers bytes as if the robot sent them.
    void feedReceived(const QByteArray& bytes) { emit received(bytes); }
    /// Everything written since the last takeWritten().
    QByteArray takeWritten();
    const QByteArray& writtenData() const { return m_written; }
    /// Drops the line as a hang-up would.
    void injectDisconnect(const QString& reason);
    /// The next open() fails with this message.
    void setOpenFailure(const QString& message) { m_openFailure = message; }

signals:
    /// Emitted for each write, so a test can answer like a robot.
    void wrote(const QByteArray& bytes);

private:
    bool m_open = false;
    QByteArray m_written;
    QString m_openFailure;
};

}  // namespace hppm::robot
