#pragma once
// The planner settings, in one table. HPPM_PLANNER_SETTINGS has one row per setting that is a single value:
// its type, member, default, file key, allowed values, label and help. Everything that handles a setting is
// made from it: the struct's members and defaults (PlannerSettings), a run's overrides (SettingOverrides,
// PlanOverrides in hppm/method/Planner.h) and applied(), validate(), the scenario file's reader, writer and
// identical() (hppm/io/ScenarioJson.h), the studio's parameter panel and the options of `hppm plan` and
// `hppm soak` (app/cli/RunOptions.h). A setting is added, renamed or re-ranged in its row and nowhere else.
// The per-link values (the aux rows and the points per link) are shaped by the arm and have their own code.

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <string>
#include <type_traits>
#include <vector>

#include "hppm/model/Issue.h"

namespace hppm {

using Mat = Eigen::MatrixXd;

/// The tracker and, for the full system, its corrector: one choice, because a corrector means something only
/// to the full system (the plane tracker's two unknowns are always solved by Newton's method). In the file it
/// is two keys, as before: "tracker" ("plane" / "full") and, with "full", "corrector" ("broyden" / "newton";
/// docs/scenario-format.md).
enum class Tracking {
    Plane,        // g(s, lambda) = 0 in the homotopy plane: the same curve in 2 unknowns, about half the cost
    FullBroyden,  // the paper's tracker: [H; S] in v + 1 unknowns, Broyden's corrector
    FullNewton,   // [H; S] with Newton's corrector on the analytic Jacobian
};

/// "plane", "full-broyden" or "full-newton" (reports, messages).
const char* trackingName(Tracking t);

namespace setting {

/// Where a setting lives. Run: in the scenario file, and one run may override it (PlanOverrides: the CLI's
/// options, the studio's paper mode, the preview's step cap). Scenario: in the file and the same for every
/// run (the safety margin decides what the scenario's poses must clear). Code: a tracker tunable, not in the
/// file (a file read gives its default, save never writes it); code and tests may change it for a run.
enum class Scope { Run, Scenario, Code };

/// When the writer writes a file setting: always, or only when it differs from the default (a setting newer
/// than the files that leave it out, so that those files save byte for byte as before).
enum class Write { Always, UnlessDefault };

/// The allowed values of a number setting, lo <= x <= hi (lo < x when openLo) and finite, and how an editor
/// steps through it and how many decimals it shows.
template <typename T>
struct Range {
    T lo = std::numeric_limits<T>::lowest();
    T hi = std::numeric_limits<T>::max();
    bool openLo = false;
    double step = 1;
    int decimals = 0;

    bool contains(T x) const {
        if constexpr (std::is_floating_point_v<T>) {
            if (!std::isfinite(x)) return false;
        }
        return (openLo ? x > lo : x >= lo) && x <= hi;
    }
    constexpr Range shown(double s, int d) const {
        Range r = *this;
        r.step = s;
        r.decimals = d;
        return r;
    }
};
/// [lo, hi].
template <typename T>
constexpr Range<T> between(T lo, T hi) {
    return {lo, hi, false};
}
/// (lo, hi].
constexpr Range<double> aboveUpTo(double lo, double hi) {
    return {lo, hi, true};
}
/// (lo, the largest double].
constexpr Range<double> above(double lo) {
    return {lo, std::numeric_limits<double>::max(), true};
}
/// [lo, the type's largest value].
template <typename T>
constexpr Range<T> atLeast(T lo) {
    return {lo, std::numeric_limits<T>::max(), false};
}
/// A switch or a choice: every value of its type is allowed.
struct Any {};

/// The rule of a setting of type T: a Range for numbers, Any for bool and Tracking.
template <typename T>
using RuleOf = std::conditional_t<std::is_arithmetic_v<T> && !std::is_same_v<T, bool>, Range<T>, Any>;

}  // namespace setting

// clang-format off
/// The table. Rows in the file's order (the writer's key order):
///   RUN(type, member, default, key, write, rule, label, help)     in the file; one run may override it
///   SCENE(type, member, default, key, write, rule, label, help)   in the file; the same for every run
///   CODE(type, member, default, rule, help)                       a tracker tunable, not in the file
/// `rule` and `write` are read in namespace hppm::setting. Defaults marked "measured" were chosen on the
/// soak and the suites (docs/scenario-format.md).
#define HPPM_PLANNER_SETTINGS(RUN, SCENE, CODE)                                                                 \
    RUN(double, sphereRadius, 0.02, "sphere_radius", Write::Always, aboveUpTo(0.0, 1.0).shown(0.005, 4),       \
        "Sphere radius", "hypersphere radius r_s in (w, lambda) space (the paper's 0.02)")                      \
    SCENE(double, safetyMargin, 0.0, "safety_margin", Write::Always,                                            \
          between(0.0, Limits::kMaxCoordinate).shown(0.01, 3), "Safety margin",                                 \
          "clearance every link must keep from every obstacle (inflates the obstacles; scenario units)")       \
    RUN(int, maxSteps, 20000, "max_steps", Write::Always, between(1, Limits::kMaxSteps), "Max spheres",         \
        "accepted spheres per segment before giving up (max_steps)")                                            \
    RUN(int, maxCrossings, 12, "max_crossings", Write::Always, between(1, Limits::kMaxCrossings),               \
        "Max crossings", "lambda = 1 crossings at other roots before giving up (other_root)")                  \
    RUN(Tracking, tracking, Tracking::Plane, "tracker", Write::Always, Any{}, "Tracker",                        \
        "plane: g(s, lambda) = 0 in the homotopy plane, the same curve in 2 unknowns; full: the paper's "       \
        "[H; S] in v + 1 unknowns with Broyden's or Newton's corrector")                                       \
    RUN(bool, adaptiveRadius, true, "adaptive_radius", Write::Always, Any{}, "Adaptive radius",                 \
        "grow and shrink the radius from the sphere radius (bounded, guarded; the path is cut back to rows "    \
        "a sphere radius apart); off = the paper's fixed radius (--paper). Measured default")                   \
    RUN(bool, stepGuard, true, "step_guard", Write::Always, Any{}, "Step guard",                                \
        "reject a step that carries a singular point across an obstacle boundary")                             \
    RUN(bool, firstCrossing, false, "first_crossing", Write::Always, Any{}, "Stop at the first crossing",       \
        "the paper's stop rule: end at the first lambda = 1 crossing, the goal or not")                        \
    RUN(double, lambdaMin, -0.2, "lambda_min", Write::UnlessDefault, between(-10.0, 0.0).shown(0.05, 3),        \
        "Band floor (lambda)", "tracking goes on through lambda >= this below 0 (0 = stop at the first "        \
        "lambda < 0). Measured default")                                                                        \
    RUN(double, limitRepulsion, 0.01, "limit_repulsion", Write::UnlessDefault,                                 \
        between(-1e6, 1e6).shown(0.001, 4), "Joint-limit repulsion",                                           \
        "the signed P of the joint-limit terms P / (r - lo) + P / (hi - r) added to W per limited link; they " \
        "keep the curve inside the limits (unused without limits; the sign picks the way along a limit)")      \
    CODE(double, goalTolerance, 1e-6, above(0.0),                                                               \
         "max |w - goal| (inf-norm) for a lambda = 1 root to count as the goal")                                \
    CODE(double, tolerance, 1e-11, above(0.0),                                                                  \
         "corrector convergence at the fixed radius (the paper's mode): inf-norm of the corrector's step")      \
    CODE(double, adaptiveTolerance, 1e-7, above(0.0),                                                           \
         "corrector convergence with the adaptive radius, at most r / 1000 (correctorTolerance). Measured: "    \
         "its points are chord ends cut into rows and certified, so 1e-11 buys nothing")                        \
    CODE(int, maxCorrectorIterations, 40, atLeast(1), "corrector iterations per sphere before it fails")        \
    CODE(double, divergenceBound, 1e3, above(0.0), "|w|, |lambda| beyond this = diverged")                      \
    CODE(int, progressEvery, 32, atLeast(1), "steps between progress callbacks and stop checks")                \
    CODE(int, bandSteps, 150, atLeast(0),                                                                       \
         "spheres the branch may take below lambda = 0 in all before it counts as wandering there "             \
         "(returned_below_zero); 0 = no limit. Measured")
// clang-format on

/// The planner's settings: the table's members and defaults, and the per-link values.
struct PlannerSettings {
    /// v x v coefficients a_{k,j} of the auxiliary lines (eq. 24); a0 is derived per segment so that
    /// l_k(goal) = 0. Absent: defaultAux() generates them.
    std::optional<Mat> aux;
    /// Singular points per link (dim v), each in 1..Limits::kMaxPointsPerLink.
    std::vector<int> pointsPerLink;

#define HPPM_SETTING_MEMBER(T, member, def, ...) T member = def;
    HPPM_PLANNER_SETTINGS(HPPM_SETTING_MEMBER, HPPM_SETTING_MEMBER, HPPM_SETTING_MEMBER)
#undef HPPM_SETTING_MEMBER

    bool fullTracker() const {
        return tracking != Tracking::Plane;
    }
    /// The corrector's tolerance on a sphere of radius r: `tolerance` at the fixed radius; with the adaptive
    /// radius `adaptiveTolerance`, but at most r / 1000 (a halved sphere keeps its point well inside it).
    double correctorTolerance(double r) const {
        return adaptiveRadius ? std::min(adaptiveTolerance, 1e-3 * r) : tolerance;
    }
    /// Below this radius a failing step is a corrector failure (follows sphereRadius).
    double minRadius() const {
        return std::min(1e-6, sphereRadius * 1e-3);
    }
    /// The adaptive radius's upper bound (follows sphereRadius).
    double maxRadius() const {
        return std::max(10 * sphereRadius, 0.2);
    }
};

/// What one run changes: the table's Run settings, each unset (the scenario's value) or set.
struct SettingOverrides {
#define HPPM_OVERRIDE_MEMBER(T, member, ...) std::optional<T> member;
#define HPPM_NO_MEMBER(...)
    HPPM_PLANNER_SETTINGS(HPPM_OVERRIDE_MEMBER, HPPM_NO_MEMBER, HPPM_NO_MEMBER)
#undef HPPM_OVERRIDE_MEMBER
#undef HPPM_NO_MEMBER
};

namespace setting {

/// One row of the table, as a value (what forEachSetting passes).
template <typename T, Scope S>
struct Row {
    using Type = T;
    static constexpr Scope scope = S;
    const char* name;  // the member's name, "sphereRadius"
    const char* key;   // the file's key, "sphere_radius" ("" for a tunable)
    T PlannerSettings::*member;
    T def;
    Write write;
    RuleOf<T> rule;
    const char* label;                             // the studio's label ("" for a tunable)
    const char* help;                              // what it means, one line
    std::optional<T> SettingOverrides::*override;  // Run rows only (else null)
};

}  // namespace setting

#define HPPM_SETTING_ROW(S, T, member, def, key, write, rule, label, help, override)                      \
    f(setting::Row<T, setting::Scope::S>{#member, key, &PlannerSettings::member, def, write, rule, label, \
                                         help, override});
#define HPPM_VISIT_RUN(T, member, def, key, write, rule, label, help) \
    HPPM_SETTING_ROW(Run, T, member, def, key, write, rule, label, help, &SettingOverrides::member)
#define HPPM_VISIT_SCENE(T, member, def, key, write, rule, label, help) \
    HPPM_SETTING_ROW(Scenario, T, member, def, key, write, rule, label, help, nullptr)
#define HPPM_VISIT_CODE(T, member, def, rule, help) \
    HPPM_SETTING_ROW(Code, T, member, def, "", Write::Always, rule, "", help, nullptr)
#define HPPM_SKIP_ROW(...)

/// Calls f(row) for every row of the table, in its order (each row a setting::Row<T, scope>).
template <class F>
constexpr void forEachSetting(F&& f) {
    using namespace setting;
    HPPM_PLANNER_SETTINGS(HPPM_VISIT_RUN, HPPM_VISIT_SCENE, HPPM_VISIT_CODE)
}
/// The same for the settings in the scenario file (Run and Scenario rows), in the file's order.
template <class F>
constexpr void forEachFileSetting(F&& f) {
    using namespace setting;
    HPPM_PLANNER_SETTINGS(HPPM_VISIT_RUN, HPPM_VISIT_SCENE, HPPM_SKIP_ROW)
}
/// The same for the settings one run may override (Run rows).
template <class F>
constexpr void forEachRunSetting(F&& f) {
    using namespace setting;
    HPPM_PLANNER_SETTINGS(HPPM_VISIT_RUN, HPPM_SKIP_ROW, HPPM_SKIP_ROW)
}

#undef HPPM_SETTING_ROW
#undef HPPM_VISIT_RUN
#undef HPPM_VISIT_SCENE
#undef HPPM_VISIT_CODE
#undef HPPM_SKIP_ROW

/// Every set field of `o` in place of the same field of `s`.
void applyOverrides(PlannerSettings& s, const SettingOverrides& o);
/// The settings a run uses: `s` with every set field of `o` in place of its own.
PlannerSettings applied(const PlannerSettings& s, const SettingOverrides& o);

/// The one rule for planner settings. Every value of the table in its range (numbers finite), the tracking a
/// Tracking, and with `links` >= 0 the per-link values shaped for that many links (points_per_link one
/// count per link, each 1..200; aux links x links, finite, non-singular). The issue's field is the file's
/// path ("planner.max_crossings") or, for a tunable, its member's name ("goalTolerance"). The scenario
/// reader (through validateStructure), the studio's edits and plan() (on the run's settings) all call it.
std::optional<ScenarioIssue> validate(const PlannerSettings& p, int links = -1);

/// The problem with one value of a number setting (`what` names it), or nullopt: "must be > 0, is -1".
template <typename T>
std::optional<ScenarioIssue> checkRange(const std::string& what, T value, const setting::Range<T>& r);
/// The same for an integer setting's value read as a number (the reader's, before it is cast): the same
/// message as validate() gives for that integer.
std::optional<ScenarioIssue> checkRange(const std::string& what, double value, const setting::Range<int>& r);

/// Aux rows for `links` links: links x links, finite, non-singular. `field` names them in the issue.
std::optional<ScenarioIssue> checkAux(const std::string& field, const Mat& aux, int links);
/// Points per link for `links` links: one count per link, each 1..Limits::kMaxPointsPerLink.
std::optional<ScenarioIssue> checkPointsPerLink(const std::string& field, const std::vector<int>& n,
                                                int links);

}  // namespace hppm
