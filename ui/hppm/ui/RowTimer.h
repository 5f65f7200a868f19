#pragma once
// How the studio learns the robot's time along a path: a function from the path's rows (absolute link
// angles, radians) to seconds at each row (empty when it cannot be timed). The robot dock provides it.

#include <functional>
#include <vector>

#include "hppm/method/Planner.h"

namespace hppm::ui {

using RowTimer = std::function<std::vector<double>(const std::vector<Vec>& rows)>;

}  // namespace hppm::ui
