#pragma once
// Inverse kinematics for dragging a joint of a pose with the mouse (used by the studio's workspace view).

#include "hppm/model/Arm.h"

namespace hppm {

/// Moves the tip of link `link` towards `target` (scenario units) by cyclic coordinate descent over the
/// chain from the base to that link; every link hanging below a rotated joint turns with it (rigid).
/// w is a pose (absolute link angles, radians, dim arm.size()). Returns the new pose.
Vec dragTipIk(const Arm& arm, const Vec& w, int link, const Vec2& target, int iterations = 30);

/// Tip positions of every link for pose w.
std::vector<Vec2> linkTips(const Arm& arm, const Vec& w);

/// The link whose tip is the end effector: the link carrying the gripper fingers (a link with two or more
/// children) when there is one, otherwise the last link without children.
int endEffectorLink(const Arm& arm);

/// True for links that share their parent with another link (the gripper fingers, drawn brown).
bool isFinger(const Arm& arm, int link);

}  // namespace hppm
