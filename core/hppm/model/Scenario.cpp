#include "hppm/model/Scenario.h"

#include <cmath>
#include <sstream>

#include "hppm/model/JointRangeCheck.h"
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

bool Scenario::hasTipTargets() const {
    for (size_t k = 0; k < tips.size(); ++k) {
        if (tipTarget(k)) return true;
    }
    return false;
}

namespace {
// Tip targets after an edit: the goal's kept when the via count changed, none naming a missing link.
bool reconcileTips(Scenario& s) {
    if (s.tips.empty()) return false;
    bool dropped = false;
    if (s.tips.size() != s.via.size() + 1) {
        const std::optional<TipTarget> goal = s.tips.back();
        for (size_t k = 0; k + 1 < s.tips.size(); ++k) dropped = dropped || s.tips[k].has_value();
        s.tips.assign(s.via.size() + 1, std::nullopt);
        s.tips.back() = goal;
    }
    for (auto& t : s.tips) {
        if (t && t->link && *t->link >= s.arm.size()) {
            t.reset();
            dropped = true;
        }
    }
    if (!s.hasTipTargets()) s.tips.clear();
    return dropped;
}
}  // namespace

bool reconcileSegments(Scenario& s) {
    const bool tipsDropped = reconcileTips(s);
    if (s.segments.empty()) return tipsDropped;
    if (s.segments.size() != s.via.size() + 1) {
        s.segments.clear();
        return true;
    }
    bool dropped = tipsDropped;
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
    return dropped || tipsDropped;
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
            if (auto e = checkPointsPerLink(f + ".points_per_link", g.pointsPerLink, v)) return e;
        }
    }
    return std::nullopt;
}

}  // namespace

std::optional<ScenarioIssue> checkJointRange(const std::string& field, const JointRange& r) {
    if (!std::isfinite(r.lo) || !std::isfinite(r.hi) || std::abs(r.lo) > kMaxLimit ||
        std::abs(r.hi) > kMaxLimit)
        return ScenarioIssue{field, "must be two finite angles within [-4 pi, 4 pi] radians"};
    if (!(r.lo < r.hi)) {
        std::ostringstream m;
        m << "lo must be < hi (is [" << r.lo << ", " << r.hi << "])";
        return ScenarioIssue{field, m.str()};
    }
    return std::nullopt;
}

namespace {

// "tips" (when they apply): each a finite place, a finite heading and a link of the arm.
std::optional<ScenarioIssue> checkTips(const Scenario& s) {
    for (size_t k = 0; k < s.tips.size(); ++k) {
        if (!s.tipTarget(k)) continue;
        const TipTarget& t = *s.tipTarget(k);
        const std::string f = k < s.via.size() ? idx("via", k) : std::string("goal");
        if (!finite2(t.tip) || t.tip.cwiseAbs().maxCoeff() > Limits::kMaxCoordinate)
            return ScenarioIssue{f + ".tip", "must be two finite coordinates within 1e6"};
        if (t.heading && !std::isfinite(*t.heading)) return ScenarioIssue{f + ".heading", "must be finite"};
        if (t.link && (*t.link < 0 || *t.link >= s.arm.size()))
            return ScenarioIssue{f + ".link", "names no link of the arm"};
    }
    return std::nullopt;
}

// "arm": the links (lengths, parents without cycles, unique names) and the base.
std::optional<ScenarioIssue> checkArm(const Arm& arm) {
    const int v = arm.size();
    if (v == 0) return ScenarioIssue{"arm.links", "the arm has no links"};
    if (v > Limits::kMaxLinks) {
        return ScenarioIssue{"arm.links", "too many links (" + std::to_string(v) + "; the cap is " +
                                              std::to_string(Limits::kMaxLinks) + ")"};
    }
    if (!finite2(arm.base()) || arm.base().cwiseAbs().maxCoeff() > Limits::kMaxCoordinate) {
        return ScenarioIssue{"arm.base", "must be two finite coordinates within 1e6"};
    }
    for (int i = 0; i < v; ++i) {
        const auto& l = arm.link(i);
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
            p = arm.link(p).parent;
            ++n;
        }
        if (p >= 0) return ScenarioIssue{f + ".parent", "the parent links form a cycle"};
        for (int j = 0; j < i; ++j) {
            if (arm.link(j).name == l.name)
                return ScenarioIssue{f + ".name", "duplicate link name '" + l.name + "'"};
        }
        if (l.limits) {
            if (auto e = checkJointRange(f + ".limits", *l.limits)) return e;
        }
    }
    return std::nullopt;
}

// One obstacle: its repulsion finite, its shape by the shape table's rule (hppm/model/Shape.h).
std::optional<ScenarioIssue> checkObstacle(const std::string& f, const Obstacle& o) {
    if (!std::isfinite(o.repulsion)) return ScenarioIssue{f + ".repulsion", "must be finite"};
    return checkShape(o, f);
}

// "obstacles": each shape, unique names, within the cap.
std::optional<ScenarioIssue> checkObstacles(const std::vector<Obstacle>& obstacles) {
    if (static_cast<int>(obstacles.size()) > Limits::kMaxObstacles) {
        return ScenarioIssue{"obstacles",
                             "too many obstacles (cap " + std::to_string(Limits::kMaxObstacles) + ")"};
    }
    for (size_t j = 0; j < obstacles.size(); ++j) {
        const std::string f = idx("obstacles", j);
        if (auto e = checkObstacle(f, obstacles[j])) return e;
        for (size_t k = 0; k < j; ++k) {
            if (obstacles[k].name == obstacles[j].name)
                return ScenarioIssue{f + ".name", "duplicate obstacle name '" + obstacles[j].name + "'"};
        }
    }
    return std::nullopt;
}

}  // namespace

std::optional<ScenarioIssue> validateStructure(const Scenario& s) {
    const int v = s.arm.size();
    if (auto e = checkArm(s.arm)) return e;
    if (auto e = checkObstacles(s.obstacles)) return e;
    if (auto e = checkPose("start", s.start, v)) return e;
    if (auto e = checkPose("goal", s.goal, v)) return e;
    if (static_cast<int>(s.via.size()) > Limits::kMaxVia) {
        return ScenarioIssue{"via", "too many via poses (cap " + std::to_string(Limits::kMaxVia) + ")"};
    }
    for (size_t i = 0; i < s.via.size(); ++i) {
        if (auto e = checkPose(idx("via", i), s.via[i], v)) return e;
    }
    if (auto e = checkTips(s)) return e;
    if (auto e = validate(s.planner, v)) return e;
    return checkSegments(s);
}

}  // namespace hppm
