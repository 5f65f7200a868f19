#pragma once
// Tip targets (Scenario::tips, the file's {"tip": [x, y], "heading": RAD, "link": NAME}): the goal or via
// pose that puts a link's tip at a place, chosen by inverse kinematics through the validity seam — valid
// (obstacles with the margin, joint limits, self-collision when on), and of those the nearest the previous
// pose in joint space (keeping a small clearance when it can: tipPadding). For a redundant arm the solutions
// form a manifold: from several seeds (the previous pose first, then the CCD approach and a fixed
// low-discrepancy set inside the joint ranges) a damped Gauss-Newton projection reaches it, then a
// projected-gradient walk on it goes towards the previous pose; every point met is checked by the seam, and
// the nearest valid one wins. Deterministic: the same scenario gives the same pose.

#include <optional>
#include <string>
#include <vector>

#include "hppm/geometry/Validity.h"
#include "hppm/model/Scenario.h"

namespace hppm {

/// The default link of a tip target: from the first link on the base down the chain while a link has exactly
/// one child (the last link of a plain chain; the link that carries the gripper fingers).
int mainChainTip(const Arm& arm);

/// The clearance the IK keeps when it can: 0.1 % of the arm's total length (scenario units). The nearest
/// valid pose next to an obstacle (or a limit, or another link) touches it in the limit, valid in exact
/// arithmetic but of no use to a planner or a robot; so the nearest pose with this clearance is chosen, and
/// only when every solution found is closer than that, the nearest valid one.
double tipPadding(const Arm& arm);

/// The link a target places: its own, else mainChainTip.
inline int targetLink(const Arm& arm, const TipTarget& t) {
    return t.link ? *t.link : mainChainTip(arm);
}

/// What the IK chose for one target.
struct TipChoice {
    std::optional<Vec> pose;  // valid under the seam, the tip on the target; none = no valid pose
    /// The pose to hold when there is none (an editor draws it, red): the nearest solution that is invalid,
    /// else the tip pointed at the target. Equals *pose when there is one. Dim v.
    Vec drawn;
    double distance = 0;                 // |drawn - previous| (2-norm of the absolute angles), radians
    int solutions = 0;                   // distinct valid local minima found (seeds that ended valid)
    std::optional<ScenarioIssue> issue;  // why there is no pose: "goal.tip: ... is out of reach: ..."
};

/// The IK of one target on v.arm(): the tip of targetLink at t.tip, with the link's absolute angle t.heading
/// when given; valid under v, nearest `previous` (dim v). Links off the chain from the base to that link keep
/// their angles relative to their parents (a gripper turns with its wrist). `field` names the target in
/// issues
/// ("goal", "via[1]"). Issues: out of reach (with the reach interval), reachable only outside the joint
/// limits, reachable only in collision (naming what collides at the nearest such pose).
TipChoice solveTipTarget(const Validity& v, const TipTarget& t, const Vec& previous,
                         const std::string& field);

/// Solves s's tip targets in path order — via[0] nearest the start, via[k] nearest via[k-1], the goal nearest
/// the pose before it (the last via pose, or the start) — and writes each chosen pose (or, without one, the
/// pose to draw) into s.via / s.goal. Returns the first issue; none when every target has a valid pose (and
/// when s has no tip targets, at no cost). The structure must be valid (validateStructure), else that issue
/// is returned and nothing changes. `choices` (optional) gets one entry per segment end (empty for a plain
/// pose).
std::optional<ScenarioIssue> resolveTipTargets(Scenario& s, std::vector<TipChoice>* choices = nullptr);

/// Whether the poses of s's tip targets are what resolveTipTargets chose: each puts the tip on its target
/// (and the link at its heading) and is valid under v (s's seam). Else the issue, in solveTipTarget's words
/// when the target has no valid pose ("goal.tip: [4, 0] is out of reach: ..."). An editor that holds the pose
/// to draw asks this before it plans, so such a target is refused, not planned to (a file that loads strictly
/// never has one). Cheap when every target is met; no cost without tip targets.
std::optional<ScenarioIssue> checkTipTargets(const Scenario& s, const Validity& v);

/// One line for a person about segment end k's tip target (k = via.size(): the goal), from the resolved
/// scenario: "goal: tip of L3 at [2.5, 1] -> pose [63.43, -12.2, 20.1] deg, 0.834 rad from the start". ""
/// when segment end k is a plain pose.
std::string describeTipChoice(const Scenario& s, size_t k);

}  // namespace hppm
