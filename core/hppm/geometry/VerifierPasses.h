#pragma once
// The verifier's constraint passes besides the obstacle pass (Verifier.cpp's; not an API): the joint limits
// and self-collision, the budget rule all passes share, and the report's reason text.

#include <cstddef>
#include <string>
#include <vector>

#include "hppm/geometry/Validity.h"
#include "hppm/geometry/Verifier.h"

namespace hppm::verify {

/// The bisection's budget (VerifyOptions::sweptCheckBudget). The automatic one is far above what real paths
/// need (the most seen: 4.2 million checks in one motion of a planner soak path whose goal touches an
/// obstacle) and ends a motion of 1e300 rad within a second.
long long sweptBudget(const VerifyOptions& opt, std::size_t rows, std::size_t pairs);

/// Every row against the joint limits. A motion between two rows inside its limits is inside all along (the
/// relative angles are linear in the absolute ones), so the rows certify the motions. The first violation is
/// reported unless the obstacle pass found an earlier one (a row comes after the motion that ends at it and
/// before the motion that leaves it); the minimum is taken over every row.
void limitRows(const JointLimitConstraint& limits, const std::vector<Vec>& rows, VerifyResult& r);

/// Every row and every motion against the self-collision pairs (hppm/geometry/SelfCollision.h). A row: each
/// pair's exact segment distance. A motion: pair by pair, bisection (left half first) until the pair's
/// Lipschitz bound along the motion (SelfCollisionConstraint::pairRate) certifies each piece clear from the
/// distances at its ends, a sample is within the margin (a violation), or a piece is below the resolution
/// (resolved, as the obstacle pass resolves its pieces). A motion with a gap is not swept (counted unchecked
/// when `countGaps`, i.e. when no obstacle pass counted it). Stops at the first violation in place order, and
/// at the first violation the other passes found (a later one would not be reported).
void selfCollisionPass(const Validity& val, const std::vector<Vec>& rows, const VerifyOptions& opt,
                       bool countGaps, VerifyResult& r);

/// Why a verification that is not ok failed, in words (the first cause: cancelled, a violation, a gap, the
/// budget, an unswept motion, the ends); "" when r is ok.
std::string reason(const Validity& val, const std::vector<Vec>& rows, const VerifyOptions& opt,
                   const VerifyResult& r);

}  // namespace hppm::verify
