#pragma once
// "Simulated robot": a transport to an in-process SimSession, so the studio works with no robot. The
// session outlives open/close, so the arm keeps its pose across a reconnect (as a real one does).

#include <memory>

#include "hppm/serial/SimSession.h"
#include "hppm/serial/Transport.h"

namespace hppm::robot {

class SimTransport : public Transport {
    Q_OBJECT
public:
    SimTransport(RobotProfile profile, SimOptions options, int delayMs = 0, QObject* parent = nullptr);
    void open() override;
    void close() override;
    void write(const QByteArray& bytes) override;
    bool isOpen() const override { return m_open; }
    QString name() const override { return QStringLiteral("Simulated robot"); }
    SimSession& session() { return *m_session; }

private:
    std::unique_ptr<SimSession> m_session;
    bool m_open = false;
};

}  // namespace hppm::robot
