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
#include <charconv>
#include <cmath>
#include <set>

#include "hppm/geometry/Validity.h"
#include "hppm/io/Builtins.h"
#include "hppm/io/Save.h"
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
    R::onlyKeys(arm, "arm", {"base", "links"});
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
    return Arm(base, ls);
}

// "start", "goal" and "via".
void parsePoses(const QJsonObject& root, Scenario& s) {
    using R = Reader;

    s.start = R::vector(R::required(root, "", "start"), "start", Limits::kMaxLinks);
    s.goal = R::vector(R::required(root, "", "goal"), "goal", Limits::kMaxLinks);
    if (root.contains(QLatin1String("via"))) {
        const QJsonArray via = R::array(root.value(QLatin1String("via")), "via");
        if (via.size() > Limits::kMaxVia)
            R::fail("via", "too many via poses (cap " + std::to_string(Limits::kMaxVia) + ")");
        for (qsizetype i = 0; i < via.size(); ++i)
            s.via.push_back(R::vector(via[i], R::at("via", i), Limits::kMaxLinks));
    }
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

// "planner" (points per link default to the paper's rule for these obstacles).
void parsePlanner(const QJsonObject& root, Scenario& s, qsizetype v) {
    using R = Reader;
    auto& pl = s.planner;
    pl.pointsPerLink = defaultPointsPerLink(s.arm, s.obstacles);
    if (root.contains(QLatin1String("planner"))) {
        const QJsonObject po = R::object(root.value(QLatin1String("planner")), "planner");
        R::onlyKeys(po, "planner",
                    {"aux", "points_per_link", "sphere_radius", "safety_margin", "max_steps", "corrector",
                     "tracker", "adaptive_radius", "step_guard", "first_crossing", "max_crossings",
                     "lambda_min", "limit_repulsion"});
        if (po.contains(QLatin1String("aux")))
            pl.aux = parseAux(po.value(QLatin1String("aux")), "planner.aux", v);
        if (po.contains(QLatin1String("points_per_link"))) {
            pl.pointsPerLink =
                parsePoints(po.value(QLatin1String("points_per_link")), "planner.points_per_link", v);
        }
        if (po.contains(QLatin1String("sphere_radius"))) {
            pl.sphereRadius = R::number(po.value(QLatin1String("sphere_radius")), "planner.sphere_radius");
        }
        if (po.contains(QLatin1String("safety_margin"))) {
            pl.safetyMargin = R::number(po.value(QLatin1String("safety_margin")), "planner.safety_margin");
        }
        if (po.contains(QLatin1String("max_steps"))) {
            pl.maxSteps =
                R::integer(po.value(QLatin1String("max_steps")), "planner.max_steps", 1, Limits::kMaxSteps);
        }
        if (po.contains(QLatin1String("max_crossings"))) {
            pl.maxCrossings =
                R::integer(po.value(QLatin1String("max_crossings")), "planner.max_crossings", 1, 1000);
        }
        if (po.contains(QLatin1String("corrector"))) {
            const std::string c = R::string(po.value(QLatin1String("corrector")), "planner.corrector");
            if (c == "broyden") {
                pl.corrector = Corrector::Broyden;
            } else if (c == "newton") {
                pl.corrector = Corrector::Newton;
            } else {
                R::fail("planner.corrector", "must be \"broyden\" or \"newton\", is \"" + c + "\"");
            }
        }
        if (po.contains(QLatin1String("tracker"))) {
            const std::string t = R::string(po.value(QLatin1String("tracker")), "planner.tracker");
            if (t == "plane") {
                pl.planeTracker = true;
            } else if (t == "full") {
                pl.planeTracker = false;
            } else {
                R::fail("planner.tracker", "must be \"plane\" or \"full\", is \"" + t + "\"");
            }
        }
        if (po.contains(QLatin1String("adaptive_radius"))) {
            pl.adaptiveRadius =
                R::boolean(po.value(QLatin1String("adaptive_radius")), "planner.adaptive_radius");
        }
        if (po.contains(QLatin1String("step_guard"))) {
            pl.stepGuard = R::boolean(po.value(QLatin1String("step_guard")), "planner.step_guard");
        }
        if (po.contains(QLatin1String("first_crossing"))) {
            pl.firstCrossing =
                R::boolean(po.value(QLatin1String("first_crossing")), "planner.first_crossing");
        }
        if (po.contains(QLatin1String("lambda_min"))) {
            pl.lambdaMin = R::number(po.value(QLatin1String("lambda_min")), "planner.lambda_min");
            if (const std::string bad = lambdaMinIssue(pl.lambdaMin); !bad.empty())
                R::fail("planner.lambda_min", bad);
        }
        if (po.contains(QLatin1String("limit_repulsion"))) {
            pl.limitRepulsion =
                R::number(po.value(QLatin1String("limit_repulsion")), "planner.limit_repulsion");
            if (std::abs(pl.limitRepulsion) > 1e6)
                R::fail("planner.limit_repulsion", "must be within [-1e6, 1e6]");
        }
    }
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

// ---- writer -------------------------------------------------------------------------------------------

void num(QByteArray& out, double d) {
    char buf[64];
    const auto r = std::to_chars(buf, buf + sizeof buf, d);
    out.append(buf, static_cast<qsizetype>(r.ptr - buf));
}

void str(QByteArray& out, const std::string& s) {
    // QJsonValue does the escaping; strip the array brackets it adds around a single string.
    const QByteArray j = QJsonDocument(QJsonArray{QString::fromStdString(s)}).toJson(QJsonDocument::Compact);
    out.append(j.mid(1, j.size() - 2));
}

void vec(QByteArray& out, const Vec& v) {
    out.append('[');
    for (Eigen::Index i = 0; i < v.size(); ++i) {
        if (i) out.append(", ");
        num(out, v[i]);
    }
    out.append(']');
}

// Rows of an aux matrix, one per line after `indent`.
void auxRows(QByteArray& out, const Mat& A, const char* indent) {
    out.append('[');
    for (Eigen::Index i = 0; i < A.rows(); ++i) {
        if (i) {
            out.append(',');
            out.append(indent);
        }
        vec(out, A.row(i).transpose());
    }
    out.append(']');
}

void pt(QByteArray& out, const Vec2& p) {
    out.append('[');
    num(out, p.x());
    out.append(", ");
    num(out, p.y());
    out.append(']');
}

void points(QByteArray& out, const std::vector<Vec2>& v) {
    out.append("[");
    for (size_t k = 0; k < v.size(); ++k) {
        if (k) out.append(", ");
        pt(out, v[k]);
    }
    out.append("]");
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
        const auto issue = checkCollisions ? validateScenario(s) : validateStructure(s);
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

namespace {

void writeArm(QByteArray& o, const Arm& arm) {
    o.append(",\n  \"arm\": {\n    \"base\": ");
    pt(o, arm.base());
    o.append(",\n    \"links\": [\n");
    for (int i = 0; i < arm.size(); ++i) {
        const auto& l = arm.link(i);
        o.append("      {\"name\": ");
        str(o, l.name);
        o.append(", \"length\": ");
        num(o, l.length);
        if (l.parent != i - 1) {
            o.append(", \"parent\": ");
            if (l.parent < 0) {
                o.append("null");
            } else {
                str(o, arm.link(l.parent).name);
            }
        }
        if (l.limits) {
            o.append(", \"limits\": [");
            num(o, l.limits->lo);
            o.append(", ");
            num(o, l.limits->hi);
            o.append("]");
        }
        o.append(i + 1 < arm.size() ? "},\n" : "}\n");
    }
}

void writePoses(QByteArray& o, const Scenario& s) {
    o.append("    ]\n  },\n  \"start\": ");
    vec(o, s.start);
    o.append(",\n  \"goal\": ");
    vec(o, s.goal);
    o.append(",\n  \"via\": [");
    for (size_t i = 0; i < s.via.size(); ++i) {
        o.append(i ? ",\n    " : "\n    ");
        vec(o, s.via[i]);
    }
    o.append(s.via.empty() ? "],\n" : "\n  ],\n");
}

void writeObstacles(QByteArray& o, const std::vector<Obstacle>& obstacles) {
    o.append("  \"obstacles\": [");
    for (size_t i = 0; i < obstacles.size(); ++i) {
        const auto& ob = obstacles[i];
        o.append(i ? ",\n    {\"name\": " : "\n    {\"name\": ");
        str(o, ob.name);
        o.append(", \"shape\": \"");
        o.append(shapeName(ob.shape));
        o.append("\"");
        switch (ob.shape) {
            case Shape::Circle:
                o.append(", \"center\": ");
                pt(o, ob.center);
                o.append(", \"radius\": ");
                num(o, ob.radius);
                break;
            case Shape::Superellipse:
                o.append(", \"center\": ");
                pt(o, ob.center);
                o.append(", \"semi_axes\": ");
                pt(o, ob.semiAxes);
                o.append(", \"exponent\": ");
                o.append(QByteArray::number(ob.exponent));
                if (ob.angle != 0) {  // files from before the angle existed are written as they were
                    o.append(", \"angle\": ");
                    num(o, ob.angle);
                }
                break;
            case Shape::Wall:
                o.append(", \"ends\": ");
                points(o, ob.vertices);
                o.append(", \"thickness\": ");
                num(o, ob.thickness);
                break;
            case Shape::Polygon:
                o.append(", \"vertices\": ");
                points(o, ob.vertices);
                break;
        }
        o.append(", \"repulsion\": ");
        num(o, ob.repulsion);
        o.append("}");
    }
    o.append(obstacles.empty() ? "],\n" : "\n  ],\n");
}

void writePlanner(QByteArray& o, const PlannerSettings& p) {
    o.append("  \"planner\": {\n");
    if (p.aux) {
        o.append("    \"aux\": ");
        auxRows(o, *p.aux, "\n            ");
        o.append(",\n");
    }
    o.append("    \"points_per_link\": [");
    for (size_t i = 0; i < p.pointsPerLink.size(); ++i) {
        if (i) o.append(", ");
        o.append(QByteArray::number(p.pointsPerLink[i]));
    }
    o.append("],\n    \"sphere_radius\": ");
    num(o, p.sphereRadius);
    o.append(",\n    \"safety_margin\": ");
    num(o, p.safetyMargin);
    o.append(",\n    \"max_steps\": ");
    o.append(QByteArray::number(p.maxSteps));
    o.append(",\n    \"max_crossings\": ");
    o.append(QByteArray::number(p.maxCrossings));
    o.append(",\n    \"corrector\": ");
    o.append(p.corrector == Corrector::Newton ? "\"newton\"" : "\"broyden\"");
    o.append(",\n    \"tracker\": ");
    o.append(p.planeTracker ? "\"plane\"" : "\"full\"");
    o.append(",\n    \"adaptive_radius\": ");
    o.append(p.adaptiveRadius ? "true" : "false");
    o.append(",\n    \"step_guard\": ");
    o.append(p.stepGuard ? "true" : "false");
    o.append(",\n    \"first_crossing\": ");
    o.append(p.firstCrossing ? "true" : "false");
    if (p.lambdaMin != PlannerSettings::kDefaultLambdaMin) {  // absent = the default: old files round-trip
        o.append(",\n    \"lambda_min\": ");
        num(o, p.lambdaMin);
    }
    if (p.limitRepulsion != PlannerSettings::kDefaultLimitRepulsion) {  // absent = the default
        o.append(",\n    \"limit_repulsion\": ");
        num(o, p.limitRepulsion);
    }
}

void writeSegments(QByteArray& o, const std::vector<SegmentSettings>& segments) {
    o.append("  \"segments\": [");
    for (size_t k = 0; k < segments.size(); ++k) {
        const SegmentSettings& g = segments[k];
        o.append(k ? ",\n    {" : "\n    {");
        const char* sep = "";
        if (g.aux) {
            o.append("\"aux\": ");
            auxRows(o, *g.aux, "\n             ");
            sep = ",\n     ";
        }
        if (!g.repulsion.empty()) {
            o.append(sep);
            o.append("\"repulsion\": ");
            vec(o, Eigen::Map<const Vec>(g.repulsion.data(), static_cast<Eigen::Index>(g.repulsion.size())));
            sep = ",\n     ";
        }
        if (!g.pointsPerLink.empty()) {
            o.append(sep);
            o.append("\"points_per_link\": [");
            for (size_t i = 0; i < g.pointsPerLink.size(); ++i) {
                if (i) o.append(", ");
                o.append(QByteArray::number(g.pointsPerLink[i]));
            }
            o.append("]");
        }
        o.append("}");
    }
    o.append("\n  ]\n");
}
}  // namespace

QByteArray toJson(const Scenario& s) {
    QByteArray o;
    // Version 1 unless some segment has its own settings, so that every v1 file round-trips byte for byte.
    const bool v2 = s.hasSegmentSettings();
    o.append(v2 ? "{\n  \"format\": \"hppm-scenario\",\n  \"version\": 2,\n  \"name\": "
                : "{\n  \"format\": \"hppm-scenario\",\n  \"version\": 1,\n  \"name\": ");
    str(o, s.name);
    if (!s.description.empty()) {
        o.append(",\n  \"description\": ");
        str(o, s.description);
    }
    writeArm(o, s.arm);
    writePoses(o, s);
    writeObstacles(o, s.obstacles);
    writePlanner(o, s.planner);
    o.append(v2 ? "\n  },\n" : "\n  }\n");
    if (v2) writeSegments(o, s.segments);
    o.append("}\n");
    return o;
}

QString backupPath(const QString& path) {
    return QString::fromStdString(backupPathOf(path.toStdString()));
}

std::string saveScenario(const Scenario& s, const QString& path) {
    SafeWriteOptions o;
    o.keepBackup = true;
    // The saved file must load again (structure and values; a start that collides may be saved).
    o.check = [&path](std::string_view back) -> std::string {
        const ScenarioLoad l = parseScenario(QByteArray(back.data(), static_cast<qsizetype>(back.size())),
                                             path.toStdString(), false);
        return l.ok() ? std::string() : l.error;
    };
    const WriteOutcome r = saveFile(toJson(s), path, o);
    if (!r.warning.empty()) qWarning("%s", r.warning.c_str());
    return r.message;
}

bool identical(const Scenario& a, const Scenario& b) {
    auto sameVec = [](const Vec& x, const Vec& y) {
        return x.size() == y.size() && (x.array() == y.array()).all();
    };
    if (a.name != b.name || a.description != b.description) return false;
    if (a.arm.size() != b.arm.size() || a.arm.base() != b.arm.base()) return false;
    for (int i = 0; i < a.arm.size(); ++i) {
        const auto &la = a.arm.link(i), &lb = b.arm.link(i);
        if (la.name != lb.name || la.length != lb.length || la.parent != lb.parent || la.limits != lb.limits)
            return false;
    }
    if (!sameVec(a.start, b.start) || !sameVec(a.goal, b.goal) || a.via.size() != b.via.size()) return false;
    for (size_t i = 0; i < a.via.size(); ++i) {
        if (!sameVec(a.via[i], b.via[i])) return false;
    }
    if (a.obstacles.size() != b.obstacles.size()) return false;
    for (size_t i = 0; i < a.obstacles.size(); ++i) {
        const auto &x = a.obstacles[i], &y = b.obstacles[i];
        if (x.name != y.name || x.shape != y.shape || x.center != y.center || x.repulsion != y.repulsion)
            return false;
        switch (x.shape) {
            case Shape::Circle:
                if (x.radius != y.radius) return false;
                break;
            case Shape::Superellipse:
                if (x.semiAxes != y.semiAxes || x.exponent != y.exponent || x.angle != y.angle) return false;
                break;
            case Shape::Wall:
                if (x.vertices != y.vertices || x.thickness != y.thickness) return false;
                break;
            case Shape::Polygon:
                if (x.vertices != y.vertices) return false;
                break;
        }
    }
    auto sameAux = [](const std::optional<Mat>& x, const std::optional<Mat>& y) {
        if (x.has_value() != y.has_value()) return false;
        return !x || (x->rows() == y->rows() && x->cols() == y->cols() && (x->array() == y->array()).all());
    };
    // Per-segment settings: a missing entry means the same as an empty one.
    const SegmentSettings none;
    for (size_t k = 0; k < std::max(a.segments.size(), b.segments.size()); ++k) {
        const SegmentSettings& x = k < a.segments.size() ? a.segments[k] : none;
        const SegmentSettings& y = k < b.segments.size() ? b.segments[k] : none;
        if (!sameAux(x.aux, y.aux) || x.pointsPerLink != y.pointsPerLink) return false;
        if (x.repulsion.size() != y.repulsion.size() ||
            !std::equal(x.repulsion.begin(), x.repulsion.end(), y.repulsion.begin())) {
            return false;
        }
    }
    const auto &p = a.planner, &q = b.planner;
    if (!sameAux(p.aux, q.aux)) return false;
    return p.pointsPerLink == q.pointsPerLink && p.sphereRadius == q.sphereRadius &&
           p.safetyMargin == q.safetyMargin && p.maxSteps == q.maxSteps && p.maxCrossings == q.maxCrossings &&
           p.corrector == q.corrector && p.planeTracker == q.planeTracker &&
           p.adaptiveRadius == q.adaptiveRadius && p.stepGuard == q.stepGuard &&
           p.firstCrossing == q.firstCrossing && p.lambdaMin == q.lambdaMin &&
           p.limitRepulsion == q.limitRepulsion;
}

}  // namespace hppm::io
