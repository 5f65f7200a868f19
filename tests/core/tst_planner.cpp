// The planner reproduces the paper's case studies and keeps its promises (plane, orientation, statuses).

#include <QtTest>
#include <atomic>
#include <numeric>
#include <tuple>

#include "../TestUtil.h"
#include "hppm/method/Planner.h"

using namespace hppm;

class TestPlanner : public QObject {
    Q_OBJECT
private slots:
    void case1_paperSettings_reachesGoalIn146Spheres() {
        const Scenario s = test::builtin("case1");
        PlanOverrides paper;
        setPaperMode(paper);
        const PlanResult r = plan(s, paper);
        QCOMPARE(statusName(r.status), "reached_goal");
        QVERIFY2(std::abs(r.totals.steps - 146) <= 3, qPrintable(QString::number(r.totals.steps)));
        QVERIFY(r.verify.ok);
        QVERIFY(r.verify.minClearance.clearance > 0);
        QVERIFY(r.verify.maxJointStep < 0.03);
        QVERIFY((r.path.front() - s.start).norm() == 0);
        QVERIFY((r.path.back() - s.goal).norm() == 0);
    }

    void case2_reachesGoalOnlyAfterOtherRoots() {
        const Scenario s = test::builtin("case2");
        PlanOverrides paper;
        setPaperMode(paper);
        const PlanResult r = plan(s, paper);
        QCOMPARE(statusName(r.status), "reached_goal");
        QVERIFY2(r.crossings > 1, qPrintable(QString::number(r.crossings)));
        QVERIFY2(std::abs(r.totals.steps - 323) <= 15, qPrintable(QString::number(r.totals.steps)));
        QVERIFY(r.verify.ok);
        QVERIFY(r.verify.minClearance.clearance > 0);
    }

    void case2_firstCrossingRule_stopsAtAnotherRoot() {
        const Scenario s = test::builtin("case2");
        PlanOverrides o;
        o.firstCrossing = true;
        const PlanResult r = plan(s, o);
        QCOMPARE(statusName(r.status), "other_root");
        QCOMPARE(r.crossings, 1);
        // The paper's loop would return this pose; it is far from the goal.
        QVERIFY((r.path.back() - s.goal).lpNorm<Eigen::Infinity>() > 0.5);
    }

    void case3_printedRows_failWithANamedStatus() {
        const Scenario s = test::builtin("case3");
        const PlanResult r = plan(s);
        QVERIFY(r.status != Status::ReachedGoal);
        QVERIFY(r.status != Status::InvalidInput);
        QVERIFY(!r.reason.empty());
    }

    void case3Tuned_reachesTheObjectThroughTheMaze() {
        const Scenario s = test::builtin("case3-tuned");
        QCOMPARE(s.dof(), 20);
        const PlanResult r = plan(s);
        QVERIFY2(r.ok(), r.reason.c_str());
        QVERIFY(r.crossings >= 1);
        QVERIFY(r.verify.minClearance.clearance > 0);
    }

    void broydenAndNewton_traceTheSameCurve_data() {
        QTest::addColumn<QString>("name");
        QTest::newRow("case1") << "case1";
        QTest::newRow("case2") << "case2";
    }
    void broydenAndNewton_traceTheSameCurve() {
        QFETCH(QString, name);
        const Scenario s = test::builtin(qPrintable(name));
        PlanOverrides b, n;
        b.tracking = Tracking::FullBroyden;  // the correctors belong to the full tracker (the default is the
        n.tracking = Tracking::FullNewton;   // plane one)
        setPaperMode(
            b);  // the same spheres: at a fixed radius (adaptive radii follow each corrector's points)
        setPaperMode(n);
        const PlanResult rb = plan(s, b), rn = plan(s, n);
        QCOMPARE(rb.totals.steps, rn.totals.steps);
        QCOMPARE(rb.path.size(), rn.path.size());
        double worst = 0;
        for (size_t i = 0; i < rb.path.size(); ++i) {
            worst = std::max(worst, (rb.path[i] - rn.path[i]).lpNorm<Eigen::Infinity>());
            worst = std::max(worst, std::abs(rb.lambda[i] - rn.lambda[i]));
        }
        QVERIFY2(worst < 1e-8, qPrintable(QString::number(worst)));
    }

    void everyTrackedPoint_liesOnThePlane_data() {
        QTest::addColumn<QString>("name");
        QTest::addColumn<bool>("paper");
        for (const char* name : {"case1", "case2", "case3"}) {
            QTest::addRow("%s", name) << name << false;
            QTest::addRow("%s-paper", name) << name << true;
        }
    }
    void everyTrackedPoint_liesOnThePlane() {
        QFETCH(QString, name);
        QFETCH(bool, paper);
        Scenario s = test::builtin(qPrintable(name));
        if (paper) s.planner.adaptiveRadius = false;
        const Homotopy h = segmentHomotopy(s, 0);
        const TrackResult t = track(h, s.planner);
        QVERIFY(t.points.size() > 10);
        const auto& pl = h.plane();
        QCOMPARE(pl.d.norm(), 1.0);
        // d spans the null space of the first v - 1 rows.
        QVERIFY((h.aux().topRows(h.dim() - 1) * pl.d).norm() < 1e-12);
        double worstOff = 0, worstG = 0;
        for (const Vec& x : t.points) {
            const double lambda = x[h.dim()];
            const Vec w = x.head(h.dim());
            const double sCoord = pl.sOf(w, lambda);
            worstOff = std::max(worstOff, (w - pl.point(sCoord, lambda)).lpNorm<Eigen::Infinity>());
            // The distance to the curve, to first order: |g| / |grad g|.
            double gs = 0, gl = 0;
            const double g = h.gGrad(sCoord, lambda, gs, gl);
            worstG = std::max(worstG, std::abs(g) / std::hypot(gs, gl));
        }
        QVERIFY2(worstOff < 1e-9, qPrintable(QString::number(worstOff)));
        // Within the corrector's tolerance of the curve (1e-11 in the paper's mode, 1e-7 adaptive).
        const double tol = s.planner.correctorTolerance(s.planner.sphereRadius);
        QVERIFY2(worstG < 10 * tol, qPrintable(QString::number(worstG)));
    }

    void tracker_neverReversesOrientation() {
        const Scenario s = test::builtin("case2");
        const Homotopy h = segmentHomotopy(s, 0);
        const TrackResult t = track(h, s.planner);
        for (size_t i = 2; i + 1 < t.points.size(); ++i) {
            const Vec a = t.points[i] - t.points[i - 1], b = t.points[i + 1] - t.points[i];
            QVERIFY2(a.dot(b) > 0, qPrintable(QString::number(i)));
        }
    }

    void stopPredicate_cancelsPromptly_andProgressIsReported() {
        const Scenario s = test::builtin("case2");
        std::atomic<int> calls{0};
        int progressCalls = 0;
        PlanOverrides paper;  // 325 spheres: long enough for several stop checks
        setPaperMode(paper);
        const PlanResult r = plan(
            s, paper, [&] { return ++calls > 3; }, [&](const TrackProgress&) { ++progressCalls; });
        QCOMPARE(statusName(r.status), "cancelled");
        QVERIFY(progressCalls >= 3);
        QVERIFY(r.totals.steps < 325);
    }

    void maxSteps_isANamedFailure() {
        Scenario s = test::builtin("case1");
        s.planner.maxSteps = 20;
        const PlanResult r = plan(s);
        QCOMPARE(statusName(r.status), "max_steps");
        QCOMPARE(r.totals.steps, 20);
    }

    void viaPoses_oneHomotopyPerSegment() {
        Scenario s = test::builtin("case1");
        // A via pose on Case 1's own path: the joined path visits it and still verifies.
        const PlanResult direct = plan(s);
        QVERIFY(direct.ok());
        s.via.push_back(direct.path[direct.path.size() / 2]);
        const PlanResult r = plan(s);
        QVERIFY2(r.ok(), r.reason.c_str());
        QCOMPARE(static_cast<int>(r.segments.size()), 2);
        bool visits = false;
        for (const Vec& w : r.path) visits = visits || (w - s.via[0]).norm() == 0;
        QVERIFY(visits);
    }

    void crsTwoGoals_visitsTheViaGoal_andVerifies() {
        const Scenario s = test::builtin("crs-two-goals");
        QCOMPARE(static_cast<int>(s.via.size()), 1);
        const PlanResult r = plan(s);
        QVERIFY2(r.ok(), r.reason.c_str());
        QCOMPARE(static_cast<int>(r.segments.size()), 2);
        const int joint = r.segments[1].firstRow - 1;  // last row of segment 1 = the via pose
        QVERIFY((r.path[static_cast<size_t>(joint)] - s.via[0]).norm() == 0);
        QVERIFY(r.verify.minClearance.clearance > 0);
    }

    void perSegmentSettings_eachSegmentUsesItsOwn() {
        // crs-two-goals tuned segment by segment (format version 2): each segment needs its own aux rows,
        // repulsion values and points per link; either segment's settings fail on the other segment.
        const auto load = io::loadScenario(QStringLiteral(HPPM_FIXTURES "/crs-two-goals-v2.json"));
        QVERIFY2(load.ok(), load.error.c_str());
        const Scenario s = *load.scenario;
        QCOMPARE(s.segments.size(), size_t(2));
        const PlanResult ok = plan(s);
        QVERIFY2(ok.ok(), ok.reason.c_str());
        QCOMPARE(ok.segments.size(), size_t(2));
        // The homotopy of each segment is built from that segment's settings.
        for (int k = 0; k < 2; ++k) {
            const Homotopy h = segmentHomotopy(s, k);
            const auto& g = s.segments[static_cast<size_t>(k)];
            QVERIFY((h.aux() - *g.aux).norm() == 0);
            QCOMPARE(h.singularPointCount(),
                     std::accumulate(g.pointsPerLink.begin(), g.pointsPerLink.end(), 0));
            for (size_t j = 0; j < s.obstacles.size(); ++j)
                QCOMPARE(h.implicitObstacles()[j].P, g.repulsion[j]);
            // segmentScenario is the same segment as a scenario of its own.
            const Scenario one = segmentScenario(s, k);
            QVERIFY(one.via.empty() && one.segments.empty());
            QVERIFY((segmentHomotopy(one, 0).aux() - h.aux()).norm() == 0);
            QVERIFY((one.start - s.waypoints()[static_cast<size_t>(k)]).norm() == 0);
            QVERIFY(plan(one).ok());
        }
        Scenario first = s, second = s;
        first.segments[1] = first.segments[0];
        PlanOverrides noBand;  // the stop rule from before the band below lambda = 0
        noBand.lambdaMin = 0.0;
        const PlanResult a = plan(first, noBand);
        QVERIFY(!a.ok());
        QVERIFY2(QString::fromStdString(a.reason).startsWith("segment 2 of 2"), a.reason.c_str());
        // With the band, segment 2 on segment 1's settings dips just below lambda = 0 and goes on to its
        // goal.
        const PlanResult a2 = plan(first);
        QVERIFY2(a2.ok(), a2.reason.c_str());
        QVERIFY(a2.segments.at(1).lambdaMinReached < 0 && a2.segments.at(0).lambdaMinReached == 0);
        second.segments[0] = second.segments[1];
        const PlanResult b = plan(second);
        QVERIFY(!b.ok());
        QVERIFY2(QString::fromStdString(b.reason).startsWith("segment 1 of 2"), b.reason.c_str());
        // Without segments every segment uses the scenario-wide values (here the first segment's).
        Scenario shared = s;
        shared.segments.clear();
        QVERIFY(!plan(shared, noBand).ok());
        QVERIFY(plan(shared).ok());  // as `first`: the band lets segment 2 through
    }

    // The paper's fixed-radius mode is one switch away from the (adaptive) default, with the paper's counts:
    // exactly 146 spheres on Case 1 and 325 on Case 2 (3 crossings), rows at most one radius apart.
    void paperMode_givesThePapersSphereCounts() {
        for (const auto& [name, spheres, crossings] :
             {std::tuple{"case1", 146, 1}, std::tuple{"case2", 325, 3}}) {
            const Scenario s = test::builtin(name);
            QVERIFY(s.planner.adaptiveRadius);  // the built-in says nothing: the default
            PlanOverrides paper;
            setPaperMode(paper);
            const PlanResult r = plan(s, paper);
            QVERIFY2(r.ok(), r.reason.c_str());
            QCOMPARE(r.totals.steps, spheres);
            QCOMPARE(r.crossings, crossings);
            QCOMPARE(r.path.size(), static_cast<size_t>(spheres) + 1);  // one row per sphere, no resampling
            QVERIFY(r.verify.maxJointStep <= s.planner.sphereRadius);
            // The same as saying so in the scenario.
            Scenario fixed = s;
            fixed.planner.adaptiveRadius = false;
            const PlanResult f = plan(fixed);
            QCOMPARE(f.totals.steps, spheres);
            QCOMPARE(f.path.size(), r.path.size());
            for (size_t i = 0; i < f.path.size(); ++i) QCOMPARE((f.path[i] - r.path[i]).norm(), 0.0);
        }
    }

    // The default planner: the adaptive radius (fewer spheres), its path cut back to rows at most one nominal
    // radius apart (the same joint-space-linear motion), verified, from start to goal exactly.
    void defaultPlanner_isAdaptive_rowsOneRadiusApart() {
        for (const char* name : {"case1", "case2", "two-link", "crs-two-goals"}) {
            const Scenario s = test::builtin(name);
            PlanOverrides paper;
            setPaperMode(paper);
            const PlanResult r = plan(s), p = plan(s, paper);
            QVERIFY2(r.ok(), qPrintable(QString("%1: %2").arg(name, r.reason.c_str())));
            QVERIFY2(r.totals.steps < p.totals.steps / 2, name);
            QVERIFY(r.verify.ok);
            QVERIFY2(r.verify.maxJointStep <= s.planner.sphereRadius * (1 + 1e-12),
                     qPrintable(QString("%1: %2").arg(name).arg(r.verify.maxJointStep)));
            QVERIFY(r.path.size() > static_cast<size_t>(r.totals.steps));  // rows were added between spheres
            QCOMPARE(r.path.size(), r.lambda.size());
            QCOMPARE(r.path.size(), r.segment.size());
            QCOMPARE((r.path.front() - s.start).norm(), 0.0);
            QCOMPARE((r.path.back() - s.goal).norm(), 0.0);
            for (size_t i = 1; i < r.segment.size(); ++i) QVERIFY(r.segment[i] >= r.segment[i - 1]);
            for (size_t k = 0; k < r.segments.size(); ++k) {
                const auto row = static_cast<size_t>(r.segments[k].firstRow);
                QCOMPARE(r.segment[row], static_cast<int>(k));
            }
        }
    }

    void adaptiveRadius_fewerSpheres_stillVerified() {
        const Scenario s = test::builtin("case1");
        PlanOverrides o;
        o.adaptiveRadius = true;
        const PlanResult r = plan(s, o);
        QVERIFY2(r.ok(), r.reason.c_str());
        QVERIFY(r.totals.steps < 146);
    }

    // One settings struct: an override replaces exactly the field of the same name, and plan() runs with
    // what applied() gives (the same run as the scenario edited to those values).
    void applied_replacesOnlyTheSetFields() {
        const Scenario s = test::builtin("case1");
        PlanOverrides o;
        QCOMPARE(applied(s.planner, o).sphereRadius, s.planner.sphereRadius);
        QCOMPARE(applied(s.planner, o).adaptiveRadius, s.planner.adaptiveRadius);
        o.sphereRadius = 0.05;
        o.adaptiveRadius = !s.planner.adaptiveRadius;
        QVERIFY(s.planner.tracking != Tracking::FullNewton);
        o.tracking = Tracking::FullNewton;
        o.maxSteps = 77;
        o.maxCrossings = 3;
        o.lambdaMin = -0.5;
        o.stepGuard = false;
        o.firstCrossing = true;
        const PlannerSettings a = applied(s.planner, o);
        QCOMPARE(a.sphereRadius, 0.05);
        QCOMPARE(a.adaptiveRadius, !s.planner.adaptiveRadius);
        QVERIFY(a.tracking == Tracking::FullNewton);
        QCOMPARE(a.maxSteps, 77);
        QCOMPARE(a.maxCrossings, 3);
        QCOMPARE(a.lambdaMin, -0.5);
        QCOMPARE(a.stepGuard, false);
        QCOMPARE(a.firstCrossing, true);
        QCOMPARE(a.pointsPerLink, s.planner.pointsPerLink);  // not overridable: the scenario's
        QCOMPARE(a.safetyMargin, s.planner.safetyMargin);
        QCOMPARE(a.maxRadius(), 0.5);  // the adaptive bounds follow the radius in use
        QCOMPARE(a.minRadius(), 1e-6);
        QCOMPARE(s.planner.maxRadius(), std::max(10 * s.planner.sphereRadius, 0.2));
        // plan() with overrides = plan() of the scenario edited to the applied settings.
        PlanOverrides paper;
        setPaperMode(paper);
        paper.sphereRadius = 0.03;
        Scenario edited = s;
        edited.planner = applied(s.planner, paper);
        const PlanResult r1 = plan(s, paper), r2 = plan(edited);
        QVERIFY2(r1.ok(), r1.reason.c_str());
        QCOMPARE(r1.totals.steps, r2.totals.steps);
        QCOMPARE(r1.path.size(), r2.path.size());
        for (size_t i = 0; i < r1.path.size(); ++i) QVERIFY(r1.path[i] == r2.path[i]);
        QVERIFY(r1.totals.steps < 146);  // a larger fixed radius: fewer spheres than the paper's 146
    }

    // The tracker's tunables are not in the file, but a run with a bad one ends as invalid input naming it
    // instead of crashing (progressEvery 0 would divide by zero).
    void badTunable_isInvalidInputNamingIt() {
        Scenario s = test::builtin("case1");
        s.planner.progressEvery = 0;
        PlanResult r = plan(s);
        QCOMPARE(statusName(r.status), "invalid_input");
        QVERIFY2(r.reason.find("progressEvery") != std::string::npos, r.reason.c_str());
        s = test::builtin("case1");
        s.planner.tolerance = std::nan("");
        r = plan(s);
        QCOMPARE(statusName(r.status), "invalid_input");
        QVERIFY2(r.reason.find("tolerance") != std::string::npos, r.reason.c_str());
        s = test::builtin("case1");
        s.planner.adaptiveTolerance = -1;
        r = plan(s);
        QCOMPARE(statusName(r.status), "invalid_input");
        QVERIFY2(r.reason.find("adaptiveTolerance") != std::string::npos, r.reason.c_str());
    }

    // The adaptive radius's looser corrector tolerance takes the same spheres to the same verified goal with
    // fewer corrector iterations; the fixed radius keeps the paper's tolerance.
    void adaptiveTolerance_sameSpheres_fewerIterations_data() {
        QTest::addColumn<QString>("name");
        for (const char* name : {"case1", "case2", "crs-two-goals", "two-link"})
            QTest::addRow("%s", name) << name;
    }
    void adaptiveTolerance_sameSpheres_fewerIterations() {
        QFETCH(QString, name);
        Scenario s = test::builtin(qPrintable(name));
        QVERIFY(s.planner.adaptiveRadius);
        QCOMPARE(s.planner.correctorTolerance(s.planner.sphereRadius), s.planner.adaptiveTolerance);
        const PlanResult loose = plan(s);
        s.planner.adaptiveTolerance = s.planner.tolerance;
        const PlanResult tight = plan(s);
        QVERIFY2(loose.ok() && tight.ok(), (loose.reason + " / " + tight.reason).c_str());
        QCOMPARE(loose.totals.steps, tight.totals.steps);
        QVERIFY2(loose.totals.correctorIterations < tight.totals.correctorIterations,
                 qPrintable(QString("%1 vs %2")
                                .arg(loose.totals.correctorIterations)
                                .arg(tight.totals.correctorIterations)));
        s.planner.adaptiveRadius = false;
        QCOMPARE(s.planner.correctorTolerance(s.planner.sphereRadius), s.planner.tolerance);
        // A halved sphere keeps its point well inside it: at most r / 1000.
        s.planner.adaptiveRadius = true;
        s.planner.adaptiveTolerance = 1e-7;
        QCOMPARE(s.planner.correctorTolerance(1e-6), 1e-9);
    }

    void defaultAux_hasTheChosenNullSpace() {
        const Scenario s = test::builtin("case2");
        const Mat A = defaultAux(s.start, s.goal);
        const Homotopy h(s.arm, s.obstacles, s.planner.pointsPerLink, 0.0, A, s.start, s.goal);
        QVERIFY((A.topRows(A.rows() - 1) * h.plane().d).norm() < 1e-12);
        QVERIFY(std::abs(h.plane().d.dot(s.start - s.goal)) < 1e-12);
        QVERIFY(std::abs(h.plane().c) > 0.5);
    }
};

QTEST_APPLESS_MAIN(TestPlanner)
#include "tst_planner.moc"
