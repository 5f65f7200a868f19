#pragma once
// The one rule for a joint's range (Link::limits), as the scenario's structure check applies it to
// arm.links[k].limits: two finite angles within [-4 pi, 4 pi] radians, lo < hi. Its own header so that its
// other users (the Python module's Link.limits and Scenario.limits) need not include the scenario.

#include <optional>
#include <string>

#include "hppm/model/Arm.h"
#include "hppm/model/Issue.h"

namespace hppm {

/// The problem with the range r, under `field` ("arm.links[1].limits"), or nullopt.
std::optional<ScenarioIssue> checkJointRange(const std::string& field, const JointRange& r);

}  // namespace hppm
