#pragma once
// What a check of the user's input says (a problem named by the JSON path of the value), and the caps on
// sizes that make absurd input fail fast instead of exhausting memory.

#include <string>

namespace hppm {

/// A problem with a scenario: `field` is the JSON path of the offending value, e.g. "arm.links[2].length".
struct ScenarioIssue {
    std::string field;
    std::string message;
    std::string text() const { return field.empty() ? message : field + ": " + message; }
};

/// Hard caps on sizes, so that absurd input fails fast instead of exhausting memory.
struct Limits {
    static constexpr int kMaxLinks = 256;
    static constexpr int kMaxObstacles = 1024;
    static constexpr int kMaxPointsPerLink = 200;
    static constexpr int kMaxVia = 256;
    static constexpr int kMaxSteps = 10'000'000;
    static constexpr int kMaxCrossings = 1000;
    static constexpr int kMaxExponent = 64;
    static constexpr int kMaxPolygonVertices = 64;
    static constexpr double kMaxCoordinate = 1e6;
};

}  // namespace hppm
