// Robot profile, mapping link angles -> joint degrees, limit checks, resampling and predicted duration; the
// planned approach from the arm's pose to the path's start.

#include <QtTest>
#include <cmath>
#include <numbers>

#include "../TestUtil.h"
#include "hppm/geometry/Validity.h"
#include "hppm/geometry/Verifier.h"
#include "hppm/io/PathCsv.h"
#include "hppm/io/ProfileJson.h"
#include "hppm/method/Planner.h"
#include "hppm/robot/Approach.h"
#include "hppm/robot/JointPath.h"
#include "hppm/robot/PathTiming.h"
#include "hppm/robot/Rapl3.h"

using namespace hppm;
using namespace hppm::robot;

namespace {
constexpr double kRad = std::numbers::pi / 180.0;
Vec w3(double a, double b, double c) {
    Vec w(3);
    w << a * kRad, b * kRad, c * kRad;
    return w;
}
// What `w` reports: three decimals.
Joints asReported(const Joints& j) {
    Joints r{};
    for (size_t i = 0; i < kAxes; ++i) r[i] = std::round(j[i] * 1000.0) / 1000.0;
    return r;
}
// The exact verifier on link-angle rows against a scenario's obstacles, from `from` to `to`.
VerifyResult verifyRows(const Scenario& s, const std::vector<Vec>& rows, const Vec& from, const Vec& to) {
    VerifyOptions vo;
    vo.margin = s.planner.safetyMargin;
    vo.maxJointStep = 0.1;
    vo.endpointTolerance = 1e-4;  // the arm's pose is known to 0.001 deg
    return verifyPath(s.arm, s.obstacles, rows, &from, &to, vo);
}
}  // namespace

class TestRobotPath : public QObject {
    Q_OBJECT
private slots:
    void defaultProfile_isValid() { QVERIFY(!validateProfile(defaultProfile()).has_value()); }

    void map_followsTheReferenceFormula_withSignAndOffset() {
        RobotProfile p = defaultProfile();
        const Joints j = mapToJoints(p, w3(30, 10, 50));
        QCOMPARE(j[0], 0.0);                  // waist fixed
        QVERIFY(std::abs(j[1] - 30) < 1e-9);  // theta2 = w1
        QVERIFY(std::abs(j[2] + 20) < 1e-9);  // theta3 = w2 - w1
        QVERIFY(std::abs(j[3] - 40) < 1e-9);  // theta4 = w3 - w2
        p.axes[2].sign = -1;
        p.axes[2].offsetDeg = 5;
        p.axes[0].fixedDeg = 12;
        const Joints k = mapToJoints(p, w3(30, 10, 50));
        QVERIFY(std::abs(k[2] - 25) < 1e-9);  // -((10 - 30) - 5)
        QCOMPARE(k[0], 12.0);
    }

    void mapPath_unwrapsAcross180() {
        RobotProfile p = defaultProfile();
        const auto j = mapPath(p, {w3(0, 0, 178), w3(0, 0, 182), w3(0, 0, 186)});
        QVERIFY(std::abs(j[1][3] - 182) < 1e-9);  // not -178: the path is continuous
        QVERIFY(std::abs(j[2][3] - 186) < 1e-9);
    }

    void jointsToLinkAngles_invertsTheMapping() {
        RobotProfile p = defaultProfile();
        p.axes[1].offsetDeg = -7;
        p.axes[3].sign = -1;
        const Vec w = w3(40, -20, 35);
        const Vec back = jointsToLinkAngles(p, mapToJoints(p, w), 3);
        QVERIFY((back - w).lpNorm<Eigen::Infinity>() < 1e-12);
    }

    void checkLimits_namesWaypointAndAxis() {
        const RobotProfile p = defaultProfile();
        std::vector<Joints> path(6, Joints{0, 45, -45, 0, 0});
        path[3][1] = 120;  // shoulder above 110
        const auto v = checkLimits(p, path);
        QVERIFY(v.has_value());
        QCOMPARE(v->waypoint, 3);
        QCOMPARE(v->axis, 2);
        QVERIFY(v->aboveMax);
        const QString t = QString::fromStdString(v->text(p));
        QVERIFY2(t.contains("waypoint 3") && t.contains("axis 2 (shoulder)") && t.contains("110.000"),
                 qPrintable(t));
        path[3][1] = 45;
        path[5][2] = -131;
        const auto u = checkLimits(p, path);
        QVERIFY(u && u->waypoint == 5 && u->axis == 3 && !u->aboveMax);
        path[5][2] = -45;
        QVERIFY(!checkLimits(p, path).has_value());
    }

    // The profile's limits on the scenario's links: for sign +1 and -1, with offsets, a relative angle is
    // inside the link's range iff the axis reading mapToJoints gives is inside [min_deg, max_deg] (checked
    // on a grid across each bound, the 1e-9 rad shrink aside); links no axis drives keep their own limits; an
    // axis that reads a link relative to a link that is not its parent is refused, naming the axis; a path
    // planned within the limits passes the sender's own limit check.
    void applyProfileLimits_mapsEveryAxisRange() {
        RobotProfile p = defaultProfile();
        p.axes[2].sign = -1;
        p.axes[2].offsetDeg = 5;    // elbow = -(rel - 5): rel in [5 - 0, 5 + 130] deg
        p.axes[3].offsetDeg = -20;  // wrist = rel + 20: rel in [-130, 90] deg
        Scenario s = test::builtin("case1");
        std::vector<Link> links = s.arm.links();
        links.push_back(Link("L4", 0.3, 2, JointRange{-0.5, 0.5}));  // no axis drives it
        s.arm = Arm(s.arm.base(), links);
        Arm a = s.arm;
        QCOMPARE(applyProfileLimits(p, a), std::string());
        QCOMPARE(a.link(3).limits, (std::optional<JointRange>{JointRange{-0.5, 0.5}}));
        for (int k = 0; k < 3; ++k) {
            const AxisConfig& ax = p.axes[static_cast<size_t>(k + 1)];
            QCOMPARE(ax.link, k);
            const JointRange r = *a.link(k).limits;
            for (double deg = -180; deg <= 180; deg += 0.25) {
                Vec w = Vec::Zero(4);
                for (int i = 0; i < 4; ++i)
                    w[i] = (i >= k ? deg : 0) * kRad;  // link k at `deg` from link k-1
                const double rel = a.relativeAngle(w, k);
                QVERIFY(std::abs(rel - deg * kRad) < 1e-12);
                if (std::abs(rel - r.lo) < 1e-8 || std::abs(rel - r.hi) < 1e-8) continue;
                const double j = mapToJoints(p, w)[static_cast<size_t>(k + 1)];
                const bool axisInside = j >= ax.minDeg && j <= ax.maxDeg && std::abs(deg) < 180;
                QVERIFY2((rel > r.lo && rel < r.hi) == axisInside,
                         qPrintable(QString("link %1 at %2 deg: axis %3 deg, range [%4, %5] rad")
                                        .arg(k)
                                        .arg(deg)
                                        .arg(j)
                                        .arg(r.lo)
                                        .arg(r.hi)));
            }
        }
        // The fingers of a gripper: link 2's parent is link 0, but the profile reads it from link 1.
        std::vector<Link> g = test::builtin("case1").arm.links();
        g[2].parent = 0;
        Arm fingers(s.arm.base(), g);
        const std::string why = applyProfileLimits(p, fingers);
        QVERIFY2(why.find("axis 4 (wrist pitch)") == 0 && why.find("L3") != std::string::npos, why.c_str());

        // case1 planned within the built-in profile's limits: the sender's check passes.
        Scenario c = test::builtin("case1");
        const RobotProfile d = defaultProfile();
        QCOMPARE(applyProfileLimits(d, c.arm), std::string());
        const PlanResult r = plan(c);
        QVERIFY2(r.ok(), r.reason.c_str());
        const PrepareResult pr = preparePath(d, r.path, 20);
        QVERIFY2(pr.ok(), pr.error.c_str());
    }

    void resample_splitsLongMoves_evenly() {
        std::vector<int> src;
        const auto out = resamplePath({Joints{0, 0, 0, 0, 0}, Joints{0, 10, -5, 0, 0}}, 2.0, 0.01, &src);
        QCOMPARE(out.size(), size_t(6));
        for (size_t k = 1; k < out.size(); ++k)
            QVERIFY(std::abs(maxJointDelta(out[k - 1], out[k]) - 2.0) < 1e-9);
        QCOMPARE(src, (std::vector<int>{0, -1, -1, -1, -1, 1}));
        QCOMPARE(out.back()[2], -5.0);
    }

    void resample_decimatesStraightRuns_butKeepsCorners() {
        std::vector<Joints> in;
        for (int i = 0; i <= 100; ++i)
            in.push_back(Joints{0, i * 0.01, -i * 0.005, 0, 0});  // straight, 1 deg
        for (int i = 1; i <= 100; ++i)
            in.push_back(Joints{0, 1.0, -0.5 + i * 0.01, 0, 0});  // corner, straight
        std::vector<int> src;
        const auto out = resamplePath(in, 2.0, 0.01, &src);
        QCOMPARE(out.size(), size_t(3));
        QCOMPARE(src, (std::vector<int>{0, 100, 200}));
        // With a step cap of 0.5 deg the straight runs are split again, never beyond the cap.
        const auto capped = resamplePath(in, 0.5, 0.01, &src);
        for (size_t k = 1; k < capped.size(); ++k)
            QVERIFY(maxJointDelta(capped[k - 1], capped[k]) <= 0.5 + 1e-9);
        QCOMPARE(capped.back(), in.back());
    }

    void prepare_case1_mapsChecksAndPredicts() {
        const Scenario s = test::builtin("case1");
        const PlanResult r = plan(s);
        QVERIFY(r.ok());
        const RobotProfile p = defaultProfile();
        const PrepareResult pr = preparePath(p, r.path, 20);
        QVERIFY2(pr.ok(), pr.error.c_str());
        const PreparedPath& pp = *pr.path;
        QCOMPARE(pp.sourceRows, int(r.path.size()));
        QCOMPARE(pp.waypoints.front(), mapToJoints(p, s.start));
        const Joints goal = mapToJoints(p, s.goal);
        for (size_t i = 0; i < kAxes; ++i) QVERIFY(std::abs(pp.waypoints.back()[i] - goal[i]) < 1e-6);
        QVERIFY(pp.maxStepDeg <= p.maxStepDeg + 1e-9);
        QVERIFY(pp.maxDeviationDeg <= p.straightTolDeg + 1e-12);
        QVERIFY(pp.waypoints.size() > 2);
        double sum = 0;
        for (const double t : pp.moveSeconds) sum += t;
        QVERIFY(std::abs(sum - pp.seconds) < 1e-9);
        QVERIFY(pp.remainingSeconds(-1) == pp.seconds &&
                pp.remainingSeconds(int(pp.waypoints.size()) - 1) == 0);
        // Slower speed, longer prediction; timeouts grow with the predicted move.
        const PrepareResult slow = preparePath(p, r.path, 5);
        QVERIFY(slow.ok() && slow.path->seconds > pp.seconds);
        QVERIFY(pp.timeoutMs(p, 1) >= int(p.timeoutMarginS * 1000));
    }

    void rapl3_case1_followsThePublicPrograms() {
        const PlanResult r = plan(test::builtin("case1"));
        const RobotProfile p = defaultProfile();
        const PreparedPath pp = *preparePath(p, r.path, 20).path;
        const QString text =
            QString::fromStdString(rapl3Program(p, pp, {"Case study 1 (case1)", "built-in"}));
        const QStringList lines = text.split('\n');
        QVERIFY(lines[0].startsWith(";; hppm-studio RAPL-3 export"));
        QVERIFY(text.contains(";; source scenario: Case study 1 (case1)"));
        QVERIFY(text.contains("every axis within its joint limits"));
        // The forms of the public C500C programs: a float[8] joint array, a precision location set up from
        // the arm before use, the point of control taken before any motion, robot_abort() to stop.
        QVERIFY(text.contains("    float[8] jt\n"));
        QVERIFY(!text.contains("float[5]") && !text.contains("{{") && !text.contains("] path"));
        const auto at = [&](const char* s) { return text.indexOf(QLatin1String(s)); };
        QVERIFY(at("ctl_get()") > 0);
        QVERIFY(at("ctl_get()") < at("loc_class_set(pos, loc_precision)"));
        QVERIFY(at("loc_class_set(pos, loc_precision)") < at("here(pos)"));
        QVERIFY(at("here(pos)") < at("motor_to_joint(pos, jt)"));
        QVERIFY(at("motor_to_joint(pos, jt)") < at("hppm_not_at_start(1,"));
        QVERIFY(at("hppm_not_at_start(5,") < at("speed_set(20)"));
        QVERIFY(at("speed_set(20)") < at("online(ON)") && at("online(ON)") < at("joint_to_motor(jt, pos)"));
        QVERIFY(at("joint_to_motor(jt, pos)") < at("status = move(pos)"));
        QVERIFY(text.lastIndexOf("status = move(pos)") < at("finish()"));
        QVERIFY(text.contains("    robot_abort()\n"));
        QCOMPARE(text.count("joint_to_motor(jt, pos)"), qsizetype(pp.waypoints.size()));
        QCOMPARE(text.count("status = move(pos)"), qsizetype(pp.waypoints.size()));
        // Waypoint 0 is the start (checked against the arm before anything moves), the last the goal.
        QVERIFY(text.contains("    d = jt[1] - 26.565\n"));
        QVERIFY(text.contains("    d = jt[2] + 71.565\n"));
        const int first = at(";; waypoint 0 of");
        QVERIFY(first > at("online(ON)"));
        QVERIFY(text.mid(first).startsWith(
            QStringLiteral(
                ";; waypoint 0 of %1, path row 0, at 0.00 s\n    jt[0] = 0.000\n    jt[1] = 26.565\n"
                "    jt[2] = -71.565\n    jt[3] = 90.000\n    jt[4] = 0.000\n")
                .arg(pp.waypoints.size())));
        const int last = text.lastIndexOf(";; waypoint ");
        QVERIFY(text.mid(last).contains("    jt[1] = 63.435\n    jt[2] = -18.435\n    jt[3] = 0.000\n"));
        QVERIFY(text.trimmed().endsWith("finish()\nend main"));
    }

    // Golden file: the export of a fixed path (Case 1's planned path, stored as CSV so a planner change
    // does not move it) with the built-in profile at 20 %, byte for byte. To regenerate after an intended
    // change of the output: HPPM_UPDATE_GOLDEN=1 build/tests/tst_robot_path rapl3_goldenFile (rewrites
    // tests/fixtures/rapl3/case1.r3; review the diff before committing it).
    void rapl3_goldenFile() {
        const QString dir = QStringLiteral(HPPM_FIXTURES "/rapl3/");
        const io::PathLoad path = io::loadPathCsv(dir + "case1-path.csv");
        QVERIFY2(path.ok(), path.error.c_str());
        QCOMPARE(path.table.rows.size(), size_t(147));
        const RobotProfile p = defaultProfile();
        const PrepareResult pr = preparePath(p, path.table.rows, 20);
        QVERIFY2(pr.ok(), pr.error.c_str());
        const QByteArray text = QByteArray::fromStdString(rapl3Program(
            p, *pr.path, {"Case study 1 (case1), path tests/fixtures/rapl3/case1-path.csv", "built-in"}));
        QFile golden(dir + "case1.r3");
        if (qEnvironmentVariableIntValue("HPPM_UPDATE_GOLDEN") == 1) {
            QVERIFY(golden.open(QIODevice::WriteOnly | QIODevice::Truncate));
            golden.write(text);
            QSKIP("golden file rewritten: review its diff");
        }
        QVERIFY2(golden.open(QIODevice::ReadOnly), qPrintable(golden.fileName()));
        const QByteArray want = golden.readAll();
        if (text != want) {
            // Name the first line that differs.
            const QList<QByteArray> a = text.split('\n'), b = want.split('\n');
            qsizetype i = 0;
            while (i < a.size() && i < b.size() && a[i] == b[i]) ++i;
            QFAIL(qPrintable(QStringLiteral("export differs from %1 at line %2:\n  got:  %3\n  want: %4")
                                 .arg(golden.fileName())
                                 .arg(i + 1)
                                 .arg(QString::fromUtf8(i < a.size() ? a[i] : "<end>"),
                                      QString::fromUtf8(i < b.size() ? b[i] : "<end>"))));
        }
    }

    void rapl3_refusesWhatTheChecksRefuse() {
        const RobotProfile p = defaultProfile();
        PreparedPath pp = *preparePath(p, {w3(30, 0, 0), w3(60, 0, 0)}, 20).path;
        QVERIFY(!rapl3Program(p, pp, {"s", "p"}).empty());
        PreparedPath fast = pp;
        fast.speedPct = p.speedCapPct + 1;
        QVERIFY_THROWS_EXCEPTION(std::invalid_argument, rapl3Program(p, fast, {"s", "p"}));
        PreparedPath outside = pp;
        outside.waypoints.back()[2] = p.axes[2].maxDeg + 1;  // elbow beyond its limit
        try {
            rapl3Program(p, outside, {"s", "p"});
            QFAIL("a waypoint outside the joint limits was written");
        } catch (const std::invalid_argument& e) {
            QVERIFY2(QString::fromStdString(e.what()).contains("axis 3"), e.what());
        }
        PreparedPath empty = pp;
        empty.waypoints.clear();
        QVERIFY_THROWS_EXCEPTION(std::invalid_argument, rapl3Program(p, empty, {"s", "p"}));
    }

    void rowTimes_matchThePredictionOfWhatIsSent() {
        const PlanResult r = plan(test::builtin("case1"));
        const RobotProfile p = defaultProfile();
        for (const int speed : {5, 20, p.speedCapPct}) {
            const PreparedPath pp = *preparePath(p, r.path, speed).path;
            const std::vector<double> t = pathRowTimes(p, r.path, speed);
            QCOMPARE(t.size(), r.path.size());
            QCOMPARE(t.front(), 0.0);
            QVERIFY2(std::abs(t.back() - pp.seconds) < 1e-9, qPrintable(QString::number(t.back())));
            // Every sent row is reached at its waypoint's predicted time; time never runs back.
            double clock = 0;
            for (size_t k = 0; k < pp.waypoints.size(); ++k) {
                clock += pp.moveSeconds[k];
                if (pp.sourceRow[k] >= 0)
                    QVERIFY(std::abs(t[static_cast<size_t>(pp.sourceRow[k])] - clock) < 1e-9);
            }
            for (size_t i = 1; i < t.size(); ++i) QVERIFY(t[i] >= t[i - 1]);
        }
        QVERIFY(pathRowTimes(p, r.path, 5).back() > pathRowTimes(p, r.path, 20).back());
    }

    void rowTimes_dropped_and_unmappable() {
        const RobotProfile p = defaultProfile();
        // A straight joint-space run: the decimation drops the middle rows; they get times in between, by
        // distance (0.3 of the 1.5 deg is a fifth of the way).
        const std::vector<Vec> line{w3(30, 0, 0), w3(30.3, 0, 0), w3(30.6, 0, 0), w3(31.5, 0, 0)};
        const PreparedPath pp = *preparePath(p, line, 20).path;
        QCOMPARE(pp.waypoints.size(), size_t(2));  // only the ends are sent
        const std::vector<double> t = pathRowTimes(p, line, 20);
        QCOMPARE(t.size(), size_t(4));
        QVERIFY(std::abs(t[3] - pp.seconds) < 1e-12);
        QVERIFY(std::abs(t[1] - pp.seconds / 5) < 1e-12 && std::abs(t[2] - 2 * pp.seconds / 5) < 1e-12);
        // Beyond the joint limits it still has a time (the animation plays it), as preparePath refuses it.
        const std::vector<Vec> outside{w3(30, 0, 0), w3(60, 0, 0), w3(60, 70, 0)};
        QVERIFY(!preparePath(p, outside, 20).ok());
        QCOMPARE(pathRowTimes(p, outside, 20).size(), size_t(3));
        // What cannot be timed: too few links, speed above the cap, an empty path, a non-finite row.
        QVERIFY(pathRowTimes(p, {Vec::Zero(2), Vec::Ones(2)}, 20).empty());
        QVERIFY(pathRowTimes(p, line, p.speedCapPct + 1).empty());
        QVERIFY(pathRowTimes(p, {}, 20).empty());
        Vec bad = w3(1, 2, 3);
        bad[0] = std::nan("");
        QVERIFY(pathRowTimes(p, {w3(0, 0, 0), bad}, 20).empty());
    }

    void prepare_refusesSpeedAboveCap_andLimitViolations() {
        const RobotProfile p = defaultProfile();
        const std::vector<Vec> rows{w3(30, 0, 0), w3(60, 0, 0)};
        QVERIFY(preparePath(p, rows, 20).ok());
        const PrepareResult fast = preparePath(p, rows, p.speedCapPct + 1);
        QVERIFY(!fast.ok() && QString::fromStdString(fast.error).contains("speed cap"));
        QVERIFY(!preparePath(p, rows, 0).ok());
        const PrepareResult lim = preparePath(p, {w3(30, 0, 0), w3(60, 0, 0), w3(60, 70, 0)}, 20);
        QVERIFY(!lim.ok());
        QVERIFY(lim.violation && lim.violation->waypoint == 2 && lim.violation->axis == 3);
        QVERIFY2(QString::fromStdString(lim.error).contains("axis 3 (elbow)"), lim.error.c_str());
        QVERIFY(!preparePath(p, {}, 20).ok());
        Vec bad = w3(1, 2, 3);
        bad[1] = std::nan("");
        QVERIFY(!preparePath(p, {bad}, 20).ok());
    }

    void profileJson_roundTrips() {
        RobotProfile p = defaultProfile();
        p.axes[2].sign = -1;
        p.axes[1].offsetDeg = 12.5;
        p.serial.baud = 115200;
        const ProfileLoad l = parseProfile(profileJson(p), "mem");
        QVERIFY2(l.ok(), l.error.c_str());
        QCOMPARE(profileJson(*l.profile), profileJson(p));
        QVERIFY(parseProfile("{}", "empty").ok());  // everything defaults
        QVERIFY(loadProfile(QString()).ok());
    }

    void profileJson_errorsNameTheField_data() {
        QTest::addColumn<QByteArray>("json");
        QTest::addColumn<QString>("field");
        QTest::newRow("unknown key") << QByteArray(R"({"speedcap": 3})") << "speedcap: unknown key";
        QTest::newRow("wrong type") << QByteArray(R"({"max_step_deg": "x"})")
                                    << "max_step_deg: must be a number";
        QTest::newRow("axes count") << QByteArray(R"({"axes": [{}]})") << "axes: must be an array of 5";
        QTest::newRow("axis min>max")
            << QByteArray(R"({"axes": [{}, {}, {"min_deg": 10, "max_deg": 5}, {}, {}]})")
            << "axes[2].max_deg";
        QTest::newRow("axis key") << QByteArray(R"({"axes": [{}, {"lenght": 1}, {}, {}, {}]})")
                                  << "axes[1].lenght: unknown key";
        QTest::newRow("sign") << QByteArray(R"({"axes": [{}, {"sign": 2}, {}, {}, {}]})") << "axes[1].sign";
        QTest::newRow("cap") << QByteArray(R"({"speed_cap_pct": 101})") << "speed_cap_pct";
        QTest::newRow("baud") << QByteArray(R"({"serial": {"baud": 1200}})") << "serial.baud";
        QTest::newRow("parity") << QByteArray(R"({"serial": {"parity": "X"}})") << "serial.parity";
        QTest::newRow("ready") << QByteArray(R"({"ready_deg": [0, 200, 0, 0, 0]})") << "ready_deg[1]";
        QTest::newRow("not json") << QByteArray("{") << "mem: offset";
        QTest::newRow("dup link") << QByteArray(R"({"axes": [{"link": 0}, {}, {}, {}, {}]})")
                                  << "axes[1].link";
    }
    void profileJson_errorsNameTheField() {
        QFETCH(QByteArray, json);
        QFETCH(QString, field);
        const ProfileLoad l = parseProfile(json, "mem");
        QVERIFY(!l.ok());
        QVERIFY2(QString::fromStdString(l.error).contains(field), l.error.c_str());
    }

    void approach_fromAPoseMidPath_isVerified_andEndsAtTheStart() {
        const Scenario s = test::builtin("case1");
        const PlanResult r = plan(s);
        QVERIFY(r.ok());
        const RobotProfile p = defaultProfile();
        const Joints at = asReported(mapToJoints(p, r.path[r.path.size() / 2]));
        const Joints startJ = mapToJoints(p, s.start);
        QVERIFY(maxJointDelta(at, startJ) > 5);  // far from the start: a real move
        const ApproachPlan a = planApproach(s, p, at, s.start, startJ, 20);
        QVERIFY2(a.ok(), a.error.c_str());
        QVERIFY(a.rows.size() > 2);
        QVERIFY(maxJointDelta(a.path->waypoints.front(), at) < 0.01);
        QVERIFY(maxJointDelta(a.path->waypoints.back(), startJ) < 0.01);
        QVERIFY(!checkLimits(p, a.path->waypoints));
        QVERIFY(a.path->maxStepDeg <= p.maxStepDeg + 1e-9);
        // Independently: the planner's rows and what would be sent (mapped back) are collision-free.
        const Vec from = jointsToLinkAngles(p, at, s.dof());
        const VerifyResult vr = verifyRows(s, a.rows, from, s.start);
        QVERIFY2(vr.ok, vr.reason.c_str());
        std::vector<Vec> sent;
        for (const Joints& j : a.path->waypoints) sent.push_back(jointsToLinkAngles(p, j, s.dof()));
        const VerifyResult vs = verifyRows(s, sent, from, s.start);
        QVERIFY2(vs.ok, vs.reason.c_str());
        QVERIFY(a.minClearance > 0);
        qInfo("approach: %zu rows -> %zu waypoints, %.2f s at 20 %%, min clearance %.4f", a.rows.size(),
              a.path->waypoints.size(), a.path->seconds, a.minClearance);
    }

    void approach_isRefused_whenAnAxisOutsideThePlaneIsOff_orThePoseCollides() {
        const Scenario s = test::builtin("case1");
        const RobotProfile p = defaultProfile();
        const Joints startJ = mapToJoints(p, s.start);
        Joints waist = startJ;
        waist[0] = 10;
        ApproachPlan a = planApproach(s, p, waist, s.start, startJ, 20);
        QVERIFY(!a.ok());
        QVERIFY2(a.error.find("axis 1 (waist)") != std::string::npos, a.error.c_str());
        // A pose in collision (found by sweeping the shoulder): the planner's own reason comes back.
        std::optional<Joints> hit;
        for (double sh = 0; sh <= 110 && !hit; sh += 2) {
            Joints j = startJ;
            j[1] = sh;
            Scenario t = s;
            t.start = jointsToLinkAngles(p, j, s.dof());
            if (validateScenario(t)) hit = j;
        }
        QVERIFY(hit);
        a = planApproach(s, p, *hit, s.start, startJ, 20);
        QVERIFY(!a.ok());
        QVERIFY2(a.error.find("no verified approach") != std::string::npos, a.error.c_str());
        // A scenario arm with more links than the profile drives: the pose is not known.
        QVERIFY(approachObstacle(p, startJ, 6).find("6 links") != std::string::npos);
        QVERIFY(approachObstacle(p, startJ, 3).empty());
    }
};

QTEST_APPLESS_MAIN(TestRobotPath)
#include "tst_robot_path.moc"
