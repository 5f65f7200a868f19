#pragma once
// Serves a SimSession on a real pseudo-terminal (posix_openpt): any serial client can open the slave
// device. A --drop-after hang-up closes the pty (the client sees the line drop) and a new one is opened,
// with the optional symlink moved to it, so a client can reconnect to the same robot.

#include <QObject>
#include <QSocketNotifier>
#include <QString>
#include <memory>

#include "hppm/serial/SimSession.h"

namespace hppm::robot {

class PtyServer : public QObject {
    Q_OBJECT
public:
    /// `linkPath` (may be empty): a symlink kept pointing at the current slave device.
    PtyServer(SimSession* session, QString linkPath, QObject* parent = nullptr);
    ~PtyServer() override;
    /// Opens the pty; false with `error` set when that fails.
    bool start(QString* error);
    /// The slave device path, e.g. "/dev/pts/7".
    QString devicePath() const { return m_device; }

signals:
    /// A (new) device is being served.
    void serving(const QString& device);
    void hungUp();

private:
    bool openPty(QString* error);
    void closePty();
    void onReadable();
    void writeOut(const QByteArray& bytes);
    void onHangup();

    SimSession* m_session;
    QString m_link;
    QString m_device;
    int m_master = -1;
    int m_slave = -1;  // held open so the master never reads EIO while no client is attached
    std::unique_ptr<QSocketNotifier> m_notifier;
    QByteArray m_backlog;
};

}  // namespace hppm::robot
