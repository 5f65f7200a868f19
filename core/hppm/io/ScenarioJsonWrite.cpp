// The writer of the hppm-scenario format (hppm/io/ScenarioJson.h), the safe save and exact equality; the
// reader is ScenarioJson.cpp.

#include <QJsonArray>
#include <QJsonDocument>
#include <algorithm>
#include <charconv>

#include "hppm/io/SafeWrite.h"
#include "hppm/io/Save.h"
#include "hppm/io/ScenarioJson.h"
#include "hppm/io/Shortest.h"
#include "hppm/model/Shape.h"

// A table of shape operations (hppm/model/Shape.h): a switch that misses a shape is an error, default or not.
#pragma GCC diagnostic error "-Wswitch-enum"

namespace hppm::io {

namespace {

void str(QByteArray& out, const std::string& s) {
    // QJsonValue does the escaping; strip the array brackets it adds around a single string.
    const QByteArray j = QJsonDocument(QJsonArray{QString::fromStdString(s)}).toJson(QJsonDocument::Compact);
    out.append(j.mid(1, j.size() - 2));
}

void vec(QByteArray& out, const Vec& v) {
    out.append('[');
    for (Eigen::Index i = 0; i < v.size(); ++i) {
        if (i) out.append(", ");
        appendShortest(out, v[i]);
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
    appendShortest(out, p.x());
    out.append(", ");
    appendShortest(out, p.y());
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

void writeArm(QByteArray& o, const Arm& arm) {
    o.append(",\n  \"arm\": {\n    \"base\": ");
    pt(o, arm.base());
    if (arm.selfCollision()) o.append(",\n    \"self_collision\": true");  // absent = off
    o.append(",\n    \"links\": [\n");
    for (int i = 0; i < arm.size(); ++i) {
        const auto& l = arm.link(i);
        o.append("      {\"name\": ");
        str(o, l.name);
        o.append(", \"length\": ");
        appendShortest(o, l.length);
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
            appendShortest(o, l.limits->lo);
            o.append(", ");
            appendShortest(o, l.limits->hi);
            o.append("]");
        }
        o.append(i + 1 < arm.size() ? "},\n" : "}\n");
    }
}

// Segment end k: its tip target as given ({"tip": [x, y], "heading": h, "link": name}), else the pose.
void poseOrTip(QByteArray& o, const Scenario& s, size_t k, const Vec& pose) {
    const TipTarget* t = s.tipTarget(k);
    if (t == nullptr) {
        vec(o, pose);
        return;
    }
    o.append("{\"tip\": ");
    pt(o, t->tip);
    if (t->heading) {
        o.append(", \"heading\": ");
        appendShortest(o, *t->heading);
    }
    if (t->link) {
        o.append(", \"link\": ");
        str(o, s.arm.link(*t->link).name);
    }
    o.append("}");
}

void writePoses(QByteArray& o, const Scenario& s) {
    o.append("    ]\n  },\n  \"start\": ");
    vec(o, s.start);
    o.append(",\n  \"goal\": ");
    poseOrTip(o, s, s.via.size(), s.goal);
    o.append(",\n  \"via\": [");
    for (size_t i = 0; i < s.via.size(); ++i) {
        o.append(i ? ",\n    " : "\n    ");
        poseOrTip(o, s, i, s.via[i]);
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
                appendShortest(o, ob.radius);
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
                    appendShortest(o, ob.angle);
                }
                break;
            case Shape::Wall:
                o.append(", \"ends\": ");
                points(o, ob.vertices);
                o.append(", \"thickness\": ");
                appendShortest(o, ob.thickness);
                break;
            case Shape::Polygon:
                o.append(", \"vertices\": ");
                points(o, ob.vertices);
                break;
        }
        o.append(", \"repulsion\": ");
        appendShortest(o, ob.repulsion);
        o.append("}");
    }
    o.append(obstacles.empty() ? "],\n" : "\n  ],\n");
}

// ",\n    "key": value" of one planner setting.
void writeKey(QByteArray& o, const char* key) {
    o.append(",\n    \"");
    o.append(key);
    o.append("\": ");
}
void writeSetting(QByteArray& o, const char* key, double x) {
    writeKey(o, key);
    appendShortest(o, x);
}
void writeSetting(QByteArray& o, const char* key, int x) {
    writeKey(o, key);
    o.append(QByteArray::number(x));
}
void writeSetting(QByteArray& o, const char* key, bool x) {
    writeKey(o, key);
    o.append(x ? "true" : "false");
}
// The full tracker with its corrector first (the files' order before the one setting); the plane tracker
// without one (it would mean nothing).
void writeSetting(QByteArray& o, const char* key, Tracking t) {
    if (t != Tracking::Plane) {
        writeKey(o, "corrector");
        o.append(t == Tracking::FullNewton ? "\"newton\"" : "\"broyden\"");
    }
    writeKey(o, key);
    o.append(t == Tracking::Plane ? "\"plane\"" : "\"full\"");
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
    o.append("]");
    forEachFileSetting([&](const auto& row) {
        const auto& x = p.*row.member;
        if (row.write == setting::Write::UnlessDefault && x == row.def) return;  // old files round-trip
        writeSetting(o, row.key, x);
    });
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
    if (a.arm.size() != b.arm.size() || a.arm.base() != b.arm.base() ||
        a.arm.selfCollision() != b.arm.selfCollision())
        return false;
    for (int i = 0; i < a.arm.size(); ++i) {
        const auto &la = a.arm.link(i), &lb = b.arm.link(i);
        if (la.name != lb.name || la.length != lb.length || la.parent != lb.parent || la.limits != lb.limits)
            return false;
    }
    if (!sameVec(a.start, b.start) || !sameVec(a.goal, b.goal) || a.via.size() != b.via.size()) return false;
    for (size_t i = 0; i <= a.via.size(); ++i) {
        if (i < a.via.size() && !sameVec(a.via[i], b.via[i])) return false;
        const TipTarget *x = a.tipTarget(i), *y = b.tipTarget(i);
        if ((x == nullptr) != (y == nullptr) || (x && !(*x == *y))) return false;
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
    bool same = sameAux(p.aux, q.aux) && p.pointsPerLink == q.pointsPerLink;
    forEachFileSetting([&](const auto& row) { same = same && p.*row.member == q.*row.member; });
    return same;
}

}  // namespace hppm::io
