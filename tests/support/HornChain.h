#pragma once
// The horn of OMPL's KinematicChainBenchmark as an HPPM scenario (test-only; a built-in chain-horn-N is to
// come with issue #22). The facts taken from OMPL's demo: d links of length 1/d from the origin, eps =
// ln(d)/d; two walls of d - 1 segments from (1/d, -eps) and (1/d, +eps), each segment turning by pi/d
// (the first heads at pi/d) and of length (1 +- pi eps)/d; the start curls the chain into the horn (relative
// angles 0, pi/d, ..., i.e. absolute k pi/d), the goal stretches it out backwards (absolute pi - 0.001 for
// every link). HPPM has circles and superellipses, not segments: each wall is a row of overlapping circles
// of radius rfrac * eps centred on it. OMPL's demo also forbids self-intersection; HPPM has no
// self-collision yet (issue #20), so neither does this scenario.

#include <cmath>
#include <numbers>
#include <string>

#include "hppm/method/Planner.h"
#include "hppm/model/Scenario.h"

namespace hppm::test {

inline Scenario hornChain(int d, double rfrac = 0.3) {
    const double w = 1.0 / d, eps = std::log(static_cast<double>(d)) / d, r = rfrac * eps;
    std::vector<Link> links;
    // (Names built with +=: GCC 12's -Wrestrict misfires on "literal" + std::string at -O3.)
    auto named = [](char c, std::size_t k) {
        std::string n(1, c);
        n += std::to_string(k);
        return n;
    };
    for (int k = 0; k < d; ++k) links.push_back({named('L', static_cast<std::size_t>(k + 1)), w, k - 1});
    Scenario s;
    s.name = "horn chain ";
    s.name += std::to_string(d);
    s.description = "OMPL KinematicChainBenchmark's horn with circles (tests/support/HornChain.h)";
    s.arm = Arm(Vec2(0, 0), links);
    s.start = Vec(d);
    s.goal = Vec::Constant(d, std::numbers::pi - 0.001);
    for (int k = 0; k < d; ++k) s.start[k] = k * std::numbers::pi / d;
    for (const double side : {-1.0, 1.0}) {
        const double scale = w * (1.0 - side * std::numbers::pi * eps);
        Vec2 p(w, side * eps);
        double th = 0;
        for (int i = 0; i < d - 1; ++i) {
            th += std::numbers::pi / d;
            const Vec2 q = p + scale * Vec2(std::cos(th), std::sin(th));
            const int n = std::max(1, static_cast<int>(std::ceil((q - p).norm() / r)));
            for (int k = (i == 0 ? 0 : 1); k <= n; ++k) {
                Obstacle o;
                o.name = named('H', s.obstacles.size() + 1);
                o.center = p + (q - p) * (static_cast<double>(k) / n);
                o.radius = r;
                o.repulsion = 0.01;
                s.obstacles.push_back(o);
            }
            p = q;
        }
    }
    s.planner.pointsPerLink = defaultPointsPerLink(s.arm, s.obstacles);
    return s;
}

}  // namespace hppm::test
