#pragma once
// One conversation with the robot over a transport: commands go out one at a time, each complete when its
// prompt returns (or failed on an error line, a timeout or a disconnect). Halt bypasses the queue.

#include <QDateTime>
#include <QObject>
#include <QStringList>
#include <QTimer>
#include <deque>

#include "hppm/robot/Protocol.h"
#include "hppm/serial/Transport.h"

namespace hppm::robot {

class RobotLink : public QObject {
    Q_OBJECT
public:
    explicit RobotLink(Transport* transport, QObject* parent = nullptr);
    Transport* transport() const { return m_transport; }

    /// Queues a command line; commandFinished() reports it. `timeoutMs` counts from when it is sent.
    /// `echo` = expect the robot's echo before the prompt (false only to resynchronise with `echo on`).
    void command(const QString& line, int timeoutMs, bool echo = true);
    /// Sends Ctrl-Z at once, ahead of anything queued; queued commands fail with "halted".
    void halt();
    /// Drops queued commands (the outstanding one still completes).
    void clearQueue();
    bool idle() const { return !m_active && m_queue.empty(); }
    /// How many commands equal to `line` are outstanding or queued (each will still be reported).
    int outstanding(const QString& line) const;
    /// No byte at all has come in since the transport last opened (a silent port: no robot, or the wrong
    /// cable).
    bool silentSinceOpen() const { return m_rxSinceOpen == 0; }

signals:
    /// `error` is empty when the prompt came back without an error line.
    void commandFinished(const QString& line, const QStringList& reply, const QString& error);
    /// Every line that went out ("tx") or came in ("rx", "echo", "err", "noise", "info"), for consoles and
    /// transfer logs.
    void traffic(const QString& kind, const QString& text);

private:
    struct Pending {
        QString line;
        int timeoutMs;
        bool echo;
    };
    void sendNext();
    void finish(const QString& error);
    QString timeoutWords() const;
    void onReceived(const QByteArray& bytes);
    void onClosed(const QString& reason);

    Transport* m_transport;
    LineDecoder m_decoder;
    Exchange m_exchange;
    std::deque<Pending> m_queue;
    bool m_active = false;
    QTimer m_timeout;
    int m_activeTimeoutMs = 0;
    qint64 m_rxSinceOpen = 0;
    // What the outstanding command received: bytes, and bytes the decoder dropped as noise.
    qint64 m_rxActive = 0;
    long m_droppedAtStart = 0;
    bool m_lineSeen = false;  // a line (echo, reply, error) came back for it
};

}  // namespace hppm::robot
