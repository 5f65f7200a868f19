#pragma once
// The mouse wheel scrolls docks; it does not change the value under the pointer. Inside a guarded widget, a
// wheel event over a spin box, a slider or a combo box goes to the scroll area around it instead, unless that
// control has the keyboard focus (the user clicked or tabbed into it: then the wheel steps it, as in Qt
// Creator). Under WheelPolicy::Never (the robot's settings) the wheel never changes a value at all. The
// guarded controls do not take the focus from the wheel (Qt::StrongFocus).

class QWidget;

namespace hppm::ui {

enum class WheelPolicy {
    Free,       // Qt's default: the wheel changes what it is over
    FocusOnly,  // only a control that has the keyboard focus
    Never,      // never: the wheel only scrolls
};

/// Applies `policy` to every value control inside `root` (now and added later); the nearest guarded
/// ancestor's policy wins.
void setWheelPolicy(QWidget* root, WheelPolicy policy);
/// The policy in force for `w` (Free when no ancestor has one).
WheelPolicy wheelPolicy(const QWidget* w);

}  // namespace hppm::ui
