#pragma once
// Sending a planned path to the robot, as a user does it: the path mapped and checked at the chosen speed;
// on Send, the arm's pose read first; at the start, one confirmation, then the transfer; elsewhere, an
// approach from the arm's pose to the start planned on a worker thread with the path's own planner and
// verifier, confirmed on its own, sent, and then the path confirmed again. "Move to start" is the approach
// alone. After a failure, the rest of the path from the waypoint after the last acknowledged one. No widgets:
// the studio's robot dock shows what this says (status, outcome, console lines) and asks the user through the
// confirm handler; a test drives it the same way.
//
// Safety is the session's and the sender's: nothing starts unless a confirmation returned true, the sender
// refuses anything outside the joint limits or above the speed cap, and an unplanned first move happens
// only when allowed, once (the allowance is cleared when a transfer uses it).
//
// QtCore (and QtConcurrent for the approach's worker). Everything else happens on the thread that owns it.

#include <QObject>
#include <QString>
#include <functional>
#include <optional>
#include <vector>

#include "hppm/model/Scenario.h"
#include "hppm/robot/Approach.h"
#include "hppm/robot/JointPath.h"

namespace hppm::robot {

class RobotSession;

class TransferWorkflow : public QObject {
    Q_OBJECT
public:
    /// `session` must outlive the workflow.
    explicit TransferWorkflow(RobotSession* session, QObject* parent = nullptr);
    ~TransferWorkflow() override;

    /// Asks the user to confirm a send (the text says what would move); true sends. Called from the event
    /// loop, never from inside a link signal. Without one nothing is ever sent.
    void setConfirmHandler(std::function<bool(const QString& summary)> confirm);

    /// The scenario and its verified path (absolute link angles; empty = no path). Maps and checks it at
    /// once; forgets the resume point and withdraws an approach not yet sent.
    void setPlan(const Scenario& s, const std::vector<Vec>& rows);
    /// The speed a transfer runs at (percent, clamped to 1..the profile's cap); the path is checked again.
    void setSpeed(int pct);
    int speed() const { return m_speed; }
    /// The profile changed (the session holds it): the path is checked again.
    void reprepare();
    /// Allow the next transfer's first move to go, unplanned, from wherever the arm stands (one shot).
    void setUnplannedFirstMoveAllowed(bool on);
    bool unplannedFirstMoveAllowed() const { return m_allowUnplanned; }

    /// The path after the checks, or nothing (no plan, or refused: prepareError()).
    const std::optional<PreparedPath>& prepared() const { return m_prepared; }
    QString prepareError() const { return m_prepareError; }
    /// "147 waypoints (from 147 path rows) · predicted 11.1 s at 20 % ..." or the refusal.
    QString summary() const;

    /// Reads the arm's pose; at the start, asks and sends from waypoint 0; elsewhere says so and offers a
    /// planned approach first (or, when allowed, the unplanned first move).
    void send();
    /// After a failure: the same from the waypoint after the last acknowledged one.
    void resumeAfterFailure();
    /// Plans the approach from the arm's pose to the path's start and, after its confirmation, sends it; the
    /// path itself is not sent.
    void moveToStart();
    /// The waypoint a resume starts from (-1: nothing to resume).
    int resumeFrom() const { return m_resumeFrom; }

    /// Waiting for a pose, planning an approach, or a transfer running or paused: no new send now.
    bool busy() const;
    bool planningApproach() const { return m_approach.planning; }
    /// The planned approach waiting for its confirmation or being sent.
    const std::optional<PreparedPath>& approachPath() const { return m_approach.path; }
    bool sendingApproach() const { return m_approach.sending; }
    /// The transfer's state in words ("Paused at waypoint 34 of 147 (path)", "Not sent", ...).
    QString status() const { return m_status; }
    /// What the last action ended with (a refusal, a stop and how to resume), "" when nothing to say.
    QString outcome() const { return m_outcome; }
    /// "the path's start (waypoint 0)" or "the resume waypoint k (the last acknowledged)".
    static QString targetName(int from);

signals:
    void statusChanged(const QString& text);
    void outcomeChanged(const QString& text);
    /// A line for the console and the transfer log: kind "info" or "err".
    void log(const QString& kind, const QString& text);
    /// The path, the profile or the speed changed and the path was checked again.
    void pathPrepared();
    /// What a view must enable or disable may have changed.
    void stateChanged();
    /// A planned approach (absolute link angles: first row the arm's pose, last the target), shown before
    /// anything is sent; empty withdraws it (sent, declined, stopped, or the plan changed).
    void approachPlanned(const std::vector<hppm::Vec>& rows);
    /// A path transfer ended (also after abort or failure). Not emitted for the approach.
    void transferFinished(bool ok, const QString& message);
    /// The one-shot allowance of an unplanned first move was used (and is now off).
    void unplannedFirstMoveAllowedChanged(bool on);

private:
    /// What a pose read was asked for.
    enum class Intent { Send, MoveToStart };
    struct Pending {
        int from = 0;
        Intent intent = Intent::Send;
    };
    /// The planned approach: being planned, waiting for its confirmation, or being sent.
    struct ApproachState {
        bool planning = false;  // on a worker thread
        bool sending = false;   // the session's transfer is the approach
        std::optional<PreparedPath> path;
        std::vector<Vec> rows;
        int leadsTo = -1;   // the path transfer (its `from`) the approach leads to
        bool then = false;  // ask to send the path once the approach ends (false: Move to start)
    };

    void connectSession();
    void prepare();
    void request(int from, Intent intent);
    void onFreshPose(const Joints& at, const QString& error);
    void checkPose(Pending p, const Joints& at);
    void planApproachTo(Pending p, const Joints& at, const QString& away);
    void onApproachPlanned(Pending p, const QString& away, const ApproachPlan& a);
    bool confirmApproach(int from, const QString& away, const ApproachPlan& a);
    void clearApproach();
    void confirmAndStart(int from, const QString& warning);
    void onTransferStarted(int from, int total);
    void onTransferFinished(bool ok, const QString& msg, int last);
    void onApproachFinished(bool ok, const QString& shown);
    void onDisconnected();
    int transferTotal() const;
    QString transferWhat() const;
    void setStatus(const QString& text, bool toLog);
    void setOutcome(const QString& text);
    void refuse(const QString& message);

    RobotSession* m_session;
    std::function<bool(const QString&)> m_confirm;
    std::optional<Scenario> m_scenario;
    std::vector<Vec> m_rows;
    int m_speed = 0;
    bool m_allowUnplanned = false;
    std::optional<PreparedPath> m_prepared;
    QString m_prepareError;
    int m_resumeFrom = -1;
    int m_transferFrom = 0;            // `from` of the path transfer last started
    std::optional<Pending> m_pending;  // waiting for a fresh `w`
    int m_connection = 0;      // bumped by every disconnect: a late approach from an old pose is dropped
    int m_planGeneration = 0;  // bumped by every prepare(): a late approach is dropped
    ApproachState m_approach;
    double m_elapsedS = 0;  // the running transfer's elapsed time at its last acknowledged waypoint
    QString m_status;
    QString m_outcome;
};

}  // namespace hppm::robot
