#pragma once
// Assembles the full studio: the main window plus the docks built in their own targets (C-space view, robot
// panel), wired to the document, the planner results and the animation.

#include <QString>

namespace hppm::robot {
struct RobotProfile;
}

namespace hppm::ui {

class MainWindow;
class ScenarioDocument;
class CSpaceView;
class SerialPanel;
class StudioTuner;

struct StudioPanels {
    CSpaceView* cspace = nullptr;
    SerialPanel* robot = nullptr;
    StudioTuner* tuner = nullptr;  // Plan > Auto-tune
};

/// Adds the C-space dock and the robot (serial) dock to `w` and connects them: document changes and plan
/// results flow into the docks; hovering a C-space cell shows that pose as a ghost in the workspace;
/// clicking a free cell adds it as a via pose before the goal; the robot panel's Teach sets the start or
/// goal pose. Each edit is one undoable step. File > Export gets a "RAPL-3 program" item. The robot panel's
/// profile times the path for real-time playback and the plots' seconds axis. Plan > Auto-tune
/// (StudioTuner) tunes the scenario, drawing its candidate planes in the C-space dock.
/// Plan > Apply the robot's joint limits (and the robot dock's button of the same name) add the robot
/// panel's profile's limits to the scenario; Plan > Remove the joint limits takes them all off. Each is one
/// undo step, and the plan runs again.
StudioPanels attachStudioPanels(MainWindow& w);

/// Puts `profile`'s joint limits on the document's arm (robot::applyProfileLimits) as one undoable edit.
/// Returns what it did, for the status bar: the ranges, and what of the scenario lies outside them (the
/// plan then fails naming it); or why it could not (the profile does not fit the arm; nothing changes).
QString applyRobotLimits(ScenarioDocument& doc, const robot::RobotProfile& profile);

}  // namespace hppm::ui
