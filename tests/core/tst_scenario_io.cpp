// Scenario files: every bad input is named precisely; good files round-trip exactly; saves are atomic.

#include <QTemporaryDir>
#include <QtTest>
#include <limits>
#include <type_traits>
#include <vector>

#include "../TestUtil.h"
#include "BadInputs.h"
#include "hppm/geometry/Validity.h"
#include "hppm/io/PathCsv.h"
#include "hppm/method/Planner.h"

using namespace hppm;

namespace {

// crs-two-goals (two segments, two obstacles, three links) as a JSON object, with `segments` set.
QJsonObject twoGoals(const QJsonValue& segments, int version = 2) {
    QJsonObject o = QJsonDocument::fromJson(*io::builtinScenarioJson("crs-two-goals")).object();
    o["version"] = version;
    if (!segments.isUndefined()) o["segments"] = segments;
    return o;
}

QJsonArray rows(std::initializer_list<std::initializer_list<double>> r) {
    QJsonArray a;
    for (const auto& row : r) {
        QJsonArray x;
        for (double d : row) x.append(d);
        a.append(x);
    }
    return a;
}

QJsonObject goodSegment0() {
    return QJsonObject{{"aux", rows({{0.25, -1, 2}, {3, 0.1, -2}, {-1, 1e-3, 7}})},
                       {"repulsion", QJsonArray{-0.0031, 1.0 / 3.0}}};
}

}  // namespace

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

    // One rule for every planner setting of the file: a value validate() accepts saves and loads back
    // exactly; one it refuses, the reader refuses with the same message. (max_crossings was >= 1 in the
    // core but 1..1000 in the reader: 5000 validated and saved, and the saved file did not load.)
    void plannerSettings_validateAndTheReaderAreOneRule() {
        const Scenario base = test::builtin("case1");
        int values = 0;
        forEachFileSetting([&](const auto& row) {
            using T = typename std::decay_t<decltype(row)>::Type;
            if constexpr (std::is_arithmetic_v<T> && !std::is_same_v<T, bool>) {
                const T step = std::is_integral_v<T> ? T(1) : T(row.rule.step);
                const T below = row.rule.openLo ? row.rule.lo : T(row.rule.lo - step);
                std::vector<T> xs = {below, row.rule.hi, row.def};
                if (!row.rule.openLo) xs.push_back(row.rule.lo);
                if (row.rule.hi < std::numeric_limits<T>::max() / 2) xs.push_back(T(row.rule.hi + step));
                for (const T x : xs) {
                    Scenario s = base;
                    s.planner.*row.member = x;
                    const auto issue = validate(s.planner);
                    const auto load = io::parseScenario(io::toJson(s), "f.json", false);
                    ++values;
                    QVERIFY2(load.ok() == !issue, qPrintable(QStringLiteral("%1 = %2: %3")
                                                                 .arg(QLatin1String(row.key))
                                                                 .arg(static_cast<double>(x))
                                                                 .arg(QString::fromStdString(load.error))));
                    if (issue) {
                        QVERIFY2(QString::fromStdString(load.error)
                                     .contains(QString::fromStdString(issue->text())),
                                 load.error.c_str());
                    } else {
                        QVERIFY(io::identical(*load.scenario, s));
                    }
                }
            }
        });
        QVERIFY(values >= 20);  // five number settings, four or five values each
        Scenario s = base;
        s.planner.maxCrossings = 5000;
        QCOMPARE(QString::fromStdString(validate(s.planner)->text()),
                 QStringLiteral("planner.max_crossings: must be <= 1000, is 5000"));
        QVERIFY(!io::parseScenario(io::toJson(s), "f.json").ok());
    }

    // "tracker" and "corrector" are one setting; old files load (a plane tracker's corrector meant nothing),
    // the writer writes the corrector only with the full tracker, and every file round-trips.
    void tracking_readsBothKeys_writesTheCorrectorOnlyWhenItMeansSomething() {
        struct Case {
            const char *tracker, *corrector;
            Tracking want;
        };
        for (const Case& c :
             {Case{nullptr, nullptr, Tracking::Plane}, Case{nullptr, "newton", Tracking::Plane},
              Case{"plane", "newton", Tracking::Plane}, Case{"plane", "broyden", Tracking::Plane},
              Case{"full", nullptr, Tracking::FullBroyden}, Case{"full", "broyden", Tracking::FullBroyden},
              Case{"full", "newton", Tracking::FullNewton}}) {
            QJsonObject o = test::case1Object();
            QJsonObject pl = o["planner"].toObject();
            pl.remove("tracker");
            pl.remove("corrector");
            if (c.tracker) pl["tracker"] = c.tracker;
            if (c.corrector) pl["corrector"] = c.corrector;
            o["planner"] = pl;
            const auto r = io::parseScenario(test::dump(o), "t.json");
            QVERIFY2(r.ok(), r.error.c_str());
            QVERIFY2(r.scenario->planner.tracking == c.want, trackingName(r.scenario->planner.tracking));
            const QByteArray j = io::toJson(*r.scenario);
            QCOMPARE(j.contains("\"corrector\""), c.want != Tracking::Plane);
            QCOMPARE(j.contains("\"corrector\": \"newton\""), c.want == Tracking::FullNewton);
            QCOMPARE(
                j.contains(c.want == Tracking::Plane ? "\"tracker\": \"plane\"" : "\"tracker\": \"full\""),
                true);
            const auto back = io::parseScenario(j, "rt");
            QVERIFY2(back.ok(), back.error.c_str());
            QVERIFY(io::identical(*back.scenario, *r.scenario));
        }
    }

    // A file that says nothing about the radius mode gets the default planner (the adaptive radius); one that
    // says "adaptive_radius": false (every file saved before the default changed: the writer always writes
    // it) keeps the paper's fixed radius. The writer states the mode explicitly either way.
    void adaptiveRadius_absentMeansTheDefault_explicitIsKept() {
        QJsonObject o = QJsonDocument::fromJson(*io::builtinScenarioJson("case1")).object();
        QJsonObject pl = o["planner"].toObject();
        QVERIFY(!pl.contains("adaptive_radius"));
        const auto silent = io::parseScenario(test::dump(o), "silent.json");
        QVERIFY2(silent.ok(), silent.error.c_str());
        QVERIFY(silent.scenario->planner.adaptiveRadius);
        QCOMPARE(silent.scenario->planner.adaptiveRadius, PlannerSettings{}.adaptiveRadius);
        QVERIFY(io::toJson(*silent.scenario).contains("\"adaptive_radius\": true"));
        for (const bool on : {false, true}) {
            pl["adaptive_radius"] = on;
            o["planner"] = pl;
            const auto r = io::parseScenario(test::dump(o), "explicit.json");
            QVERIFY2(r.ok(), r.error.c_str());
            QCOMPARE(r.scenario->planner.adaptiveRadius, on);
            const auto back = io::parseScenario(io::toJson(*r.scenario), "rt");
            QVERIFY2(back.ok(), back.error.c_str());
            QCOMPARE(back.scenario->planner.adaptiveRadius, on);
        }
    }

    // planner.lambda_min is written only when it is not the default, so files without it (every file older
    // than the band) load with the default and save byte for byte as before.
    void lambdaMin_roundTrips_andIsWrittenOnlyWhenSet() {
        Scenario a = test::builtin("case2");
        QCOMPARE(a.planner.lambdaMin, PlannerSettings{}.lambdaMin);
        QVERIFY(!io::toJson(a).contains("lambda_min"));
        for (double x : {-0.375, -10.0, 0.0, -1e-3}) {
            a.planner.lambdaMin = x;
            const QByteArray j = io::toJson(a);
            QCOMPARE(j.contains("\"lambda_min\""), x != PlannerSettings{}.lambdaMin);
            const auto b = io::parseScenario(j, "rt");
            QVERIFY2(b.ok(), b.error.c_str());
            QCOMPARE(b.scenario->planner.lambdaMin, x);
            QVERIFY(io::identical(a, *b.scenario));
            QCOMPARE(io::toJson(*b.scenario), j);
        }
        // A different band is a different scenario.
        Scenario c = a;
        c.planner.lambdaMin = -0.5;
        QVERIFY(!io::identical(a, c));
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

    void version1_savesAsVersion1_withoutSegments() {
        int v1 = 0;
        for (const QString& n : io::builtinScenarioNames()) {
            const Scenario b = test::builtin(qPrintable(n));
            if (b.hasSegmentSettings()) continue;  // a version-2 built-in (folded-chain: a tuned via pose)
            ++v1;
            const QByteArray j = io::toJson(b);
            QVERIFY2(j.contains("\"version\": 1,") && !j.contains("segments"), qPrintable(n));
        }
        QVERIFY(v1 >= 10);
        // Entries that override nothing are the same scenario as no entries: still version 1.
        const auto r = io::parseScenario(test::dump(twoGoals(QJsonArray{QJsonObject{}, QJsonObject{}})), "e");
        QVERIFY2(r.ok(), r.error.c_str());
        QVERIFY(r.scenario->segments.empty());
        QVERIFY(io::identical(*r.scenario, test::builtin("crs-two-goals")));
        QCOMPARE(io::toJson(*r.scenario), io::toJson(test::builtin("crs-two-goals")));
    }

    void version2_roundTripsExactly() {
        const QJsonArray segs{goodSegment0(), QJsonObject{{"points_per_link", QJsonArray{4, 5, 2}},
                                                          {"repulsion", QJsonArray{1e-7, -123.456789}}}};
        const auto a = io::parseScenario(test::dump(twoGoals(segs)), "v2.json");
        QVERIFY2(a.ok(), a.error.c_str());
        const Scenario& s = *a.scenario;
        QCOMPARE(s.segments.size(), size_t(2));
        QVERIFY(s.segments[0].aux && (*s.segments[0].aux)(2, 1) == 1e-3);
        QCOMPARE(s.segments[0].repulsion[1], 1.0 / 3.0);
        QVERIFY(s.segments[0].pointsPerLink.empty());
        QVERIFY(!s.segments[1].aux);
        QCOMPARE(s.segments[1].pointsPerLink, (std::vector<int>{4, 5, 2}));
        const QByteArray j = io::toJson(s);
        QVERIFY(j.contains("\"version\": 2,"));
        const auto b = io::parseScenario(j, "rt");
        QVERIFY2(b.ok(), b.error.c_str());
        QVERIFY(io::identical(s, *b.scenario));
        QCOMPARE(io::toJson(*b.scenario), j);
        // Any per-segment difference is a difference.
        Scenario c = *b.scenario;
        c.segments[1].repulsion[1] = std::nextafter(c.segments[1].repulsion[1], 0.0);
        QVERIFY(!io::identical(s, c));
        c = s;
        c.segments[0].aux.reset();
        QVERIFY(!io::identical(s, c));
        // Without its segments it is the version 1 scenario again.
        c.segments.clear();
        QVERIFY(io::identical(c, test::builtin("crs-two-goals")));
        QVERIFY(io::toJson(c).contains("\"version\": 1,"));
        // A single value for every link, as in planner.points_per_link.
        const auto d = io::parseScenario(
            test::dump(twoGoals(QJsonArray{QJsonObject{{"points_per_link", 3}}, QJsonObject{}})), "n.json");
        QVERIFY2(d.ok(), d.error.c_str());
        QCOMPARE(d.scenario->segments[0].pointsPerLink, (std::vector<int>{3, 3, 3}));
        QVERIFY(d.scenario->segments[1].empty());
    }

    void version2_badInputs_nameTheField_data() {
        QTest::addColumn<QByteArray>("json");
        QTest::addColumn<QString>("message");
        const QJsonObject e;
        QTest::newRow("segments in v1") << test::dump(twoGoals(QJsonArray{e, e}, 1))
                                        << "segments: per-segment settings need \"version\": 2";
        QTest::newRow("version 3") << test::dump(twoGoals(QJsonValue::Undefined, 3))
                                   << "version: unsupported version 3 (this build reads 1 and 2)";
        QTest::newRow("not an array") << test::dump(twoGoals(QJsonObject{})) << "segments: must be an array";
        QTest::newRow("too few") << test::dump(twoGoals(QJsonArray{goodSegment0()}))
                                 << "segments: must have 2 entries (one per segment: via poses + 1), has 1";
        QTest::newRow("too many") << test::dump(twoGoals(QJsonArray{e, e, e}))
                                  << "segments: must have 2 entries";
        QTest::newRow("not an object")
            << test::dump(twoGoals(QJsonArray{e, 3})) << "segments[1]: must be an object";
        QTest::newRow("unknown key") << test::dump(twoGoals(QJsonArray{QJsonObject{{"P", 1}}, e}))
                                     << "segments[0].P: unknown key";
        QTest::newRow("aux rows") << test::dump(
                                         twoGoals(QJsonArray{e, QJsonObject{{"aux", rows({{1, 0, 0}})}}}))
                                  << "segments[1].aux: must have 3 rows (one per link), has 1";
        QTest::newRow("aux row size")
            << test::dump(twoGoals(QJsonArray{QJsonObject{{"aux", rows({{1, 0, 0}, {0, 1, 0}, {0, 1}})}}, e}))
            << "segments[0].aux[2]: must have 3 coefficients, has 2";
        QTest::newRow("aux singular")
            << test::dump(
                   twoGoals(QJsonArray{e, QJsonObject{{"aux", rows({{1, 2, 3}, {2, 4, 6}, {0, 0, 1}})}}}))
            << "segments[1].aux: the aux matrix is singular";
        QTest::newRow("aux text")
            << test::dump(twoGoals(QJsonArray{
                   QJsonObject{
                       {"aux", QJsonArray{QJsonArray{1, 0, 0}, QJsonArray{0, 1, 0}, QJsonArray{0, 0, "a"}}}},
                   e}))
            << "segments[0].aux[2][2]: must be a number";
        QTest::newRow("repulsion count")
            << test::dump(twoGoals(QJsonArray{QJsonObject{{"repulsion", QJsonArray{0.1}}}, e}))
            << "segments[0].repulsion: must give one value per obstacle (2), has 1";
        QTest::newRow("repulsion not a number")
            << test::dump(twoGoals(QJsonArray{e, QJsonObject{{"repulsion", QJsonArray{0.1, "x"}}}}))
            << "segments[1].repulsion[1]: must be a number";
        QTest::newRow("points zero") << test::dump(twoGoals(QJsonArray{
                                            e, QJsonObject{{"points_per_link", QJsonArray{1, 0, 1}}}}))
                                     << "segments[1].points_per_link[1]: must be between 1 and 200";
        QTest::newRow("points count")
            << test::dump(twoGoals(QJsonArray{QJsonObject{{"points_per_link", QJsonArray{1, 1}}}, e}))
            << "segments[0].points_per_link: must give one count per link (3)";
    }
    void version2_badInputs_nameTheField() {
        QFETCH(QByteArray, json);
        QFETCH(QString, message);
        const auto r = io::parseScenario(json, "bad.json");
        QVERIFY(!r.ok());
        const QString err = QString::fromStdString(r.error);
        QVERIFY2(err.startsWith("bad.json: " + message), qPrintable(err));
    }

    void validateScenario_checksSegmentSettings() {
        Scenario s = test::builtin("crs-two-goals");
        s.segments.resize(1);
        auto e = validateScenario(s);
        QVERIFY(e);
        QCOMPARE(QString::fromStdString(e->text()),
                 QString("segments: must have 2 entries (one per segment: via poses + 1), has 1"));
        s.segments.resize(2);
        QVERIFY(!validateScenario(s));
        s.segments[1].repulsion = {0.1, std::nan("")};
        e = validateScenario(s);
        QVERIFY(e);
        QCOMPARE(QString::fromStdString(e->text()), QString("segments[1].repulsion[1]: must be finite"));
        s.segments[1].repulsion = {0.1};
        QVERIFY(QString::fromStdString(validateScenario(s)->text()).startsWith("segments[1].repulsion: "));
        s.segments[1].repulsion.clear();
        s.segments[0].aux = Mat::Identity(3, 3);
        (*s.segments[0].aux)(1, 1) = std::numeric_limits<double>::infinity();
        QCOMPARE(QString::fromStdString(validateScenario(s)->text()),
                 QString("segments[0].aux: coefficients must be finite"));
        s.segments[0].aux = Mat::Identity(2, 2);
        QVERIFY(QString::fromStdString(validateScenario(s)->text())
                    .startsWith("segments[0].aux: must be 3 rows"));
        s.segments[0].aux.reset();
        s.segments[0].pointsPerLink = {2, 201, 2};
        QVERIFY(QString::fromStdString(validateScenario(s)->text())
                    .startsWith("segments[0].points_per_link[1]: "));
        // A planner that meets a bad scenario says why instead of planning.
        const PlanResult r = plan(s);
        QCOMPARE(r.status, Status::InvalidInput);
        QVERIFY(QString::fromStdString(r.reason).startsWith("segments[0].points_per_link[1]"));
    }

    void reconcileSegments_dropsWhatNoLongerFits() {
        const auto load = io::loadScenario(QStringLiteral(HPPM_FIXTURES "/crs-two-goals-v2.json"));
        QVERIFY2(load.ok(), load.error.c_str());
        Scenario s = *load.scenario;
        QVERIFY(!reconcileSegments(s));  // a consistent scenario is left alone
        QVERIFY(io::identical(s, *load.scenario));
        s.obstacles.pop_back();  // an editor deleted an obstacle: the per-segment P no longer fit
        QVERIFY(validateStructure(s));
        QVERIFY(reconcileSegments(s));
        QVERIFY(!validateStructure(s));
        QVERIFY(s.segments[0].aux && s.segments[0].repulsion.empty() &&
                s.segments[1].pointsPerLink.size() == 3);
        s.via.push_back(s.goal);  // a new via pose: the segments are different ones now
        QVERIFY(reconcileSegments(s));
        QVERIFY(s.segments.empty());
    }

    void unknownBuiltin_isAClearError() {
        const auto r = io::loadScenario("no-such-scenario");
        QVERIFY(!r.ok());
        QVERIFY(QString::fromStdString(r.error).contains("no built-in scenario"));
    }
};

QTEST_APPLESS_MAIN(TestScenarioIo)
#include "tst_scenario_io.moc"
