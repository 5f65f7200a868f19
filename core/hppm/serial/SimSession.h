#pragma once
// A running simulated controller: the SimRobot engine on a monotonic clock, polled every kPollMs, with
// the --delay-ms output latency. The pty server and the in-process transport both drive one of these.

#include <QElapsedTimer>
#include <QObject>
#include <QTimer>
#include <deque>

#include "hppm/robot/SimRobot.h"

namespace hppm::robot {

class SimSession : public QObject {
    Q_OBJECT
public:
    static constexpr int kPollMs = 5;  // motion and output granularity, milliseconds

    SimSession(RobotProfile profile, SimOptions options, int delayMs = 0, QObject* parent = nullptr);
    SimRobot& robot() { return m_robot; }
    double now() const { return static_cast<double>(m_clock.nsecsElapsed()) * 1e-9; }
    /// Emits the start-up banner (call when a line opens).
    void sendBanner();
    /// Bytes from the host.
    void input(const QByteArray& bytes);

signals:
    void output(const QByteArray& bytes);
    /// --drop-after fired: the owner must cut the line now.
    void hangup();

private:
    void poll();
    void collect();
    SimRobot m_robot;
    int m_delayMs;
    QElapsedTimer m_clock;
    QTimer m_timer;
    std::deque<std::pair<double, QByteArray>> m_pending;  // output due at (seconds)
};

}  // namespace hppm::robot
