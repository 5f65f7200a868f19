// The random scenario generator (soak and round-trip tests) and file safety: generated scenarios are valid,
// deterministic, cover the nasty cases, round-trip exactly through JSON; saves keep a backup.

#include <QFile>
#include <QTemporaryDir>
#include <QtTest>

#include "../TestUtil.h"
#include "hppm/geometry/Validity.h"
#include "hppm/method/Planner.h"
#include "hppm/tools/ScenarioGen.h"

using namespace hppm;

class TestScenarioGen : public QObject {
    Q_OBJECT
private slots:
    void sameSeed_sameScenario_differentSeed_differentScenario() {
        for (std::uint64_t seed = 0; seed < 40; ++seed) {
            const auto a = generateScenario(seed), b = generateScenario(seed);
            QVERIFY2(io::identical(a.scenario, b.scenario), qPrintable(QString::number(seed)));
            QCOMPARE(io::toJson(a.scenario), io::toJson(b.scenario));
        }
        QVERIFY(io::toJson(generateScenario(1).scenario) != io::toJson(generateScenario(2).scenario));
    }

    void generated_areValid_andCoverEveryNastyCase() {
        int fingers = 0, touching = 0, zeroVia = 0, exp8 = 0, extreme = 0, minV = 1000, maxV = 0,
            withObstacles = 0;
        int superellipses = 0, negative = 0, positive = 0;
        std::map<std::string, int> aux;
        for (std::uint64_t seed = 0; seed < 400; ++seed) {
            const auto g = generateScenario(seed);
            const Scenario& s = g.scenario;
            const auto issue = validateScenario(s);
            QVERIFY2(!issue,
                     qPrintable(QString("seed %1: %2").arg(seed).arg(issue ? issue->text().c_str() : "")));
            minV = std::min(minV, s.dof());
            maxV = std::max(maxV, s.dof());
            if (g.fingers) {
                ++fingers;
                QCOMPARE(s.arm.link(s.dof() - 1).parent, s.arm.link(s.dof() - 2).parent);
            }
            if (g.touchingGoal) {
                ++touching;
                const double c =
                    configurationClearance(s.arm, s.obstacles, s.goal, s.planner.safetyMargin).clearance;
                QVERIFY2(c > 0 && c <= 1e-3, qPrintable(QString("seed %1 clearance %2").arg(seed).arg(c)));
            }
            if (g.zeroLengthVia) {
                ++zeroVia;
                const auto wp = s.waypoints();
                bool repeated = false;
                for (size_t i = 1; i < wp.size(); ++i)
                    repeated = repeated || (wp[i].array() == wp[i - 1].array()).all();
                QVERIFY(repeated);
            }
            exp8 += g.exponent8;
            extreme += g.extremeRepulsion;
            ++aux[g.auxKind];
            withObstacles += !s.obstacles.empty();
            for (const auto& o : s.obstacles) {
                superellipses += o.shape == Shape::Superellipse;
                QVERIFY(o.shape == Shape::Circle ||
                        (o.exponent >= 2 && o.exponent <= 8 && o.exponent % 2 == 0));
                negative += o.repulsion < 0;
                positive += o.repulsion > 0;
                QVERIFY(std::abs(o.repulsion) >= 1e-7 * (1 - 1e-12) &&
                        std::abs(o.repulsion) <= 1e3 * (1 + 1e-12));
            }
            QCOMPARE(s.name, "gen-" + std::to_string(seed));
        }
        QCOMPARE(minV, 2);
        QCOMPARE(maxV, 30);
        QVERIFY(fingers > 20);
        QVERIFY(touching > 5);
        QVERIFY(zeroVia > 5);
        QVERIFY(exp8 > 5);
        QVERIFY(extreme > 5);
        QVERIFY(withObstacles > 300);
        QVERIFY(superellipses > 100);
        QVERIFY(negative > 100 && positive > 100);
        QVERIFY(aux["default"] > 50 && aux["random"] > 50 && aux["nasty"] > 10);
    }

    // A scenario written by the app always loads back to the identical scenario.
    void generated_roundTripThroughJson_exactly() {
        for (std::uint64_t seed = 1000; seed < 1200; ++seed) {
            const Scenario a = generateScenario(seed).scenario;
            const QByteArray j = io::toJson(a);
            const auto b = io::parseScenario(j, "gen.json");
            QVERIFY2(b.ok(), b.error.c_str());
            QVERIFY2(io::identical(a, *b.scenario), qPrintable(QString("seed %1").arg(seed)));
            QCOMPARE(io::toJson(*b.scenario), j);
        }
    }

    // Zero-length segments (a via equal to the pose before it) plan without NaN and reach the goal of the
    // segment at once or fail with a named status.
    void zeroLengthSegment_plansCleanly() {
        Scenario s = test::builtin("case1");
        s.via = {s.start};
        const PlanResult r = plan(s);
        for (const auto& row : r.path) QVERIFY(row.allFinite());
        QVERIFY2(r.ok(), r.reason.c_str());
        QVERIFY(r.verify.ok);
    }

    // Soak finding (seed 55): after the tracker stopped at its step limit close to an obstacle, the swept
    // verification of the partial path needed far more than 40 s of distance checks and ignored the stop
    // predicate, so a cancelled plan never returned. The verifier now polls the plan's stop predicate.
    void verification_honoursTheStopPredicate() {
        const auto load = io::loadScenario(QStringLiteral(HPPM_FIXTURES "/soak-seed55-slow-verify.json"));
        QVERIFY2(load.ok(), load.error.c_str());
        // This scene's branch runs to the step limit at the corrector's fixed-radius tolerance (at the
        // adaptive one it fails early, at lambda = 0.63): a long path whose verification is slow.
        Scenario s = *load.scenario;
        s.planner.adaptiveTolerance = s.planner.tolerance;
        PlanOverrides ov;
        ov.maxSteps = 3000;
        int calls = 0;
        bool trackerDone = false;
        // The tracker polls every 32 steps (< 100 calls for 3000 steps); afterwards only the verifier polls.
        const PlanResult r = plan(s, ov, [&] {
            if (++calls > 200) trackerDone = true;
            return trackerDone;
        });
        QVERIFY(trackerDone);
        QCOMPARE(r.status, Status::MaxSteps);
        QVERIFY(r.verify.cancelled);
        QVERIFY(!r.verify.ok);
        QVERIFY2(QString::fromStdString(r.verify.reason).contains("verification cancelled"),
                 r.verify.reason.c_str());
    }

    void save_keepsABackupOfThePreviousVersion() {
        QTemporaryDir dir;
        const QString path = dir.filePath("s.json");
        const Scenario a = test::builtin("case1"), b = test::builtin("case2");
        QCOMPARE(io::saveScenario(a, path), std::string());
        QVERIFY(!QFile::exists(io::backupPath(path)));  // nothing to back up on the first save
        QCOMPARE(io::saveScenario(b, path), std::string());
        QCOMPARE(io::backupPath(path), path + ".bak");
        const auto cur = io::loadScenario(path), bak = io::loadScenario(io::backupPath(path));
        QVERIFY2(cur.ok() && bak.ok(), (cur.error + bak.error).c_str());
        QVERIFY(io::identical(*cur.scenario, b));
        QVERIFY(io::identical(*bak.scenario, a));
        // Saving the same content again keeps the backup of the real previous version.
        QCOMPARE(io::saveScenario(b, path), std::string());
        QVERIFY(io::identical(*io::loadScenario(io::backupPath(path)).scenario, a));
        // No temporary files are left behind.
        QCOMPARE(QDir(dir.path()).entryList(QDir::Files).size(), 2);
    }
};

QTEST_APPLESS_MAIN(TestScenarioGen)
#include "tst_scenario_gen.moc"
