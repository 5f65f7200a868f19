#include "hppm/tune/Suite.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <sstream>

#include "hppm/geometry/Validity.h"
#include "hppm/geometry/Verifier.h"
#include "hppm/robot/JointPath.h"
#include "hppm/robot/RobotProfile.h"
#include "hppm/sampling/Sampling.h"
#include "hppm/tune/AutoTune.h"

namespace hppm::tune {

namespace {

// A standard normal from the portable generator (Box-Muller), so that the suite is the same everywhere.
double gaussian(GenRng& rng) {
    const double u = 1.0 - rng.uniform();  // (0, 1]
    return std::sqrt(-2.0 * std::log(u)) * std::cos(2.0 * 3.14159265358979323846 * rng.uniform());
}

VerifyResult verifyRows(const Scenario& s, const std::vector<Vec>& rows, const StopFn& stop) {
    VerifyOptions vo;
    vo.maxJointStep = 1e9;  // a certificate may take long straight motions: each is checked exactly
    vo.stop = stop;
    return Validity::forScenario(s).verify(rows, &s.start, &s.goal, vo);
}

// Certificate 2: a path of free cells in one of `planes` random planes through start and goal (a coarse
// raster, so the path is then checked exactly: a raster can miss a thin wall between two cells). Fills
// out.certificate and out.certificatePlane when one verifies.
void planeCertificate(const Scenario& s, std::uint64_t gs, int planes, const StopFn& expired,
                      SuiteScenario& out) {
    GenRng dirs(gs ^ 0x5DEECE66DULL);
    const Vec e = (s.start - s.goal).normalized();
    TuneOptions ro;
    ro.gridS = 161;
    ro.gridLambda = 121;
    for (int k = 0; k < planes && out.certificate.empty(); ++k) {
        if (expired()) return;
        Vec d(s.dof());
        for (int i = 0; i < s.dof(); ++i) d[i] = gaussian(dirs);
        d -= e * e.dot(d);
        if (d.norm() < 1e-9) continue;
        d.normalize();
        const PlaneRaster r = rasterizePlane(s, s.start, s.goal, d, ro, expired);
        const std::vector<int> cells = cellPath(r);
        if (cells.empty()) continue;
        std::vector<Vec> rows;
        for (int c : cells)
            rows.push_back(s.goal + (1.0 - r.lambda(c / r.ns)) * (s.start - s.goal) + r.s(c % r.ns) * d);
        rows.front() = s.start;
        rows.back() = s.goal;
        if (verifyRows(s, rows, expired).ok) {
            out.certificatePlane = k;
            out.certificate = std::move(rows);
        }
    }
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
        s.planner.pointsPerLink = defaultPointsPerLink(s.arm, s.obstacles);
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
            // Certificate 2: a path of free cells in a random plane through start and goal.
            planeCertificate(s, gs, o.certificatePlanes, expired, out);
            if (out.certificate.empty() && expired()) return std::nullopt;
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

namespace hppm::tune {

namespace {

constexpr double kPi = 3.14159265358979323846;

// An arm of n links from the base at the origin, total length about 1.
Arm randomArm(GenRng& rng, int n) {
    std::vector<Link> links;
    std::vector<double> len;
    double sum = 0;
    for (int i = 0; i < n; ++i) {
        len.push_back(rng.uniform(0.6, 1.4));
        sum += len.back();
    }
    for (int i = 0; i < n; ++i)
        links.push_back(Link{std::string(1, 'L').append(std::to_string(i + 1)),
                             len[static_cast<size_t>(i)] / sum, i - 1});
    return Arm(Vec2::Zero(), std::move(links));
}

// A smooth pose: each absolute angle a small turn from its parent's.
Vec smoothPose(GenRng& rng, int n, double turn) {
    Vec w(n);
    double a = rng.uniform(-kPi, kPi);
    for (int i = 0; i < n; ++i) {
        w[i] = a;
        a += rng.uniform(-turn, turn);
    }
    return w;
}

// Points along the arm's links for every pose of the joint-space-linear motions through `poses` (about 0.02
// rad apart), `perLink` points per link.
std::vector<Vec2> sweptPoints(const Arm& arm, const std::vector<Vec>& poses, int perLink) {
    std::vector<Vec2> pts, bases, tips;
    for (size_t i = 0; i + 1 < poses.size(); ++i) {
        const Vec d = poses[i + 1] - poses[i];
        const int n = std::max(1, static_cast<int>(std::ceil(d.lpNorm<Eigen::Infinity>() / 0.02)));
        for (int k = 0; k <= n; ++k) {
            arm.linkEnds(poses[i] + (static_cast<double>(k) / n) * d, bases, tips);
            for (int t = 0; t < arm.size(); ++t) {
                for (int q = 0; q <= perLink; ++q) {
                    const double u = static_cast<double>(q) / perLink;
                    pts.push_back(bases[static_cast<size_t>(t)] +
                                  u * (tips[static_cast<size_t>(t)] - bases[static_cast<size_t>(t)]));
                }
            }
        }
    }
    return pts;
}

double nearest(const std::vector<Vec2>& pts, const Vec2& c) {
    double best = std::numeric_limits<double>::infinity();
    for (const Vec2& p : pts) best = std::min(best, (p - c).squaredNorm());
    return std::sqrt(best);
}

Obstacle randomObstacle(GenRng& rng, const Vec2& c, double size, int index) {
    Obstacle o;
    o.name = std::string(1, 'O').append(std::to_string(index + 1));
    o.center = c;
    o.repulsion = 0.01;
    if (rng.chance(0.5)) {
        o.shape = Shape::Circle;
        o.radius = size;
    } else {
        o.shape = Shape::Superellipse;
        o.semiAxes = Vec2(size * rng.uniform(0.6, 1.4), size * rng.uniform(0.6, 1.4));
        o.exponent = 4;
    }
    return o;
}

// Plain planner settings for a generated scene (what a user gets without tuning).
void plainSettings(Scenario& s) {
    PlannerSettings plain;
    s.planner = plain;
    s.planner.pointsPerLink = defaultPointsPerLink(s.arm, s.obstacles);
}

// m obstacles sitting on the arm along its straight motion (so the line is blocked), clear of the start and
// goal poses; false when fewer than 2 fit.
bool blockTheMotion(GenRng& rng, Scenario& s, int m) {
    const int n = s.dof();
    std::vector<Vec2> bases, tips;
    for (int tries = 0; static_cast<int>(s.obstacles.size()) < m && tries < 200; ++tries) {
        const double tau = rng.uniform(0.2, 0.8);
        s.arm.linkEnds(s.start + tau * (s.goal - s.start), bases, tips);
        const int t = rng.integer(0, n - 1);
        const double u = rng.uniform(0.3, 1.0);
        const Vec2 p = bases[static_cast<size_t>(t)] +
                       u * (tips[static_cast<size_t>(t)] - bases[static_cast<size_t>(t)]);
        const double size = rng.uniform(0.03, 0.09);
        const Vec2 c = p + Vec2(rng.uniform(-1, 1), rng.uniform(-1, 1)) * size;
        Obstacle o = randomObstacle(rng, c, size, static_cast<int>(s.obstacles.size()));
        std::vector<Obstacle> one{o};
        if (configurationClearance(s.arm, one, s.start, 0).clearance <= 0.01) continue;
        if (configurationClearance(s.arm, one, s.goal, 0).clearance <= 0.01) continue;
        s.obstacles.push_back(o);
    }
    return static_cast<int>(s.obstacles.size()) >= 2;
}

// A user-like candidate: obstacles on the arm along its straight motion.
std::optional<Scenario> userLikeCandidate(GenRng& rng) {
    const int n = rng.integer(3, 7);
    Scenario s;
    s.arm = randomArm(rng, n);
    s.start = smoothPose(rng, n, 1.2);
    s.goal = s.start;
    for (int i = 0; i < n; ++i) s.goal[i] += rng.uniform(-1.6, 1.6);
    if (!blockTheMotion(rng, s, rng.integer(2, 5))) return std::nullopt;
    plainSettings(s);
    return s;
}

// A candidate within the CataLyst-5 profile's limits: 3 links, start and goal drawn inside the ranges (5 %
// of each range away from its bounds), obstacles on the straight motion.
std::optional<Scenario> limitsCandidate(GenRng& rng) {
    Scenario s;
    s.arm = randomArm(rng, 3);
    if (!robot::applyProfileLimits(robot::defaultProfile(), s.arm).empty()) return std::nullopt;
    auto inside = [&] {
        Vec w(3);
        double a = 0;
        for (int k = 0; k < 3; ++k) {
            const JointRange& r = *s.arm.link(k).limits;
            const double pad = 0.05 * (r.hi - r.lo);
            a += rng.uniform(r.lo + pad, r.hi - pad);
            w[k] = a;
        }
        return w;
    };
    s.start = inside();
    s.goal = inside();
    if (!blockTheMotion(rng, s, rng.integer(2, 5))) return std::nullopt;
    plainSettings(s);
    return s;
}

// A folded pose: the first link at a random heading, each next one turned 0.9-2.4 rad (either way) from its
// parent, so that the links come close to each other.
Vec foldedPose(GenRng& rng, int n) {
    Vec w(n);
    double a = rng.uniform(-kPi, kPi);
    for (int i = 0; i < n; ++i) {
        w[i] = a;
        a += (rng.chance(0.5) ? 1.0 : -1.0) * rng.uniform(0.9, 2.4);
    }
    return w;
}

// A candidate where self-collision binds: 4-8 links with the rule on, the start folded (free of
// self-collision: the scenario's validation checks it). In two of three, the goal is the start with every
// joint turned a little (within 0.6 rad) and the last joint turned the long way round (its relative angle r
// to the mirror image through pi, +-2 pi - r): the straight motion folds the last link back over its parent,
// where it meets the link before (they share no joint) unless the arm opens that joint on the way. Else the
// goal is folded independently and 2-3 obstacles sit on the straight motion. The family keeps it only when
// that motion is blocked and OMPL, with the same rule, finds a path.
std::optional<Scenario> selfCandidate(GenRng& rng) {
    const int n = rng.integer(4, 8);
    Scenario s;
    std::vector<Link> links = randomArm(rng, n).links();
    const bool longWay = rng.chance(2.0 / 3.0);
    // Only the last link can pass through pi (a link after it would start on its parent) and only when it
    // is shorter than its parent (else it sweeps over the joint before its parent): half as long.
    if (longWay) links[static_cast<size_t>(n - 1)].length = 0.5 * links[static_cast<size_t>(n - 2)].length;
    s.arm = Arm(Vec2::Zero(), std::move(links), true);
    s.start = foldedPose(rng, n);
    if (longWay) {
        Vec rel(n);
        for (int i = 0; i < n; ++i) rel[i] = s.start[i] - (i ? s.start[i - 1] : 0.0) + rng.uniform(-0.6, 0.6);
        const int k = n - 1;
        const double r = rel[k];
        rel[k] = r - (r > 0 ? -1.0 : 1.0) * (2 * kPi - 2 * std::abs(r));
        s.goal = Vec(n);
        double a = 0;
        for (int i = 0; i < n; ++i) s.goal[i] = a += rel[i];
    } else {
        s.goal = foldedPose(rng, n);
        if (!blockTheMotion(rng, s, rng.integer(2, 3))) return std::nullopt;
    }
    plainSettings(s);
    return s;
}

// A cluttered candidate (the harder user family): 5-10 links, 5-9 circles and superellipses, most of them on
// the arm along its straight motion (so the line is blocked), the rest near the arm at the start or the goal
// (clear of both poses by 0.01): the start and goal are boxed in, not only the middle of the motion.
std::optional<Scenario> clutteredCandidate(GenRng& rng) {
    const int n = rng.integer(5, 10);
    Scenario s;
    s.arm = randomArm(rng, n);
    s.start = smoothPose(rng, n, 1.0);
    s.goal = s.start;
    for (int i = 0; i < n; ++i) s.goal[i] += rng.uniform(-1.8, 1.8);
    const int m = rng.integer(5, 9);
    std::vector<Vec2> bases, tips;
    for (int tries = 0; static_cast<int>(s.obstacles.size()) < m && tries < 400; ++tries) {
        const double pick = rng.uniform();
        const double tau = pick < 0.6 ? rng.uniform(0.15, 0.85) : (pick < 0.8 ? 0.0 : 1.0);
        s.arm.linkEnds(s.start + tau * (s.goal - s.start), bases, tips);
        const int t = rng.integer(0, n - 1);
        const double u = rng.uniform(0.2, 1.0);
        const Vec2 p = bases[static_cast<size_t>(t)] +
                       u * (tips[static_cast<size_t>(t)] - bases[static_cast<size_t>(t)]);
        const double size = rng.uniform(0.025, 0.07);
        // On the arm in the middle of the motion; beside it (one to two sizes off) at the start and goal.
        const double off = tau > 0 && tau < 1 ? rng.uniform(-1, 1) * size : rng.uniform(1.0, 2.0) * size;
        const double a = rng.uniform(-kPi, kPi);
        const Vec2 c = p + off * Vec2(std::cos(a), std::sin(a));
        Obstacle o = randomObstacle(rng, c, size, static_cast<int>(s.obstacles.size()));
        std::vector<Obstacle> one{o};
        if (configurationClearance(s.arm, one, s.start, 0).clearance <= 0.01) continue;
        if (configurationClearance(s.arm, one, s.goal, 0).clearance <= 0.01) continue;
        s.obstacles.push_back(o);
    }
    if (static_cast<int>(s.obstacles.size()) < 5) return std::nullopt;
    plainSettings(s);
    return s;
}

// A maze candidate: a detour start -> mid -> goal and small circles close to (but clear of) its sweep,
// half of them on the straight motion's sweep so that the straight line is blocked.
std::optional<Scenario> mazeCandidate(GenRng& rng, std::vector<Vec>& detour) {
    const int n = rng.integer(10, 20);
    Scenario s;
    s.arm = randomArm(rng, n);
    s.start = smoothPose(rng, n, 0.6);
    s.goal = smoothPose(rng, n, 0.6);
    const Vec mid = 0.5 * (s.start + s.goal) + [&] {
        Vec dv(n);
        for (int i = 0; i < n; ++i) dv[i] = rng.uniform(-0.8, 0.8);
        return dv;
    }();
    detour = {s.start, mid, s.goal};
    const std::vector<Vec2> swept = sweptPoints(s.arm, detour, 6);
    const std::vector<Vec2> line = sweptPoints(s.arm, {s.start, s.goal}, 6);
    // A corridor: circles lining the detour's sweep a little beyond it, and every third one on the straight
    // motion's sweep (so that the straight line is blocked), each clear of the detour by 6 thousandths.
    const int m = rng.integer(24, 40);
    for (int tries = 0; static_cast<int>(s.obstacles.size()) < m && tries < 4000; ++tries) {
        const bool onLine = s.obstacles.size() % 3 == 0;
        const std::vector<Vec2>& from = onLine ? line : swept;
        const Vec2 p = from[static_cast<size_t>(rng.integer(0, static_cast<int>(from.size()) - 1))];
        const double a = rng.uniform(-kPi, kPi), r = onLine ? 0.0 : rng.uniform(0.01, 0.05);
        const Vec2 c = p + r * Vec2(std::cos(a), std::sin(a));
        const double room = nearest(swept, c) - 0.006;
        if (room < 0.01) continue;
        Obstacle o;
        o.name = std::string(1, 'C').append(std::to_string(s.obstacles.size() + 1));
        o.center = c;
        o.radius = std::min(room, rng.uniform(0.02, 0.08));
        o.repulsion = 0.01;
        s.obstacles.push_back(o);
    }
    if (static_cast<int>(s.obstacles.size()) < 8) return std::nullopt;
    plainSettings(s);
    return s;
}

}  // namespace

const char* familyName(SuiteFamily f) {
    switch (f) {
        case SuiteFamily::Connected:
            return "connected";
        case SuiteFamily::UserLike:
            return "user";
        case SuiteFamily::Maze:
            return "maze";
        case SuiteFamily::Clutter:
            return "clutter";
        case SuiteFamily::Limits:
            return "limits";
        case SuiteFamily::SelfCollision:
            return "self";
    }
    return "?";
}

std::optional<SuiteScenario> familyScenario(SuiteFamily family, std::uint64_t seed, int index,
                                            const FamilyOptions& o, const StopFn& stop) {
    if (family == SuiteFamily::Connected) return suiteScenario(seed, index, {}, stop);
    GenRng seeds(seed * 0xA24BAED4963EE407ULL + static_cast<std::uint64_t>(index) * 0x9FB21C651E98DF25ULL +
                 (family == SuiteFamily::Maze            ? 11
                  : family == SuiteFamily::Clutter       ? 17
                  : family == SuiteFamily::Limits        ? 19
                  : family == SuiteFamily::SelfCollision ? 23
                                                         : 13));
    for (int a = 0; a < o.maxAttempts; ++a) {
        if (stop && stop()) return std::nullopt;
        const std::uint64_t gs = seeds.next();
        GenRng rng(gs);
        std::vector<Vec> detour;
        auto cand = family == SuiteFamily::Maze            ? mazeCandidate(rng, detour)
                    : family == SuiteFamily::Clutter       ? clutteredCandidate(rng)
                    : family == SuiteFamily::Limits        ? limitsCandidate(rng)
                    : family == SuiteFamily::SelfCollision ? selfCandidate(rng)
                                                           : userLikeCandidate(rng);
        if (!cand || validateScenario(*cand)) continue;
        Scenario& s = *cand;
        if (verifyRows(s, {s.start, s.goal}, stop).ok) continue;  // the straight line must be blocked
        SuiteScenario out;
        out.generatorSeed = gs;
        out.attempts = a + 1;
        if (family == SuiteFamily::Maze) {
            if (!verifyRows(s, detour, stop).ok) continue;
            out.certificate = detour;
        } else {
            sampling::BaselineOptions bo;
            bo.timeLimit = o.omplSeconds;
            bo.seed = static_cast<std::uint32_t>(gs & 0x7fffffffu) | 1u;
            bo.stop = stop;
            const sampling::BaselineResult br = sampling::planBaseline(s, "RRTConnect", bo);
            if (!br.solved || !verifyRows(s, br.vertices, stop).ok) continue;
            out.certificate = br.vertices;
        }
        out.certificatePlane = -2;
        s.name = std::string(familyName(family)) + "-" + std::to_string(seed) + "-" + std::to_string(index);
        std::ostringstream why;
        why << "hppm tune-suite --family " << familyName(family) << " entry " << index << " of seed " << seed
            << " (generator seed " << gs << ", " << s.dof() << " links, " << s.obstacles.size()
            << " obstacles); solvable: "
            << (family == SuiteFamily::Maze ? "the detour it was built around verifies"
                                            : "OMPL RRTConnect found a verified path");
        s.description = why.str();
        out.scenario = std::move(s);
        return out;
    }
    return std::nullopt;
}

}  // namespace hppm::tune
