#pragma once
// Plain-words explanations of a plan's outcome for the studio's Result box: what happened, in a sentence a
// new user understands, and what to try next (Auto-tune, or the obstacle whose repulsion P to change).

#include <QString>

#include "hppm/method/Planner.h"

namespace hppm::ui {

struct PlanExplanation {
    QString what;                // one plain sentence: what happened
    QString next;                // what to try next ("" when nothing is needed)
    int obstacle = -1;           // the obstacle the sentences name (nearest the failure, or hit), -1 = none
    bool offerAutoTune = false;  // the Result box offers the Auto-tune button
};

/// Explains `r`, the plan of `s` with the settings that ran (the paper mode's fixed radius applied, say: the
/// advice names only settings that would change something). Every Status has its own sentence; failures of
/// the homotopy curve name the obstacle nearest the arm where the curve failed, an unsafe path names the
/// obstacle it hits.
PlanExplanation explainPlan(const Scenario& s, const PlanResult& r);

/// The obstacle nearest to any link of the arm at pose w (dim s.dof()) under the one collision rule: the
/// least certified distance minus the scenario's safety margin (ObstacleConstraint::clearance). -1 without
/// obstacles or for a pose of another dimension or with non-finite angles.
int nearestObstacle(const Scenario& s, const Vec& w);

/// The path row where the curve of a failed plan failed: the highest-λ row for a curve that turned back
/// (returned below zero, other roots), else the last finite row. -1 for an empty path.
int failureRow(const PlanResult& r);

}  // namespace hppm::ui
