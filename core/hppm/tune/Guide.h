#pragma once
// Guide paths for the auto-tuner: a collision-free joint-space path from a sampling planner (OMPL RRTConnect
// with the exact motion checker), the homotopy plane through start and goal that best holds it, and where
// the path leaves that plane (where a via pose goes when no single plane serves).

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "hppm/model/Scenario.h"

namespace hppm::tune {

struct GuideOptions {
    double seconds = 3.0;    // planner time limit
    std::uint32_t seed = 1;  // the sampler's own seed: the same seed gives the same guide path
    std::string planner = "RRTConnect";
    std::function<bool()> stop;  // polled by the planner
};

struct Guide {
    bool found = false;
    std::vector<Vec> vertices;  // start .. goal; consecutive vertices are joined by exactly checked motions
    double seconds = 0;         // planner + simplification time
    std::string reason;         // why none was found (no OMPL in this build, time limit, ...)
};

/// A guide path from start to goal (s.start -> s.goal; via poses are ignored). Deterministic per seed when
/// the planner finishes within its time limit.
Guide guidePath(const Scenario& s, const GuideOptions& o);

/// The plane w = goal + (1 - lambda)(start - goal) + s d that best holds a path: d is the main direction
/// (first principal axis, uncentred, weighted by arc length) of the path's deviation from the straight line,
/// orthogonal to start - goal. Empty when the path does not leave the straight line (then any d holds it).
std::optional<Vec> bestPlaneDirection(const Vec& start, const Vec& goal, const std::vector<Vec>& path);

/// The distance (joint-space 2-norm, radians) of w from the plane through start and goal spanned by d.
double distanceFromPlane(const Vec& start, const Vec& goal, const Vec& d, const Vec& w);

/// The interior vertex of `path` (index 1 .. size - 2) farthest from the plane (start, goal, d); -1 when the
/// path has no interior vertex.
int farthestFromPlane(const Vec& start, const Vec& goal, const Vec& d, const std::vector<Vec>& path);

/// (s, lambda) of a configuration projected onto the plane (start, goal, d).
std::pair<double, double> planeCoordinates(const Vec& start, const Vec& goal, const Vec& d, const Vec& w);

}  // namespace hppm::tune
