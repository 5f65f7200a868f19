#pragma once
// The field's smallest wall (hppm/method/Field.cpp, FieldModel): a wall whose thickness / 2 + margin is below
// kWallFieldFloor * the arm's total length gets a field inside of that half-width. The validity seam and the
// verifier keep the exact wall. With zero thickness and margin (OMPL's benchmarks) C = d^2 >= 0 has no
// inside, so the step guard's sign test could never see a singular point jump the segment. A point moves at
// most (total length) * r in a step of radius r; the guard samples the step's end and middle, so with the
// default r = 0.02 an inside of half-width 0.005 * (total length) holds one of the samples of a straight
// crossing (docs/shapes.md).

namespace hppm {

inline constexpr double kWallFieldFloor = 0.005;

}  // namespace hppm
