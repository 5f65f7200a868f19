#include "hppm/io/ProfileJson.h"

#include <QFile>
#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <QSet>
#include <cmath>

namespace hppm::robot {

namespace {

struct ParseError {
    std::string field, message;
};

class Reader {
public:
    explicit Reader(std::string prefix) : m_prefix(std::move(prefix)) {}
    std::string path(const QString& key) const { return m_prefix + key.toStdString(); }

    void allowOnly(const QJsonObject& o, std::initializer_list<const char*> keys) const {
        QSet<QString> allowed;
        for (const char* k : keys) allowed.insert(QString::fromLatin1(k));
        for (auto it = o.begin(); it != o.end(); ++it) {
            if (!allowed.contains(it.key())) throw ParseError{path(it.key()), "unknown key"};
        }
    }
    void number(const QJsonObject& o, const char* key, double& v) const {
        const QJsonValue j = o.value(QLatin1String(key));
        if (j.isUndefined()) return;
        if (!j.isDouble() || !std::isfinite(j.toDouble()))
            throw ParseError{path(QLatin1String(key)), "must be a number"};
        v = j.toDouble();
    }
    void integer(const QJsonObject& o, const char* key, int& v) const {
        double d = v;
        number(o, key, d);
        if (d != std::floor(d) || std::abs(d) > 1e9)
            throw ParseError{path(QLatin1String(key)), "must be an integer"};
        v = static_cast<int>(d);
    }
    void string(const QJsonObject& o, const char* key, std::string& v) const {
        const QJsonValue j = o.value(QLatin1String(key));
        if (j.isUndefined()) return;
        if (!j.isString()) throw ParseError{path(QLatin1String(key)), "must be a string"};
        v = j.toString().toStdString();
    }
    void joints(const QJsonObject& o, const char* key, Joints& v) const {
        const QJsonValue j = o.value(QLatin1String(key));
        if (j.isUndefined()) return;
        const QJsonArray a = j.toArray();
        if (!j.isArray() || a.size() != kAxes) {
            throw ParseError{path(QLatin1String(key)),
                             "must be an array of " + std::to_string(kAxes) + " numbers"};
        }
        for (int i = 0; i < kAxes; ++i) {
            if (!a[i].isDouble()) {
                throw ParseError{path(QLatin1String(key)) + "[" + std::to_string(i) + "]",
                                 "must be a number"};
            }
            v[static_cast<size_t>(i)] = a[i].toDouble();
        }
    }
    QJsonObject object(const QJsonObject& o, const char* key) const {
        const QJsonValue j = o.value(QLatin1String(key));
        if (j.isUndefined()) return {};
        if (!j.isObject()) throw ParseError{path(QLatin1String(key)), "must be an object"};
        return j.toObject();
    }

private:
    std::string m_prefix;
};

RobotProfile parseObject(const QJsonObject& root) {
    RobotProfile p = defaultProfile();
    const Reader r("");
    r.allowOnly(root, {"format", "version", "name", "axes", "mm_per_unit", "max_step_deg", "straight_tol_deg",
                       "speed_cap_pct", "default_speed_pct", "move_overhead_s", "timeout_factor",
                       "timeout_margin_s", "ready_deg", "home_deg", "serial"});
    if (root.contains(QLatin1String("format")) &&
        root.value(QLatin1String("format")).toString() != QLatin1String("hppm-robot-profile")) {
        throw ParseError{"format", "must be \"hppm-robot-profile\""};
    }
    if (root.contains(QLatin1String("version")) && root.value(QLatin1String("version")).toDouble() != 1) {
        throw ParseError{"version", "must be 1"};
    }
    r.string(root, "name", p.name);
    if (root.contains(QLatin1String("axes"))) {
        const QJsonValue av = root.value(QLatin1String("axes"));
        const QJsonArray axes = av.toArray();
        if (!av.isArray() || axes.size() != kAxes) {
            throw ParseError{"axes", "must be an array of " + std::to_string(kAxes) + " axis objects"};
        }
        for (int i = 0; i < kAxes; ++i) {
            const std::string prefix = "axes[" + std::to_string(i) + "].";
            if (!axes[i].isObject()) throw ParseError{"axes[" + std::to_string(i) + "]", "must be an object"};
            const QJsonObject a = axes[i].toObject();
            const Reader ar(prefix);
            ar.allowOnly(a, {"name", "min_deg", "max_deg", "max_speed_deg_s", "link", "sign", "offset_deg",
                             "fixed_deg"});
            AxisConfig& ax = p.axes[static_cast<size_t>(i)];
            ar.string(a, "name", ax.name);
            ar.number(a, "min_deg", ax.minDeg);
            ar.number(a, "max_deg", ax.maxDeg);
            ar.number(a, "max_speed_deg_s", ax.maxSpeedDegS);
            ar.integer(a, "link", ax.link);
            ar.number(a, "sign", ax.sign);
            ar.number(a, "offset_deg", ax.offsetDeg);
            ar.number(a, "fixed_deg", ax.fixedDeg);
        }
    }
    r.number(root, "mm_per_unit", p.mmPerUnit);
    r.number(root, "max_step_deg", p.maxStepDeg);
    r.number(root, "straight_tol_deg", p.straightTolDeg);
    r.integer(root, "speed_cap_pct", p.speedCapPct);
    r.integer(root, "default_speed_pct", p.defaultSpeedPct);
    r.number(root, "move_overhead_s", p.moveOverheadS);
    r.number(root, "timeout_factor", p.timeoutFactor);
    r.number(root, "timeout_margin_s", p.timeoutMarginS);
    r.joints(root, "ready_deg", p.readyDeg);
    r.joints(root, "home_deg", p.homeDeg);
    const QJsonObject s = r.object(root, "serial");
    const Reader sr("serial.");
    sr.allowOnly(s, {"baud", "data_bits", "parity", "stop_bits", "flow"});
    sr.integer(s, "baud", p.serial.baud);
    sr.integer(s, "data_bits", p.serial.dataBits);
    std::string parity(1, p.serial.parity);
    sr.string(s, "parity", parity);
    if (parity.size() != 1) throw ParseError{"serial.parity", "must be \"N\", \"E\" or \"O\""};
    p.serial.parity = parity[0];
    sr.integer(s, "stop_bits", p.serial.stopBits);
    sr.string(s, "flow", p.serial.flow);
    return p;
}

QJsonArray jointsArray(const Joints& j) {
    QJsonArray a;
    for (const double v : j) a.append(v);
    return a;
}

}  // namespace

ProfileLoad parseProfile(const QByteArray& json, const std::string& source) {
    ProfileLoad out;
    QJsonParseError pe{};
    const QJsonDocument doc = QJsonDocument::fromJson(json, &pe);
    if (pe.error != QJsonParseError::NoError) {
        out.error = source + ": offset " + std::to_string(pe.offset) + ": " + pe.errorString().toStdString();
        return out;
    }
    if (!doc.isObject()) {
        out.error = source + ": the profile must be a JSON object";
        return out;
    }
    try {
        RobotProfile p = parseObject(doc.object());
        if (const auto issue = validateProfile(p)) {
            out.error = source + ": " + issue->text();
            return out;
        }
        out.profile = std::move(p);
    } catch (const ParseError& e) {
        out.error = source + ": " + e.field + ": " + e.message;
    }
    return out;
}

ProfileLoad loadProfile(const QString& path) {
    if (path.isEmpty()) return ProfileLoad{defaultProfile(), {}};
    QFile f(path);
    if (!f.open(QIODevice::ReadOnly)) {
        return ProfileLoad{std::nullopt, path.toStdString() + ": " + f.errorString().toStdString()};
    }
    if (f.size() > 1 << 20) return ProfileLoad{std::nullopt, path.toStdString() + ": file larger than 1 MiB"};
    return parseProfile(f.readAll(), path.toStdString());
}

QByteArray profileJson(const RobotProfile& p) {
    QJsonObject root;
    root[QLatin1String("format")] = QStringLiteral("hppm-robot-profile");
    root[QLatin1String("version")] = 1;
    root[QLatin1String("name")] = QString::fromStdString(p.name);
    QJsonArray axes;
    for (const AxisConfig& a : p.axes) {
        QJsonObject o;
        o[QLatin1String("name")] = QString::fromStdString(a.name);
        o[QLatin1String("min_deg")] = a.minDeg;
        o[QLatin1String("max_deg")] = a.maxDeg;
        o[QLatin1String("max_speed_deg_s")] = a.maxSpeedDegS;
        o[QLatin1String("link")] = a.link;
        o[QLatin1String("sign")] = a.sign;
        o[QLatin1String("offset_deg")] = a.offsetDeg;
        o[QLatin1String("fixed_deg")] = a.fixedDeg;
        axes.append(o);
    }
    root[QLatin1String("axes")] = axes;
    root[QLatin1String("mm_per_unit")] = p.mmPerUnit;
    root[QLatin1String("max_step_deg")] = p.maxStepDeg;
    root[QLatin1String("straight_tol_deg")] = p.straightTolDeg;
    root[QLatin1String("speed_cap_pct")] = p.speedCapPct;
    root[QLatin1String("default_speed_pct")] = p.defaultSpeedPct;
    root[QLatin1String("move_overhead_s")] = p.moveOverheadS;
    root[QLatin1String("timeout_factor")] = p.timeoutFactor;
    root[QLatin1String("timeout_margin_s")] = p.timeoutMarginS;
    root[QLatin1String("ready_deg")] = jointsArray(p.readyDeg);
    root[QLatin1String("home_deg")] = jointsArray(p.homeDeg);
    QJsonObject s;
    s[QLatin1String("baud")] = p.serial.baud;
    s[QLatin1String("data_bits")] = p.serial.dataBits;
    s[QLatin1String("parity")] = QString(QLatin1Char(p.serial.parity));
    s[QLatin1String("stop_bits")] = p.serial.stopBits;
    s[QLatin1String("flow")] = QString::fromStdString(p.serial.flow);
    root[QLatin1String("serial")] = s;
    return QJsonDocument(root).toJson(QJsonDocument::Indented);
}

}  // namespace hppm::robot
