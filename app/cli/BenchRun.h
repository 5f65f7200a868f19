#pragma once
// hppm bench's runs: one run of one planner on one scenario (HPPM's, hppm-tune, OMPL's), its measures and the
// row of a planner's runs on a scenario. Part of hppm-bench (Bench.cpp); not an API.

#include <chrono>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "AllocHook.h"
#include "hppm/model/Scenario.h"
#include "hppm/tune/AutoTune.h"

namespace hppm::cli::benchcmd {

using Clock = std::chrono::steady_clock;
/// Seconds since t0 (wall).
double since(Clock::time_point t0);

// One run of one planner on one scenario.
struct Run {
    bool verified = false;
    std::string status;
    double planSeconds = 0;    // planning (tracking or sampling + simplification + resampling)
    double verifySeconds = 0;  // exact verification of the final path
    double totalSeconds = 0;   // time to the first verified path (everything, validation included)
    double cpuSeconds = 0;     // process CPU time of the same span
    int steps = 0;             // spheres (hppm) or raw solution states (OMPL)
    long long correctorIterations = -1, hEvaluations = -1, jacobianEvaluations = -1;
    long long validityChecks = -1, motionChecks = -1;
    bench::AllocCounters heap;  // over the whole planner call
    long long retainedBytes = 0;
    long long trackerWorkingBytes = -1;  // hppm: the tracker's own peak heap, output buffer excluded
    std::size_t rows = 0, pathBytes = 0;
    double pathLength = 0, maxJointStep = 0, minClearance = std::numeric_limits<double>::quiet_NaN();
    unsigned long seed = 0;
    std::string reason;
    std::optional<tune::TuneStages> stages;  // hppm-tune: where the run's time went
};

struct Stats {
    double median = 0, min = 0, max = 0;
};
/// Median, min and max of v (NaN for an empty v).
Stats stats(std::vector<double> v);

struct Row {
    std::string scenario, planner;
    int dof = 0, obstacles = 0;
    std::vector<Run> runs;  // measured runs (the warm-up is not kept)
};

/// The HPPM planners' names start with "hppm"; the others are "ompl:NAME".
bool isHppm(const std::string& p);
/// hppm-tune: a new scene's first verified path, as a user meets it (the scene's own settings with the
/// default planner, then hppm tune when they fail). Like an OMPL run it starts cold: no warm-up.
inline constexpr const char* kTunePlanner = "hppm-tune";
/// A planner measured cold (no warm-up run): OMPL's and hppm-tune.
bool isCold(const std::string& p);

/// The HPPM planners. `step` is the max joint step the comparison is held to (the sphere radius).
Run runHppm(const Scenario& s, const std::string& planner, double step);
/// hppm-tune with tuner seed `seed` (each run its own, as each OMPL run has its own): autoTune with
/// keepWorkingSettings, so the scene's own settings are planned first within the same budget.
Run runTune(const Scenario& scene, double step, double budget, std::uint64_t seed);
/// OMPL's planner `planner` (without the "ompl:" prefix) with the same checker and step.
Run runOmpl(const Scenario& s, const std::string& planner, double step, double timeLimit);

}  // namespace hppm::cli::benchcmd
