#pragma once
// Random planning problems for soak tests and round-trip tests: arms of 2-30 links (optionally with gripper
// fingers), circles and superellipses, collision-free start/via/goal poses, random repulsion and aux rows,
// and deliberately nasty variants. Deterministic per seed on every platform (own PRNG, no <random>
// distributions).

#include <cstdint>
#include <string>

#include "hppm/model/Scenario.h"

namespace hppm {

/// Small deterministic PRNG (splitmix64): the same seed gives the same stream everywhere.
class GenRng {
public:
    explicit GenRng(std::uint64_t seed) : m_state(seed) {}
    std::uint64_t next();
    /// Uniform in [0, 1).
    double uniform();
    /// Uniform in [lo, hi).
    double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
    /// Uniform integer in [lo, hi] (inclusive).
    int integer(int lo, int hi);
    /// True with probability p.
    bool chance(double p) { return uniform() < p; }
    /// Log-uniform in [lo, hi], lo > 0.
    double logUniform(double lo, double hi);

private:
    std::uint64_t m_state;
};

struct GenOptions {
    int minLinks = 2;  // links per arm, inclusive range
    int maxLinks = 30;
    int maxObstacles = 8;
    double nastyProbability = 0.3;  // chance that a scenario gets one or more nasty features
};

/// A generated scenario and what was put into it (for reports and coverage checks).
struct GeneratedScenario {
    Scenario scenario;
    bool fingers = false;           // the last two links share a parent (a gripper)
    bool touchingGoal = false;      // an obstacle lies within 1e-3 of the goal pose (not touching it)
    bool zeroLengthVia = false;     // a via pose equals the pose before it (a zero-length segment)
    bool exponent8 = false;         // a superellipse with exponent 8
    bool extremeRepulsion = false;  // some |P| is 1e-7 or 1e3
    std::string auxKind;            // "default", "random" or "nasty"
    std::string features;           // the above as a readable list, also stored in the scenario's description
};

/// The scenario of `seed`. Always passes validateScenario (start, via and goal collision-free); its name is
/// "gen-<seed>". Planner settings (radius, corrector, points per link, ...) are randomised too.
GeneratedScenario generateScenario(std::uint64_t seed, const GenOptions& options = {});

}  // namespace hppm
