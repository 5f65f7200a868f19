#include "hppm/geometry/Validity.h"

#include <sstream>

#include "hppm/geometry/CollisionChecker.h"

namespace hppm {

std::optional<ScenarioIssue> validateScenario(const Scenario& s) {
    if (auto e = validateStructure(s)) return e;
    // The one collision rule: configurationClearance is CollisionChecker::clearance, whose sign is isValid's
    // (clearance > 0 iff valid). It is used here instead of building a checker because every plan validates
    // its scenario, and a checker's support tables cost more than these few poses.
    auto poseIssue = [&](const std::string& field, const Vec& w) -> std::optional<ScenarioIssue> {
        const ClearanceAt c = configurationClearance(s.arm, s.obstacles, w, s.planner.safetyMargin);
        if (c.link < 0 || c.clearance > 0) return std::nullopt;
        std::ostringstream m;
        m << "link " << s.arm.link(c.link).name << " collides with obstacle "
          << s.obstacles[static_cast<size_t>(c.obstacle)].name << " (clearance " << c.clearance << ")";
        return ScenarioIssue{field, m.str()};
    };
    if (auto e = poseIssue("start", s.start)) return e;
    for (size_t i = 0; i < s.via.size(); ++i) {
        if (auto e = poseIssue("via[" + std::to_string(i) + "]", s.via[i])) return e;
    }
    if (auto e = poseIssue("goal", s.goal)) return e;
    return std::nullopt;
}

}  // namespace hppm
