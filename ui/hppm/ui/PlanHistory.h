#pragma once
// The plan results of the scenario on screen: the newest result (failed or not), the last verified path
// (kept, to play and export, while later plans fail) and which of them is a failed attempt. Every change
// bumps revision(); views compare revisions, not paths, to know whether what they draw is still current.
// No widgets: the main window feeds it, the workspace, the plots, the C-space dock and the robot panel read
// it when changed() says so.

#include <QObject>
#include <optional>

#include "hppm/method/Planner.h"

namespace hppm::ui {

class PlanHistory : public QObject {
    Q_OBJECT
public:
    using QObject::QObject;

    /// The newest request's result. A verified one (ok()) becomes the path to play; a failed one is the
    /// attempt shown next to the last verified path. A kept path of another arm (`dof` links now) is dropped.
    void add(const PlanResult& r, quint64 requestId, int dof);
    /// A new scenario (New, Open, recovery): nothing of the old one is kept.
    void reset();

    /// Bumped by every add() and reset(); 0 before the first.
    quint64 revision() const { return m_revision; }
    /// The revision at which the verified path on show last changed (0: none); a re-plan that gives the same
    /// path keeps it.
    quint64 verifiedRevision() const { return m_verifiedRevision; }
    /// The same for the failed attempt on show (0: the newest result is verified).
    quint64 failedRevision() const { return m_failedRevision; }

    bool hasResult() const { return m_hasResult; }
    /// The newest result (an empty InvalidInput result before the first).
    const PlanResult& latest() const { return m_latest; }
    /// The request id of latest() (0 before the first).
    quint64 requestId() const { return m_requestId; }
    /// The last verified path of this scenario (null: none yet).
    const PlanResult* lastVerified() const { return m_verified ? &*m_verified : nullptr; }
    /// The newest result when it failed, else null.
    const PlanResult* failedAttempt() const { return m_hasResult && !m_latest.ok() ? &m_latest : nullptr; }
    /// A verified path is shown but it predates the scene (the newest plan failed).
    bool stale() const { return m_verified && failedAttempt(); }
    /// What File > Export > Path writes: the last verified path, or else the failed attempt (null: nothing).
    const PlanResult* exported() const;

signals:
    /// Something changed: `revision` is the new revision().
    void changed(quint64 revision);

private:
    quint64 m_revision = 0;
    quint64 m_verifiedRevision = 0;
    quint64 m_failedRevision = 0;
    quint64 m_requestId = 0;
    bool m_hasResult = false;
    PlanResult m_latest;
    std::optional<PlanResult> m_verified;
    std::optional<PlanResult> m_failed;  // the failed attempt the failed revision belongs to
};

}  // namespace hppm::ui
