// The reader of the hppm-scenario format (hppm/io/ScenarioJson.h): typed accessors that name the JSON path
// of a bad value, then validation. The writer, the save and identical() are ScenarioJsonWrite.cpp.

#include "hppm/io/ScenarioJson.h"

// A table of shape operations (hppm/model/Shape.h): a switch that misses a shape is an error, default or not.
#pragma GCC diagnostic error "-Wswitch-enum"

#include <QFile>
#include <QFileInfo>
#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <QtGlobal>
#include <algorithm>
#include <cmath>

#include "hppm/geometry/TipGoal.h"
#include "hppm/geometry/Validity.h"
#include "hppm/io/Builtins.h"
#include "hppm/method/Planner.h"
#include "hppm/model/Shape.h"

namespace hppm::io {

namespace {

constexpr qint64 kMaxFileBytes = 16 * 1024 * 1024;

struct ParseError {
    std::string path;
    std::string message;
};

// Typed accessors that throw ParseError with the JSON path of the offending value.
class Reader {
public:
    static std::string key(const std::string& base, const QString& k) {
        return base.empty() ? k.toStdString() : base + "." + k.toStdString();
    }
    static std::string at(const std::string& base, qsizetype i) {
        return base + "[" + std::to_string(i) + "]";
    }

    [[noreturn]] static void fail(const std::string& path, const std::string& msg) {
        throw ParseError{path, msg};
    }

    static QJsonObject object(const QJsonValue& v, const std::string& path) {
        if (!v.isObject()) fail(path, "must be an object");
        return v.toObject();
    }
    static QJsonArray array(const QJsonValue& v, const std::string& path) {
        if (!v.isArray()) fail(path, "must be an array");
        return v.toArray();
    }
    static double number(const QJsonValue& v, const std::string& path) {
        if (!v.isDouble()) fail(path, "must be a number");
        const double d = v.toDouble();
        if (!std::isfinite(d)) fail(path, "must be finite");
        return d;
    }
    static int integer(const QJsonValue& v, const std::string& path, int lo, int hi) {
        const double d = number(v, path);
        if (d != std::floor(d)) fail(path, "must be an integer");
        if (d < lo || d > hi)
            fail(path, "must be between " + std::to_string(lo) + " and " + std::to_string(hi));
        return static_cast<int>(d);
    }
    static std::string string(const QJsonValue& v, const std::string& path) {
        if (!v.isString()) fail(path, "must be a string");
        return v.toString().toStdString();
    }
    static bool boolean(const QJsonValue& v, const std::string& path) {
        if (!v.isBool()) fail(path, "must be true or false");
        return v.toBool();
    }
    static Vec2 point(const QJsonValue& v, const std::string& path) {
        const QJsonArray a = array(v, path);
        if (a.size() != 2) fail(path, "must be [x, y]");
        return Vec2(number(a[0], at(path, 0)), number(a[1], at(path, 1)));
    }
    static Vec vector(const QJsonValue& v, const std::string& path, qsizetype maxSize) {
        const QJsonArray a = array(v, path);
        if (a.size() > maxSize) fail(path, "is too long (cap " + std::to_string(maxSize) + ")");
        Vec out(a.size());
        for (qsizetype i = 0; i < a.size(); ++i) out[i] = number(a[i], at(path, i));
        return out;
    }
    static void onlyKeys(const QJsonObject& o, const std::string& path,
                         std::initializer_list<const char*> allowed) {
        onlyKeys(o, path, std::vector<const char*>(allowed));
    }
    static void onlyKeys(const QJsonObject& o, const std::string& path,
                         const std::vector<const char*>& allowed) {
        for (auto it = o.begin(); it != o.end(); ++it) {
            const QString k = it.key();
            if (k.startsWith(QLatin1String("x-"))) continue;
            bool known = false;
            for (const char* a : allowed) known = known || k == QLatin1String(a);
            if (!known) fail(key(path, k), "unknown key (free annotations must start with 'x-')");
        }
    }
    static QJsonValue required(const QJsonObject& o, const std::string& path, const char* k) {
        if (!o.contains(QLatin1String(k))) fail(key(path, QString::fromLatin1(k)), "is missing");
        return o.value(QLatin1String(k));
    }
};

// v rows of v numbers (planner.aux, segments[k].aux).
Mat parseAux(const QJsonValue& value, const std::string& path, qsizetype v) {
    using R = Reader;
    const QJsonArray rows = R::array(value, path);
    if (rows.size() != v) {
        R::fail(path, "must have " + std::to_string(v) + " rows (one per link), has " +
                          std::to_string(rows.size()));
    }
    Mat A(v, v);
    for (qsizetype i = 0; i < v; ++i) {
        const Vec row = R::vector(rows[i], R::at(path, i), Limits::kMaxLinks);
        if (row.size() != v) {
            R::fail(R::at(path, i),
                    "must have " + std::to_string(v) + " coefficients, has " + std::to_string(row.size()));
        }
        A.row(i) = row.transpose();
    }
    return A;
}

// An integer (the same count for every link) or one integer per link (planner.points_per_link, segments).
std::vector<int> parsePoints(const QJsonValue& pv, const std::string& path, qsizetype v) {
    using R = Reader;
    std::vector<int> out;
    if (pv.isArray()) {
        const QJsonArray a = pv.toArray();
        if (a.size() != v) R::fail(path, "must give one count per link (" + std::to_string(v) + ")");
        for (qsizetype i = 0; i < a.size(); ++i)
            out.push_back(R::integer(a[i], R::at(path, i), 1, Limits::kMaxPointsPerLink));
    } else {
        out.assign(static_cast<size_t>(v), R::integer(pv, path, 1, Limits::kMaxPointsPerLink));
    }
    return out;
}

// Version 2: one object per segment with optional aux, repulsion (one per obstacle) and points_per_link.
std::vector<SegmentSettings> parseSegments(const QJsonValue& value, qsizetype v, size_t nvia, size_t nobs) {
    using R = Reader;
    const QJsonArray a = R::array(value, "segments");
    const size_t nseg = nvia + 1;
    if (static_cast<size_t>(a.size()) != nseg) {
        R::fail("segments", "must have " + std::to_string(nseg) +
                                " entries (one per segment: via poses + 1), has " + std::to_string(a.size()));
    }
    std::vector<SegmentSettings> out;
    for (qsizetype k = 0; k < a.size(); ++k) {
        const std::string p = R::at("segments", k);
        const QJsonObject so = R::object(a[k], p);
        R::onlyKeys(so, p, {"aux", "repulsion", "points_per_link"});
        SegmentSettings g;
        if (so.contains(QLatin1String("aux")))
            g.aux = parseAux(so.value(QLatin1String("aux")), p + ".aux", v);
        if (so.contains(QLatin1String("repulsion"))) {
            const Vec r = R::vector(so.value(QLatin1String("repulsion")), p + ".repulsion",
                                    static_cast<qsizetype>(Limits::kMaxObstacles));
            if (static_cast<size_t>(r.size()) != nobs) {
                R::fail(p + ".repulsion", "must give one value per obstacle (" + std::to_string(nobs) +
                                              "), has " + std::to_string(r.size()));
            }
            g.repulsion.assign(r.data(), r.data() + r.size());
        }
        if (so.contains(QLatin1String("points_per_link"))) {
            g.pointsPerLink =
                parsePoints(so.value(QLatin1String("points_per_link")), p + ".points_per_link", v);
        }
        out.push_back(std::move(g));
    }
    // Entries that override nothing mean the same as no entries: keep one representation, so that
    // toJson(parse(x)) is stable.
    bool any = false;
    for (const auto& g : out) any = any || !g.empty();
    if (!any) out.clear();
    return out;
}

// "arm": the links, their parents (by name; checked for cycles) and the base.
Arm parseArm(const QJsonObject& root) {
    using R = Reader;
    const QJsonObject arm = R::object(R::required(root, "", "arm"), "arm");
    R::onlyKeys(arm, "arm", {"base", "links", "self_collision"});
    const Vec2 base = arm.contains(QLatin1String("base"))
                          ? R::point(arm.value(QLatin1String("base")), "arm.base")
                          : Vec2::Zero();
    const QJsonArray links = R::array(R::required(arm, "arm", "links"), "arm.links");
    if (links.isEmpty()) R::fail("arm.links", "the arm has no links");
    if (links.size() > Limits::kMaxLinks) {
        R::fail("arm.links", "too many links (" + std::to_string(links.size()) + "; the cap is " +
                                 std::to_string(Limits::kMaxLinks) + ")");
    }
    std::vector<Link> ls;
    std::vector<std::pair<std::string, QJsonValue>> parents;  // resolved once all names are known
    for (qsizetype i = 0; i < links.size(); ++i) {
        const std::string p = R::at("arm.links", i);
        const QJsonObject lo = R::object(links[i], p);
        R::onlyKeys(lo, p, {"name", "length", "parent", "limits"});
        Link l;
        l.name = lo.contains(QLatin1String("name")) ? R::string(lo.value(QLatin1String("name")), p + ".name")
                                                    : std::string(1, 'L').append(std::to_string(i + 1));
        if (l.name.empty()) R::fail(p + ".name", "must not be empty");
        l.length = R::number(R::required(lo, p, "length"), p + ".length");
        if (l.length <= 0) R::fail(p + ".length", "must be > 0");
        l.parent = static_cast<int>(i) - 1;
        if (lo.contains(QLatin1String("limits"))) {
            const QJsonArray r = R::array(lo.value(QLatin1String("limits")), p + ".limits");
            if (r.size() != 2) R::fail(p + ".limits", "must be [lo, hi] (radians)");
            l.limits = JointRange{R::number(r[0], R::at(p + ".limits", 0)),
                                  R::number(r[1], R::at(p + ".limits", 1))};
        }
        ls.push_back(l);
        parents.emplace_back(p + ".parent", lo.contains(QLatin1String("parent"))
                                                ? lo.value(QLatin1String("parent"))
                                                : QJsonValue(QJsonValue::Undefined));
    }
    for (size_t i = 0; i < ls.size(); ++i) {
        const auto& [p, pv] = parents[i];
        if (pv.isUndefined()) continue;
        if (pv.isNull()) {
            ls[i].parent = -1;
            continue;
        }
        const std::string name = R::string(pv, p);
        int found = -1;
        for (size_t j = 0; j < ls.size(); ++j) {
            if (ls[j].name == name) found = static_cast<int>(j);
        }
        if (found < 0) R::fail(p, "no link is named '" + name + "'");
        if (found == static_cast<int>(i)) R::fail(p, "a link cannot be its own parent");
        ls[i].parent = found;
    }
    // Cycle check before building the arm (the Arm constructor assumes a forest).
    for (size_t i = 0; i < ls.size(); ++i) {
        int q = ls[i].parent;
        size_t n = 0;
        while (q >= 0 && n <= ls.size()) {
            q = ls[static_cast<size_t>(q)].parent;
            ++n;
        }
        if (q >= 0) R::fail(parents[i].first, "the parent links form a cycle");
    }
    const bool self = arm.contains(QLatin1String("self_collision")) &&
                      R::boolean(arm.value(QLatin1String("self_collision")), "arm.self_collision");
    return Arm(base, ls, self);
}

// A goal or via given as a tip target: {"tip": [x, y], "heading": RAD, "link": NAME} (link by name).
TipTarget parseTip(const QJsonObject& o, const std::string& p, const Arm& arm) {
    using R = Reader;
    R::onlyKeys(o, p, {"tip", "heading", "link"});
    TipTarget t;
    t.tip = R::point(R::required(o, p, "tip"), p + ".tip");
    if (o.contains(QLatin1String("heading")))
        t.heading = R::number(o.value(QLatin1String("heading")), p + ".heading");
    if (o.contains(QLatin1String("link"))) {
        const std::string name = R::string(o.value(QLatin1String("link")), p + ".link");
        for (int i = 0; i < arm.size() && !t.link; ++i) {
            if (arm.link(i).name == name) t.link = i;
        }
        if (!t.link) R::fail(p + ".link", "no link is named '" + name + "'");
    }
    return t;
}

// "start", "goal" and "via"; a tip target's pose is the start's until resolveTipTargets chooses it.
void parsePoses(const QJsonObject& root, Scenario& s) {
    using R = Reader;

    s.start = R::vector(R::required(root, "", "start"), "start", Limits::kMaxLinks);
    std::vector<std::optional<TipTarget>> tips;
    auto pose = [&](const QJsonValue& v, const std::string& p) {
        tips.emplace_back();
        if (!v.isObject()) return R::vector(v, p, Limits::kMaxLinks);
        tips.back() = parseTip(v.toObject(), p, s.arm);
        return Vec(s.start);
    };
    s.goal = pose(R::required(root, "", "goal"), "goal");
    if (root.contains(QLatin1String("via"))) {
        const QJsonArray via = R::array(root.value(QLatin1String("via")), "via");
        if (via.size() > Limits::kMaxVia)
            R::fail("via", "too many via poses (cap " + std::to_string(Limits::kMaxVia) + ")");
        for (qsizetype i = 0; i < via.size(); ++i) s.via.push_back(pose(via[i], R::at("via", i)));
    }
    std::rotate(tips.begin(), tips.begin() + 1, tips.end());  // via..., goal
    if (std::any_of(tips.begin(), tips.end(), [](const auto& t) { return t.has_value(); })) s.tips = tips;
}

// The file format's part of the table of shapes: the keys each shape reads (the others must be absent).
// Geometry beyond types (convex, zero length, ...) is checked by validateStructure (hppm/model/Shape.h).
void parseShape(const QJsonObject& oo, const std::string& p, Obstacle& o) {
    using R = Reader;
    struct Key {
        const char* key;
        const char* owners;  // for the message
        std::initializer_list<Shape> shapes;
    };
    static const Key keys[] = {
        {"center", "circles and superellipses", {Shape::Circle, Shape::Superellipse}},
        {"radius", "circles", {Shape::Circle}},
        {"semi_axes", "superellipses", {Shape::Superellipse}},
        {"paper_alpha_beta", "superellipses", {Shape::Superellipse}},
        {"exponent", "superellipses", {Shape::Superellipse}},
        {"angle", "superellipses", {Shape::Superellipse}},
        {"ends", "walls", {Shape::Wall}},
        {"thickness", "walls", {Shape::Wall}},
        {"vertices", "polygons", {Shape::Polygon}},
    };
    for (const Key& k : keys) {
        if (!oo.contains(QLatin1String(k.key))) continue;
        if (std::find(k.shapes.begin(), k.shapes.end(), o.shape) == k.shapes.end())
            R::fail(R::key(p, QString::fromLatin1(k.key)), std::string("applies to ") + k.owners + " only");
    }
    auto points = [&](const char* key, qsizetype cap) {
        const std::string f = R::key(p, QString::fromLatin1(key));
        const QJsonArray a = R::array(R::required(oo, p, key), f);
        if (a.size() > cap) R::fail(f, "too many points (cap " + std::to_string(cap) + ")");
        std::vector<Vec2> v;
        for (qsizetype k = 0; k < a.size(); ++k) v.push_back(R::point(a[k], R::at(f, k)));
        return v;
    };
    switch (o.shape) {
        case Shape::Circle:
            o.center = R::point(R::required(oo, p, "center"), p + ".center");
            o.radius = R::number(R::required(oo, p, "radius"), p + ".radius");
            if (o.radius <= 0) R::fail(p + ".radius", "must be > 0");
            return;
        case Shape::Superellipse: {
            o.center = R::point(R::required(oo, p, "center"), p + ".center");
            o.exponent =
                oo.contains(QLatin1String("exponent"))
                    ? R::integer(oo.value(QLatin1String("exponent")), p + ".exponent", -1000000, 1000000)
                    : 4;
            if (o.exponent < 2 || o.exponent % 2 != 0) {
                R::fail(p + ".exponent", "must be an even integer >= 2, is " + std::to_string(o.exponent));
            }
            const bool hasAxes = oo.contains(QLatin1String("semi_axes"));
            const bool hasAB = oo.contains(QLatin1String("paper_alpha_beta"));
            if (hasAxes == hasAB)
                R::fail(p + ".semi_axes", "give exactly one of semi_axes or paper_alpha_beta");
            if (hasAxes) {
                o.semiAxes = R::point(oo.value(QLatin1String("semi_axes")), p + ".semi_axes");
                if (o.semiAxes.minCoeff() <= 0) R::fail(p + ".semi_axes", "both semi-axes must be > 0");
            } else {
                const Vec2 ab =
                    R::point(oo.value(QLatin1String("paper_alpha_beta")), p + ".paper_alpha_beta");
                if (ab.minCoeff() <= 0) R::fail(p + ".paper_alpha_beta", "alpha and beta must be > 0");
                // The paper's tables read R = dx^e / alpha + dy^e / beta - 1: semi-axes alpha^(1/e),
                // beta^(1/e).
                o.semiAxes = Vec2(std::pow(ab.x(), 1.0 / o.exponent), std::pow(ab.y(), 1.0 / o.exponent));
            }
            if (oo.contains(QLatin1String("angle")))
                o.angle = R::number(oo.value(QLatin1String("angle")), p + ".angle");
            return;
        }
        case Shape::Wall:
            o.vertices = points("ends", 2);
            if (o.vertices.size() != 2) R::fail(p + ".ends", "must be two points [[x0, y0], [x1, y1]]");
            if (oo.contains(QLatin1String("thickness")))
                o.thickness = R::number(oo.value(QLatin1String("thickness")), p + ".thickness");
            return;
        case Shape::Polygon:
            o.vertices = points("vertices", Limits::kMaxPolygonVertices);
            return;
    }
}

// "obstacles".
std::vector<Obstacle> parseObstacles(const QJsonObject& root) {
    using R = Reader;
    std::vector<Obstacle> out;
    if (root.contains(QLatin1String("obstacles"))) {
        const QJsonArray obs = R::array(root.value(QLatin1String("obstacles")), "obstacles");
        if (obs.size() > Limits::kMaxObstacles) {
            R::fail("obstacles", "too many obstacles (cap " + std::to_string(Limits::kMaxObstacles) + ")");
        }
        for (qsizetype i = 0; i < obs.size(); ++i) {
            const std::string p = R::at("obstacles", i);
            const QJsonObject oo = R::object(obs[i], p);
            R::onlyKeys(oo, p,
                        {"name", "shape", "center", "radius", "semi_axes", "paper_alpha_beta", "exponent",
                         "angle", "ends", "thickness", "vertices", "repulsion"});
            Obstacle o;
            o.name = oo.contains(QLatin1String("name"))
                         ? R::string(oo.value(QLatin1String("name")), p + ".name")
                         // (QString: GCC 12 -O3 sees a false -Wrestrict in "O" + std::string here.)
                         : QStringLiteral("O%1").arg(i + 1).toStdString();
            const std::string shape = R::string(R::required(oo, p, "shape"), p + ".shape");
            const std::optional<Shape> known = shapeFromName(shape);
            if (!known) {
                R::fail(p + ".shape", "must be \"circle\", \"superellipse\", \"wall\" or \"polygon\", is \"" +
                                          shape + "\"");
            }
            o.shape = *known;
            o.repulsion = R::number(R::required(oo, p, "repulsion"), p + ".repulsion");
            parseShape(oo, p, o);
            out.push_back(o);
        }
    }

    return out;
}

// One value of a planner setting (the table's rows, hppm/model/PlannerSettings.h). The reader checks the
// type; the range is validate()'s, which validateStructure calls on what was read. An integer is checked
// against its range here too, before it is cast (the same rule and the same message).
void readSetting(const QJsonValue& value, const std::string& path, double& out,
                 const setting::Range<double>&) {
    out = Reader::number(value, path);
}
void readSetting(const QJsonValue& value, const std::string& path, int& out, const setting::Range<int>& r) {
    const double d = Reader::number(value, path);
    if (d != std::floor(d)) Reader::fail(path, "must be an integer");
    if (auto issue = checkRange(path, d, r)) Reader::fail(path, issue->message);
    out = static_cast<int>(d);
}
void readSetting(const QJsonValue& value, const std::string& path, bool& out, setting::Any) {
    out = Reader::boolean(value, path);
}

// "tracker" ("plane" or "full"; absent = plane) and "corrector" ("broyden" or "newton"; absent = broyden)
// are one Tracking. The corrector is checked whenever it is there but means something only with "full":
// files written before the one setting carry it with the plane tracker too, and still load.
Tracking readTracking(const QJsonObject& po) {
    using R = Reader;
    bool newton = false;
    if (po.contains(QLatin1String("corrector"))) {
        const std::string c = R::string(po.value(QLatin1String("corrector")), "planner.corrector");
        if (c != "broyden" && c != "newton")
            R::fail("planner.corrector", "must be \"broyden\" or \"newton\", is \"" + c + "\"");
        newton = c == "newton";
    }
    if (!po.contains(QLatin1String("tracker"))) return Tracking::Plane;
    const std::string t = R::string(po.value(QLatin1String("tracker")), "planner.tracker");
    if (t == "plane") return Tracking::Plane;
    if (t != "full") R::fail("planner.tracker", "must be \"plane\" or \"full\", is \"" + t + "\"");
    return newton ? Tracking::FullNewton : Tracking::FullBroyden;
}

// The keys of "planner": the per-link values, the table's file settings and the full tracker's corrector.
const std::vector<const char*>& plannerKeys() {
    static const std::vector<const char*> keys = [] {
        std::vector<const char*> k{"aux", "points_per_link", "corrector"};
        forEachFileSetting([&](const auto& row) { k.push_back(row.key); });
        return k;
    }();
    return keys;
}

// "planner" (points per link default to the paper's rule for these obstacles).
void parsePlanner(const QJsonObject& root, Scenario& s, qsizetype v) {
    using R = Reader;
    auto& pl = s.planner;
    pl.pointsPerLink = defaultPointsPerLink(s.arm, s.obstacles);
    if (!root.contains(QLatin1String("planner"))) return;
    const QJsonObject po = R::object(root.value(QLatin1String("planner")), "planner");
    R::onlyKeys(po, "planner", plannerKeys());
    if (po.contains(QLatin1String("aux")))
        pl.aux = parseAux(po.value(QLatin1String("aux")), "planner.aux", v);
    if (po.contains(QLatin1String("points_per_link"))) {
        pl.pointsPerLink =
            parsePoints(po.value(QLatin1String("points_per_link")), "planner.points_per_link", v);
    }
    forEachFileSetting([&](const auto& row) {
        using T = typename std::decay_t<decltype(row)>::Type;
        if constexpr (std::is_same_v<T, Tracking>) {
            pl.*row.member = readTracking(po);
        } else if (po.contains(QLatin1String(row.key))) {
            readSetting(po.value(QLatin1String(row.key)), "planner." + std::string(row.key), pl.*row.member,
                        row.rule);
        }
    });
}

Scenario parseObject(const QJsonObject& root) {
    using R = Reader;
    R::onlyKeys(root, "",
                {"format", "version", "name", "description", "arm", "start", "goal", "via", "obstacles",
                 "planner", "segments"});
    if (R::string(R::required(root, "", "format"), "format") != "hppm-scenario") {
        R::fail("format", "must be \"hppm-scenario\"");
    }
    const int version = R::integer(R::required(root, "", "version"), "version", 0, 1000000);
    if (version != 1 && version != 2)
        R::fail("version", "unsupported version " + std::to_string(version) + " (this build reads 1 and 2)");
    if (version == 1 && root.contains(QLatin1String("segments")))
        R::fail("segments", "per-segment settings need \"version\": 2");

    Scenario s;
    if (root.contains(QLatin1String("name"))) s.name = R::string(root.value(QLatin1String("name")), "name");
    if (root.contains(QLatin1String("description"))) {
        s.description = R::string(root.value(QLatin1String("description")), "description");
    }

    s.arm = parseArm(root);
    const qsizetype v = s.arm.size();
    parsePoses(root, s);
    s.obstacles = parseObstacles(root);
    parsePlanner(root, s, v);
    if (root.contains(QLatin1String("segments"))) {
        s.segments =
            parseSegments(root.value(QLatin1String("segments")), v, s.via.size(), s.obstacles.size());
    }
    return s;
}

}  // namespace

ScenarioLoad parseScenario(const QByteArray& json, const std::string& source, bool checkCollisions) {
    ScenarioLoad r;
    const std::string prefix = source.empty() ? std::string() : source + ": ";
    if (json.size() > kMaxFileBytes) {
        r.error = prefix + "the file is larger than 16 MiB";
        return r;
    }
    QJsonParseError pe{};
    const QJsonDocument doc = QJsonDocument::fromJson(json, &pe);
    if (pe.error != QJsonParseError::NoError) {
        // Report line and column: offsets are bytes.
        int line = 1, col = 1;
        for (int i = 0; i < pe.offset && i < json.size(); ++i) {
            if (json[i] == '\n') {
                ++line;
                col = 1;
            } else {
                ++col;
            }
        }
        r.error = prefix + "malformed JSON at line " + std::to_string(line) + ", column " +
                  std::to_string(col) + ": " + pe.errorString().toStdString();
        return r;
    }
    if (!doc.isObject()) {
        r.error = prefix + "the document must be a JSON object";
        return r;
    }
    try {
        Scenario s = parseObject(doc.object());
        auto issue = validateStructure(s);
        // Tip targets get their poses (an editor keeps the pose to draw when none is valid).
        if (auto tip = issue ? std::nullopt : resolveTipTargets(s); tip && checkCollisions) issue = tip;
        if (!issue && checkCollisions) issue = validatePoses(s, Validity::forScenario(s));
        if (issue) {
            r.error = prefix + issue->text();
            return r;
        }
        r.scenario = std::move(s);
    } catch (const ParseError& e) {
        r.error = prefix + (e.path.empty() ? e.message : e.path + ": " + e.message);
    }
    return r;
}

ScenarioLoad loadScenario(const QString& pathOrName, bool checkCollisions) {
    QFileInfo fi(pathOrName);
    if (!fi.exists()) {
        if (auto data = builtinScenarioJson(pathOrName)) {
            return parseScenario(*data, "builtin:" + pathOrName.toStdString(), checkCollisions);
        }
        ScenarioLoad r;
        r.error = pathOrName.toStdString() +
                  ": no such file, and no built-in scenario of that name (see `hppm list`)";
        return r;
    }
    QFile f(pathOrName);
    if (fi.size() > kMaxFileBytes) {
        ScenarioLoad r;
        r.error = pathOrName.toStdString() + ": the file is larger than 16 MiB";
        return r;
    }
    if (!f.open(QIODevice::ReadOnly)) {
        ScenarioLoad r;
        r.error = pathOrName.toStdString() + ": cannot open: " + f.errorString().toStdString();
        return r;
    }
    return parseScenario(f.readAll(), pathOrName.toStdString(), checkCollisions);
}

}  // namespace hppm::io
