#include "hppm/model/PlannerSettings.h"

#include <Eigen/Dense>
#include <charconv>

namespace hppm {

const char* trackingName(Tracking t) {
    switch (t) {
        case Tracking::Plane:
            return "plane";
        case Tracking::FullBroyden:
            return "full-broyden";
        case Tracking::FullNewton:
            return "full-newton";
    }
    return "unknown";
}

void applyOverrides(PlannerSettings& s, const SettingOverrides& o) {
    forEachRunSetting([&](const auto& row) {
        if (const auto& value = o.*row.override) s.*row.member = *value;
    });
}

PlannerSettings applied(const PlannerSettings& s, const SettingOverrides& o) {
    PlannerSettings r = s;
    applyOverrides(r, o);
    return r;
}

namespace {

// A number as the file writes it: shortest round trip ("0.02", "-10", "1e+07").
template <typename T>
std::string numberText(T x) {
    if constexpr (std::is_floating_point_v<T>) {
        char buf[32];
        const auto r = std::to_chars(buf, buf + sizeof buf, x);
        return std::string(buf, r.ptr);
    } else {
        return std::to_string(x);
    }
}

std::string indexed(const std::string& base, std::size_t i) {
    return base + "[" + std::to_string(i) + "]";
}

}  // namespace

namespace {

// The issue of `value` against r, the bounds written as T is, the value as V is.
template <typename T, typename V>
std::optional<ScenarioIssue> rangeIssue(const std::string& what, V value, const setting::Range<T>& r) {
    if constexpr (std::is_floating_point_v<V>) {
        if (!std::isfinite(value)) return ScenarioIssue{what, "must be finite"};
    }
    const std::string is = ", is " + numberText(value);
    if (value > r.hi) return ScenarioIssue{what, "must be <= " + numberText(r.hi) + is};
    if (r.openLo ? value > r.lo : value >= r.lo) return std::nullopt;
    return ScenarioIssue{what, (r.openLo ? "must be > " : "must be >= ") + numberText(r.lo) + is};
}

}  // namespace

template <typename T>
std::optional<ScenarioIssue> checkRange(const std::string& what, T value, const setting::Range<T>& r) {
    return rangeIssue(what, value, r);
}
template std::optional<ScenarioIssue> checkRange(const std::string&, double, const setting::Range<double>&);
template std::optional<ScenarioIssue> checkRange(const std::string&, int, const setting::Range<int>&);

std::optional<ScenarioIssue> checkRange(const std::string& what, double value, const setting::Range<int>& r) {
    return rangeIssue(what, value, r);
}

std::optional<ScenarioIssue> checkAux(const std::string& field, const Mat& aux, int links) {
    if (aux.rows() != links || aux.cols() != links) {
        return ScenarioIssue{field, "must be " + std::to_string(links) + " rows of " + std::to_string(links) +
                                        " coefficients"};
    }
    if (!aux.allFinite()) return ScenarioIssue{field, "coefficients must be finite"};
    if (links == 0) return std::nullopt;
    const Eigen::JacobiSVD<Mat> svd(aux);
    const auto& sv = svd.singularValues();
    if (sv[0] == 0 || sv[links - 1] / sv[0] < 1e-12) {
        return ScenarioIssue{field, "the aux matrix is singular (its rows must be linearly independent)"};
    }
    return std::nullopt;
}

std::optional<ScenarioIssue> checkPointsPerLink(const std::string& field, const std::vector<int>& n,
                                                int links) {
    if (static_cast<int>(n.size()) != links) {
        return ScenarioIssue{field, "must give one count per link (" + std::to_string(links) + ")"};
    }
    for (std::size_t i = 0; i < n.size(); ++i) {
        if (n[i] < 1) return ScenarioIssue{indexed(field, i), "must be >= 1"};
        if (n[i] > Limits::kMaxPointsPerLink) {
            return ScenarioIssue{indexed(field, i),
                                 "is too large (cap " + std::to_string(Limits::kMaxPointsPerLink) + ")"};
        }
    }
    return std::nullopt;
}

std::optional<ScenarioIssue> validate(const PlannerSettings& p, int links) {
    std::optional<ScenarioIssue> issue;
    forEachSetting([&](const auto& row) {
        using Row = std::decay_t<decltype(row)>;
        using T = typename Row::Type;
        if (issue) return;
        const T& value = p.*row.member;
        bool good = true;
        if constexpr (std::is_same_v<T, Tracking>) {
            good =
                value == Tracking::Plane || value == Tracking::FullBroyden || value == Tracking::FullNewton;
        } else if constexpr (!std::is_same_v<T, bool>) {
            good = row.rule.contains(value);
        }
        if (good) return;  // the field's name is made only for an issue (plan() checks every run)
        const std::string what =
            Row::scope == setting::Scope::Code ? std::string(row.name) : "planner." + std::string(row.key);
        if constexpr (std::is_same_v<T, Tracking>) {
            issue = ScenarioIssue{what, "must be plane, full-broyden or full-newton"};
        } else if constexpr (!std::is_same_v<T, bool>) {
            issue = checkRange(what, value, row.rule);
        }
    });
    if (issue || links < 0) return issue;
    if (auto e = checkPointsPerLink("planner.points_per_link", p.pointsPerLink, links)) return e;
    if (p.aux) return checkAux("planner.aux", *p.aux, links);
    return std::nullopt;
}

}  // namespace hppm
