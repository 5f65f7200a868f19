#pragma once
// The robot dock: connection (serial ports, any typed device path, or the in-process simulated robot), live
// console, robot state, Home/Ready/Halt, manual commands, and sending the planned path after an explicit
// confirmation, with progress, pause/resume/abort and resume after a failure, and Move to start. Views only:
// the connection, the link and the sender belong to a hppm::robot::RobotSession, and the send workflow (the
// pose read first, the planned approach, the confirmations, the resume point) to a
// hppm::robot::TransferWorkflow; the panel shows what they say and asks the user. Works on the GUI thread
// only; the serial port runs on its own thread behind hppm::robot::Transport.

#include <QDockWidget>
#include <functional>
#include <memory>
#include <optional>

#include "hppm/method/Planner.h"
#include "hppm/model/Scenario.h"
#include "hppm/robot/Approach.h"
#include "hppm/robot/JointPath.h"
#include "hppm/robot/RobotProfile.h"
#include "hppm/robot/SimRobot.h"

class QCheckBox;
class QComboBox;
class QHBoxLayout;
class QLabel;
class QLineEdit;
class QPlainTextEdit;
class QProgressBar;
class QPushButton;
class QSpinBox;

namespace hppm::robot {
class RobotSession;
class SimTransport;
class Transport;
class TransferWorkflow;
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
    const robot::RobotProfile& profile() const;
    /// Options of the in-process simulator (time scale, faults); applies at the next connect.
    void setSimulatorOptions(const robot::SimOptions& o);
    /// Asks the user to confirm a send; returns true to send. Default: a modal dialog. Tests replace it.
    void setConfirmHandler(std::function<bool(const QString& summary)> confirm);

    bool isConnected() const;
    /// The speed a transfer would run at, percent (the speed box).
    int speedPct() const;
    /// The prepared path (after the checks) or nothing when there is no plan or it was refused.
    const std::optional<robot::PreparedPath>& preparedPath() const;
    /// What the checks said about the current plan ("147 waypoints, 11.1 s, limits OK" or the refusal).
    QString pathSummary() const;
    /// The connection and its transfers (the panel only shows them and asks for them).
    robot::RobotSession* session() const { return m_session.get(); }
    /// The in-process simulator while it is the transport (tests inspect its log), else nullptr.
    robot::SimTransport* simulator() const;
    /// The send workflow (prepared path, approach, confirmations, resume point).
    robot::TransferWorkflow* workflow() const { return m_workflow.get(); }
    /// The planned approach waiting for its confirmation or being sent, if any.
    const std::optional<robot::PreparedPath>& approachPath() const;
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
    /// Plans the approach from the arm's pose to the path's start and, after its confirmation, sends it.
    void moveToStart();
    /// Writes the prepared path as a RAPL-3 program; returns an error message or "". On success it says what
    /// it wrote (where, how many moves, the predicted time) in the console, the path box and exported().
    QString exportRapl3(const QString& path);
    /// Asks for a file name, then exportRapl3 (for a menu item); a note box confirms the file.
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
    /// A file was written (the RAPL-3 program): what and where, for a status bar.
    void exported(const QString& message);
    /// "Apply limits to the scene": the user asks that the scenario be planned within this profile's joint
    /// limits (the studio applies them as one undoable edit).
    void applyLimitsRequested();

private:
    void buildUi();
    QHBoxLayout* buildConnectionBar(QWidget* body);
    QHBoxLayout* buildTransferBar(QWidget* body);
    QWidget* buildConsole(QWidget* parent);
    QWidget* buildConnectionBox(QWidget* body);
    QWidget* buildStateBox(QWidget* body);
    QWidget* buildPathBox(QWidget* body);
    void connectSession();
    void connectWorkflow();
    /// The port the field names: a listed port's device, or the typed text.
    QString portText() const;
    /// Shows (or clears, for "") a connection error under the port field and in the console.
    void showPortError(const QString& message);
    /// The transport for the chosen port (nullptr, error shown, when the port is not usable); the simulator
    /// the session still holds is reused (the arm keeps its pose).
    std::unique_ptr<robot::Transport> makeTransport();
    void updateEnabled();
    void log(const QString& kind, const QString& text);
    void onConnected(const QString& name);
    void onDisconnected(const QString& reason);
    void onTransferStarted(int from, int total);
    void onProgress(int acked, int total, double elapsedS, double remainingS);
    void queryState();
    void onPose(const robot::Joints& j, bool measured);
    void showRobotPose(const robot::Joints& j);
    /// Says so (under the joints, and in the console) when the arm's pose collides in the scenario.
    void warnIfColliding(const robot::Joints& j);
    void teach(bool asGoal);
    void editProfile();
    void loadProfileFile();
    void saveTransferLog();

    // The widgets, by the box they sit in.
    struct ConnectionWidgets {
        QComboBox* port = nullptr;
        QComboBox* baud = nullptr;
        QComboBox* parity = nullptr;
        QComboBox* stop = nullptr;
        QComboBox* flow = nullptr;
        QPushButton* refresh = nullptr;
        QPushButton* connect = nullptr;
        QLabel* portError = nullptr;
        QLabel* profile = nullptr;
    };
    struct RobotWidgets {
        QLabel* joints = nullptr;
        QLabel* state = nullptr;
        QLabel* warning = nullptr;  // the arm's pose collides in the scene
        QPushButton* home = nullptr;
        QPushButton* ready = nullptr;
        QPushButton* halt = nullptr;
        QPushButton* readPose = nullptr;
        QPushButton* teachStart = nullptr;
        QPushButton* teachGoal = nullptr;
    };
    struct PathWidgets {
        QLabel* summary = nullptr;
        QSpinBox* speed = nullptr;
        QCheckBox* approach = nullptr;  // allow an unplanned first move
        QPushButton* send = nullptr;
        QPushButton* moveToStart = nullptr;
        QPushButton* pause = nullptr;
        QPushButton* resume = nullptr;
        QPushButton* abort = nullptr;
        QPushButton* resumeFailed = nullptr;
        QPushButton* exportRapl3 = nullptr;
        QProgressBar* progress = nullptr;
        QLabel* progressText = nullptr;
        QLabel* status = nullptr;
        QLabel* outcome = nullptr;
    };
    struct ConsoleWidgets {
        QPlainTextEdit* view = nullptr;
        QLineEdit* commandLine = nullptr;
    };
    std::unique_ptr<robot::RobotSession> m_session;  // transport, link and sender
    std::unique_ptr<robot::TransferWorkflow> m_workflow;
    robot::SimOptions m_simOptions;
    std::optional<Scenario> m_scenario;
    bool m_pendingTeach = false;
    bool m_pendingTeachGoal = false;
    QStringList m_consoleLines;

    ConnectionWidgets m_conn;
    RobotWidgets m_robot;
    PathWidgets m_path;
    ConsoleWidgets m_console;
};

}  // namespace hppm::ui
