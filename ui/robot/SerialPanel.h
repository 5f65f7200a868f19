#pragma once
// The robot dock: connection (serial ports, any typed device path, or the in-process simulated robot), live
// console, robot state, Home/Ready/Halt, manual commands, and sending the planned path after an explicit
// confirmation, with progress, pause/resume/abort and resume after a failure. Before asking to send, the
// panel reads the arm's pose; when the arm is not where the transfer starts, it says so and offers a
// planned, verified approach (sent only after its own confirmation). Works on the GUI thread only; the serial
// port runs on its own thread behind hppm::robot::Transport.

#include <QDockWidget>
#include <QElapsedTimer>
#include <functional>
#include <memory>
#include <optional>

#include "hppm/Planner.h"
#include "hppm/Scenario.h"
#include "hppm/robot/Approach.h"
#include "hppm/robot/JointPath.h"
#include "hppm/robot/RobotProfile.h"
#include "hppm/robot/Sender.h"
#include "hppm/robot/SimRobot.h"

class QCheckBox;
class QComboBox;
class QLabel;
class QLineEdit;
class QPlainTextEdit;
class QProgressBar;
class QPushButton;
class QSpinBox;

namespace hppm::robot {
class RobotLink;
class SimTransport;
class Transport;
}  // namespace hppm::robot

namespace hppm::ui {

class SerialPanel : public QDockWidget {
    Q_OBJECT
public:
    /// The entry of the port list that selects the in-process simulator.
    static QString simulatedPortName();

    explicit SerialPanel(QWidget* parent = nullptr);
    ~SerialPanel() override;

    /// Replaces the robot profile (disconnects first when connected).
    void setProfile(const robot::RobotProfile& p);
    const robot::RobotProfile& profile() const { return m_profile; }
    /// Options of the in-process simulator (time scale, faults); applies at the next connect.
    void setSimulatorOptions(const robot::SimOptions& o);
    /// Asks the user to confirm a send; returns true to send. Default: a modal dialog. Tests replace it.
    void setConfirmHandler(std::function<bool(const QString& summary)> confirm);

    bool isConnected() const;
    /// The speed a transfer would run at, percent (the speed box).
    int speedPct() const;
    /// The prepared path (after the checks) or nothing when there is no plan or it was refused.
    const std::optional<robot::PreparedPath>& preparedPath() const { return m_prepared; }
    /// What the checks said about the current plan ("147 waypoints, 11.1 s, limits OK" or the refusal).
    QString pathSummary() const;
    robot::Sender* sender() const { return m_sender.get(); }
    /// The in-process simulator while it is the transport (tests inspect its log), else nullptr.
    robot::SimTransport* simulator() const { return m_sim.get(); }
    /// The planned approach waiting for its confirmation or being sent, if any.
    const std::optional<robot::PreparedPath>& approachPath() const { return m_approachPath; }
    /// The transfer's state in words ("Paused at waypoint 34 of 147 (path)", ...).
    QString transferStatus() const;
    /// Every line of the console, with timestamps.
    QStringList consoleLines() const { return m_consoleLines; }

public slots:
    /// The scenario and its planning result; the panel maps and checks the path at once.
    void setPlan(const hppm::Scenario& scenario, const hppm::PlanResult& result);
    void connectRobot();
    void disconnectRobot();
    void refreshPorts();
    /// Sends Ctrl-Z at once (always enabled while connected).
    void halt();
    /// Reads the arm's pose; at the path's start, asks for confirmation and sends from waypoint 0. Elsewhere
    /// it says so first and offers a planned approach (or, when allowed, an unplanned first move).
    void sendPath();
    /// After a failure: the same from the waypoint after the last acknowledged one (asks again).
    void resumePath();
    /// Writes the prepared path as a RAPL-3 program; returns an error message or "".
    QString exportRapl3(const QString& path);
    /// Asks for a file name, then exportRapl3 (for a menu item).
    void exportRapl3Dialog();
    /// Sends one typed command line (refused when it would break the profile's limits or speed cap).
    void sendManual(const QString& line);

signals:
    /// "Teach": the robot's current joints mapped back to absolute link angles (radians) for the start
    /// (asGoal = false) or goal pose. The main window applies it as an undoable edit.
    void teachRequested(hppm::Vec linkAngles, bool asGoal);
    void connectedChanged(bool connected);
    /// The path, the profile or the speed changed and the path was checked again (preparedPath()).
    void pathPrepared();
    /// A path transfer ended (also after abort or failure). Not emitted for the approach.
    void transferFinished(bool ok, const QString& message);
    /// A planned approach (absolute link angles, radians: first row = the arm's pose, last = the path's start
    /// or resume waypoint), shown before anything is sent; an empty vector withdraws it (sent, declined,
    /// stopped, or the plan changed). The main window may draw it in the workspace view.
    void approachPlanned(const std::vector<hppm::Vec>& rows);
    /// The robot's pose as absolute link angles (radians), after every `w` and every acknowledged waypoint
    /// while connected (for a ghost arm in the workspace); an empty Vec on disconnect. Not emitted when
    /// the pose cannot be drawn in the plane (an out-of-plane axis off its fixed value, or links the profile
    /// does not drive).
    void robotPoseChanged(const hppm::Vec& linkAngles);

private:
    void buildUi();
    QWidget* buildConnectionBox(QWidget* body);
    QWidget* buildStateBox(QWidget* body);
    QWidget* buildPathBox(QWidget* body);
    /// The port the field names: a listed port's device, or the typed text.
    QString portText() const;
    /// Shows (or clears, for "") a connection error under the port field and in the console.
    void showPortError(const QString& message);
    /// Creates the transport for the chosen port; false (error shown) when the port is not usable.
    bool openTransport();
    void updateEnabled();
    void log(const QString& kind, const QString& text);
    void prepare();
    QString targetName(int from) const;
    void setStatus(const QString& text, bool toLog);
    void refuseSend(const QString& message);
    void requestSend(int from);
    void checkPoseThenConfirm(int from, const robot::Joints& at);
    void startApproachPlanning(int from, const robot::Joints& at, const QString& away);
    void onApproachPlanned(int from, const QString& away, const robot::ApproachPlan& a);
    void clearApproach();
    void confirmAndStart(int from, const QString& warning);
    void onSenderState(robot::Sender::State state);
    void onSenderFinished(bool ok, const QString& msg, int last);
    void queryState();
    void onCommandFinished(const QString& line, const QStringList& reply, const QString& error);
    void onTransportClosed(const QString& reason);
    void showRobotPose(const robot::Joints& j);
    void teach(bool asGoal);
    void editProfile();
    void loadProfileFile();
    void saveTransferLog();
    QString refuseManual(const QString& line) const;

    robot::RobotProfile m_profile;
    robot::SimOptions m_simOptions;
    std::function<bool(const QString&)> m_confirm;
    std::optional<Scenario> m_scenario;
    std::vector<Vec> m_rows;
    std::optional<robot::PreparedPath> m_prepared;
    QString m_prepareError;

    std::unique_ptr<robot::SimTransport> m_sim;  // persists across reconnects (the arm keeps its pose)
    std::unique_ptr<robot::Transport> m_serial;
    robot::Transport* m_transport = nullptr;  // m_sim or m_serial while connected
    std::unique_ptr<robot::RobotLink> m_link;
    std::unique_ptr<robot::Sender> m_sender;
    std::optional<robot::Joints> m_lastPose;
    int m_resumeFrom = -1;
    int m_transferFrom = 0;            // `from` of the path transfer last started
    std::optional<int> m_pendingSend;  // waiting for `w` before asking to send from this waypoint
    int m_pendingSkip = 0;             // replies to `w` queued before that one
    bool m_planningApproach = false;   // an approach is being planned on a worker thread
    bool m_sendingApproach = false;    // the sender's transfer is the approach
    int m_connection = 0;      // bumped by every disconnect: a late approach from an old pose is dropped
    int m_planGeneration = 0;  // bumped by every prepare(): a late approach is dropped
    std::optional<robot::PreparedPath> m_approachPath;
    std::vector<Vec> m_approachRows;
    int m_approachFor = -1;  // the path transfer (its `from`) the approach leads to
    robot::Sender::State m_senderState = robot::Sender::State::Idle;
    bool m_pendingTeach = false;
    bool m_pendingTeachGoal = false;
    QStringList m_consoleLines;

    QComboBox* m_port = nullptr;
    QComboBox* m_baud = nullptr;
    QComboBox* m_parity = nullptr;
    QComboBox* m_stop = nullptr;
    QComboBox* m_flow = nullptr;
    QPushButton* m_refresh = nullptr;
    QLabel* m_portError = nullptr;
    QPushButton* m_connect = nullptr;
    QLabel* m_profileLabel = nullptr;
    QLabel* m_joints = nullptr;
    QLabel* m_state = nullptr;
    QPushButton* m_home = nullptr;
    QPushButton* m_ready = nullptr;
    QPushButton* m_haltButton = nullptr;
    QPushButton* m_readPose = nullptr;
    QPushButton* m_teachStart = nullptr;
    QPushButton* m_teachGoal = nullptr;
    QLabel* m_summary = nullptr;
    QSpinBox* m_speed = nullptr;
    QCheckBox* m_approach = nullptr;
    QPushButton* m_send = nullptr;
    QPushButton* m_pause = nullptr;
    QPushButton* m_resumeButton = nullptr;
    QPushButton* m_abort = nullptr;
    QPushButton* m_resumeFailed = nullptr;
    QPushButton* m_export = nullptr;
    QProgressBar* m_progress = nullptr;
    QLabel* m_progressText = nullptr;
    QLabel* m_status = nullptr;
    QLabel* m_outcome = nullptr;
    QPlainTextEdit* m_console = nullptr;
    QLineEdit* m_commandLine = nullptr;
};

}  // namespace hppm::ui
