// The `hppm` Python module: scenarios (load, edit, save), plan / tune / verify and the C-space grids of
// HPPM Studio's core, with NumPy arrays for poses, paths and grids. Robot-free: nothing here talks to a
// robot. Long calls release the GIL and stop on a CancelToken, a time limit or Ctrl-C. docs/python.md.

#include <pybind11/eigen.h>
#include <pybind11/functional.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <QJsonDocument>
#include <QJsonObject>
#include <QString>
#include <array>
#include <atomic>
#include <memory>
#include <optional>
#include <thread>
#include <tuple>
#include <type_traits>

#include "Convert.h"
#include "Run.h"
#include "hppm/geometry/Validity.h"
#include "hppm/geometry/Verifier.h"
#include "hppm/io/Builtins.h"
#include "hppm/io/Report.h"
#include "hppm/io/ScenarioJson.h"
#include "hppm/method/Planner.h"
#include "hppm/model/JointRangeCheck.h"
#include "hppm/model/Shape.h"
#include "hppm/scene/CSpaceScene.h"
#include "hppm/tune/AutoTune.h"

namespace pyb = pybind11;
using namespace pybind11::literals;

namespace hppm::py {

namespace {

using TokenPtr = std::shared_ptr<CancelToken>;

// ---- scenarios ----------------------------------------------------------------------------------------

Scenario fromLoad(const io::ScenarioLoad& l) {
    if (!l.ok()) raiseScenarioError(l.error);
    return *l.scenario;
}

Scenario loadFile(const std::string& path, bool checkCollisions) {
    return fromLoad(io::loadScenario(QString::fromStdString(path), checkCollisions));
}

std::vector<std::string> builtinNames() {
    std::vector<std::string> out;
    for (const QString& n : io::builtinScenarioNames()) out.push_back(n.toStdString());
    return out;
}

Scenario loadBuiltin(const std::string& name) {
    const auto json = io::builtinScenarioJson(QString::fromStdString(name));
    if (!json) {
        std::string list;
        for (const auto& n : builtinNames()) list += (list.empty() ? "" : ", ") + n;
        throw pyb::value_error("'" + name + "' is not a built-in scenario (" + list + ")");
    }
    return fromLoad(io::parseScenario(*json, name));
}

Scenario fromJsonText(const std::string& text, const std::string& source, bool checkCollisions) {
    return fromLoad(io::parseScenario(QByteArray::fromStdString(text), source, checkCollisions));
}

Scenario fromDict(const pyb::dict& d, bool checkCollisions) {
    const QJsonValue v = toJson(d, "");
    return fromLoad(io::parseScenario(QJsonDocument(v.toObject()).toJson(QJsonDocument::Compact), "dict",
                                      checkCollisions));
}

pyb::object toDict(const Scenario& s) {
    return toPython(QJsonDocument::fromJson(io::toJson(s)).object());
}

/// The structure the editing calls keep: an Arm is immutable, so a link or base edit builds a new one.
constexpr int kPreviousLink = -2;  // hppm.Link(parent=None): the link before it in the list (a chain)

void setArm(Scenario& s, const Vec2& base, std::vector<Link> links) {
    for (size_t i = 0; i < links.size(); ++i) {
        if (links[i].parent == kPreviousLink) links[i].parent = static_cast<int>(i) - 1;
    }
    s.arm = Arm(base, std::move(links), s.arm.selfCollision());  // the arm keeps its rule
    reconcileSegments(s);
}

/// A joint's range from Python: None (the joint turns freely) or two numbers (lo, hi), radians, checked by
/// the scenario's own rule under `field` (the file reader's words: "arm.links[1].limits: lo must be < hi").
std::optional<JointRange> jointRangeFrom(const pyb::handle& value, const std::string& field) {
    if (value.is_none()) return std::nullopt;
    std::vector<double> v;
    try {
        v = value.cast<std::vector<double>>();
    } catch (const pyb::cast_error&) {
        v.clear();
    }
    if (v.size() != 2) throw pyb::value_error(field + ": must be [lo, hi] (radians)");
    const JointRange r{v[0], v[1]};
    if (const auto issue = checkJointRange(field, r)) raiseScenarioError(issue->text(), issue->field);
    return r;
}

pyb::object jointRangeTo(const std::optional<JointRange>& r) {
    return r ? pyb::object(pyb::make_tuple(r->lo, r->hi)) : pyb::object(pyb::none());
}

/// Scenario.limits = [...]: one entry per link, each checked (arm.links[k].limits); all or nothing.
void setLimits(Scenario& s, const pyb::sequence& limits) {
    const auto n = static_cast<std::size_t>(s.dof());
    if (limits.size() != n) {
        throw pyb::value_error("limits: expected " + std::to_string(n) + " entries (one per link), got " +
                               std::to_string(limits.size()));
    }
    std::vector<Link> links = s.arm.links();
    for (std::size_t k = 0; k < n; ++k)
        links[k].limits = jointRangeFrom(limits[k], "arm.links[" + std::to_string(k) + "].limits");
    s.arm = s.arm.withLinks(std::move(links));
}

/// Raises ScenarioError with the field when the scenario cannot be planned (structure and poses).
void check(const Scenario& s, bool poses = true) {
    const auto issue = poses ? validateScenario(s) : validateStructure(s);
    if (issue) raiseScenarioError(issue->text(), issue->field);
}

// The shape table's names (hppm/model/Shape.h): "circle", "superellipse", "wall", "polygon".
Shape shapeFrom(const std::string& n) {
    if (const std::optional<Shape> k = shapeFromName(n)) return *k;
    throw pyb::value_error("shape: expected 'circle', 'superellipse', 'wall' or 'polygon', got '" + n + "'");
}

// ---- results ------------------------------------------------------------------------------------------

pyb::dict placeDict(const Scenario& s, const ClearanceAt& c) {
    pyb::dict d;
    d["clearance"] = c.clearance;
    d["error_bound"] = c.errorBound;
    d["row"] = c.row;
    d["tau"] = c.tau;
    d["link"] = c.link >= 0 ? pyb::object(pyb::str(s.arm.link(c.link).name)) : pyb::object(pyb::none());
    d["obstacle"] = c.obstacle >= 0 ? pyb::object(pyb::str(s.obstacles[static_cast<size_t>(c.obstacle)].name))
                                    : pyb::object(pyb::none());
    return d;
}

/// hppm.VerifyResult: the exact verifier's verdict on a path.
struct PyVerify {
    std::shared_ptr<const Scenario> scenario;
    VerifyResult v;
    pyb::dict report() const { return toPython(io::verifyReport(*scenario, v)).cast<pyb::dict>(); }
};

/// hppm.PlanResult: one plan() run; arrays and the report are built on first access.
struct PyPlan {
    std::shared_ptr<const Scenario> scenario;
    std::shared_ptr<const PlanResult> r;
    mutable pyb::object path, lambdas, segments;
    pyb::object pathArray() const {
        if (!path) path = rowsToArray(r->path, scenario->dof());
        return path;
    }
    pyb::object lambdaArray() const {
        if (!lambdas)
            lambdas = pyb::array_t<double>(static_cast<pyb::ssize_t>(r->lambda.size()), r->lambda.data());
        return lambdas;
    }
    pyb::object segmentArray() const {
        if (!segments) {
            segments = pyb::array_t<int>(static_cast<pyb::ssize_t>(r->segment.size()), r->segment.data());
        }
        return segments;
    }
};

/// hppm.TuneResult.
struct PyTune {
    tune::TuneResult t;
    bool cancelled = false;
    std::shared_ptr<const Scenario> tuned;
};

PyPlan makePlan(std::shared_ptr<const Scenario> s, PlanResult&& r) {
    PyPlan p;
    p.scenario = std::move(s);
    p.r = std::make_shared<const PlanResult>(std::move(r));
    return p;
}

std::string planRepr(const PyPlan& p) {
    return "<hppm.PlanResult " + std::string(statusName(p.r->status)) + ": " +
           std::to_string(p.r->totals.steps) + " spheres, " + std::to_string(p.r->path.size()) + " rows, " +
           std::to_string(p.r->seconds * 1e3) + " ms>";
}

// ---- plan / verify / tune -----------------------------------------------------------------------------

struct PlanArgs {
    bool paper = false;
    std::optional<bool> adaptive, firstCrossing, stepGuard;
    std::optional<std::string> tracker, corrector;
    std::optional<double> radius, lambdaMin;
    std::optional<int> maxSteps;
};

// The range of the number setting `member` (its row of the settings table).
template <typename T>
setting::Range<T> rangeOf(T PlannerSettings::*member) {
    setting::Range<T> r;
    forEachSetting([&](const auto& row) {
        if constexpr (std::is_same_v<decltype(row.member), T PlannerSettings::*>) {
            if (row.member == member) r = row.rule;
        }
    });
    return r;
}

// A number option of plan() in its setting's range (the table's, as `hppm plan` checks it): the file
// reader's words under the option's name ("radius: must be > 0, is 0").
template <typename T>
std::optional<T> checkedOption(const char* option, const std::optional<T>& value,
                               T PlannerSettings::*member) {
    if (value) {
        if (const auto issue = checkRange(option, *value, rangeOf(member)))
            throw pyb::value_error(issue->text());
    }
    return value;
}

// The tracking of a tracker / corrector pair, as `hppm plan --tracker` / `--corrector` (a corrector is a
// choice of the full tracker, so it implies tracker='full').
std::optional<Tracking> trackingOf(const std::optional<std::string>& tracker,
                                   const std::optional<std::string>& corrector) {
    if (corrector && *corrector != "broyden" && *corrector != "newton")
        throw pyb::value_error("corrector: expected 'broyden' or 'newton', got '" + *corrector + "'");
    if (tracker && *tracker != "plane" && *tracker != "full")
        throw pyb::value_error("tracker: expected 'plane' or 'full', got '" + *tracker + "'");
    if (tracker && *tracker == "plane" && corrector)
        throw pyb::value_error("corrector: only with tracker='full'");
    if (corrector) return *corrector == "newton" ? Tracking::FullNewton : Tracking::FullBroyden;
    if (tracker) return *tracker == "plane" ? Tracking::Plane : Tracking::FullBroyden;
    return std::nullopt;
}

PlanOverrides overrides(const PlanArgs& a) {
    PlanOverrides o;
    if (a.paper && a.adaptive.value_or(false))
        throw pyb::value_error("paper: paper=True and adaptive=True exclude each other");
    if (a.paper) setPaperMode(o);
    if (a.adaptive) o.adaptiveRadius = *a.adaptive;
    if (a.firstCrossing) o.firstCrossing = *a.firstCrossing;
    if (a.stepGuard) o.stepGuard = *a.stepGuard;
    if (const auto t = trackingOf(a.tracker, a.corrector)) o.tracking = *t;
    o.sphereRadius = checkedOption("radius", a.radius, &PlannerSettings::sphereRadius);
    o.lambdaMin = checkedOption("lambda_min", a.lambdaMin, &PlannerSettings::lambdaMin);
    o.maxSteps = checkedOption("max_steps", a.maxSteps, &PlannerSettings::maxSteps);
    return o;
}

void checkTimeLimit(const std::optional<double>& t, const char* name) {
    if (t && !(*t > 0)) throw pyb::value_error(std::string(name) + ": must be > 0 seconds");
}

PyPlan runPlan(const Scenario& scenario, const PlanArgs& a, std::optional<double> timeLimit,
               TokenPtr cancel) {
    const PlanOverrides o = overrides(a);
    checkTimeLimit(timeLimit, "time_limit");
    auto s = std::make_shared<const Scenario>(scenario);  // the call's own copy: Python may edit the original
    const Stopper stop(std::move(cancel), timeLimit);
    PlanResult r;
    {
        pyb::gil_scoped_release nogil;
        r = plan(*s, o, std::cref(stop));
    }
    stop.rethrow();
    if (r.status == Status::InvalidInput) {
        const auto issue = validateScenario(*s);
        raiseScenarioError(r.reason, issue ? issue->field : std::string());
    }
    return makePlan(std::move(s), std::move(r));
}

PyVerify runVerify(const Scenario& scenario, const pyb::handle& path, double maxStep, TokenPtr cancel) {
    check(scenario, false);
    if (!(maxStep > 0)) throw pyb::value_error("max_step: must be > 0 radians");
    auto s = std::make_shared<const Scenario>(scenario);
    const std::vector<Vec> rows = arrayToRows(path, s->dof(), "path");
    const Stopper stop(std::move(cancel), std::nullopt);
    VerifyOptions vo;
    vo.margin = s->planner.safetyMargin;
    vo.maxJointStep = maxStep;
    vo.stop = std::cref(stop);
    PyVerify out;
    {
        pyb::gil_scoped_release nogil;
        out.v = Validity::forScenario(*s).verify(rows, &s->start, &s->goal, vo);  // the validity seam
    }
    stop.rethrow();
    out.scenario = std::move(s);
    return out;
}

pyb::dict progressDict(const tune::TuneProgress& p) {
    return pyb::dict("stage"_a = p.stage, "planes_tried"_a = p.planesTried,
                     "planes_connected"_a = p.planesConnected, "candidates_tracked"_a = p.candidatesTracked,
                     "seconds"_a = p.seconds, "vias"_a = p.vias.size());
}

PyTune runTune(const Scenario& scenario, double budget, std::uint64_t seed, bool split, bool guide,
               bool keepWorking, TokenPtr cancel, const std::optional<pyb::function>& progress) {
    check(scenario);
    if (!(budget > 0 && budget <= 86400)) throw pyb::value_error("budget_s: expected a number in (0, 86400]");
    const Scenario s = scenario;
    tune::TuneOptions o;
    o.budgetSeconds = budget;
    o.seed = seed;
    o.insertVias = split;
    o.useGuide = guide;
    o.keepWorkingSettings = keepWorking;
    const Stopper stop(std::move(cancel), std::nullopt);
    const auto caller = std::this_thread::get_id();
    std::atomic<bool> callbackFailed{false};
    tune::TuneProgressFn onProgress;
    if (progress) {
        // Called on the tuning thread (the caller's): the GIL is taken for the callback only. An exception
        // in it ends the tune and is raised from tune().
        onProgress = [&](const tune::TuneProgress& p) {
            if (std::this_thread::get_id() != caller || callbackFailed) return;
            pyb::gil_scoped_acquire gil;
            try {
                (*progress)(progressDict(p));
            } catch (pyb::error_already_set& e) {
                e.restore();
                callbackFailed = true;
            }
        };
    }
    const StopFn stopFn = [&] { return callbackFailed.load() || stop(); };
    PyTune out;
    {
        pyb::gil_scoped_release nogil;
        out.t = tune::autoTune(s, o, stopFn, onProgress);
    }
    if (callbackFailed && PyErr_Occurred()) throw pyb::error_already_set();
    stop.rethrow();
    out.cancelled = stop.fired() && !out.t.ok;
    if (out.t.ok) out.tuned = std::make_shared<const Scenario>(out.t.scenario);
    return out;
}

// ---- C-space ------------------------------------------------------------------------------------------

/// hppm.CSpace: one slice's grids and what the picture shows, in slice coordinates.
struct PyCSpace {
    CSpaceScene scene;
};

pyb::object polylines(const std::vector<std::vector<Vec2>>& lines) {
    pyb::list out;
    for (const auto& l : lines) {
        pyb::array_t<double> a({static_cast<pyb::ssize_t>(l.size()), pyb::ssize_t{2}});
        auto m = a.mutable_unchecked<2>();
        for (size_t k = 0; k < l.size(); ++k) {
            m(static_cast<pyb::ssize_t>(k), 0) = l[k].x();
            m(static_cast<pyb::ssize_t>(k), 1) = l[k].y();
        }
        out.append(a);
    }
    return out;
}

pyb::object point(const std::optional<Vec2>& p) {
    if (!p) return pyb::none();
    return pyb::make_tuple(p->x(), p->y());
}

template <typename T>
pyb::object grid(const std::vector<T>& v, const GridSpec& g) {
    if (v.empty()) return pyb::none();
    pyb::array_t<T> a({static_cast<pyb::ssize_t>(g.ny), static_cast<pyb::ssize_t>(g.nx)});
    std::copy(v.begin(), v.end(), a.mutable_data());
    return a;
}

int angleIndex(const Scenario& s, const pyb::handle& h, const char* what) {
    if (pyb::isinstance<pyb::str>(h)) {
        const std::string n = h.cast<std::string>();
        for (int k = 0; k < s.dof(); ++k) {
            if (s.arm.link(k).name == n) return k;
        }
        throw pyb::value_error(std::string(what) + ": '" + n + "' is not a link of this arm");
    }
    const int k = h.cast<int>();
    if (k < 0 || k >= s.dof())
        throw pyb::value_error(std::string(what) + ": must be an angle 0.." + std::to_string(s.dof() - 1) +
                               " (0-based) or a link name, is " + std::to_string(k));
    return k;
}

PyCSpace runCSpace(const Scenario& scenario, CSpaceRequest r, const pyb::object& size,
                   const std::optional<std::array<double, 4>>& window, const pyb::object& planArg,
                   int threads, TokenPtr cancel) {
    check(scenario, false);
    int nx = 256, ny = 256;
    if (pyb::isinstance<pyb::int_>(size)) {
        nx = ny = size.cast<int>();
    } else {
        std::tie(nx, ny) = size.cast<std::pair<int, int>>();
    }
    r.size = nx;
    if (window || nx != ny) {
        // A window, or a joint pair's [-pi, pi]^2 at nx x ny nodes. The plane's default window follows the
        // path (computeScene), at size x size nodes.
        if (r.plane && !window) throw pyb::value_error("size: a plane grid of nx != ny nodes needs a window");
        GridSpec g;
        if (window) std::tie(g.x0, g.x1, g.y0, g.y1) = std::tuple_cat(*window);
        g.nx = nx;
        g.ny = ny;
        r.spec = g;
    }
    if (threads < 1 || threads > 64) throw pyb::value_error("threads: must be 1..64");
    if (const std::string e = checkRequest(scenario, r); !e.empty()) throw pyb::value_error(e);
    const Scenario s = scenario;
    std::optional<PlanResult> planned;
    const PlanResult* planPtr = nullptr;
    bool planHere = false;
    if (pyb::isinstance<PyPlan>(planArg)) {
        const auto& p = planArg.cast<const PyPlan&>();
        planned = *p.r;
        planPtr = &*planned;
    } else if (planArg.is_none()) {
    } else {
        planHere = planArg.cast<bool>();
    }
    const Stopper stop(std::move(cancel), std::nullopt);
    PyCSpace out;
    {
        pyb::gil_scoped_release nogil;
        if (planHere) {
            planned = plan(s, {}, std::cref(stop));
            planPtr = &*planned;
        }
        out.scene = computeScene(s, planPtr, r, threads, std::cref(stop));
    }
    stop.rethrow();
    if (!out.scene.complete()) throw pyb::value_error("cancelled: the grid was not completed");
    return out;
}

/// The arrays need NumPy in the interpreter that imports the module. The usual reason it is missing: another
/// python3 (a pyenv shim, a venv) than the one the module was built for; say which one that was.
void requireNumpy() {
    try {
        pyb::module_::import("numpy");
    } catch (pyb::error_already_set& e) {
        if (!e.matches(PyExc_ImportError)) throw;
        const auto exe = pyb::module_::import("sys").attr("executable").cast<std::string>();
        throw pyb::import_error("hppm needs NumPy, which " + exe + " cannot import (" + e.what() +
                                "); the module was built for " HPPM_PYTHON_EXECUTABLE
                                ": run it with that interpreter (Debian: python3-numpy), or configure the "
                                "build with -DPython3_EXECUTABLE=" +
                                exe);
    }
}

}  // namespace

}  // namespace hppm::py

PYBIND11_MODULE(hppm, m) {
    using namespace hppm;
    using namespace hppm::py;
    m.doc() =
        "HPPM Studio's planner for planar robot arms (homotopy continuation, the HPPM-PRA method) from "
        "Python.\n\n"
        "    import hppm\n"
        "    s = hppm.Scenario.builtin('case1')\n"
        "    r = hppm.plan(s, paper=True)       # r.status, r.spheres, r.path (N x v NumPy array)\n"
        "    g = hppm.cspace_plane(s)           # g.mask, g.field, g.zero_set, g.path\n\n"
        "Long calls (plan, tune, verify, the C-space grids) release the GIL and stop on a CancelToken, a "
        "time\n"
        "limit or Ctrl-C. Bad input raises hppm.ScenarioError (a ValueError) with the hppm CLI's message.";
    m.attr("__version__") = HPPM_VERSION;
    requireNumpy();
    registerExceptions(m);

    pyb::class_<CancelToken, std::shared_ptr<CancelToken>>(
        m, "CancelToken",
        "Cancels long calls from any thread: pass it as cancel=token, call token.cancel() elsewhere; the "
        "call\n"
        "ends at its next check (plan: status 'cancelled'; tune: status 'cancelled'; verify: reason says "
        "so).")
        .def(pyb::init<>())
        .def(
            "cancel", [](CancelToken& t) { t.flag = true; }, "Ask every call holding this token to stop.")
        .def(
            "reset", [](CancelToken& t) { t.flag = false; }, "Make the token usable again.")
        .def_property_readonly("cancelled", [](const CancelToken& t) { return t.flag.load(); });

    pyb::class_<Link>(
        m, "Link",
        "One rigid link: name, length (> 0) and parent: the index of the link whose tip is its\n"
        "base, -1 = the arm's base, None (the default) = the link before it in the list (a chain).")
        .def(pyb::init(
                 [](double length, std::string name, std::optional<int> parent, const pyb::object& limits) {
                     Link l;
                     l.length = length;
                     l.name = std::move(name);
                     l.parent = parent.value_or(kPreviousLink);
                     l.limits = jointRangeFrom(limits, "limits");
                     return l;
                 }),
             "length"_a = 1.0, "name"_a = "", "parent"_a = pyb::none(), "limits"_a = pyb::none())
        .def_readwrite("name", &Link::name)
        .def_readwrite("length", &Link::length)
        .def_property(
            "parent",
            [](const Link& l) -> std::optional<int> {
                return l.parent == kPreviousLink ? std::nullopt : std::optional<int>(l.parent);
            },
            [](Link& l, std::optional<int> p) { l.parent = p.value_or(kPreviousLink); },
            "Index of the link whose tip is this link's base; -1 = the base; None = the previous link.")
        .def_property(
            "limits", [](const Link& l) { return jointRangeTo(l.limits); },
            [](Link& l, const pyb::object& r) { l.limits = jointRangeFrom(r, "limits"); },
            "The joint's range (lo, hi) in radians on the link's angle relative to its parent's (the first\n"
            "link's: relative to +x), or None (turns freely). A pose is inside iff lo < angle < hi. Checked\n"
            "when set, with the scenario file's rule and words (ScenarioError).")
        .def("__repr__", [](const Link& l) {
            const std::string limits =
                l.limits ? "(" + std::to_string(l.limits->lo) + ", " + std::to_string(l.limits->hi) + ")"
                         : "None";
            return "Link(length=" + std::to_string(l.length) + ", name='" + l.name + "', parent=" +
                   (l.parent == kPreviousLink ? std::string("None") : std::to_string(l.parent)) +
                   ", limits=" + limits + ")";
        });

    pyb::class_<Obstacle>(
        m, "Obstacle",
        "A circle, a superellipse ((x'/a)^e + (y'/b)^e <= 1 in its axes turned by angle), a "
        "wall (a segment, thickness >= 0) or a convex polygon, with its signed repulsion P.")
        .def(pyb::init([](std::string shape, Vec2 center, double radius, Vec2 semiAxes, int exponent,
                          double repulsion, std::string name) {
                 Obstacle o;
                 o.shape = shapeFrom(shape);
                 o.center = center;
                 o.radius = radius;
                 o.semiAxes = semiAxes;
                 o.exponent = exponent;
                 o.repulsion = repulsion;
                 o.name = std::move(name);
                 return o;
             }),
             "shape"_a = "circle", "center"_a = Vec2(0, 0), "radius"_a = 1.0, "semi_axes"_a = Vec2(1, 1),
             "exponent"_a = 4, "repulsion"_a = 0.0, "name"_a = "")
        .def_static(
            "circle",
            [](Vec2 center, double radius, double repulsion, std::string name) {
                Obstacle o;
                o.center = center;
                o.radius = radius;
                o.repulsion = repulsion;
                o.name = std::move(name);
                return o;
            },
            "center"_a, "radius"_a, "repulsion"_a = 0.0, "name"_a = "", "A circle obstacle.")
        .def_static(
            "superellipse",
            [](Vec2 center, Vec2 semiAxes, int exponent, double repulsion, std::string name) {
                Obstacle o;
                o.shape = Shape::Superellipse;
                o.center = center;
                o.semiAxes = semiAxes;
                o.exponent = exponent;
                o.repulsion = repulsion;
                o.name = std::move(name);
                return o;
            },
            "center"_a, "semi_axes"_a, "exponent"_a = 4, "repulsion"_a = 0.0, "name"_a = "",
            "A superellipse obstacle (even exponent >= 2).")
        .def_static(
            "wall",
            [](Vec2 a, Vec2 b, double thickness, double repulsion, std::string name) {
                Obstacle o;
                o.shape = Shape::Wall;
                o.vertices = {a, b};
                o.thickness = thickness;
                o.repulsion = repulsion;
                o.name = std::move(name);
                return o;
            },
            "a"_a, "b"_a, "thickness"_a = 0.0, "repulsion"_a = 0.0, "name"_a = "",
            "A wall from a to b: the points within thickness / 2 of the segment (0: the segment).")
        .def_static(
            "polygon",
            [](std::vector<Vec2> vertices, double repulsion, std::string name) {
                Obstacle o;
                o.shape = Shape::Polygon;
                o.vertices = std::move(vertices);
                o.repulsion = repulsion;
                o.name = std::move(name);
                return o;
            },
            "vertices"_a, "repulsion"_a = 0.0, "name"_a = "", "A convex polygon (its vertices in order).")
        .def_property(
            "shape", [](const Obstacle& o) { return hppm::shapeName(o.shape); },
            [](Obstacle& o, const std::string& n) { o.shape = shapeFrom(n); },
            "'circle', 'superellipse', 'wall' or 'polygon'.")
        .def_readwrite("name", &Obstacle::name)
        .def_readwrite("center", &Obstacle::center)
        .def_readwrite("radius", &Obstacle::radius)
        .def_readwrite("semi_axes", &Obstacle::semiAxes)
        .def_readwrite("exponent", &Obstacle::exponent)
        .def_readwrite("angle", &Obstacle::angle, "A superellipse's axes turned counter-clockwise (radians).")
        .def_readwrite("thickness", &Obstacle::thickness, "A wall's full width (>= 0).")
        .def_readwrite("vertices", &Obstacle::vertices, "A wall's two ends or a polygon's vertices.")
        .def_readwrite("repulsion", &Obstacle::repulsion, "The signed P of the field (paper eq. 23).")
        .def("__repr__", [](const Obstacle& o) {
            auto pair = [](const Vec2& p) {
                return "(" + std::to_string(p.x()) + ", " + std::to_string(p.y()) + ")";
            };
            const std::string tail =
                ", repulsion=" + std::to_string(o.repulsion) + ", name='" + o.name + "')";
            switch (o.shape) {
                case Shape::Circle:
                    return "Obstacle.circle(center=" + pair(o.center) +
                           ", radius=" + std::to_string(o.radius) + tail;
                case Shape::Superellipse:
                    return "Obstacle.superellipse(center=" + pair(o.center) +
                           ", semi_axes=" + pair(o.semiAxes) + ", exponent=" + std::to_string(o.exponent) +
                           (o.angle != 0 ? ", angle=" + std::to_string(o.angle) : std::string()) + tail;
                case Shape::Wall:
                    return "Obstacle.wall(a=" + (o.vertices.size() > 0 ? pair(o.vertices[0]) : "?") +
                           ", b=" + (o.vertices.size() > 1 ? pair(o.vertices[1]) : "?") +
                           ", thickness=" + std::to_string(o.thickness) + tail;
                case Shape::Polygon: {
                    std::string v = "[";
                    for (size_t k = 0; k < o.vertices.size(); ++k) v += (k ? ", " : "") + pair(o.vertices[k]);
                    return "Obstacle.polygon(vertices=" + v + "]" + tail;
                }
            }
            return std::string("Obstacle(?)");
        });

    pyb::class_<PlannerSettings> planner(
        m, "PlannerSettings",
        "The scenario's planner settings (the file's \"planner\" object, same names: one attribute per\n"
        "row of `hppm settings`). scenario.planner is a view: setting a field edits the scenario. Assign a\n"
        "whole new list to points_per_link (appending to the returned list edits a copy). A value is\n"
        "checked when the scenario is planned or checked (the file reader's rule and words).");
    planner
        .def_readwrite("aux", &PlannerSettings::aux, "v x v aux rows (NumPy array), or None for the default.")
        .def_readwrite("points_per_link", &PlannerSettings::pointsPerLink);
    forEachFileSetting([&](const auto& row) {
        using T = typename std::decay_t<decltype(row)>::Type;
        if constexpr (!std::is_same_v<T, Tracking>) planner.def_readwrite(row.key, row.member, row.help);
    });
    planner
        .def_property(
            "tracker", [](const PlannerSettings& p) { return p.fullTracker() ? "full" : "plane"; },
            [](PlannerSettings& p, const std::string& n) {
                const Tracking t = *trackingOf(n, std::nullopt);
                if (t == Tracking::Plane || !p.fullTracker()) p.tracking = t;  // 'full' keeps the corrector
            },
            "'plane' (g(s, lambda) = 0 in the homotopy plane) or 'full' (the paper's [H; S]).")
        .def_property(
            "corrector",
            [](const PlannerSettings& p) {
                return p.tracking == Tracking::FullNewton ? "newton" : "broyden";
            },
            [](PlannerSettings& p, const std::string& n) { p.tracking = *trackingOf(std::nullopt, n); },
            "The full tracker's corrector, 'broyden' (the paper's) or 'newton'; setting it sets "
            "tracker='full'\n"
            "(a corrector means nothing to the plane tracker, which reads 'broyden').");

    pyb::class_<Scenario>(
        m, "Scenario",
        "A planning problem: arm (base, links), start / via / goal poses (absolute link\n"
        "angles, radians), obstacles and planner settings. Load one with Scenario.builtin,\n"
        "Scenario.load, Scenario.from_dict or Scenario.from_json; edit it with its properties\n"
        "(links, obstacles and via are lists of copies: assign the edited list back).")
        .def_static("builtin", &loadBuiltin, "name"_a, "A built-in scenario by name (hppm.builtins()).")
        .def_static("load", &loadFile, "path"_a, "check_collisions"_a = true,
                    "A scenario file (or a built-in's name, like the CLI). Raises ScenarioError.")
        .def_static("from_dict", &fromDict, "data"_a, "check_collisions"_a = true,
                    "A scenario from a dict in the file format's layout (docs/scenario-format.md).")
        .def_static(
            "from_json",
            [](const std::string& text, const std::string& source, bool cc) {
                return fromJsonText(text, source, cc);
            },
            "text"_a, "source"_a = "json", "check_collisions"_a = true,
            "A scenario from JSON text; `source` names it in error messages.")
        .def("to_dict", &toDict, "The scenario in the file format's layout (what from_dict reads).")
        .def(
            "to_json", [](const Scenario& s) { return io::toJson(s).toStdString(); },
            "The scenario file's text.")
        .def(
            "save",
            [](const Scenario& s, const std::string& path) {
                const std::string err = io::saveScenario(s, QString::fromStdString(path));
                if (!err.empty()) throw pyb::value_error(err);
            },
            "path"_a, "Saves through the safe-write routine (the old file is kept as PATH.bak).")
        .def("copy", [](const Scenario& s) { return s; })
        .def("__copy__", [](const Scenario& s) { return s; })
        .def(
            "__deepcopy__", [](const Scenario& s, const pyb::dict&) { return s; }, "memo"_a)
        .def(
            "check", [](const Scenario& s) { check(s); },
            "Raises ScenarioError naming the field when the scenario cannot be planned (structure, poses in\n"
            "collision).")
        .def("__eq__", [](const Scenario& a, const Scenario& b) { return io::identical(a, b); })
        .def_readwrite("name", &Scenario::name)
        .def_readwrite("description", &Scenario::description)
        .def_property_readonly("dof", &Scenario::dof, "Number of links (angles per pose).")
        .def_property(
            "base", [](const Scenario& s) { return s.arm.base(); },
            [](Scenario& s, const Vec2& b) { setArm(s, b, s.arm.links()); }, "The arm's base (x, y).")
        .def_property(
            "links", [](const Scenario& s) { return s.arm.links(); },
            [](Scenario& s, const std::vector<Link>& l) { setArm(s, s.arm.base(), l); },
            "The links (a list of copies; assign a list to change the arm).")
        .def_property(
            "self_collision", [](const Scenario& s) { return s.arm.selfCollision(); },
            [](Scenario& s, bool on) { s.arm = Arm(s.arm.base(), s.arm.links(), on); },
            "The file's arm.self_collision: True = links that share no joint must stay more than the safety\n"
            "margin apart (validation, plan, tune, verify and the C-space grids all check it; a report "
            "names\n"
            "the two links). False (the default, the paper's model) = links may pass through each other.")
        .def_property(
            "limits",
            [](const Scenario& s) {
                pyb::list out;
                for (const Link& l : s.arm.links()) out.append(jointRangeTo(l.limits));
                return out;
            },
            &setLimits,
            "Every link's joint range, (lo, hi) radians relative to its parent's, or None: a list with one\n"
            "entry per link (assign a list; the file's arm.links[k].limits). A bad entry raises\n"
            "ScenarioError with the file reader's field and words and changes nothing.")
        .def_readwrite("start", &Scenario::start, "Start pose: absolute link angles (radians).")
        .def_readwrite("goal", &Scenario::goal, "Goal pose: absolute link angles (radians).")
        .def_property(
            "via", [](const Scenario& s) { return s.via; },
            [](Scenario& s, const std::vector<Vec>& v) {
                s.via = v;
                reconcileSegments(s);
            },
            "Intermediate poses visited in order (a list of copies; assign a list).")
        .def_property(
            "obstacles", [](const Scenario& s) { return s.obstacles; },
            [](Scenario& s, const std::vector<Obstacle>& o) {
                s.obstacles = o;
                reconcileSegments(s);
            },
            "The obstacles (a list of copies; assign a list).")
        .def_property(
            "planner", [](Scenario& s) -> PlannerSettings& { return s.planner; },
            [](Scenario& s, const PlannerSettings& p) { s.planner = p; },
            pyb::return_value_policy::reference_internal,
            "The planner settings (a view: editing a field edits the scenario).")
        .def(
            "forward",
            [](const Scenario& s, const Vec& w) {
                if (w.size() != s.dof())
                    throw pyb::value_error("w: expected " + std::to_string(s.dof()) + " angles, got " +
                                           std::to_string(w.size()));
                std::vector<Vec2> b, t;
                s.arm.linkEnds(w, b, t);
                pyb::array_t<double> a(
                    {static_cast<pyb::ssize_t>(s.dof()), pyb::ssize_t{2}, pyb::ssize_t{2}});
                auto mm = a.mutable_unchecked<3>();
                for (int k = 0; k < s.dof(); ++k) {
                    const auto kk = static_cast<pyb::ssize_t>(k);
                    mm(kk, 0, 0) = b[static_cast<size_t>(k)].x();
                    mm(kk, 0, 1) = b[static_cast<size_t>(k)].y();
                    mm(kk, 1, 0) = t[static_cast<size_t>(k)].x();
                    mm(kk, 1, 1) = t[static_cast<size_t>(k)].y();
                }
                return a;
            },
            "w"_a, "Link ends for pose w: a v x 2 x 2 array, [k, 0] = base and [k, 1] = tip of link k.")
        .def("__repr__", [](const Scenario& s) {
            return "<hppm.Scenario '" + s.name + "': " + std::to_string(s.dof()) + " links, " +
                   std::to_string(s.obstacles.size()) + " obstacles, " + std::to_string(s.via.size()) +
                   " via>";
        });

    pyb::class_<PyVerify>(m, "VerifyResult", "The exact verifier's verdict on a path (hppm verify).")
        .def_property_readonly("ok", [](const PyVerify& v) { return v.v.ok; })
        .def_property_readonly("collision_free", [](const PyVerify& v) { return v.v.collisionFree; })
        .def_property_readonly("gap_free", [](const PyVerify& v) { return v.v.gapFree; })
        .def_property_readonly("starts_at_start", [](const PyVerify& v) { return v.v.startsAtStart; })
        .def_property_readonly("ends_at_goal", [](const PyVerify& v) { return v.v.endsAtGoal; })
        .def_property_readonly("max_joint_step", [](const PyVerify& v) { return v.v.maxJointStep; })
        .def_property_readonly("cancelled", [](const PyVerify& v) { return v.v.cancelled; })
        .def_property_readonly(
            "min_clearance", [](const PyVerify& v) { return v.v.minClearance.clearance; },
            "Smallest certified clearance over all rows and motions (scenario units).")
        .def_property_readonly(
            "first_collision",
            [](const PyVerify& v) -> pyb::object {
                if (!v.v.firstCollision) return pyb::none();
                return placeDict(*v.scenario, *v.v.firstCollision);
            },
            "Where the first collision is (row, tau, link, obstacle), or None.")
        .def_property_readonly("reason", [](const PyVerify& v) { return v.v.reason; })
        .def_property_readonly("report", &PyVerify::report,
                               "The JSON report of `hppm verify --report` as a dict.")
        .def("__bool__", [](const PyVerify& v) { return v.v.ok; })
        .def("__repr__", [](const PyVerify& v) {
            return std::string("<hppm.VerifyResult ") + (v.v.ok ? "ok" : "rejected: " + v.v.reason) + ">";
        });

    pyb::class_<PyPlan>(
        m, "PlanResult",
        "One plan() run. status is one of reached_goal, other_root, returned_below_zero,\n"
        "diverged, corrector_failed, max_steps, cancelled, unsafe; ok is status == 'reached_goal'\n"
        "(a verified path from start to goal).")
        .def_property_readonly("status", [](const PyPlan& p) { return statusName(p.r->status); })
        .def_property_readonly("reason", [](const PyPlan& p) { return p.r->reason; })
        .def_property_readonly("ok", [](const PyPlan& p) { return p.r->ok(); })
        .def_property_readonly(
            "spheres", [](const PyPlan& p) { return p.r->totals.steps; },
            "Accepted hyperspheres (all segments).")
        .def_property_readonly("rejected", [](const PyPlan& p) { return p.r->totals.rejected; })
        .def_property_readonly("guard_rejections",
                               [](const PyPlan& p) { return p.r->totals.guardRejections; })
        .def_property_readonly("corrector_iterations",
                               [](const PyPlan& p) { return p.r->totals.correctorIterations; })
        .def_property_readonly(
            "crossings", [](const PyPlan& p) { return p.r->crossings; },
            "lambda = 1 crossings (the goal's included).")
        .def_property_readonly("lambda_min_reached", [](const PyPlan& p) { return p.r->lambdaMinReached; })
        .def_property_readonly(
            "seconds", [](const PyPlan& p) { return p.r->seconds; },
            "Wall time of the run inside the core (validation, tracking, verification).")
        .def_property_readonly("track_seconds", [](const PyPlan& p) { return p.r->trackSeconds; })
        .def_property_readonly("verify_seconds", [](const PyPlan& p) { return p.r->verifySeconds; })
        .def_property_readonly("path", &PyPlan::pathArray,
                               "The path: an N x v float64 array of absolute link angles, start .. goal.")
        .def_property_readonly("lambdas", &PyPlan::lambdaArray, "The homotopy parameter of each row (N).")
        .def_property_readonly("segments", &PyPlan::segmentArray, "The segment index of each row (N, int32).")
        .def_property_readonly(
            "verify",
            [](const PyPlan& p) {
                PyVerify v;
                v.scenario = p.scenario;
                v.v = p.r->verify;
                return v;
            },
            "The exact verifier's verdict on this path.")
        .def_property_readonly(
            "report", [](const PyPlan& p) { return toPython(io::planReport(*p.scenario, *p.r)); },
            "The JSON report of `hppm plan --report` as a dict (same fields).")
        .def_property_readonly(
            "scenario", [](const PyPlan& p) { return *p.scenario; },
            "A copy of the scenario as it was planned.")
        .def("__bool__", [](const PyPlan& p) { return p.r->ok(); })
        .def("__repr__", &planRepr);

    pyb::class_<PyTune>(m, "TuneResult", "One tune() run (hppm tune).")
        .def_property_readonly("ok", [](const PyTune& t) { return t.t.ok; })
        .def_property_readonly(
            "status",
            [](const PyTune& t) { return t.t.ok ? "tuned" : (t.cancelled ? "cancelled" : "not_found"); },
            "'tuned', 'not_found' (the budget ran out) or 'cancelled'.")
        .def_property_readonly("reason", [](const PyTune& t) { return t.t.reason; })
        .def_property_readonly(
            "scenario",
            [](const PyTune& t) -> pyb::object {
                if (!t.tuned) return pyb::none();
                return pyb::cast(*t.tuned);
            },
            "The tuned scenario (None unless ok).")
        .def_property_readonly(
            "plan",
            [](const PyTune& t) -> pyb::object {
                if (!t.tuned) return pyb::none();
                PlanResult r = t.t.plan;
                return pyb::cast(makePlan(t.tuned, std::move(r)));
            },
            "The tuned scenario's verified plan (None unless ok).")
        .def_property_readonly(
            "log", [](const PyTune& t) { return t.t.log; }, "What was tried, one line each.")
        .def_property_readonly("vias_inserted", [](const PyTune& t) { return t.t.viasInserted; })
        .def_property_readonly("guide_found", [](const PyTune& t) { return t.t.guideFound; })
        .def_property_readonly("seconds", [](const PyTune& t) { return t.t.counts.seconds; })
        .def_property_readonly("planes_tried", [](const PyTune& t) { return t.t.counts.planesTried; })
        .def("__bool__", [](const PyTune& t) { return t.t.ok; })
        .def("__repr__", [](const PyTune& t) {
            return std::string("<hppm.TuneResult ") +
                   (t.t.ok ? "tuned" : (t.cancelled ? "cancelled" : "not_found")) + ": " + t.t.reason + ">";
        });

    pyb::class_<PyCSpace>(
        m, "CSpace",
        "A 2-D slice of C-space sampled on a grid: the homotopy plane (x = s, y = lambda) or a\n"
        "joint pair (x = w_i, y = w_j). Grids are ny x nx arrays, row k at y[k]; draw them with\n"
        "imshow(grid, origin='lower', extent=c.extent).")
        .def_property_readonly("x",
                               [](const PyCSpace& c) {
                                   const GridSpec& g = c.scene.grid.spec;
                                   pyb::array_t<double> a(g.nx);
                                   for (int k = 0; k < g.nx; ++k) a.mutable_data()[k] = g.x(k);
                                   return a;
                               })
        .def_property_readonly("y",
                               [](const PyCSpace& c) {
                                   const GridSpec& g = c.scene.grid.spec;
                                   pyb::array_t<double> a(g.ny);
                                   for (int k = 0; k < g.ny; ++k) a.mutable_data()[k] = g.y(k);
                                   return a;
                               })
        .def_property_readonly(
            "extent",
            [](const PyCSpace& c) {
                const GridSpec& g = c.scene.grid.spec;
                return pyb::make_tuple(g.x0, g.x1, g.y0, g.y1);
            },
            "(x0, x1, y0, y1), for Matplotlib's imshow.")
        .def_property_readonly(
            "mask",
            [](const PyCSpace& c) -> pyb::object {
                pyb::object a = grid(c.scene.grid.mask, c.scene.grid.spec);
                return a.is_none() ? a : a.attr("astype")("bool");
            },
            "True where the pose collides (the one collision rule, with the safety margin).")
        .def_property_readonly(
            "field", [](const PyCSpace& c) { return grid(c.scene.grid.logField, c.scene.grid.spec); },
            "log10 |W| of the singularity field (float32; -inf where W = 0).")
        .def_property_readonly(
            "g", [](const PyCSpace& c) { return grid(c.scene.grid.g, c.scene.grid.spec); },
            "g(s, lambda) (plane only, else None); the curve is g = 0.")
        .def_property_readonly(
            "zero_set", [](const PyCSpace& c) { return polylines(c.scene.zeroSet); },
            "g = 0 in free cells: a list of K x 2 arrays (plane only).")
        .def_property_readonly("zero_set_blocked",
                               [](const PyCSpace& c) { return polylines(c.scene.zeroSetBlocked); })
        .def_property_readonly(
            "path", [](const PyCSpace& c) { return polylines(c.scene.path); },
            "The tracked path in slice coordinates: a list of K x 2 arrays.")
        .def_property_readonly("start", [](const PyCSpace& c) { return point(c.scene.start); })
        .def_property_readonly("goal", [](const PyCSpace& c) { return point(c.scene.goal); })
        .def_property_readonly(
            "crossings",
            [](const PyCSpace& c) {
                std::vector<std::vector<Vec2>> one{c.scene.crossings};
                return c.scene.crossings.empty()
                           ? pyb::array_t<double>(std::vector<pyb::ssize_t>{0, 2})
                           : polylines(one).cast<pyb::list>()[0].cast<pyb::array_t<double>>();
            },
            "Where the path crosses lambda = 1 (plane): K x 2.")
        .def_property_readonly("is_plane", [](const PyCSpace& c) { return c.scene.request.plane; })
        .def_property_readonly("title", [](const PyCSpace& c) { return c.scene.title.toStdString(); })
        .def_property_readonly("note", [](const PyCSpace& c) { return c.scene.note.toStdString(); })
        .def_property_readonly("xlabel", [](const PyCSpace& c) { return c.scene.xLabel.toStdString(); })
        .def_property_readonly("ylabel", [](const PyCSpace& c) { return c.scene.yLabel.toStdString(); })
        .def("__repr__", [](const PyCSpace& c) {
            return "<hppm.CSpace " + c.scene.title.toStdString() + ": " +
                   std::to_string(c.scene.grid.spec.nx) + " x " + std::to_string(c.scene.grid.spec.ny) + ">";
        });

    m.def("builtins", &builtinNames, "Names of the built-in scenarios.");

    m.def(
        "plan",
        [](const Scenario& s, bool paper, std::optional<bool> adaptive, std::optional<std::string> tracker,
           std::optional<std::string> corrector, std::optional<bool> firstCrossing,
           std::optional<bool> stepGuard, std::optional<double> radius, std::optional<double> lambdaMin,
           std::optional<int> maxSteps, std::optional<double> timeLimit, TokenPtr cancel) {
            PlanArgs a;
            a.paper = paper;
            a.adaptive = adaptive;
            a.tracker = std::move(tracker);
            a.corrector = std::move(corrector);
            a.firstCrossing = firstCrossing;
            a.stepGuard = stepGuard;
            a.radius = radius;
            a.lambdaMin = lambdaMin;
            a.maxSteps = maxSteps;
            return runPlan(s, a, timeLimit, std::move(cancel));
        },
        "scenario"_a, pyb::kw_only(), "paper"_a = false, "adaptive"_a = pyb::none(),
        "tracker"_a = pyb::none(), "corrector"_a = pyb::none(), "first_crossing"_a = pyb::none(),
        "step_guard"_a = pyb::none(), "radius"_a = pyb::none(), "lambda_min"_a = pyb::none(),
        "max_steps"_a = pyb::none(), "time_limit"_a = pyb::none(), "cancel"_a = pyb::none(),
        "Plans a path by homotopy continuation and verifies it exactly (hppm plan). The options are\n"
        "`hppm plan`'s: paper=True is the paper's fixed radius (case1: 146 spheres); tracker 'plane' | "
        "'full';\n"
        "corrector 'broyden' | 'newton' (full tracker); radius; lambda_min; max_steps. time_limit (s) and\n"
        "cancel (a CancelToken) end the run with status 'cancelled'; so does Ctrl-C (then KeyboardInterrupt\n"
        "is raised). Runs without the GIL. Raises ScenarioError when the scenario cannot be planned.");

    m.def(
        "verify",
        [](const Scenario& s, const pyb::object& path, double maxStep, TokenPtr cancel) {
            return runVerify(s, path, maxStep, std::move(cancel));
        },
        "scenario"_a, "path"_a, pyb::kw_only(), "max_step"_a = 0.1, "cancel"_a = pyb::none(),
        "The exact verifier on any path (hppm verify): an N x v array of absolute link angles. A joint step\n"
        "above max_step (rad) is a gap. Runs without the GIL.");

    m.def(
        "tune",
        [](const Scenario& s, double budget, std::uint64_t seed, bool split, bool guide, bool keep,
           TokenPtr cancel, std::optional<pyb::function> progress) {
            return runTune(s, budget, seed, split, guide, keep, std::move(cancel), progress);
        },
        "scenario"_a, pyb::kw_only(), "budget_s"_a = 30.0, "seed"_a = 1, "split"_a = true, "guide"_a = true,
        "keep_working"_a = false, "cancel"_a = pyb::none(), "progress"_a = pyb::none(),
        "Searches aux rows, repulsion values and points per link until the plan verifies (hppm tune).\n"
        "split: insert via poses where no plane serves; guide: OMPL guide paths (when built with OMPL);\n"
        "keep_working: return the scenario's own settings when they already verify. progress(dict) is\n"
        "called now and then (stage, planes_tried, ..., seconds); an exception in it ends the tune and is\n"
        "raised. Runs without the GIL; cancel / Ctrl-C end it.");

    m.def(
        "cspace_plane",
        [](const Scenario& s, int segment, const pyb::object& size,
           std::optional<std::array<double, 4>> window, const pyb::object& planArg, int threads,
           TokenPtr cancel) {
            CSpaceRequest r;
            r.plane = true;
            r.segment = segment;
            return runCSpace(s, r, size, window, planArg, threads, std::move(cancel));
        },
        "scenario"_a, pyb::kw_only(), "segment"_a = 0, "size"_a = 256, "window"_a = pyb::none(),
        "plan"_a = true, "threads"_a = 2, "cancel"_a = pyb::none(),
        "The (s, lambda) plane that holds segment `segment`'s homotopy curve (hppm cspace --plane): mask,\n"
        "field, g, the zero set g = 0 and the tracked path. size: N or (nx, ny); window: (s0, s1, l0, l1)\n"
        "(default: around the path); plan: True (plan with the scenario's settings), a PlanResult, or None.");

    m.def(
        "cspace_joints",
        [](const Scenario& s, const pyb::object& i, const pyb::object& j, std::optional<Vec> at,
           const pyb::object& size, std::optional<std::array<double, 4>> window, const pyb::object& planArg,
           int threads, TokenPtr cancel) {
            CSpaceRequest r;
            r.plane = false;
            r.i = angleIndex(s, i, "i");
            r.j = angleIndex(s, j, "j");
            r.at = std::move(at);
            return runCSpace(s, r, size, window, planArg, threads, std::move(cancel));
        },
        "scenario"_a, "i"_a, "j"_a, pyb::kw_only(), "at"_a = pyb::none(), "size"_a = 256,
        "window"_a = pyb::none(), "plan"_a = true, "threads"_a = 2, "cancel"_a = pyb::none(),
        "Angles i and j (0-based indices or link names) over [-pi, pi]^2 (or window), every other angle "
        "held\n"
        "at `at` (default: the start) (hppm cspace --joints): mask, field and the path's projection.");
}
