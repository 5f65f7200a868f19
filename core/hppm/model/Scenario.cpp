#include "hppm/model/Scenario.h"

#include <Eigen/Dense>
#include <cmath>
#include <sstream>

#include "hppm/model/Shape.h"

namespace hppm {

namespace {
constexpr double kMaxLimit = 4 * 3.14159265358979323846;  // joint limits, radians
}  // namespace

std::vector<Vec> Scenario::waypoints() const {
    std::vector<Vec> w;
    w.reserve(via.size() + 2);
    w.push_back(start);
    for (const auto& p : via) w.push_back(p);
    w.push_back(goal);
    return w;
}

bool Scenario::hasSegmentSettings() const {
    for (const auto& g : segments) {
        if (!g.empty()) return true;
    }
    return false;
}

bool reconcileSegments(Scenario& s) {
    if (s.segments.empty()) return false;
    if (s.segments.size() != s.via.size() + 1) {
        s.segments.clear();
        return true;
    }
    bool dropped = false;
    const auto v = static_cast<Eigen::Index>(s.arm.size());
    for (auto& g : s.segments) {
        if (g.aux && (g.aux->rows() != v || g.aux->cols() != v)) {
            g.aux.reset();
            dropped = true;
        }
        if (!g.repulsion.empty() && g.repulsion.size() != s.obstacles.size()) {
            g.repulsion.clear();
            dropped = true;
        }
        if (!g.pointsPerLink.empty() && static_cast<Eigen::Index>(g.pointsPerLink.size()) != v) {
            g.pointsPerLink.clear();
            dropped = true;
        }
    }
    if (!s.hasSegmentSettings()) s.segments.clear();
    return dropped;
}

namespace {

std::string idx(const std::string& base, size_t i) {
    return base + "[" + std::to_string(i) + "]";
}

std::optional<ScenarioIssue> checkPose(const std::string& field, const Vec& w, int v) {
    if (w.size() != v) {
        return ScenarioIssue{field, "must have " + std::to_string(v) + " angles (one per link), has " +
                                        std::to_string(w.size())};
    }
    for (Eigen::Index i = 0; i < w.size(); ++i) {
        if (!std::isfinite(w[i])) return ScenarioIssue{idx(field, static_cast<size_t>(i)), "must be finite"};
        if (std::abs(w[i]) > 1e3)
            return ScenarioIssue{idx(field, static_cast<size_t>(i)),
                                 "is absurdly large (|angle| > 1000 rad)"};
    }
    return std::nullopt;
}

bool finite2(const Vec2& p) {
    return std::isfinite(p.x()) && std::isfinite(p.y());
}

std::optional<ScenarioIssue> checkAux(const std::string& field, const Mat& A, int v) {
    if (A.rows() != v || A.cols() != v) {
        return ScenarioIssue{
            field, "must be " + std::to_string(v) + " rows of " + std::to_string(v) + " coefficients"};
    }
    if (!A.allFinite()) return ScenarioIssue{field, "coefficients must be finite"};
    Eigen::JacobiSVD<Mat> svd(A);
    const auto& sv = svd.singularValues();
    if (sv[0] == 0 || sv[v - 1] / sv[0] < 1e-12) {
        return ScenarioIssue{field, "the aux matrix is singular (its rows must be linearly independent)"};
    }
    return std::nullopt;
}

std::optional<ScenarioIssue> checkPoints(const std::string& field, const std::vector<int>& n, int v) {
    if (static_cast<int>(n.size()) != v) {
        return ScenarioIssue{field, "must give one count per link (" + std::to_string(v) + ")"};
    }
    for (size_t i = 0; i < n.size(); ++i) {
        if (n[i] < 1) return ScenarioIssue{idx(field, i), "must be >= 1"};
        if (n[i] > Limits::kMaxPointsPerLink) {
            return ScenarioIssue{idx(field, i),
                                 "is too large (cap " + std::to_string(Limits::kMaxPointsPerLink) + ")"};
        }
    }
    return std::nullopt;
}

// Per-segment overrides (format version 2): one entry per segment, each value shaped like its
// scenario-wide counterpart.
std::optional<ScenarioIssue> checkSegments(const Scenario& s) {
    if (s.segments.empty()) return std::nullopt;
    const int v = s.arm.size();
    const size_t nseg = s.via.size() + 1;
    if (s.segments.size() != nseg) {
        return ScenarioIssue{"segments", "must have " + std::to_string(nseg) +
                                             " entries (one per segment: via poses + 1), has " +
                                             std::to_string(s.segments.size())};
    }
    for (size_t k = 0; k < nseg; ++k) {
        const SegmentSettings& g = s.segments[k];
        const std::string f = idx("segments", k);
        if (g.aux) {
            if (auto e = checkAux(f + ".aux", *g.aux, v)) return e;
        }
        if (!g.repulsion.empty()) {
            if (g.repulsion.size() != s.obstacles.size()) {
                return ScenarioIssue{f + ".repulsion", "must give one value per obstacle (" +
                                                           std::to_string(s.obstacles.size()) + "), has " +
                                                           std::to_string(g.repulsion.size())};
            }
            for (size_t j = 0; j < g.repulsion.size(); ++j) {
                if (!std::isfinite(g.repulsion[j]))
                    return ScenarioIssue{idx(f + ".repulsion", j), "must be finite"};
            }
        }
        if (!g.pointsPerLink.empty()) {
            if (auto e = checkPoints(f + ".points_per_link", g.pointsPerLink, v)) return e;
        }
    }
    return std::nullopt;
}

}  // namespace

std::optional<ScenarioIssue> validateStructure(const Scenario& s) {
    const int v = s.arm.size();
    if (v == 0) return ScenarioIssue{"arm.links", "the arm has no links"};
    if (v > Limits::kMaxLinks) {
        return ScenarioIssue{"arm.links", "too many links (" + std::to_string(v) + "; the cap is " +
                                              std::to_string(Limits::kMaxLinks) + ")"};
    }
    if (!finite2(s.arm.base()) || s.arm.base().cwiseAbs().maxCoeff() > Limits::kMaxCoordinate) {
        return ScenarioIssue{"arm.base", "must be two finite coordinates within 1e6"};
    }
    for (int i = 0; i < v; ++i) {
        const auto& l = s.arm.link(i);
        const std::string f = idx("arm.links", static_cast<size_t>(i));
        if (!std::isfinite(l.length) || l.length <= 0) return ScenarioIssue{f + ".length", "must be > 0"};
        if (l.length > Limits::kMaxCoordinate)
            return ScenarioIssue{f + ".length", "is absurdly large (> 1e6)"};
        if (l.parent >= v || l.parent < -1 || l.parent == i) {
            return ScenarioIssue{f + ".parent", "names no other link of the arm"};
        }
        // Cycle: walking up from i must reach the base within v steps.
        int p = l.parent, n = 0;
        while (p >= 0 && n <= v) {
            p = s.arm.link(p).parent;
            ++n;
        }
        if (p >= 0) return ScenarioIssue{f + ".parent", "the parent links form a cycle"};
        for (int j = 0; j < i; ++j) {
            if (s.arm.link(j).name == l.name)
                return ScenarioIssue{f + ".name", "duplicate link name '" + l.name + "'"};
        }
        if (l.limits) {
            const JointRange& r = *l.limits;
            if (!std::isfinite(r.lo) || !std::isfinite(r.hi) || std::abs(r.lo) > kMaxLimit ||
                std::abs(r.hi) > kMaxLimit) {
                return ScenarioIssue{f + ".limits", "must be two finite angles within [-4 pi, 4 pi] radians"};
            }
            if (!(r.lo < r.hi)) {
                std::ostringstream m;
                m << "lo must be < hi (is [" << r.lo << ", " << r.hi << "])";
                return ScenarioIssue{f + ".limits", m.str()};
            }
        }
    }
    if (static_cast<int>(s.obstacles.size()) > Limits::kMaxObstacles) {
        return ScenarioIssue{"obstacles",
                             "too many obstacles (cap " + std::to_string(Limits::kMaxObstacles) + ")"};
    }
    for (size_t j = 0; j < s.obstacles.size(); ++j) {
        const auto& o = s.obstacles[j];
        const std::string f = idx("obstacles", j);
        if (!std::isfinite(o.repulsion)) return ScenarioIssue{f + ".repulsion", "must be finite"};
        if (auto e = checkShape(o, f)) return e;
        for (size_t k = 0; k < j; ++k) {
            if (s.obstacles[k].name == o.name)
                return ScenarioIssue{f + ".name", "duplicate obstacle name '" + o.name + "'"};
        }
    }
    if (auto e = checkPose("start", s.start, v)) return e;
    if (auto e = checkPose("goal", s.goal, v)) return e;
    if (static_cast<int>(s.via.size()) > Limits::kMaxVia) {
        return ScenarioIssue{"via", "too many via poses (cap " + std::to_string(Limits::kMaxVia) + ")"};
    }
    for (size_t i = 0; i < s.via.size(); ++i) {
        if (auto e = checkPose(idx("via", i), s.via[i], v)) return e;
    }
    const auto& p = s.planner;
    if (auto e = checkPoints("planner.points_per_link", p.pointsPerLink, v)) return e;
    if (!std::isfinite(p.sphereRadius) || p.sphereRadius <= 0)
        return ScenarioIssue{"planner.sphere_radius", "must be > 0"};
    if (p.sphereRadius > 1.0) return ScenarioIssue{"planner.sphere_radius", "must be <= 1 (radians)"};
    if (!std::isfinite(p.safetyMargin) || p.safetyMargin < 0)
        return ScenarioIssue{"planner.safety_margin", "must be >= 0"};
    if (p.maxSteps < 1) return ScenarioIssue{"planner.max_steps", "must be >= 1"};
    if (p.maxSteps > Limits::kMaxSteps) {
        return ScenarioIssue{"planner.max_steps",
                             "is too large (cap " + std::to_string(Limits::kMaxSteps) + ")"};
    }
    if (p.maxCrossings < 1) return ScenarioIssue{"planner.max_crossings", "must be >= 1"};
    if (!std::isfinite(p.limitRepulsion) || std::abs(p.limitRepulsion) > 1e6)
        return ScenarioIssue{"planner.limit_repulsion", "must be finite, within [-1e6, 1e6]"};
    if (p.aux) {
        if (auto e = checkAux("planner.aux", *p.aux, v)) return e;
    }
    if (auto e = checkSegments(s)) return e;
    return std::nullopt;
}

}  // namespace hppm
