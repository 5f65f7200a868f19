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
#include "hppm/tune/Suite.h"

using namespace hppm;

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
        // Bad input is named.
        const CliRun bad = runHppm({"tune-suite", "--count", "0"});
        QCOMPARE(bad.code, 2);
        QVERIFY(bad.err.contains("--count"));
    }
};

QTEST_APPLESS_MAIN(TestTuneSuite)
#include "tst_tune_suite.moc"
