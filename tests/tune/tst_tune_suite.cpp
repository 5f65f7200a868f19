// The tuning suite: generated scenarios are what they claim (3-12 links, 1-6 obstacles, plain settings,
// start and goal connected by an exactly verified path), deterministic per seed, and `hppm tune-suite`
// runs a small suite end to end and reports (no timing assertions).

#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <QTemporaryDir>
#include <QtTest>

#include "../CliRun.h"
#include "../TestUtil.h"
#include "hppm/geometry/Validity.h"
#include "hppm/geometry/Verifier.h"
#include "hppm/sampling/Sampling.h"
#include "hppm/tune/Suite.h"

using namespace hppm;

namespace {

// hppm tune-suite on 3 scenes of `family` (seed 2, short budgets): the scenes saved in DIR/scen, the JSON in
// DIR/suite.json.
CliRun runSmallFamily(const char* family, const QTemporaryDir& dir) {
    return runHppm({"tune-suite", "--family", family, "--count", "3", "--seed", "2", "--budget-s", "3",
                    "--plan-s", "1", "--ompl-s", "1", "--solvable-s", "3", "--json",
                    dir.filePath("suite.json"), "--save", dir.filePath("scen")},
                   600000);
}

// The JSON object in `path`; empty when the file cannot be read.
QJsonObject readJson(const QString& path) {
    QFile f(path);
    if (!f.open(QIODevice::ReadOnly)) return {};
    return QJsonDocument::fromJson(f.readAll()).object();
}

}  // namespace

class TestTuneSuite : public QObject {
    Q_OBJECT
private slots:
    void suiteScenarios_areConnected_plain_andDeterministic() {
        for (int i = 0; i < 4; ++i) {
            const auto a = tune::suiteScenario(7, i);
            QVERIFY(a.has_value());
            const Scenario& s = a->scenario;
            QVERIFY2(!validateScenario(s), s.name.c_str());
            QVERIFY(s.dof() >= 3 && s.dof() <= 12);
            QVERIFY(!s.obstacles.empty() && s.obstacles.size() <= 6);
            QVERIFY(s.via.empty() && s.segments.empty());
            QVERIFY(!s.planner.aux.has_value());  // default aux rows: what plain planning uses
            QCOMPARE(s.name, "suite-7-" + std::to_string(i));
            // The certificate is a real collision-free motion from start to goal (exact swept check).
            QVERIFY(a->certificate.size() >= 2);
            VerifyOptions vo;
            vo.margin = s.planner.safetyMargin;
            vo.maxJointStep = 1e9;
            const VerifyResult vr = verifyPath(s.arm, s.obstacles, a->certificate, &s.start, &s.goal, vo);
            QVERIFY2(vr.ok, vr.reason.c_str());
            QCOMPARE(a->straightLineFree, a->certificatePlane < 0);
            const auto b = tune::suiteScenario(7, i);
            QVERIFY(b && io::identical(s, b->scenario));
            QCOMPARE(b->generatorSeed, a->generatorSeed);
        }
        QVERIFY(!io::identical(tune::suiteScenario(7, 0)->scenario, tune::suiteScenario(8, 0)->scenario));
        // Cancellable: a stop that is already set gives no scenario instead of hanging.
        QVERIFY(!tune::suiteScenario(7, 0, {}, [] { return true; }).has_value());
    }

    void cli_runsASmallSuite_andReports() {
        QTemporaryDir dir;
        const QString json = dir.filePath("suite.json");
        const CliRun r =
            runHppm({"tune-suite", "--count", "5", "--seed", "3", "--budget-s", "1.5", "--plan-s", "1",
                     "--ompl-s", "0.5", "--json", json, "--save", dir.filePath("scen")},
                    600000);
        QVERIFY2(r.code == 0, qPrintable(r.out + r.err));
        QVERIFY2(r.out.contains("plain planning (default aux, generator's P): "), qPrintable(r.out));
        QVERIFY(r.out.contains("hppm tune (budget 1.5 s): "));
        QVERIFY(r.out.contains("tuning time, all runs:"));
        QVERIFY(r.out.contains("OMPL"));
        QFile f(json);
        QVERIFY(f.open(QIODevice::ReadOnly));
        const QJsonObject root = QJsonDocument::fromJson(f.readAll()).object();
        const QJsonObject sum = root["summary"].toObject();
        const QJsonArray rows = root["scenarios"].toArray();
        QCOMPARE(sum["scenarios"].toInt(), 5);  // skipped indices are replaced by later ones
        QCOMPARE(rows.size(), sum["scenarios"].toInt());
        int plainOk = 0, tuneOk = 0;
        for (const auto& v : rows) {
            const QJsonObject e = v.toObject();
            plainOk += e["plain_ok"].toBool();
            tuneOk += e["tune_ok"].toBool();
            QVERIFY(e["links"].toInt() >= 3 && e["links"].toInt() <= 12);
            QVERIFY(e.contains("tune_reason") && e.contains("tune_s"));
            // Every scenario of the suite was saved and loads back as a valid scenario.
            const auto load = io::loadScenario(dir.filePath("scen/" + e["name"].toString() + ".json"), true);
            QVERIFY2(load.ok(), load.error.c_str());
        }
        QCOMPARE(sum["plain_ok"].toInt(), plainOk);
        QCOMPARE(sum["tune_ok"].toInt(), tuneOk);
        QCOMPARE(sum["tune_time_all"].toObject()["n"].toInt(), rows.size());
        QCOMPARE(sum["rows_outside_limits"].toInt(), 0);  // no limits in this family: nothing is outside
        // Bad input is named.
        const CliRun bad = runHppm({"tune-suite", "--count", "0"});
        QCOMPARE(bad.code, 2);
        QVERIFY(bad.err.contains("--count"));
    }

    // --family self: every saved scene has self_collision on (read back from the file), and the independent
    // plain-geometry check of the verified paths is reported, per scene and in total, with no place where
    // links cross.
    void cli_selfFamily_keepsTheLinksApart() {
        if (!sampling::baselinesAvailable()) QSKIP("OMPL is not built in");
        QTemporaryDir dir;
        const CliRun r = runSmallFamily("self", dir);
        QVERIFY2(r.code == 0, qPrintable(r.out + r.err));
        QVERIFY2(r.out.contains("independent self-collision check (plain geometry, rows and 16 poses per "
                                "motion): 0 places where links cross"),
                 qPrintable(r.out));
        const QJsonObject root = readJson(dir.filePath("suite.json"));
        QVERIFY(!root.isEmpty());
        const QJsonArray rows = root["scenarios"].toArray();
        QCOMPARE(rows.size(), 3);
        int crossing = 0, ok = 0;
        for (const auto& v : rows) {
            const QJsonObject e = v.toObject();
            crossing += e["places_links_cross"].toInt();
            ok += e["plain_ok"].toBool() || e["tune_ok"].toBool() || e["ompl_ok"].toBool();
            const auto load = io::loadScenario(dir.filePath("scen/" + e["name"].toString() + ".json"), true);
            QVERIFY2(load.ok(), load.error.c_str());
            QVERIFY(load.scenario->arm.selfCollision());
        }
        QCOMPARE(root["summary"].toObject()["places_links_cross"].toInt(), crossing);
        QCOMPARE(crossing, 0);
        QVERIFY(ok > 0);  // some path was checked
    }

    // --family limits: every saved scene carries the CataLyst-5 limits on its three links with start and goal
    // inside (read back from the file, checked by plain arithmetic), and the independent check of the
    // verified paths is reported, per scene and in total, with no row outside.
    void cli_limitsFamily_keepsEveryPathInside() {
        if (!sampling::baselinesAvailable()) QSKIP("OMPL is not built in");
        QTemporaryDir dir;
        const CliRun r = runSmallFamily("limits", dir);
        QVERIFY2(r.code == 0, qPrintable(r.out + r.err));
        QVERIFY2(
            r.out.contains("independent limit check (plain arithmetic on the file's limits): 0 rows outside"),
            qPrintable(r.out));
        const QJsonObject root = readJson(dir.filePath("suite.json"));
        QVERIFY(!root.isEmpty());
        const QJsonArray rows = root["scenarios"].toArray();
        QCOMPARE(rows.size(), 3);
        int outside = 0, ok = 0;
        constexpr double kDeg = 180 / 3.14159265358979323846;
        const double lo[] = {0, -130, -110}, hi[] = {110, 0, 110};  // the CataLyst-5's shoulder, elbow, wrist
        for (const auto& v : rows) {
            const QJsonObject e = v.toObject();
            outside += e["rows_outside_limits"].toInt();
            ok += e["plain_ok"].toBool() || e["tune_ok"].toBool() || e["ompl_ok"].toBool();
            const auto load = io::loadScenario(dir.filePath("scen/" + e["name"].toString() + ".json"), true);
            QVERIFY2(load.ok(), load.error.c_str());
            const Scenario& s = *load.scenario;
            QCOMPARE(s.dof(), 3);
            for (int k = 0; k < 3; ++k) {
                QVERIFY(s.arm.link(k).limits);
                QVERIFY(std::abs(s.arm.link(k).limits->lo * kDeg - lo[k]) < 1e-6);
                QVERIFY(std::abs(s.arm.link(k).limits->hi * kDeg - hi[k]) < 1e-6);
                for (const Vec* w : {&s.start, &s.goal}) {
                    const double rel = (*w)[k] - (k == 0 ? 0.0 : (*w)[k - 1]);
                    QVERIFY(rel * kDeg > lo[k] && rel * kDeg < hi[k]);
                }
            }
        }
        QCOMPARE(root["summary"].toObject()["rows_outside_limits"].toInt(), outside);
        QCOMPARE(outside, 0);
        QVERIFY(ok > 0);  // some path was checked
    }
};

QTEST_APPLESS_MAIN(TestTuneSuite)
#include "tst_tune_suite.moc"
