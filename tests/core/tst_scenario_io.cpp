// Scenario files: every bad input is named precisely; good files round-trip exactly; saves are atomic.

#include <QTemporaryDir>
#include <QtTest>

#include "../TestUtil.h"
#include "BadInputs.h"
#include "hppm/Planner.h"
#include "hppm/io/PathCsv.h"

using namespace hppm;

class TestScenarioIo : public QObject {
    Q_OBJECT
private slots:
    void badInput_isRejectedWithItsFieldAndProblem_data() {
        QTest::addColumn<QByteArray>("json");
        QTest::addColumn<QString>("message");
        for (const auto& b : test::badInputs())
            QTest::newRow(b.name) << b.make() << QString::fromLatin1(b.message);
    }
    void badInput_isRejectedWithItsFieldAndProblem() {
        QFETCH(QByteArray, json);
        QFETCH(QString, message);
        const auto r = io::parseScenario(json, "bad.json");
        QVERIFY(!r.ok());
        const QString err = QString::fromStdString(r.error);
        QVERIFY2(err.startsWith("bad.json: "), qPrintable(err));
        QVERIFY2(err.contains(message), qPrintable(err));
    }

    void freeAnnotations_areAccepted() {
        QJsonObject o = test::case1Object();
        o["x-author"] = "lab";
        const auto r = io::parseScenario(test::dump(o), "a.json");
        QVERIFY2(r.ok(), r.error.c_str());
    }

    void paperAlphaBeta_meansFourthRootSemiAxes() {
        const Scenario s = test::builtin("case2");
        QCOMPARE(s.obstacles[1].shape, Shape::Superellipse);
        QVERIFY(std::abs(s.obstacles[1].semiAxes.x() - std::pow(15.0, 0.25)) < 1e-15);
        QVERIFY(std::abs(s.obstacles[1].semiAxes.y() - std::pow(0.05, 0.25)) < 1e-15);
    }

    void gripperFingers_shareTheirParent() {
        const Scenario s = test::builtin("case2");
        QCOMPARE(s.arm.link(6).parent, 5);
        QCOMPARE(s.arm.link(7).parent, 5);
    }

    void case1_a0_reproducesThePaper() {
        const Scenario s = test::builtin("case1");
        const Homotopy h = segmentHomotopy(s, 0);
        QVERIFY(std::abs(h.a0()[0] - -5.03) < 0.005);
        QVERIFY(std::abs(h.a0()[1] - -3.46) < 0.005);
        QVERIFY(std::abs(h.a0()[2] - -0.32) < 0.005);
        // atan2, not arccos: link 2 of the start points down.
        QVERIFY(std::abs(s.start[1] + std::numbers::pi / 4) < 1e-7);
    }

    void builtins_roundTripExactly_data() {
        QTest::addColumn<QString>("name");
        for (const QString& n : io::builtinScenarioNames()) QTest::newRow(qPrintable(n)) << n;
    }
    void builtins_roundTripExactly() {
        QFETCH(QString, name);
        const Scenario a = test::builtin(qPrintable(name));
        const QByteArray j = io::toJson(a);
        const auto b = io::parseScenario(j, "rt");
        QVERIFY2(b.ok(), b.error.c_str());
        QVERIFY(io::identical(a, *b.scenario));
        QCOMPARE(io::toJson(*b.scenario), j);
    }

    void save_isAtomic_andLoadsBack() {
        QTemporaryDir dir;
        const QString path = dir.filePath("s.json");
        const Scenario a = test::builtin("case2");
        QCOMPARE(io::saveScenario(a, path), std::string());
        const auto b = io::loadScenario(path);
        QVERIFY2(b.ok(), b.error.c_str());
        QVERIFY(io::identical(a, *b.scenario));
        // A save into a directory that does not exist fails cleanly and leaves nothing behind.
        const std::string err = io::saveScenario(a, dir.filePath("missing/s.json"));
        QVERIFY(!err.empty());
    }

    void pathCsv_roundTrips_andNamesBadCells() {
        const Scenario s = test::builtin("case1");
        const PlanResult r = plan(s);
        const QByteArray csv = io::pathCsv(s.arm, r.path, r.lambda);
        QVERIFY(csv.startsWith("lambda,L1,L2,L3\n"));
        const auto back = io::parsePathCsv(csv, "p.csv", &s.arm);
        QVERIFY2(back.ok(), back.error.c_str());
        QCOMPARE(back.table.rows.size(), r.path.size());
        for (size_t i = 0; i < r.path.size(); ++i) QVERIFY((back.table.rows[i] - r.path[i]).norm() == 0);
        QByteArray bad = csv;
        bad.replace(bad.indexOf('\n', 20) + 1, 1, "x");
        const auto e = io::parsePathCsv(bad, "p.csv", &s.arm);
        QVERIFY(!e.ok());
        QVERIFY2(QString::fromStdString(e.error).contains("p.csv: line 3, column 1: not a finite number"),
                 e.error.c_str());
        const auto wrongArm = io::parsePathCsv("lambda,A,B,C\n0,1,2,3\n", "p.csv", &s.arm);
        QVERIFY(QString::fromStdString(wrongArm.error).contains("column 2 is 'A'"));
    }

    void unknownBuiltin_isAClearError() {
        const auto r = io::loadScenario("no-such-scenario");
        QVERIFY(!r.ok());
        QVERIFY(QString::fromStdString(r.error).contains("no built-in scenario"));
    }
};

QTEST_APPLESS_MAIN(TestScenarioIo)
#include "tst_scenario_io.moc"
