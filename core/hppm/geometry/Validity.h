#pragma once
// Whether a scenario can be planned: its structure (hppm/model/Scenario.h, validateStructure) and the
// validity of its poses under the one collision rule (hppm/geometry/CollisionChecker.h).

#include <optional>

#include "hppm/model/Scenario.h"

namespace hppm {

/// Checks everything the planner relies on: sizes, finiteness, signs, tree structure, a non-singular aux
/// matrix, and that start, via and goal poses are collision-free (exact geometry, with the safety margin).
/// Returns the first issue found.
std::optional<ScenarioIssue> validateScenario(const Scenario& s);

}  // namespace hppm
