#include "BenchScenarios.h"

#include <cmath>
#include <string>

namespace hppm::cli {

Scenario corridorScenario(int links, int obstacles) {
    Scenario s;
    // Appended piecewise: GCC 12's -Wrestrict misfires on "literal" + std::to_string(...).
    s.name = "corridor-v";
    s.name += std::to_string(links);
    s.name += "-m";
    s.name += std::to_string(obstacles);
    s.description = "generated scaling corridor";
    std::vector<Link> ls;
    for (int i = 0; i < links; ++i) {
        std::string n = "L";
        n += std::to_string(i + 1);
        ls.push_back({n, 1.0 / links, i - 1});
    }
    s.arm = Arm(Vec2::Zero(), ls);
    s.start = Vec::Constant(links, 0.5);
    s.goal = Vec::Constant(links, -0.5);
    for (int k = 0; k < obstacles; ++k) {
        // Alternate sides; along each side the obstacles walk outwards in polar angle and in and out in
        // range, so every one stays > 0.3 rad outside the swept sector [-0.5, 0.5].
        const double side = k % 2 == 0 ? 1.0 : -1.0;
        const int j = k / 2;
        const double angle = side * (0.95 + 0.04 * j);
        const double range = 0.35 + 0.55 * std::fmod(0.37 * j, 1.0);
        Obstacle o;
        o.name = "C";
        o.name += std::to_string(k + 1);
        o.shape = Shape::Circle;
        o.center = Vec2(range * std::cos(angle), range * std::sin(angle));
        o.radius = 0.05;
        o.repulsion = 1e-3;
        s.obstacles.push_back(o);
    }
    s.planner.pointsPerLink.assign(static_cast<size_t>(links), 2);
    return s;
}

}  // namespace hppm::cli
