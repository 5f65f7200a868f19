#pragma once
// A planning problem as the user states it: arm, poses, obstacles and planner settings (PlannerSettings.h).
// Plain value type.

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "hppm/model/Arm.h"
#include "hppm/model/Obstacle.h"
#include "hppm/model/PlannerSettings.h"

namespace hppm {

/// Settings of one segment (start -> via 1, via k -> via k + 1, ..., last via -> goal) that replace the
/// scenario-wide values for that segment only (scenario format version 2). Empty members = the scenario's.
struct SegmentSettings {
    std::optional<Mat> aux;          // v x v aux rows of this segment (a0 from the segment's goal)
    std::vector<double> repulsion;   // one signed P per obstacle, in obstacle order (empty = obstacles[j])
    std::vector<int> pointsPerLink;  // one count per link (empty = planner.pointsPerLink)
    bool empty() const { return !aux && repulsion.empty() && pointsPerLink.empty(); }
};

/// A goal or via given as a place for a link's tip (the file's {"tip": [x, y], "heading": RAD, "link": NAME};
/// docs/scenario-format.md, "Tip targets"). The pose the path goes to is chosen by IK
/// (hppm/geometry/TipGoal.h: valid, inside the limits, nearest the previous pose) and kept in Scenario::goal
/// or via[k], which every planner, view and check reads as before.
struct TipTarget {
    Vec2 tip = Vec2::Zero();        // scenario units
    std::optional<double> heading;  // the tip link's absolute angle, radians; none = free
    std::optional<int> link;        // the link whose tip is placed; none = mainChainTip(arm) (TipGoal.h)
    bool operator==(const TipTarget& o) const {
        return tip == o.tip && heading == o.heading && link == o.link;
    }
};

struct Scenario {
    std::string name;
    std::string description;
    Arm arm;
    Vec start;             // absolute link angles, radians (dim v)
    Vec goal;              // absolute link angles, radians (dim v)
    std::vector<Vec> via;  // intermediate goals, visited in order
    std::vector<Obstacle> obstacles;
    PlannerSettings planner;
    /// Per-segment overrides: empty, or exactly one entry per segment (via.size() + 1).
    std::vector<SegmentSettings> segments;
    /// Tip targets: one entry per segment end (tips[k] for via[k], tips.back() for the goal); an entry
    /// without a value is a pose as given. They apply only while their count is via.size() + 1: a scenario
    /// derived by clearing or inserting via poses (a segment, a tuned split) keeps the chosen poses and drops
    /// the targets. resolveTipTargets (hppm/geometry/TipGoal.h) fills the poses.
    std::vector<std::optional<TipTarget>> tips;

    int dof() const { return arm.size(); }
    int segmentCount() const { return static_cast<int>(via.size()) + 1; }
    /// True when some segment overrides a scenario-wide value (the JSON is then written as version 2).
    bool hasSegmentSettings() const;
    /// The tip target of segment end k (k < via.size(): via[k]; k == via.size(): the goal), nullptr = a pose.
    const TipTarget* tipTarget(size_t k) const {
        return tips.size() == via.size() + 1 && k < tips.size() && tips[k] ? &*tips[k] : nullptr;
    }
    const TipTarget* goalTip() const { return tipTarget(via.size()); }
    bool hasTipTargets() const;
    /// start, via..., goal: the poses the path visits in order.
    std::vector<Vec> waypoints() const;
};

/// Drops per-segment settings that no longer fit after an edit (an obstacle, link or via pose added or
/// removed): all entries when their count is not via.size() + 1, else each value of the wrong size.
/// Returns true when something was dropped. Tip targets that no longer fit are dropped too: all via entries
/// when their count changed (the goal's is kept), and any target naming a link the arm no longer has.
bool reconcileSegments(Scenario& s);

/// Structural checks only (no collision test): what an editor needs before it can draw the scenario.
/// validateScenario (hppm/geometry/Validity.h) adds the collision test of the poses.
std::optional<ScenarioIssue> validateStructure(const Scenario& s);

}  // namespace hppm
