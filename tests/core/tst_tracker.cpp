// The tracker's contract after the performance work: the same curve as before (recorded reference points),
// the plane tracker traces the same points as the full tracker, and the loop allocates nothing per step.

#include <Eigen/Cholesky>
#include <QJsonArray>
#include <QtTest>
#include <limits>

#include "../TestUtil.h"
#include "AllocHook.h"
#include "hppm/io/Builtins.h"
#include "hppm/io/PathCsv.h"
#include "hppm/io/Report.h"
#include "hppm/io/ScenarioJson.h"
#include "hppm/method/Planner.h"

using namespace hppm;

class TestTracker : public QObject {
    Q_OBJECT

    static io::PathTable reference(const Scenario& s, const QString& file) {
        const auto r = io::loadPathCsv(QStringLiteral(HPPM_FIXTURES "/tracker/") + file, &s.arm);
        if (!r.ok()) qFatal("%s", r.error.c_str());
        return r.table;
    }
    // Largest difference between a plan's rows (and lambda) and a reference table; -1 if the row counts
    // differ.
    static Scenario fixture(const char* file) {
        const auto r = io::loadScenario(QStringLiteral(HPPM_FIXTURES "/") + QString::fromLatin1(file));
        if (!r.ok()) qFatal("%s", r.error.c_str());
        return *r.scenario;
    }
    static double lowestLambda(const PlanResult& r) {
        return r.lambda.empty() ? 0.0 : *std::min_element(r.lambda.begin(), r.lambda.end());
    }
    // The tracker's own points of a single-segment plan as rows (plan() adds rows between adaptive spheres).
    static PlanResult trackerRows(const Scenario& s, const PlanOverrides& o) {
        const TrackResult t = track(segmentHomotopy(s, 0), applied(s.planner, o));
        PlanResult r;
        for (const Vec& x : t.points) {
            r.path.emplace_back(x.head(s.dof()));
            r.lambda.push_back(x[s.dof()]);
        }
        return r;
    }
    // How far x = (w, lambda) is from the curve H = 0: the length of the least-norm Newton step
    // J^T (J J^T)^-1 H (first order), inf-norm.
    static double distanceToCurve(const Homotopy& h, const Vec& x) {
        Vec hv;
        Mat J(h.dim(), h.dim() + 1);
        h.HJ(x, hv, J);
        const Mat JJt = J * J.transpose();
        return (J.transpose() * JJt.ldlt().solve(hv)).lpNorm<Eigen::Infinity>();
    }
    static double worstDifference(const PlanResult& r, const io::PathTable& t) {
        if (r.path.size() != t.rows.size()) return -1;
        double worst = 0;
        for (size_t i = 0; i < r.path.size(); ++i) {
            worst = std::max(worst, (r.path[i] - t.rows[i]).lpNorm<Eigen::Infinity>());
            worst = std::max(worst, std::abs(r.lambda[i] - t.lambda[i]));
        }
        return worst;
    }

private slots:
    // The reference CSVs were written by `hppm plan CASE --out` before the tracker was restructured (commit
    // fc53bc8); the curve must not move.
    void sameCurveAsBefore_data() {
        QTest::addColumn<QString>("name");
        QTest::addColumn<QString>("mode");
        for (const char* c : {"case1", "case2", "case3"}) {
            for (const char* m : {"broyden", "newton", "adaptive", "plane"})
                QTest::newRow(qPrintable(QString("%1-%2").arg(c, m))) << c << m;
        }
    }
    void sameCurveAsBefore() {
        QFETCH(QString, name);
        QFETCH(QString, mode);
        const Scenario s = test::builtin(qPrintable(name));
        PlanOverrides o;
        QString file = name + "-broyden.csv";
        o.tracking = mode == "plane"    ? Tracking::Plane
                     : mode == "newton" ? Tracking::FullNewton
                                        : Tracking::FullBroyden;  // the other modes are the full tracker's
        const bool adaptive = mode == "adaptive";
        if (adaptive) {
            o.adaptiveRadius = true;
            file = name + "-adaptive.csv";
        } else {
            setPaperMode(o);  // the references were recorded at the paper's fixed radius
        }
        // The adaptive references are the tracker's points (plan() now adds rows between its spheres).
        auto run = [&] { return adaptive ? trackerRows(s, o) : plan(s, o); };
        o.lambdaMin = 0.0;  // the references were recorded with the stop rule from before the band
        const PlanResult r = run();
        const io::PathTable ref = reference(s, file);
        QCOMPARE(r.path.size(), ref.rows.size());
        const double worst = worstDifference(r, ref);
        QVERIFY2(worst >= 0 && worst < 1e-8, qPrintable(QString::number(worst)));
        // With the default band the curve is the same up to there; case 3, which dips, goes on from it.
        o.lambdaMin.reset();
        const PlanResult b = run();
        QVERIFY(b.path.size() >= ref.rows.size());
        QCOMPARE(b.path.size() > ref.rows.size(), name == "case3");
        for (size_t i = 0; i < ref.rows.size(); ++i) {
            QVERIFY((b.path[i] - ref.rows[i]).lpNorm<Eigen::Infinity>() < 1e-8);
            QVERIFY(std::abs(b.lambda[i] - ref.lambda[i]) < 1e-8);
        }
    }

    // Plane tracker vs full tracker directly, with and without the step guard and the adaptive radius, on
    // every built-in, segment by segment. Every point either run takes is a point of the full system's curve
    // (|H| < 1e-9: the plane reduction tracks the same curve). At the fixed radius both take the same
    // spheres: the same status, the same points to 1e-8. With the adaptive radius both correctors are held to
    // the fixed radius's tolerance (1e-11; at the adaptive default, 1e-7, their points differ by about 2e-7
    // and the radius rule, which reads them, may take another radius). Then they take the same spheres too,
    // up to where a large sphere (up to 0.2) is rejected by one corrector and solved by the other (Broyden
    // from the chord fails to converge where Newton from the plane's quadratic predictor does): from there
    // they may part, and only there. That point must be a sphere of the same centre whose radius one run
    // halved.
    void planeTracker_tracesTheSamePoints_data() {
        QTest::addColumn<QString>("name");
        QTest::addColumn<bool>("guard");
        QTest::addColumn<bool>("adaptive");
        for (const QString& c : io::builtinScenarioNames()) {
            for (const bool adaptive : {false, true}) {
                const QString a = adaptive ? "-adaptive" : "";
                QTest::newRow(qPrintable(c + "-guard" + a)) << c << true << adaptive;
                QTest::newRow(qPrintable(c + "-noguard" + a)) << c << false << adaptive;
            }
        }
    }
    void planeTracker_tracesTheSamePoints() {
        QFETCH(QString, name);
        QFETCH(bool, guard);
        QFETCH(bool, adaptive);
        const Scenario s = test::builtin(qPrintable(name));
        PlanOverrides o;
        o.stepGuard = guard;
        o.adaptiveRadius = adaptive;
        PlannerSettings full = applied(s.planner, o);
        if (adaptive) full.adaptiveTolerance = full.tolerance;
        PlannerSettings pl = full;
        full.tracking = Tracking::FullBroyden;
        pl.tracking = Tracking::Plane;
        double worst = 0, worstH = 0;
        size_t compared = 0;
        for (int k = 0; k < s.segmentCount(); ++k) {
            const Homotopy h = segmentHomotopy(s, k);
            const TrackResult a = track(h, full), b = track(h, pl);
            for (const TrackResult* t : {&a, &b}) {
                for (const Vec& x : t->points) worstH = std::max(worstH, distanceToCurve(h, x));
            }
            const size_t n = std::min(a.points.size(), b.points.size());
            size_t i = 0;
            for (; i < n && (a.points[i] - b.points[i]).lpNorm<Eigen::Infinity>() < 1e-8; ++i)
                worst = std::max(worst, (a.points[i] - b.points[i]).lpNorm<Eigen::Infinity>());
            compared += i;
            if (i == a.points.size() && i == b.points.size()) {  // the same spheres throughout
                QCOMPARE(statusName(b.status), statusName(a.status));
                QCOMPARE(b.stats.steps, a.stats.steps);
                QCOMPARE(b.crossings.size(), a.crossings.size());
                if (a.status != Status::ReachedGoal) break;
                continue;
            }
            // They part at point i: only with the adaptive radius, and only where one run halved the radius
            // of the same sphere (around point i - 1) that the other took.
            QVERIFY2(adaptive,
                     qPrintable(QStringLiteral("segment %1: the trackers part at point %2").arg(k).arg(i)));
            QVERIFY(i >= 1 && i < n);
            const double ra = (a.points[i] - a.points[i - 1]).norm(),
                         rb = (b.points[i] - b.points[i - 1]).norm();
            const double ratio = std::max(ra, rb) / std::min(ra, rb);
            const double halvings = std::log2(ratio);
            qInfo(
                "%s segment %d: the trackers part at point %zu (lambda %.4g): radius %.4g (full) vs %.4g "
                "(plane)",
                qPrintable(name), k, i, a.points[i - 1][h.dim()], ra, rb);
            // Either one run halved the radius of the sphere the other took, or the same sphere meets the
            // curve at two points and the two correctors found different ones (both on the curve, above).
            const bool halved = halvings > 0.5 && std::abs(halvings - std::round(halvings)) < 1e-6;
            const bool otherIntersection = ratio < 1 + 1e-6 && (a.points[i] - b.points[i]).norm() > 0.1 * ra;
            QVERIFY2(halved || otherIntersection, qPrintable(QStringLiteral("radius ratio %1").arg(ratio)));
            break;
        }
        qInfo(
            "%s: plane vs full, worst difference %.3g over %zu common points, distance to the curve <= %.3g",
            qPrintable(name), worst, compared, worstH);
        QVERIFY2(worst < 1e-8, qPrintable(QString::number(worst)));
        QVERIFY2(worstH < 1e-9, qPrintable(QString::number(worstH)));
    }

    // Allocations of a run do not grow with its number of steps (the output buffer is reserved up front).
    void trackingLoop_allocatesNothingPerStep_data() {
        QTest::addColumn<QString>("name");
        QTest::addColumn<int>("tracking");
        for (const char* c : {"case1", "case2"}) {
            QTest::newRow(qPrintable(QString(c) + "-broyden")) << c << int(Tracking::FullBroyden);
            QTest::newRow(qPrintable(QString(c) + "-newton")) << c << int(Tracking::FullNewton);
            QTest::newRow(qPrintable(QString(c) + "-plane")) << c << int(Tracking::Plane);
        }
    }
    void trackingLoop_allocatesNothingPerStep() {
        if (!bench::allocHookActive()) QSKIP("sanitizer build: ASan owns malloc, no allocation counts");
        QFETCH(QString, name);
        QFETCH(int, tracking);
        const Scenario s = test::builtin(qPrintable(name));
        const Homotopy h = segmentHomotopy(s, 0);
        std::vector<double> flat;
        flat.reserve(100000);
        auto allocations = [&](int steps) {
            PlannerSettings o = s.planner;
            o.tracking = static_cast<Tracking>(tracking);
            o.maxSteps = steps;
            o.adaptiveRadius = false;  // the paper's fixed radius: 100 spheres stay short of the goal
            bench::allocStart();
            const TrackResult r = trackFlat(h, o, flat, {}, {}, 0);
            const auto c = bench::allocStop();
            if (r.status != Status::MaxSteps || !r.crossings.empty())
                qFatal("expected a plain max_steps run");
            if (c.allocations == 0) qFatal("the allocation hook counted nothing: is it linked?");
            return c.allocations;
        };
        const long long few = allocations(10), many = allocations(100);
        QVERIFY2(few == many,
                 qPrintable(QString("%1 allocations for 10 steps, %2 for 100").arg(few).arg(many)));
    }

    // The paper's mode (fixed radius 0.02, the paper's settings) gives exactly the recorded sphere counts on
    // Cases 1 and 2 with either tracker: 146 spheres and 1 crossing, 325 spheres and 3 crossings.
    void paperMode_exactSphereCounts_data() {
        QTest::addColumn<QString>("name");
        QTest::addColumn<bool>("plane");
        QTest::addColumn<int>("spheres");
        QTest::addColumn<int>("crossings");
        for (bool plane : {true, false}) {
            const char* t = plane ? "-plane" : "-full";
            QTest::newRow(qPrintable(QString("case1") + t)) << "case1" << plane << 146 << 1;
            QTest::newRow(qPrintable(QString("case2") + t)) << "case2" << plane << 325 << 3;
        }
    }
    void paperMode_exactSphereCounts() {
        QFETCH(QString, name);
        QFETCH(bool, plane);
        QFETCH(int, spheres);
        QFETCH(int, crossings);
        const Scenario s = test::builtin(qPrintable(name));
        PlanOverrides o;
        o.adaptiveRadius = false;
        o.sphereRadius = 0.02;
        o.tracking = plane ? Tracking::Plane : Tracking::FullBroyden;
        const PlanResult r = plan(s, o);
        QVERIFY2(r.ok(), r.reason.c_str());
        QCOMPARE(r.totals.steps, spheres);
        QCOMPARE(r.crossings, crossings);
        QCOMPARE(r.totals.rejected, 0);
        // One model shared by two workspaces: the same points, bit for bit.
        const Homotopy h = segmentHomotopy(s, 0);
        const PlannerSettings t = applied(s.planner, o);
        TrackWorkspace a(h, t), b(h, t);
        std::vector<double> fa, fb;
        TrackResult ra, rb;
        trackInto(h, a, t, fa, ra);
        trackInto(h, b, t, fb, rb);
        QCOMPARE(ra.stats.steps, spheres);
        QVERIFY(fa == fb);
        QCOMPARE(fa.size(), r.path.size() * static_cast<size_t>(s.dof() + 1));
    }

    // No heap allocation in a run on a reused workspace: once a workspace, a point buffer and a result have
    // served a run, the same run (to the goal, crossings, reason text and all) and a shorter one allocate
    // nothing.
    void reusedWorkspace_runAllocatesNothing_data() {
        QTest::addColumn<QString>("name");
        QTest::addColumn<bool>("plane");
        QTest::addColumn<bool>("adaptive");
        for (const char* c : {"case1", "case2", "case3-tuned"}) {
            QTest::newRow(qPrintable(QString(c) + "-plane")) << c << true << false;
            QTest::newRow(qPrintable(QString(c) + "-full")) << c << false << false;
            QTest::newRow(qPrintable(QString(c) + "-adaptive")) << c << true << true;
        }
    }
    void reusedWorkspace_runAllocatesNothing() {
        if (!bench::allocHookActive()) QSKIP("sanitizer build: ASan owns malloc, no allocation counts");
        QFETCH(QString, name);
        QFETCH(bool, plane);
        QFETCH(bool, adaptive);
        const Scenario s = test::builtin(qPrintable(name));
        const Homotopy h = segmentHomotopy(s, 0);
        PlannerSettings o = s.planner;
        o.tracking = plane ? Tracking::Plane : Tracking::FullBroyden;
        o.adaptiveRadius = adaptive;
        TrackWorkspace ws(h, o);
        std::vector<double> flat;
        TrackResult first, again;
        trackInto(h, ws, o, flat, first);  // set-up: sizes the point buffer and the result
        QCOMPARE(statusName(first.status), "reached_goal");
        const std::vector<double> points = flat;
        again = first;
        bench::allocStart();
        trackInto(h, ws, o, flat, again);
        const auto full = bench::allocStop();
        QCOMPARE(full.allocations, 0LL);
        QCOMPARE(statusName(again.status), "reached_goal");
        QCOMPARE(again.reason, first.reason);
        QCOMPARE(again.crossings.size(), first.crossings.size());
        QVERIFY(flat == points);
        PlannerSettings shorter = o;
        shorter.maxSteps = 10;
        bench::allocStart();
        trackInto(h, ws, shorter, flat, again);
        const auto part = bench::allocStop();
        QCOMPARE(part.allocations, 0LL);
        QCOMPARE(statusName(again.status), "max_steps");
        QVERIFY2(again.reason.rfind("step limit 10 reached at lambda = ", 0) == 0, again.reason.c_str());
    }

    // The tracker's working memory (its workspace and whatever a run on it allocates; the model and the
    // output excluded), measured with the allocation hook: within the targets of 2 KB on Case 1 and 16 KB on
    // the 20-link case3-tuned for the default (plane) tracker; the workspace reports the bytes it holds.
    void workingMemory_withinTargets_data() {
        QTest::addColumn<QString>("name");
        QTest::addColumn<bool>("plane");
        QTest::addColumn<long long>("limit");
        QTest::newRow("case1-plane") << "case1" << true << 2048LL;
        QTest::newRow("case3-tuned-plane") << "case3-tuned" << true << 16384LL;
        QTest::newRow("case1-full") << "case1" << false << -1LL;
        QTest::newRow("case3-tuned-full") << "case3-tuned" << false << -1LL;
    }
    void workingMemory_withinTargets() {
        if (!bench::allocHookActive()) QSKIP("sanitizer build: ASan owns malloc, no allocation counts");
        QFETCH(QString, name);
        QFETCH(bool, plane);
        QFETCH(long long, limit);
        const Scenario s = test::builtin(qPrintable(name));
        PlannerSettings o = s.planner;
        o.tracking = plane ? Tracking::Plane : Tracking::FullBroyden;
        bench::allocStart();
        const Homotopy h = segmentHomotopy(s, 0);
        const long long model = bench::allocStop().peak;
        std::vector<double> flat;
        TrackResult out;
        {
            TrackWorkspace sizing(h, o);
            trackInto(h, sizing, o, flat, out);
        }
        bench::allocStart();
        std::size_t held = 0;
        {
            TrackWorkspace ws(h, o);
            held = ws.bytes();
            trackInto(h, ws, o, flat, out);
        }
        const auto c = bench::allocStop();
        qInfo(
            "%s: tracker working memory %lld bytes peak (workspace reports %zu), %lld allocations; model "
            "%lld "
            "bytes",
            qPrintable(QString::fromLatin1(QTest::currentDataTag())), c.peak, held, c.allocations, model);
        QVERIFY(c.peak > 0);
        QVERIFY2(static_cast<long long>(held) <= c.peak, "the workspace reports more than it allocated");
        if (limit > 0) QVERIFY2(c.peak <= limit, qPrintable(QString::number(c.peak)));
    }

    // tests/fixtures/dip-below-zero.json (soak seed 266): the curve dips to lambda = -0.044 two spheres after
    // the start, turns, and reaches the goal through free space. With the default band it plans and
    // verifies; the rows below zero are poses like any other (the verifier checks them all).
    void dipBelowZero_reachesTheGoal_withTheDefaultBand() {
        const Scenario s = fixture("dip-below-zero.json");
        QVERIFY(PlannerSettings{}.lambdaMin < -0.044);
        QCOMPARE(s.planner.lambdaMin, PlannerSettings{}.lambdaMin);
        const PlanResult r = plan(s);
        QVERIFY2(r.ok(), r.reason.c_str());
        QVERIFY(r.verify.ok);
        QVERIFY(r.verify.minClearance.clearance > 0);
        const double low = lowestLambda(r);
        QVERIFY2(low < -0.04 && low >= s.planner.lambdaMin, qPrintable(QString::number(low)));
        QCOMPARE(r.lambdaMinReached, low);
        QCOMPARE(r.segments.at(0).lambdaMinReached, low);
        const auto below = std::count_if(r.lambda.begin(), r.lambda.end(), [](double l) { return l < 0; });
        QVERIFY(below > 1);
        QCOMPARE(static_cast<long>(r.segments.at(0).belowZeroSteps), static_cast<long>(below));
        QVERIFY2(QString::fromStdString(r.reason).contains("down to lambda = -0.04"), r.reason.c_str());
        // The report says how far below zero the curve went, overall and per segment.
        const QJsonObject rep = io::planReport(s, r);
        QCOMPARE(rep["lambda_min_reached"].toDouble(), low);
        QCOMPARE(rep["lambda_min"].toDouble(), s.planner.lambdaMin);
        PlanOverrides deeper;  // the report gives the band the run used, an override included
        deeper.lambdaMin = -0.5;
        QCOMPARE(io::planReport(s, plan(s, deeper))["lambda_min"].toDouble(), -0.5);
        const QJsonObject seg = rep["segments"].toArray().at(0).toObject();
        QCOMPARE(seg["lambda_min_reached"].toDouble(), low);
        QCOMPARE(seg["below_zero_spheres"].toInt(), static_cast<int>(below));
        // Without the band (the rule before it): the first point below zero ends the run.
        PlanOverrides noBand;
        noBand.lambdaMin = 0.0;
        const PlanResult old = plan(s, noBand);
        QCOMPARE(statusName(old.status), "returned_below_zero");
        QVERIFY2(QString::fromStdString(old.reason).startsWith("the branch returned below lambda = 0"),
                 old.reason.c_str());
        QVERIFY(old.lambda.back() < 0);
        QVERIFY(old.path.size() < 10);
    }

    // A branch that goes deeper than the band ends returned_below_zero, and the reason names the band.
    void branchLeavingTheBand_endsReturnedBelowZero_namingTheBand() {
        const Scenario s = fixture("dip-below-zero.json");
        PlanOverrides o;
        o.lambdaMin = -0.02;
        const PlanResult r = plan(s, o);
        QCOMPARE(statusName(r.status), "returned_below_zero");
        QVERIFY2(QString::fromStdString(r.reason).contains("left the band lambda >= -0.02"),
                 r.reason.c_str());
        QVERIFY(r.lambda.back() < -0.02);
        for (size_t i = 0; i + 1 < r.lambda.size(); ++i) QVERIFY(r.lambda[i] >= -0.02);
        QCOMPARE(r.lambdaMinReached, r.lambda.back());
    }

    // A branch that stays below zero longer than the band's budget ends there (it must not wander until the
    // step limit). Tracked directly, with a budget smaller than the fixture's dip.
    void branchWanderingInTheBand_endsAtTheBudget() {
        const Scenario s = fixture("dip-below-zero.json");
        const Homotopy h = segmentHomotopy(s, 0);
        PlannerSettings o = s.planner;
        QVERIFY(o.bandSteps > 20);  // the default budget lets the fixture's dip through
        o.bandSteps = 5;
        const TrackResult r = track(h, o);
        QCOMPARE(statusName(r.status), "returned_below_zero");
        QVERIFY2(QString::fromStdString(r.reason).contains("wandered in the band: more than 5 spheres"),
                 r.reason.c_str());
        QCOMPARE(r.belowZeroSteps, 6);
        QVERIFY(r.points.back()[h.dim()] < 0);
        QVERIFY(r.points.back()[h.dim()] >= o.lambdaMin);
    }

    // tests/fixtures/closes-at-start.json (soak seed 90): the branch is a closed loop through the start.
    // It comes back from below zero and crosses lambda = 0 at the start pose: the run ends there (it would
    // go round again until the step limit), the reason says so, both trackers agree.
    void closedBranch_endsWhereItComesBackToTheStart_data() {
        QTest::addColumn<bool>("planeTracker");
        QTest::newRow("plane") << true;
        QTest::newRow("full") << false;
    }
    void closedBranch_endsWhereItComesBackToTheStart() {
        QFETCH(bool, planeTracker);
        const Scenario s = fixture("closes-at-start.json");
        PlanOverrides o;
        o.tracking = planeTracker ? Tracking::Plane : Tracking::FullBroyden;
        const PlanResult r = plan(s, o);
        QCOMPARE(statusName(r.status), "returned_below_zero");
        QVERIFY2(QString::fromStdString(r.reason).contains("came back to the start and closed"),
                 r.reason.c_str());
        QVERIFY(r.path.size() > 100);
        QVERIFY((r.path.back() - s.start).norm() < 2 * s.planner.sphereRadius);
        QVERIFY(r.lambdaMinReached < 0 && r.lambdaMinReached > -0.01);
        QVERIFY(r.totals.steps < 2000);
    }

    // The band floor is checked where the planner starts, whoever built the scenario.
    void badLambdaMin_isInvalidInput_namingTheField() {
        Scenario s = test::builtin("case1");
        for (double bad : {0.5, -11.0, std::numeric_limits<double>::quiet_NaN()}) {
            s.planner.lambdaMin = bad;
            const PlanResult r = plan(s);
            QCOMPARE(statusName(r.status), "invalid_input");
            QVERIFY2(QString::fromStdString(r.reason).startsWith("planner.lambda_min: must be"),
                     r.reason.c_str());
        }
    }

    void gGrad_matchesFiniteDifferences() {
        const Scenario s = test::builtin("case2");
        const Homotopy h = segmentHomotopy(s, 0);
        for (double lambda : {0.1, 0.4, 0.8}) {
            for (double sc : {-0.2, 0.0, 0.3}) {
                double gs = 0, gl = 0;
                const double g = h.gGrad(sc, lambda, gs, gl);
                QVERIFY(std::abs(g - h.g(sc, lambda)) < 1e-12 * (1 + std::abs(g)));
                const double e = 1e-6;
                const double fs = (h.g(sc + e, lambda) - h.g(sc - e, lambda)) / (2 * e);
                const double fl = (h.g(sc, lambda + e) - h.g(sc, lambda - e)) / (2 * e);
                QVERIFY2(std::abs(gs - fs) < 1e-5 * (1 + std::abs(fs)),
                         qPrintable(QString("%1 %2").arg(gs).arg(fs)));
                QVERIFY2(std::abs(gl - fl) < 1e-5 * (1 + std::abs(fl)),
                         qPrintable(QString("%1 %2").arg(gl).arg(fl)));
            }
        }
    }
};

QTEST_APPLESS_MAIN(TestTracker)
#include "tst_tracker.moc"
