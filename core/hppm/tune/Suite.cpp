#include "hppm/tune/Suite.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <sstream>

#include "hppm/Verifier.h"
#include "hppm/tune/AutoTune.h"

namespace hppm::tune {

namespace {

// The paper's rule (the same as io::defaultPointsPerLink, which lives in the Qt-side io target):
// ceil(L / d_min) per link, d_min the smallest obstacle diameter, 5 without obstacles.
std::vector<int> paperPoints(const Scenario& s) {
    double dmin = std::numeric_limits<double>::infinity();
    for (const auto& o : s.obstacles) {
        dmin = std::min(dmin, o.shape == Shape::Circle ? 2 * o.radius : 2 * o.semiAxes.minCoeff());
    }
    std::vector<int> n;
    for (const auto& l : s.arm.links()) {
        const double k = std::isfinite(dmin) && dmin > 0 ? std::ceil(l.length / dmin - 1e-9) : 5.0;
        n.push_back(static_cast<int>(std::clamp(k, 1.0, static_cast<double>(Limits::kMaxPointsPerLink))));
    }
    return n;
}

// A standard normal from the portable generator (Box-Muller), so that the suite is the same everywhere.
double gaussian(GenRng& rng) {
    const double u = 1.0 - rng.uniform();  // (0, 1]
    return std::sqrt(-2.0 * std::log(u)) * std::cos(2.0 * 3.14159265358979323846 * rng.uniform());
}

VerifyResult verifyRows(const Scenario& s, const std::vector<Vec>& rows, const StopFn& stop) {
    VerifyOptions vo;
    vo.margin = s.planner.safetyMargin;
    vo.maxJointStep = 1e9;  // a certificate may take long straight motions: each is checked exactly
    vo.stop = stop;
    return verifyPath(s.arm, s.obstacles, rows, &s.start, &s.goal, vo);
}

}  // namespace

std::optional<SuiteScenario> suiteScenario(std::uint64_t seed, int index, const SuiteOptions& o,
                                           const StopFn& stop) {
    using Clock = std::chrono::steady_clock;
    const auto t0 = Clock::now();
    auto expired = [&] {
        return (stop && stop()) ||
               std::chrono::duration<double>(Clock::now() - t0).count() > o.certificateSeconds;
    };
    GenOptions g;
    g.minLinks = o.minLinks;
    g.maxLinks = o.maxLinks;
    g.maxObstacles = o.maxObstacles;
    g.nastyProbability = 0;
    GenRng seeds(seed * 0x9E3779B97F4A7C15ULL + static_cast<std::uint64_t>(index) * 0xD1B54A32D192ED03ULL +
                 7);
    for (int a = 0; a < o.maxAttempts; ++a) {
        if (expired()) return std::nullopt;
        const std::uint64_t gs = seeds.next();
        Scenario s = generateScenario(gs, g).scenario;
        const int m = static_cast<int>(s.obstacles.size());
        if (s.dof() < o.minLinks || s.dof() > o.maxLinks || m < o.minObstacles || m > o.maxObstacles)
            continue;
        // Plain settings: what a user gets without tuning, except the scene's own safety margin and P.
        PlannerSettings plain;
        plain.safetyMargin = s.planner.safetyMargin;
        s.planner = plain;
        s.via.clear();
        s.segments.clear();
        s.planner.pointsPerLink = paperPoints(s);
        s.name = "suite-" + std::to_string(seed) + "-" + std::to_string(index);
        if ((s.start - s.goal).lpNorm<Eigen::Infinity>() < 1e-3 || validateScenario(s)) continue;

        SuiteScenario out;
        out.generatorSeed = gs;
        out.attempts = a + 1;
        // Certificate 1: the straight joint-space line.
        const VerifyResult line = verifyRows(s, {s.start, s.goal}, expired);
        if (line.ok && o.requireDetour) continue;
        if (line.ok) {
            out.straightLineFree = true;
            out.certificate = {s.start, s.goal};
        } else {
            // Certificate 2: a path of free cells in a random plane through start and goal (a coarse raster,
            // so the path is then checked exactly: a raster can miss a thin wall between two cells).
            GenRng dirs(gs ^ 0x5DEECE66DULL);
            const Vec e = (s.start - s.goal).normalized();
            TuneOptions ro;
            ro.gridS = 161;
            ro.gridLambda = 121;
            for (int k = 0; k < o.certificatePlanes && out.certificate.empty(); ++k) {
                if (expired()) return std::nullopt;
                Vec d(s.dof());
                for (int i = 0; i < s.dof(); ++i) d[i] = gaussian(dirs);
                d -= e * e.dot(d);
                if (d.norm() < 1e-9) continue;
                d.normalize();
                const PlaneRaster r = rasterizePlane(s, s.start, s.goal, d, ro, expired);
                const std::vector<int> cells = cellPath(r);
                if (cells.empty()) continue;
                std::vector<Vec> rows;
                for (int c : cells) {
                    rows.push_back(s.goal + (1.0 - r.lambda(c / r.ns)) * (s.start - s.goal) +
                                   r.s(c % r.ns) * d);
                }
                rows.front() = s.start;
                rows.back() = s.goal;
                if (verifyRows(s, rows, expired).ok) {
                    out.certificatePlane = k;
                    out.certificate = std::move(rows);
                }
            }
            if (out.certificate.empty()) continue;
        }
        std::ostringstream why;
        why << "hppm tune-suite entry " << index << " of seed " << seed << " (generator seed " << gs << ", "
            << s.dof() << " links, " << m << " obstacles); start and goal connected: "
            << (out.straightLineFree
                    ? "the straight joint-space line is free"
                    : "a verified path in random plane " + std::to_string(out.certificatePlane));
        s.description = why.str();
        out.scenario = std::move(s);
        return out;
    }
    return std::nullopt;
}

}  // namespace hppm::tune
