#include "hppm/geometry/Validity.h"

#include <array>
#include <iomanip>
#include <limits>
#include <numbers>
#include <sstream>
#include <stdexcept>

#include "hppm/model/SinCos.h"

namespace hppm {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Arms up to this many links keep their link ends on the stack; longer ones (validation allows 256) in a
// vector of the call.
constexpr int kStackLinks = 64;

}  // namespace

Validity::Validity(const Arm& arm, const std::vector<Obstacle>& obstacles, double margin)
    : m_arm(arm), m_limits(arm), m_obstacles(obstacles, margin), m_self(arm, margin) {
    const auto v = static_cast<size_t>(arm.size());
    m_order = arm.order();
    m_parent.resize(v);
    m_len.resize(v);
    for (int t = 0; t < arm.size(); ++t) {
        m_parent[static_cast<size_t>(t)] = arm.link(t).parent;
        m_len[static_cast<size_t>(t)] = arm.link(t).length;
    }
}

Validity Validity::forScenario(const Scenario& s) {
    return Validity(s.arm, s.obstacles, s.planner.safetyMargin);
}

void Validity::checkDim(const Vec& w) const {
    if (w.size() != m_arm.size()) {
        throw std::invalid_argument("Validity: pose has " + std::to_string(w.size()) + " angles, the arm " +
                                    std::to_string(m_arm.size()) + " links");
    }
}

// Calls fn(bases, tips) with the link ends of w (the arithmetic of Arm::linkEnds and of the verifier's rows)
// in buffers of this call.
template <class Fn>
auto Validity::withEnds(const Vec& w, Fn&& fn) const {
    checkDim(w);
    const int v = m_arm.size();
    auto compute = [&](Vec2* bases, Vec2* tips) {
        const double* wd = w.data();
        for (int t : m_order) {
            const auto ut = static_cast<size_t>(t);
            const int p = m_parent[ut];
            const Vec2 b = p < 0 ? m_arm.base() : tips[p];
            bases[t] = b;
            double s, c;
            sinCos(wd[t], s, c);
            tips[t] = b + m_len[ut] * Vec2(c, s);
        }
        return fn(static_cast<const Vec2*>(bases), static_cast<const Vec2*>(tips));
    };
    if (v <= kStackLinks) {
        std::array<Vec2, kStackLinks> bases, tips;
        return compute(bases.data(), tips.data());
    }
    std::vector<Vec2> bases(static_cast<size_t>(v)), tips(static_cast<size_t>(v));
    return compute(bases.data(), tips.data());
}

bool Validity::isValid(const Vec& w) const {
    checkDim(w);
    if (!m_limits.contains(w.data())) return false;  // cheap, and no link ends needed
    return withEnds(w, [&](const Vec2* b, const Vec2* t) {
        return m_obstacles.scan(b, t, dim(), false) < 0 && (m_self.empty() || m_self.scan(b, t) < 0);
    });
}

bool Validity::isValid(const Vec& w, const Vec2* bases, const Vec2* tips) const {
    checkDim(w);
    return m_limits.contains(w.data()) && m_obstacles.scan(bases, tips, m_arm.size(), false) < 0 &&
           (m_self.empty() || m_self.scan(bases, tips) < 0);
}

Violation Validity::firstViolation(const Vec& w) const {
    return withEnds(w, [&](const Vec2* b, const Vec2* t) { return firstViolation(w, b, t); });
}

Violation Validity::firstViolation(const Vec& w, const Vec2* bases, const Vec2* tips) const {
    checkDim(w);
    Violation out = m_limits.firstViolation(w.data());
    if (!out.valid()) return out;
    const int p = m_obstacles.scan(bases, tips, m_arm.size(), true);
    if (p >= 0) {
        const int m = m_obstacles.size();
        out.kind = Constraint::Obstacle;
        out.link = p / m;
        out.obstacle = p % m;
        return out;
    }
    if (const int q = m_self.empty() ? -1 : m_self.scan(bases, tips); q >= 0) {
        const SelfCollisionConstraint::Pair& pair = m_self.pairs()[static_cast<size_t>(q)];
        out = {Constraint::Links, pair.i, -1, pair.j};
    }
    return out;
}

std::vector<char> Validity::violatingLinks(const Vec& w) const {
    std::vector<char> out(static_cast<size_t>(dim()), 0);
    withEnds(w, [&](const Vec2* bases, const Vec2* tips) {
        for (int t = 0; t < dim(); ++t)
            out[static_cast<size_t>(t)] = m_obstacles.segmentBlocking(bases[t], tips[t]) >= 0 ? 1 : 0;
        for (int p = 0; p < static_cast<int>(m_self.pairs().size()); ++p) {
            if (m_self.pairClearance(p, bases, tips) > 0) continue;
            const SelfCollisionConstraint::Pair& pair = m_self.pairs()[static_cast<size_t>(p)];
            out[static_cast<size_t>(pair.i)] = out[static_cast<size_t>(pair.j)] = 1;
        }
        return 0;
    });
    for (const JointLimitConstraint::Joint& j : m_limits.joints()) {
        const double r = m_arm.relativeAngle(w, j.link);
        if (!(r > j.lo && r < j.hi)) out[static_cast<size_t>(j.link)] = 1;
    }
    return out;
}

int Validity::blockingObstacle(const Vec& w) const {
    return firstViolation(w).obstacle;
}

ClearanceAt Validity::clearance(const Vec& w) const {
    const ClearanceAt obstacles = withEnds(w, [&](const Vec2* b, const Vec2* t) {
        ClearanceAt o = m_obstacles.clearance(b, t, m_arm.size());
        if (m_self.empty()) return o;
        const ClearanceAt links = m_self.clearance(b, t);
        return links.clearance < o.clearance ? links : o;
    });
    if (m_limits.empty()) return obstacles;
    const ClearanceAt joints = m_limits.clearance(w.data());
    return joints.clearance <= obstacles.clearance ? joints : obstacles;
}

bool Validity::motionValid(const Vec& a, const Vec& b) const {
    VerifyOptions opt;
    opt.maxJointStep = kInf;
    return verify({a, b}, nullptr, nullptr, opt).collisionFree;
}

VerifyResult Validity::verify(const std::vector<Vec>& rows, const Vec* start, const Vec* goal,
                              const VerifyOptions& options) const {
    return verifyPath(*this, rows, start, goal, options);
}

AngleBox Validity::searchBox(const std::vector<Vec>& waypoints) const {
    const int v = dim();
    AngleBox box{Vec::Constant(v, kInf), Vec::Constant(v, -kInf)};
    for (const Vec& w : waypoints) {
        checkDim(w);
        box.lo = box.lo.cwiseMin(w);
        box.hi = box.hi.cwiseMax(w);
    }
    box.lo.array() -= std::numbers::pi;
    box.hi.array() += std::numbers::pi;
    if (m_limits.empty()) return box;
    std::vector<double> lo, hi;
    m_limits.impliedBounds(v, lo, hi);
    for (int i = 0; i < v; ++i) {
        box.lo[i] = std::max(box.lo[i], lo[static_cast<size_t>(i)]);
        box.hi[i] = std::min(box.hi[i], hi[static_cast<size_t>(i)]);
    }
    return box;
}

std::string Validity::describe(const ClearanceAt& c) const {
    std::ostringstream s;
    if (c.row >= 0) {
        s << "row " << c.row;
        if (c.tau > 0) s << " (+" << c.tau << " towards row " << c.row + 1 << ")";
        s << ", ";
    }
    auto linkName = [&](int t) { return t >= 0 && t < m_arm.size() ? m_arm.link(t).name : std::string("?"); };
    switch (c.kind) {
        case Constraint::None:
        case Constraint::Obstacle:
            s << "link " << linkName(c.link) << ", obstacle "
              << (c.obstacle >= 0 && c.obstacle < m_obstacles.size()
                      ? obstacles()[static_cast<size_t>(c.obstacle)].name
                      : std::string("?"));
            break;
        case Constraint::JointMin:
        case Constraint::JointMax:
            s << "joint " << linkName(c.link) << " at its "
              << (c.kind == Constraint::JointMin ? "min" : "max") << "imum";
            if (c.link >= 0 && c.link < dim() && m_arm.link(c.link).limits) {
                const JointRange& r = *m_arm.link(c.link).limits;
                s << " " << (c.kind == Constraint::JointMin ? r.lo : r.hi) << " rad";
            }
            break;
        case Constraint::Links:
            s << "links " << linkName(c.link) << " and " << linkName(c.otherLink);
            break;
    }
    return s.str();
}

std::optional<ScenarioIssue> validatePoses(const Scenario& s, const Validity& v) {
    auto poseIssue = [&](const std::string& field, const Vec& w) -> std::optional<ScenarioIssue> {
        const ClearanceAt c = v.clearance(w);
        if (c.kind == Constraint::None || c.clearance > 0) return std::nullopt;
        std::ostringstream m;
        switch (c.kind) {
            case Constraint::None:
            case Constraint::Obstacle:
                m << "link " << s.arm.link(c.link).name << " collides with obstacle "
                  << s.obstacles[static_cast<size_t>(c.obstacle)].name << " (clearance " << c.clearance
                  << ")";
                break;
            case Constraint::JointMin:
            case Constraint::JointMax: {
                const Link& l = s.arm.link(c.link);
                const bool below = c.kind == Constraint::JointMin;
                const double r = s.arm.relativeAngle(w, c.link), bound = below ? l.limits->lo : l.limits->hi;
                constexpr double kDeg = 180 / std::numbers::pi;
                m << "joint " << l.name << " = " << r << " rad (relative to "
                  << (l.parent < 0 ? std::string("+x") : s.arm.link(l.parent).name) << ") is "
                  << (below ? "below its minimum " : "above its maximum ") << bound << " rad (" << std::fixed
                  << std::setprecision(3) << r * kDeg << (below ? " < " : " > ") << bound * kDeg << " deg)";
                break;
            }
            case Constraint::Links:
                m << v.describe(c)
                  << (c.clearance + v.selfCollision().margin() > 0 ? " come within the margin" : " intersect")
                  << " (clearance " << c.clearance << ")";
                break;
        }
        return ScenarioIssue{field, m.str()};
    };
    if (auto e = poseIssue("start", s.start)) return e;
    for (size_t i = 0; i < s.via.size(); ++i) {
        if (auto e = poseIssue("via[" + std::to_string(i) + "]", s.via[i])) return e;
    }
    if (auto e = poseIssue("goal", s.goal)) return e;
    return std::nullopt;
}

std::optional<ScenarioIssue> validateScenario(const Scenario& s) {
    if (auto e = validateStructure(s)) return e;
    return validatePoses(s, Validity::forScenario(s));
}

std::optional<ScenarioIssue> validateScenario(const Scenario& s, const Validity& v) {
    if (auto e = validateStructure(s)) return e;
    return validatePoses(s, v);
}

}  // namespace hppm

namespace hppm {

ClearanceAt configurationClearance(const Arm& arm, const std::vector<Obstacle>& obstacles, const Vec& w,
                                   double margin) {
    std::vector<Vec2> bases, tips;
    arm.linkEnds(w, bases, tips);
    return ObstacleConstraint(obstacles, margin).clearance(bases.data(), tips.data(), arm.size());
}

}  // namespace hppm
