#pragma once
// A benchmark suite of random planning problems whose start and goal are known to be connected: arms of
// 3-12 links, 1-6 obstacles, plain settings (default aux rows, the generator's repulsion values), each with
// an exactly verified collision-free path from start to goal as the certificate (docs/autotune.md).

#include <cstdint>
#include <functional>
#include <optional>
#include <vector>

#include "hppm/method/Tracker.h"
#include "hppm/tools/ScenarioGen.h"

namespace hppm::tune {

struct SuiteOptions {
    int minLinks = 3, maxLinks = 12;
    int minObstacles = 1, maxObstacles = 6;
    int certificatePlanes = 24;      // random planes tried per candidate to find a connecting path
    int maxAttempts = 400;           // generated candidates per suite entry before giving up
    double certificateSeconds = 60;  // wall-time cap of the search for one entry
    /// Reject scenes whose straight joint-space line is already free: every method solves those, so they
    /// say nothing about tuning. The certificate is then always a detour in some plane.
    bool requireDetour = true;
};

struct SuiteScenario {
    Scenario scenario;                // name "suite-<seed>-<index>", no via poses, default aux rows
    std::uint64_t generatorSeed = 0;  // the generateScenario seed the scene came from
    int attempts = 0;                 // candidates generated for this entry (rejected ones included)
    bool straightLineFree = false;    // the straight joint-space line is itself collision-free
    int certificatePlane = -1;        // which random plane gave the certificate (-1: the straight line)
    std::vector<Vec> certificate;     // joint rows start .. goal that the exact verifier accepts
};

/// Entry `index` of the suite of `seed`: deterministic. Candidates from generateScenario (no nasty
/// variants, via poses dropped, planner settings reset to the defaults except the safety margin, points per
/// link by the paper's rule) are kept only when a plane flood fill yields a path that verifyPath accepts
/// (collision-free swept motion, exact geometry). Empty when none was found within the attempts or the stop.
std::optional<SuiteScenario> suiteScenario(std::uint64_t seed, int index, const SuiteOptions& o = {},
                                           const StopFn& stop = {});

/// Suites whose scenes are not selected by the tuner's own filter.
enum class SuiteFamily {
    /// suiteScenario above: a random plane flood fill certifies the scene (favours the plane tuner).
    Connected,
    /// User-like scenes made with no plane filter: 3-7 links, 2-5 circles and superellipses placed on the arm
    /// along the straight joint-space motion (which is therefore blocked), untuned P and default aux rows.
    /// Kept when OMPL RRTConnect (seeded, exact motion checks) finds a verified path within
    /// FamilyOptions::omplSeconds: "solvable" is decided by OMPL, not by the method under test.
    UserLike,
    /// Case-3-like narrow mazes: 10-20 links, 24-40 small circles lining a detour (start -> a random
    /// pose -> goal) within a few hundredths of its swept arm, the straight line blocked. The detour is the
    /// certificate, checked by the exact verifier: solvable by construction, not by any planner.
    Maze,
    /// The harder user family: 5-10 links, 5-9 circles and superellipses, most on the arm along the straight
    /// motion (blocked), the rest beside the arm at the start or the goal (boxed-in ends). Kept, as UserLike,
    /// only when OMPL RRTConnect finds a verified path within FamilyOptions::omplSeconds.
    Clutter,
    /// The robot's limits: 3-link arms (the CataLyst-5's shoulder, elbow and wrist) with the built-in
    /// profile's joint limits on their links (robot::applyProfileLimits), start and goal drawn inside them,
    /// 2-5 circles and superellipses on the arm along the straight motion (blocked). Kept, as UserLike, only
    /// when OMPL RRTConnect, with the same validity (the limits included) and state-space bounds, finds a
    /// verified path.
    Limits,
    /// Self-collision binds: 4-8 links with arm.self_collision on, the start folded (each link turned
    /// 0.9-2.4 rad from its parent); in two of three the goal turns one joint the long way round (through pi:
    /// the straight motion folds a link back over its parent, where the links cross), else it is folded too
    /// and 2-3 obstacles sit on the straight motion; the straight motion blocked. Kept, as UserLike, only
    /// when
    /// OMPL RRTConnect, with the same validity (self-collision included), finds a verified path.
    SelfCollision,
};
const char* familyName(SuiteFamily f);

struct FamilyOptions {
    double omplSeconds = 10;  // UserLike: RRTConnect's time limit for the solvability check
    int maxAttempts = 40;     // generated candidates per entry before giving up
};

/// Entry `index` of a family's suite of `seed` (deterministic up to OMPL's time limit for UserLike). Names:
/// "user-<seed>-<index>", "maze-<seed>-<index>", "clutter-<seed>-<index>", "limits-<seed>-<index>",
/// "self-<seed>-<index>". The certificate is OMPL's path (UserLike) or the detour (Maze). Connected delegates
/// to suiteScenario.
std::optional<SuiteScenario> familyScenario(SuiteFamily family, std::uint64_t seed, int index,
                                            const FamilyOptions& o = {}, const StopFn& stop = {});

}  // namespace hppm::tune
