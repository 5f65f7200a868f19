#pragma once
// Assembles the full studio: the main window plus the docks built in their own targets (C-space view, robot
// panel), wired to the document, the planner results and the animation.

namespace hppm::ui {

class MainWindow;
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
StudioPanels attachStudioPanels(MainWindow& w);

}  // namespace hppm::ui
