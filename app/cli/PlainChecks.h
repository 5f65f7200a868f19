#pragma once
// The suite's independent checks of a verified path: plain arithmetic and plain geometry on the file's
// arm, written apart from the validity seam (core/hppm/geometry/Validity.h) so that a bug there cannot hide
// itself. hppm tune-suite counts what they find in the paths it was told are verified.

#include <vector>

#include "hppm/model/Scenario.h"

namespace hppm::cli {

/// Rows outside the file's joint limits (the relative angle w[k] - w[parent] against Link::limits). Rows
/// inside certify the motions between them (the limits are linear in the angles).
int rowsOutsideLimits(const Scenario& s, const std::vector<Vec>& rows);

/// With arm.self_collision: the places (every row, and `samples` evenly spaced poses inside each motion)
/// where two links that share no joint (neither is the other's parent, and they do not hang from the same
/// joint) come within the safety margin of each other. 0 when the rule is off.
int placesWhereLinksCross(const Scenario& s, const std::vector<Vec>& rows, int samples = 16);

}  // namespace hppm::cli
