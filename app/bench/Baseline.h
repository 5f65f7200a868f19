#pragma once
// Sampling-based baselines (OMPL) behind a small interface, so the bench builds with or without OMPL.
// The validity checker is the exact clearance of Verifier.h and every motion is checked by the exact
// verifier.

#include <string>
#include <vector>

#include "hppm/Scenario.h"

namespace hppm::bench {

struct BaselineOptions {
    double timeLimit = 10.0;     // per run (all segments), seconds
    double maxJointStep = 0.02;  // the solution is interpolated so that no angle changes more, radians
    bool simplify = true;        // simplifySolution() before interpolation
};

struct BaselineResult {
    bool solved = false;           // an exact solution was found within the time limit
    std::vector<Vec> path;         // interpolated rows (dim v), start .. goal
    int rawStates = 0;             // states of the planner's solution before simplification
    double solveSeconds = 0;       // planner time to the first solution, s
    double simplifySeconds = 0;    // simplification + interpolation, s
    long long validityChecks = 0;  // configuration clearance evaluations
    long long motionChecks = 0;    // exact swept-motion checks
    unsigned long seed = 0;        // OMPL's RNG seed for this process (runs are deterministic in sequence)
    std::string reason;            // why it failed, empty when solved
};

/// True when the bench was built with OMPL.
bool baselinesAvailable();
/// OMPL version string, or "" without OMPL.
std::string baselineVersion();
/// The planners this build offers: RRTConnect, RRT, PRM, KPIECE1, BiTRRT (empty without OMPL).
std::vector<std::string> baselinePlanners();
/// Sets OMPL's global seed; call once before the first run (later calls cannot make runs deterministic).
void seedBaselines(unsigned long seed);
/// Plans start -> via... -> goal with the named planner.
BaselineResult planBaseline(const Scenario& s, const std::string& planner, const BaselineOptions& o);

}  // namespace hppm::bench
