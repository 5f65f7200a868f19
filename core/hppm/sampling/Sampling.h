#pragma once
// Sampling-based planners (OMPL) behind a small interface, so that everything builds with or without OMPL
// (-DHPPM_WITH_OMPL=OFF, and the sanitizer build, which links the stub). The state validity checker is the
// validity seam (Validity::isValid) and every motion is checked by its exact swept check
// (Validity::motionValid). Two users: the benchmark's baselines (`hppm bench`, `hppm tune-suite`) and the
// auto-tuner's guide paths (tune/Guide.h).

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "hppm/model/Scenario.h"

namespace hppm::sampling {

struct BaselineOptions {
    double timeLimit = 10.0;     // per run (all segments), seconds
    double maxJointStep = 0.02;  // the solution is interpolated so that no angle changes more, radians
    bool simplify = true;        // OMPL's simplifySolution() before interpolation (randomised)
    /// 0: OMPL's process-wide random stream (seedBaselines). Otherwise this run's own seed: the state sampler
    /// is seeded with it and OMPL's randomised simplification is replaced by a deterministic greedy shortcut,
    /// so the same seed gives the same path in any process, whatever ran before.
    std::uint32_t seed = 0;
    /// Polled by the planner (OMPL's termination condition); true ends the run unsolved.
    std::function<bool()> stop;
};

struct BaselineResult {
    bool solved = false;           // an exact solution was found within the time limit
    std::vector<Vec> path;         // interpolated rows (dim v), start .. goal
    std::vector<Vec> vertices;     // the (simplified) solution's own states, start .. goal
    int rawStates = 0;             // states of the planner's solution before simplification
    double solveSeconds = 0;       // planner time to the first solution, s
    double simplifySeconds = 0;    // simplification + interpolation, s
    long long validityChecks = 0;  // configuration clearance evaluations
    long long motionChecks = 0;    // exact swept-motion checks
    unsigned long seed = 0;        // the RNG seed of this run (OMPL's global seed when options.seed = 0)
    std::string reason;            // why it failed, empty when solved
};

/// True when this build has OMPL.
bool baselinesAvailable();
/// OMPL version string, or "" without OMPL.
std::string baselineVersion();
/// The planners this build offers: RRTConnect, RRT, PRM, KPIECE1, BiTRRT (empty without OMPL).
std::vector<std::string> baselinePlanners();
/// Sets OMPL's global seed; call once before the first run (later calls cannot make runs deterministic).
/// Runs with BaselineOptions::seed != 0 do not depend on it.
void seedBaselines(unsigned long seed);
/// Plans start -> via... -> goal with the named planner.
BaselineResult planBaseline(const Scenario& s, const std::string& planner, const BaselineOptions& o);

/// Inserts joint-space-linear rows so that no angle changes by more than `step` between rows.
std::vector<Vec> interpolate(const std::vector<Vec>& in, double step);

/// Deterministic greedy shortcut: from each kept vertex, jump to the farthest later vertex that `valid`
/// (an exact motion check) accepts. Keeps the first and last vertex.
std::vector<Vec> shortcut(const std::vector<Vec>& in,
                          const std::function<bool(const Vec&, const Vec&)>& valid);

}  // namespace hppm::sampling
