#include "hppm/tools/ScenarioGen.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <numbers>

#include "hppm/geometry/Validity.h"
#include "hppm/geometry/Verifier.h"

namespace hppm {

std::uint64_t GenRng::next() {
    std::uint64_t z = (m_state += 0x9E3779B97F4A7C15ULL);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    return z ^ (z >> 31);
}

double GenRng::uniform() {
    return static_cast<double>(next() >> 11) * 0x1.0p-53;
}

int GenRng::integer(int lo, int hi) {
    const auto span = static_cast<std::uint64_t>(static_cast<std::int64_t>(hi) - lo + 1);
    return lo + static_cast<int>(next() % span);
}

double GenRng::logUniform(double lo, double hi) {
    return std::exp(uniform(std::log(lo), std::log(hi)));
}

namespace {

constexpr double kPi = std::numbers::pi;

// Absolute angles of a pose: a random root direction, then each link turns by a bounded relative angle from
// its parent (so poses look like arms, not like random sticks). Fingers spread to both sides.
Vec randomPose(GenRng& rng, const Arm& arm, bool fingers) {
    const int v = arm.size();
    Vec w(v);
    for (int i : arm.order()) {
        const int p = arm.link(i).parent;
        if (p < 0) {
            w[i] = rng.uniform(-kPi, kPi);
        } else if (fingers && i >= v - 2) {
            w[i] = w[p] + (i == v - 2 ? 1.0 : -1.0) * rng.uniform(0.2, 0.9);
        } else {
            w[i] = w[p] + rng.uniform(-1.2, 1.2);
        }
    }
    return w;
}

// A pose near `from`: every relative joint angle moves by up to `amp` radians (children follow parents).
Vec nearPose(GenRng& rng, const Arm& arm, const Vec& from, double amp) {
    Vec w = from;
    Vec delta = Vec::Zero(arm.size());
    for (int i : arm.order()) {
        const int p = arm.link(i).parent;
        delta[i] = (p < 0 ? 0.0 : delta[p]) + rng.uniform(-amp, amp);
        w[i] = from[i] + delta[i];
    }
    return w;
}

double randomRepulsion(GenRng& rng) {
    return (rng.chance(0.5) ? -1.0 : 1.0) * rng.logUniform(1e-7, 1e3);
}

bool clearOfAll(const Arm& arm, const Obstacle& o, const std::vector<Vec>& poses, double margin) {
    const std::vector<Obstacle> one{o};
    for (const auto& w : poses) {
        if (!(configurationClearance(arm, one, w, margin).clearance > 0)) return false;
    }
    return true;
}

Mat randomAux(GenRng& rng, int v, std::string& kind) {
    if (rng.chance(0.4)) {
        kind = "default";
        return Mat();
    }
    Mat A(v, v);
    if (rng.chance(0.75)) {
        kind = "random";
        const bool integers = rng.chance(0.3);  // like the paper's hand-written rows
        for (int attempt = 0;; ++attempt) {
            for (int i = 0; i < v; ++i) {
                for (int j = 0; j < v; ++j) A(i, j) = integers ? rng.integer(-4, 4) : rng.uniform(-3.0, 3.0);
            }
            Eigen::JacobiSVD<Mat> svd(A);
            const auto& sv = svd.singularValues();
            if ((sv[0] > 0 && sv[v - 1] / sv[0] > 1e-6) || attempt > 50) break;
        }
        if (Eigen::JacobiSVD<Mat>(A).singularValues()[v - 1] == 0) A = Mat::Identity(v, v);
        return A;
    }
    kind = "nasty";
    for (int i = 0; i < v; ++i) {
        for (int j = 0; j < v; ++j) A(i, j) = rng.uniform(-1.0, 1.0);
    }
    switch (rng.integer(0, 3)) {
        case 0: {  // two nearly parallel rows: condition number ~1e9, still accepted by validateScenario
            const int a = rng.integer(0, v - 1), b = (a + 1) % v;
            for (int j = 0; j < v; ++j) A(b, j) = A(a, j) + 1e-9 * rng.uniform(-1.0, 1.0);
            break;
        }
        case 1:
            A *= 1e6;
            break;  // huge coefficients
        case 2:
            A *= 1e-6;
            break;  // tiny coefficients
        default:
            A = Mat::Identity(v, v);
            break;
    }
    // Keep what validateScenario accepts (its test: smallest / largest singular value >= 1e-12).
    Eigen::JacobiSVD<Mat> svd(A);
    const auto& sv = svd.singularValues();
    if (!(sv[0] > 0 && sv[v - 1] / sv[0] >= 1e-11)) A = Mat::Identity(v, v);
    return A;
}

// The steps of one attempt, in the order they draw from the generator (a seed's scene depends on it).

// The arm: a chain, optionally ending in two fingers that share the last chain link as parent. `unit` is
// the scale of its links.
Arm randomArm(GenRng& rng, const GenOptions& opt, GeneratedScenario& g, double& unit) {
    const int v = rng.integer(std::max(2, opt.minLinks), std::max(2, opt.maxLinks));
    g.fingers = v >= 3 && rng.chance(0.35);
    std::vector<Link> links;
    unit = rng.uniform(0.3, 2.0);
    for (int i = 0; i < v; ++i) {
        Link l;
        l.name = "L";
        l.name += std::to_string(i + 1);  // (not "L" + ...: GCC 12 warns falsely, -Wrestrict)
        l.length = unit * rng.uniform(0.3, 1.5);
        l.parent = i - 1;
        if (g.fingers && i == v - 1) l.parent = v - 3;
        if (g.fingers && i >= v - 2) l.length *= 0.4;
        links.push_back(l);
    }
    return Arm(Vec2(rng.uniform(-1.0, 1.0), rng.uniform(-1.0, 1.0)), links);
}

// Start, goal and via poses (a nasty scene may repeat a pose: a zero-length segment).
void randomPoses(GenRng& rng, bool nasty, GeneratedScenario& g) {
    Scenario& s = g.scenario;
    s.start = randomPose(rng, s.arm, g.fingers);
    s.goal = rng.chance(0.6) ? nearPose(rng, s.arm, s.start, rng.uniform(0.1, 1.2))
                             : randomPose(rng, s.arm, g.fingers);
    const int nvia = rng.chance(0.2) ? rng.integer(1, 2) : 0;
    for (int i = 0; i < nvia; ++i) s.via.push_back(nearPose(rng, s.arm, i ? s.via.back() : s.start, 0.6));
    if (nasty && rng.chance(0.3)) {
        const auto at = static_cast<size_t>(rng.integer(0, static_cast<int>(s.via.size())));
        const Vec prev = at == 0 ? s.start : s.via[at - 1];
        s.via.insert(s.via.begin() + static_cast<std::ptrdiff_t>(at), prev);
        g.zeroLengthVia = true;
    }
}

// The table's settings (before the obstacles: the safety margin decides what is collision-free).
void randomSettings(GenRng& rng, double unit, PlannerSettings& p) {
    p.sphereRadius = rng.logUniform(0.005, 0.05);
    p.safetyMargin = rng.chance(0.3) ? rng.uniform(0.0, 0.05) * unit : 0.0;
    // Once a corrector for the plane tracker, which has none: still drawn so that every seed keeps its scene.
    (void)rng.chance(0.5);
    p.adaptiveRadius = rng.chance(0.3);
    p.stepGuard = rng.chance(0.85);
    p.firstCrossing = rng.chance(0.1);
    p.maxCrossings = rng.integer(1, 12);
    p.maxSteps = 20000;
}

// Up to opt.maxObstacles obstacles around the arm, each rejected when it touches a waypoint (with the
// margin); a nasty scene may get exponent-8 shapes and extreme repulsion values.
void randomObstacles(GenRng& rng, const GenOptions& opt, bool nasty, GeneratedScenario& g) {
    Scenario& s = g.scenario;
    const double reach = s.arm.totalLength();
    const std::vector<Vec> poses = s.waypoints();
    const int nobs = rng.integer(0, opt.maxObstacles);
    for (int k = 0, tries = 0; k < nobs && tries < 40 * nobs; ++tries) {
        Obstacle o;
        o.name = "O";
        o.name += std::to_string(k + 1);
        const double rho = reach * std::sqrt(rng.uniform()) * 1.1, phi = rng.uniform(-kPi, kPi);
        o.center = s.arm.base() + rho * Vec2(std::cos(phi), std::sin(phi));
        if (rng.chance(0.5)) {
            o.shape = Shape::Circle;
            o.radius = rng.logUniform(0.01, 0.25) * reach;
        } else {
            o.shape = Shape::Superellipse;
            o.semiAxes = Vec2(rng.logUniform(0.01, 0.25) * reach, rng.logUniform(0.01, 0.25) * reach);
            o.exponent = 2 * rng.integer(1, 4);
            if (nasty && rng.chance(0.5)) o.exponent = 8;
        }
        o.repulsion = randomRepulsion(rng);
        if (nasty && rng.chance(0.3)) {
            o.repulsion = (rng.chance(0.5) ? -1.0 : 1.0) * (rng.chance(0.5) ? 1e-7 : 1e3);
            g.extremeRepulsion = true;
        }
        if (!clearOfAll(s.arm, o, poses, s.planner.safetyMargin)) continue;
        g.exponent8 = g.exponent8 || (o.shape == Shape::Superellipse && o.exponent == 8);
        s.obstacles.push_back(o);
        ++k;
    }
}

// A circle whose boundary passes within eps of a goal link (plus the margin): "touching" the goal.
void touchingObstacle(GenRng& rng, GeneratedScenario& g) {
    Scenario& s = g.scenario;
    const double margin = s.planner.safetyMargin;
    const std::vector<Vec> poses = s.waypoints();
    std::vector<Vec2> bases, tips;
    s.arm.linkEnds(s.goal, bases, tips);
    for (int tries = 0; tries < 20; ++tries) {
        const int l = rng.integer(0, s.dof() - 1);
        const Vec2 a = bases[static_cast<size_t>(l)], b = tips[static_cast<size_t>(l)];
        const Vec2 dir = (b - a).normalized();
        const Vec2 n = (rng.chance(0.5) ? 1.0 : -1.0) * Vec2(-dir.y(), dir.x());
        const double eps = rng.logUniform(1e-9, 1e-3);
        Obstacle o;
        o.name = "touch";
        o.shape = Shape::Circle;
        o.radius = rng.logUniform(0.05, 0.5) * s.arm.link(l).length;
        o.center = a + rng.uniform(0.2, 0.8) * (b - a) + n * (o.radius + margin + eps);
        o.repulsion = randomRepulsion(rng);
        if (!clearOfAll(s.arm, o, poses, margin)) continue;
        const double c = configurationClearance(s.arm, {o}, s.goal, margin).clearance;
        if (c > 1e-3) continue;
        s.obstacles.push_back(o);
        g.touchingGoal = true;
        return;
    }
}

// "v=3 obstacles=2 via=0 aux=default fingers ...": what the scene has, for the soak's report.
std::string featuresOf(const GeneratedScenario& g) {
    const Scenario& s = g.scenario;
    std::string f = "v=" + std::to_string(s.dof()) + " obstacles=" + std::to_string(s.obstacles.size()) +
                    " via=" + std::to_string(s.via.size()) + " aux=" + g.auxKind;
    if (g.fingers) f += " fingers";
    if (g.touchingGoal) f += " touching-goal";
    if (g.zeroLengthVia) f += " zero-length-via";
    if (g.exponent8) f += " exponent-8";
    if (g.extremeRepulsion) f += " extreme-repulsion";
    return f;
}

GeneratedScenario attempt(GenRng& rng, std::uint64_t seed, const GenOptions& opt, bool withObstacles) {
    GeneratedScenario g;
    Scenario& s = g.scenario;
    s.name = "gen-" + std::to_string(seed);
    const bool nasty = rng.chance(opt.nastyProbability);
    double unit = 1;
    s.arm = randomArm(rng, opt, g, unit);
    randomPoses(rng, nasty, g);
    randomSettings(rng, unit, s.planner);
    if (withObstacles) randomObstacles(rng, opt, nasty, g);
    if (withObstacles && nasty && rng.chance(0.5)) touchingObstacle(rng, g);

    // Aux rows and singular points.
    auto& p = s.planner;
    const int v = s.dof();
    const Mat A = randomAux(rng, v, g.auxKind);
    if (A.size() > 0) p.aux = A;
    const int ppl = nasty && rng.chance(0.3) ? rng.integer(1, 20) : rng.integer(1, 6);
    p.pointsPerLink.assign(static_cast<size_t>(v), ppl);
    if (rng.chance(0.3)) {
        for (auto& n : p.pointsPerLink) n = rng.integer(1, 6);
    }
    g.features = featuresOf(g);
    s.description = "generated by hppm soak, seed " + std::to_string(seed) + ": " + g.features;
    return g;
}

}  // namespace

GeneratedScenario generateScenario(std::uint64_t seed, const GenOptions& options) {
    GenRng rng(seed * 0x2545F4914F6CDD1DULL + 1);
    for (int i = 0; i < 50; ++i) {
        GeneratedScenario g = attempt(rng, seed, options, true);
        if (!validateScenario(g.scenario)) return g;
    }
    // Without obstacles every pose is collision-free, so this always validates.
    return attempt(rng, seed, options, false);
}

}  // namespace hppm
