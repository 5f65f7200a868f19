// The exact verifier: independent of singular points, continuous between rows, with honest bounds.

#include <QtTest>
#include <limits>
#include <numbers>
#include <random>

#include "../TestUtil.h"
#include "hppm/method/Planner.h"
#include "hppm/tools/ScenarioGen.h"

using namespace hppm;

namespace {

Scenario oneLink(double obstacleX, double radius) {
    Scenario s;
    s.arm = Arm(Vec2::Zero(), {Link{"L1", 2.0, -1}});
    Obstacle o;
    o.name = "C1";
    o.center = Vec2(obstacleX, 0.0);
    o.radius = radius;
    o.repulsion = 0.1;
    s.obstacles = {o};
    s.start = Vec::Constant(1, 0.5);
    s.goal = Vec::Constant(1, -0.5);
    s.planner.pointsPerLink = {1};
    return s;
}

// Brute-force distance from a segment to a superellipse boundary (dense polygon), and inside test.
double bruteDistance(const Obstacle& o, const Vec2& a, const Vec2& b, bool& inside) {
    // Boundary points along rays from the centre (uniform in angle, so no flat side is undersampled).
    const int N = 200000;
    double best = 1e300;
    inside = false;
    for (int i = 0; i < N; ++i) {
        const double t = 2 * std::numbers::pi * i / N;
        const double c = std::cos(t), s = std::sin(t);
        const double rad = std::pow(std::pow(std::abs(c) / o.semiAxes.x(), o.exponent) +
                                        std::pow(std::abs(s) / o.semiAxes.y(), o.exponent),
                                    -1.0 / o.exponent);
        best = std::min(best, pointSegmentDistance(o.center + rad * Vec2(c, s), a, b));
    }
    for (int k = 0; k <= 2000; ++k) {
        const Vec2 q = a + (k / 2000.0) * (b - a);
        const Vec2 d = q - o.center;
        if (std::pow(std::abs(d.x()) / o.semiAxes.x(), o.exponent) +
                std::pow(std::abs(d.y()) / o.semiAxes.y(), o.exponent) <
            1) {
            inside = true;
        }
    }
    return best;
}

// The plain exact check that verifyPath must agree with: every pair's exact distance at every row, and every
// motion bisected on exact values with the same rule and traversal order (a stack of intervals, each with
// the pairs still pending), so the minimum and the first collision are the same places.
VerifyResult referenceVerify(const Arm& arm, const std::vector<Obstacle>& obs, const std::vector<Vec>& rows,
                             double margin) {
    VerifyResult r;
    r.minClearance.clearance = std::numeric_limits<double>::infinity();
    const int v = arm.size(), m = static_cast<int>(obs.size());
    std::vector<Vec2> bases, tips;
    auto at = [&](int p, int row, double tau) {
        const int t = p / m, j = p % m;
        const SegmentDistance d = segmentDistance(obs[static_cast<size_t>(j)], bases[static_cast<size_t>(t)],
                                                  tips[static_cast<size_t>(t)]);
        const double cl = d.intersects ? std::min(d.lower, 0.0) - margin : d.lower - margin;
        const ClearanceAt c{cl, d.upper - d.lower, row, tau, t, j};
        if (cl < r.minClearance.clearance) r.minClearance = c;
        if (cl <= 0 && !r.firstCollision) r.firstCollision = c;
        return cl;
    };
    auto rowValues = [&](size_t i) {
        arm.linkEnds(rows[i], bases, tips);
        std::vector<double> c(static_cast<size_t>(v * m));
        for (int p = 0; p < v * m; ++p) c[static_cast<size_t>(p)] = at(p, static_cast<int>(i), 0.0);
        return c;
    };
    std::vector<double> ca = rowValues(0);
    for (size_t i = 0; i + 1 < rows.size(); ++i) {
        const std::vector<double> cb = rowValues(i + 1);
        std::vector<double> D(static_cast<size_t>(v));
        for (int t : arm.order()) {
            const Link& L = arm.link(t);
            D[static_cast<size_t>(t)] = L.length * std::abs(rows[i + 1][t] - rows[i][t]) +
                                        (L.parent < 0 ? 0.0 : D[static_cast<size_t>(L.parent)]);
        }
        struct Item {
            double ta, tb;
            std::vector<std::array<double, 3>> pairs;  // pair, value at ta, value at tb
        };
        std::vector<Item> stack(1, Item{0.0, 1.0, {}});
        for (int p = 0; p < v * m; ++p) {
            const double h = 0.5 * D[static_cast<size_t>(p / m)];
            if (!(ca[static_cast<size_t>(p)] > h && cb[static_cast<size_t>(p)] > h))
                stack[0].pairs.push_back({double(p), ca[static_cast<size_t>(p)], cb[static_cast<size_t>(p)]});
        }
        if (stack[0].pairs.empty()) stack.clear();
        while (!stack.empty() && !r.firstCollision) {
            const Item it = stack.back();
            stack.pop_back();
            const double tm = 0.5 * (it.ta + it.tb), half = 0.5 * (it.tb - it.ta);
            arm.linkEnds(rows[i] + tm * (rows[i + 1] - rows[i]), bases, tips);
            Item left{it.ta, tm, {}}, right{tm, it.tb, {}};
            for (const auto& q : it.pairs) {
                const int p = static_cast<int>(q[0]);
                const double bound = 0.5 * half * D[static_cast<size_t>(p / m)];
                const double mid = at(p, static_cast<int>(i), tm);
                if (r.firstCollision) break;
                if (bound < 1e-9) continue;
                if (!(q[1] > bound && mid > bound)) left.pairs.push_back({q[0], q[1], mid});
                if (!(mid > bound && q[2] > bound)) right.pairs.push_back({q[0], mid, q[2]});
            }
            if (!left.pairs.empty()) stack.push_back(left);
            if (!right.pairs.empty()) stack.push_back(right);
        }
        ca = cb;
    }
    r.collisionFree = !r.firstCollision;
    return r;
}

// Joint-linear rows through the scenario's waypoints, no joint moving more than `step` between rows.
std::vector<Vec> lineRows(const Scenario& s, double step) {
    const std::vector<Vec> wp = s.waypoints();
    std::vector<Vec> out{wp.front()};
    for (size_t i = 0; i + 1 < wp.size(); ++i) {
        const Vec d = wp[i + 1] - wp[i];
        const int n = std::max(1, static_cast<int>(std::ceil(d.lpNorm<Eigen::Infinity>() / step)));
        for (int k = 1; k <= n; ++k) out.push_back(k == n ? wp[i + 1] : Vec(wp[i] + (double(k) / n) * d));
    }
    return out;
}

}  // namespace

class TestVerifier : public QObject {
    Q_OBJECT
private slots:
    void catchesALinkCuttingAnObstacleBetweenSingularPoints() {
        // One singular point (the tip, at x = 2) is clear, but the link's middle passes through the circle.
        Scenario s = oneLink(1.0, 0.2);
        const Vec w = Vec::Zero(1);
        const Homotopy h = segmentHomotopy(s, 0);
        std::vector<double> vals;
        h.implicitValues(w, vals);
        QVERIFY(vals[0] > 0);  // the singular point sees no obstacle
        const VerifyResult r = verifyPath(s.arm, s.obstacles, {w}, nullptr, nullptr, {});
        QVERIFY(!r.collisionFree);
        QVERIFY(r.firstCollision.has_value());
        QCOMPARE(r.firstCollision->link, 0);
        QCOMPARE(r.firstCollision->obstacle, 0);
    }

    void catchesACollisionBetweenTwoClearRows() {
        // Both rows are clear of a small circle that the motion between them sweeps through.
        Scenario s = oneLink(1.0, 0.05);
        const std::vector<Vec> rows{Vec::Constant(1, 0.08), Vec::Constant(1, -0.08)};
        VerifyOptions o;
        o.maxJointStep = 1.0;
        QVERIFY(configurationClearance(s.arm, s.obstacles, rows[0], 0).clearance > 0);
        QVERIFY(configurationClearance(s.arm, s.obstacles, rows[1], 0).clearance > 0);
        const VerifyResult r = verifyPath(s.arm, s.obstacles, rows, nullptr, nullptr, o);
        QVERIFY(!r.collisionFree);
        QCOMPARE(r.firstCollision->row, 0);
        QVERIFY(r.firstCollision->tau > 0 && r.firstCollision->tau < 1);
    }

    void certifiesACloseButClearMotion() {
        Scenario s = oneLink(1.0, 0.05);
        // Passing above the circle: the lowest point of the motion stays 0.01 clear.
        const double a = std::asin(0.06 / 1.0) + 1e-3;
        const std::vector<Vec> rows{Vec::Constant(1, a + 0.05), Vec::Constant(1, a)};
        VerifyOptions o;
        o.maxJointStep = 1.0;
        const VerifyResult r = verifyPath(s.arm, s.obstacles, rows, nullptr, nullptr, o);
        QVERIFY2(r.collisionFree, r.reason.c_str());
        QVERIFY(r.minClearance.clearance > 0 && r.minClearance.clearance < 0.012);
    }

    void catchesAGap() {
        const Scenario s = test::builtin("case1");
        PlanResult p = plan(s);
        QVERIFY(p.ok());
        std::vector<Vec> rows = p.path;
        rows.erase(rows.begin() + 40, rows.begin() + 60);
        const VerifyResult r = verifyPath(s.arm, s.obstacles, rows, &s.start, &s.goal, {});
        QVERIFY(!r.gapFree);
        QVERIFY(!r.ok);
        QCOMPARE(r.maxJointStepRow, 39);
        QVERIFY(QString::fromStdString(r.reason).contains("gap"));
    }

    void absurdSteps_areGapsThatEndPromptly_data() {
        QTest::addColumn<double>("value");  // the new angle of link L1 at row 50 (NaN: row 50 + 1e6 rad)
        QTest::addColumn<int>("unchecked");
        QTest::newRow("1e300 angle") << 1e300 << 2;
        QTest::newRow("-1e308 angle") << -1e308 << 2;
        QTest::newRow("1e6 rad step") << std::numeric_limits<double>::quiet_NaN() << 2;
    }
    void absurdSteps_areGapsThatEndPromptly() {
        // Bisecting a 1e300 rad motion down to the resolution would never end: a motion with a gap is not
        // swept-checked, it is reported as a gap and not certified (it used to need the stop callback).
        QFETCH(double, value);
        QFETCH(int, unchecked);
        const Scenario s = test::builtin("case1");
        const PlanResult p = plan(s);
        QVERIFY(p.ok());
        std::vector<Vec> rows = p.path;
        rows[50][0] = std::isnan(value) ? rows[50][0] + 1e6 : value;
        VerifyOptions o;
        o.margin = s.planner.safetyMargin;
        const VerifyResult r = verifyPath(s.arm, s.obstacles, rows, &s.start, &s.goal, o);
        QVERIFY(!r.ok && !r.gapFree && !r.collisionFree && !r.cancelled);
        QVERIFY(!r.firstCollision);
        QCOMPARE(r.uncheckedMotions, unchecked);
        QCOMPARE(r.firstUncheckedRow, 49);
        QVERIFY(r.maxJointStepRow == 49 || r.maxJointStepRow == 50);
        QVERIFY2(QString::fromStdString(r.reason).startsWith("gap after row 49") ||
                     QString::fromStdString(r.reason).startsWith("gap after row 50"),
                 r.reason.c_str());
        QVERIFY2(QString::fromStdString(r.reason).contains("not checked for collisions"), r.reason.c_str());
        // The rows are still checked: the minimum is over the rows and the motions that were swept.
        QVERIFY(r.minClearance.clearance >= p.verify.minClearance.clearance);
    }

    void nonFiniteRows_areRejectedBeforeAnyCheck() {
        const Scenario s = test::builtin("case1");
        for (const double bad :
             {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity(),
              -std::numeric_limits<double>::infinity()}) {
            std::vector<Vec> rows{s.start, s.start, s.goal};
            rows[1][2] = bad;
            VerifyOptions o;
            o.maxJointStep = std::numeric_limits<double>::infinity();
            const VerifyResult r = verifyPath(s.arm, s.obstacles, rows, &s.start, &s.goal, o);
            QVERIFY(!r.ok && !r.collisionFree);
            QCOMPARE(QString::fromStdString(r.reason), QStringLiteral("row 1 is not 3 finite angles"));
        }
    }

    void aStepThatOverflows_isAGapUnderAnyLimit() {
        // Finite rows whose difference is not finite: no limit (not even an infinite one) makes it checkable.
        Scenario s = oneLink(1.0, 0.2);
        const std::vector<Vec> rows{Vec::Constant(1, 1e308), Vec::Constant(1, -1e308)};
        VerifyOptions o;
        o.maxJointStep = std::numeric_limits<double>::infinity();
        const VerifyResult r = verifyPath(s.arm, s.obstacles, rows, nullptr, nullptr, o);
        QVERIFY(!r.ok && !r.gapFree && !r.collisionFree);
        QCOMPARE(r.uncheckedMotions, 1);
        QVERIFY2(QString::fromStdString(r.reason).startsWith("gap after row 0"), r.reason.c_str());
    }

    void theRowAfterAGap_isCheckedAfresh() {
        // Link L1 (length 2) far above a circle at x = 1 for three identical rows, then a jump straight
        // through it. The rows before the jump let the pair be skipped while the arm does not move; the jump
        // must not inherit that: row 3 collides and is reported, the gap motions are not checked.
        const Scenario s = oneLink(1.0, 0.2);
        const std::vector<Vec> rows{Vec::Constant(1, 1.5), Vec::Constant(1, 1.5), Vec::Constant(1, 1.5),
                                    Vec::Constant(1, 0.0), Vec::Constant(1, 1.5)};
        const VerifyResult r = verifyPath(s.arm, s.obstacles, rows, nullptr, nullptr, {});
        QVERIFY(!r.ok && !r.gapFree && !r.collisionFree);
        QVERIFY(r.firstCollision.has_value());
        QCOMPARE(r.firstCollision->row, 3);
        QCOMPARE(r.firstCollision->tau, 0.0);
        QCOMPARE(r.uncheckedMotions, 2);
        QCOMPARE(r.firstUncheckedRow, 2);
        QVERIFY2(QString::fromStdString(r.reason).startsWith("collision at row 3"), r.reason.c_str());
    }

    void aHugeTwoStateMotion_exhaustsTheBudget() {
        // What the OMPL motion validator asks: two states, no gap limit. A 1e300 rad turn of L1 is finite, so
        // it is bisected, and only the budget ends it: not certified, never ok.
        const Scenario s = test::builtin("case1");
        std::vector<Vec> rows{s.start, s.start};
        rows[1][0] += 1e300;
        VerifyOptions o;
        o.margin = s.planner.safetyMargin;
        o.maxJointStep = std::numeric_limits<double>::infinity();
        const VerifyResult r = verifyPath(s.arm, s.obstacles, rows, nullptr, nullptr, o);
        QVERIFY(!r.ok && !r.collisionFree && !r.cancelled);
        QVERIFY(r.gapFree);
        QVERIFY(r.budgetExhausted);
        QCOMPARE(r.budgetRow, 0);
        QVERIFY(!r.firstCollision);
        QVERIFY(r.distanceChecks >= 16777216);
        QVERIFY2(QString::fromStdString(r.reason).startsWith("not certified: verification budget exhausted"),
                 r.reason.c_str());
    }

    void aMotionAboutATouchingJoint_isBudgetedNotEndless() {
        // L1 rotates about its base, which is `gap` from a circle below it: the clearance stays near `gap`
        // along the whole motion, and the bisection needs about swept bound / gap checks (1e8 at 1e-9). A
        // small budget ends it as not certified; with a wide gap the same budget certifies the motion.
        for (const double gap : {1e-9, 1e-3}) {
            Scenario s = oneLink(0.0, 0.1);
            s.obstacles[0].center = Vec2(0.0, -0.1 - gap);
            const std::vector<Vec> rows{Vec::Constant(1, 0.1), Vec::Constant(1, 0.2)};
            VerifyOptions o;
            o.sweptCheckBudget = 100000;
            const VerifyResult r = verifyPath(s.arm, s.obstacles, rows, nullptr, nullptr, o);
            const QString at = QStringLiteral("gap %1: %2").arg(gap).arg(QString::fromStdString(r.reason));
            QVERIFY2(!r.firstCollision, qPrintable(at));
            QVERIFY2(r.budgetExhausted == (gap < 1e-6), qPrintable(at));
            QVERIFY2(r.collisionFree == !r.budgetExhausted && r.ok == r.collisionFree, qPrintable(at));
            if (r.budgetExhausted) {
                QCOMPARE(r.budgetRow, 0);
                QVERIFY2(QString::fromStdString(r.reason).contains("budget exhausted"), qPrintable(at));
            } else {
                QVERIFY2(r.minClearance.clearance > 0 && r.minClearance.clearance <= gap + 1e-12,
                         qPrintable(at));
            }
        }
    }

    void checksEndpoints() {
        const Scenario s = test::builtin("case1");
        PlanResult p = plan(s);
        std::vector<Vec> rows = p.path;
        rows.pop_back();
        const VerifyResult r = verifyPath(s.arm, s.obstacles, rows, &s.start, &s.goal, {});
        QVERIFY(!r.endsAtGoal);
        QVERIFY(!r.ok);
    }

    void marginIsRequiredClearance() {
        const Scenario s = test::builtin("case1");
        const PlanResult p = plan(s);
        VerifyOptions o;
        o.margin = p.verify.minClearance.clearance + 0.01;  // more than the path keeps
        const VerifyResult r = verifyPath(s.arm, s.obstacles, p.path, &s.start, &s.goal, o);
        QVERIFY(!r.collisionFree);
    }

    void superellipseDistance_boundsBracketBruteForce() {
        std::mt19937 rng(7);
        std::uniform_real_distribution<double> u(-3, 3), ax(0.1, 2.0);
        std::uniform_int_distribution<int> ex(1, 4);
        int disjoint = 0, intersecting = 0;
        for (int trial = 0; trial < 150; ++trial) {
            Obstacle o;
            o.shape = Shape::Superellipse;
            o.center = Vec2(u(rng) * 0.2, u(rng) * 0.2);
            o.semiAxes = Vec2(ax(rng), ax(rng));
            o.exponent = 2 * ex(rng);
            const Vec2 a(u(rng), u(rng)), b(u(rng), u(rng));
            bool inside = false;
            const double brute = bruteDistance(o, a, b, inside);
            const SegmentDistance d = segmentDistance(o, a, b);
            QCOMPARE(d.intersects, inside);
            if (inside) {
                ++intersecting;
                QVERIFY(d.lower <= 0);
                QCOMPARE(d.upper, 0.0);
                continue;
            }
            ++disjoint;
            // Sampled boundary points overestimate the distance by at most ~1e-6 here.
            QVERIFY2(d.lower <= brute + 1e-9, qPrintable(QStringLiteral("%1 > %2").arg(d.lower).arg(brute)));
            QVERIFY2(d.upper >= brute - 1e-6, qPrintable(QStringLiteral("%1 < %2").arg(d.upper).arg(brute)));
            QVERIFY2(d.upper - d.lower < 1e-6, qPrintable(QString::number(d.upper - d.lower)));
        }
        QVERIFY(disjoint > 20 && intersecting > 20);
    }

    void matchesThePlainExactCheck_onGeneratedPaths() {
        // The fast verifier skips work that cannot change its answer: it must report what evaluating every
        // pair exactly at every row and bisecting on exact values reports (same verdict, same first
        // collision, same minimum within its error bound).
        int clear = 0, colliding = 0, superMin = 0;
        for (std::uint64_t seed = 0; seed < 120; ++seed) {
            GenOptions go;
            go.maxLinks = 10;
            const Scenario s = generateScenario(seed, go).scenario;
            if (s.obstacles.empty()) continue;
            const std::vector<Vec> rows = lineRows(s, 0.02);
            for (double extra : {0.0, 0.05}) {
                VerifyOptions o;
                o.margin = s.planner.safetyMargin + extra;
                o.maxJointStep = 1.0;
                const VerifyResult fast = verifyPath(s.arm, s.obstacles, rows, nullptr, nullptr, o);
                const VerifyResult ref = referenceVerify(s.arm, s.obstacles, rows, o.margin);
                const QString at = QStringLiteral("seed %1 margin +%2").arg(seed).arg(extra);
                QVERIFY2(fast.collisionFree == ref.collisionFree, qPrintable(at));
                if (ref.firstCollision) {
                    ++colliding;
                    QVERIFY2(fast.firstCollision->row == ref.firstCollision->row &&
                                 fast.firstCollision->tau == ref.firstCollision->tau &&
                                 fast.firstCollision->link == ref.firstCollision->link &&
                                 fast.firstCollision->obstacle == ref.firstCollision->obstacle,
                             qPrintable(at));
                } else {
                    ++clear;
                }
                const ClearanceAt &a = fast.minClearance, &b = ref.minClearance;
                const double tol = std::max(a.errorBound, b.errorBound) + 1e-12;
                QVERIFY2(std::abs(a.clearance - b.clearance) <= tol,
                         qPrintable(at + QStringLiteral(": %1 vs %2")
                                             .arg(a.clearance, 0, 'g', 17)
                                             .arg(b.clearance, 0, 'g', 17)));
                superMin += s.obstacles[static_cast<size_t>(b.obstacle)].shape == Shape::Superellipse;
            }
        }
        QVERIFY2(clear > 40 && colliding > 40 && superMin > 20,
                 qPrintable(QStringLiteral("%1 %2 %3").arg(clear).arg(colliding).arg(superMin)));
    }

    void certifiedPaths_areClearEverywhereWhenSampledDensely() {
        // Soundness against brute force: along every certified motion, 16 samples per motion are clear and
        // none is below the reported minimum by more than half the motion's swept bound.
        int certified = 0;
        for (std::uint64_t seed = 0; seed < 40; ++seed) {
            GenOptions go;
            go.maxLinks = 8;
            const Scenario s = generateScenario(seed, go).scenario;
            const std::vector<Vec> rows = lineRows(s, 0.02);
            VerifyOptions o;
            o.margin = s.planner.safetyMargin;
            o.maxJointStep = 1.0;
            const VerifyResult r = verifyPath(s.arm, s.obstacles, rows, nullptr, nullptr, o);
            if (!r.collisionFree) continue;
            ++certified;
            for (size_t i = 0; i + 1 < rows.size(); ++i) {
                for (int k = 0; k < 16; ++k) {
                    const Vec w = rows[i] + (k / 16.0) * (rows[i + 1] - rows[i]);
                    const double c = configurationClearance(s.arm, s.obstacles, w, o.margin).clearance;
                    QVERIFY2(c > 0,
                             qPrintable(QStringLiteral("seed %1 row %2 sample %3").arg(seed).arg(i).arg(k)));
                    QVERIFY(c >= r.minClearance.clearance - 0.5 * s.arm.totalLength() * 0.02 - 1e-9);
                }
            }
        }
        QVERIFY(certified > 20);
    }

    void nearTouchingMotions_areCaughtOrCertifiedExactly() {
        // One link of length 2 sweeping from +0.1 to -0.1 rad: its tip passes x = 2 at the middle of the
        // motion, next to a circle / a superellipse whose leftmost point is at x = 2 + gap. The rows are
        // clear by more than 0.01; only the middle of the motion comes within a hair (in or out).
        for (const bool superellipse : {false, true}) {
            for (const double gap : {-1e-7, 1e-7}) {
                Scenario s = oneLink(0.0, 0.1);
                Obstacle& o = s.obstacles[0];
                if (superellipse) {
                    o.shape = Shape::Superellipse;
                    o.semiAxes = Vec2(0.1, 0.3);
                    o.exponent = 4;
                }
                o.center = Vec2(2.1 + gap, 0.0);
                const std::vector<Vec> rows{Vec::Constant(1, 0.1), Vec::Constant(1, -0.1)};
                VerifyOptions vo;
                vo.maxJointStep = 1.0;
                const VerifyResult r = verifyPath(s.arm, s.obstacles, rows, nullptr, nullptr, vo);
                const QString at =
                    QStringLiteral("%1 gap %2").arg(superellipse ? "superellipse" : "circle").arg(gap);
                QVERIFY2(r.collisionFree == (gap > 0), qPrintable(at));
                if (gap > 0) {
                    QVERIFY2(r.minClearance.clearance <= gap + r.minClearance.errorBound + 1e-12,
                             qPrintable(at));
                    QVERIFY2(r.minClearance.clearance > 0, qPrintable(at));
                } else {
                    QCOMPARE(r.firstCollision->row, 0);
                    QVERIFY(r.firstCollision->tau > 0 && r.firstCollision->tau < 1);
                }
            }
        }
    }

    void stopPredicate_cancelsTheCheck() {
        const Scenario s = test::builtin("case2");
        const PlanResult p = plan(s);
        QVERIFY(p.ok());
        VerifyOptions o;
        o.margin = s.planner.safetyMargin;
        int polls = 0;
        o.stop = [&] { return ++polls >= 1; };
        const VerifyResult r = verifyPath(s.arm, s.obstacles, p.path, &s.start, &s.goal, o);
        QVERIFY(r.cancelled);
        QVERIFY(!r.ok && !r.collisionFree);
        QVERIFY(QString::fromStdString(r.reason).contains("cancelled"));
        QVERIFY(polls >= 1);
        o.stop = [] { return false; };
        const VerifyResult full = verifyPath(s.arm, s.obstacles, p.path, &s.start, &s.goal, o);
        QVERIFY(full.ok && !full.cancelled);
        QCOMPARE(full.minClearance.clearance, p.verify.minClearance.clearance);
    }

    void circleDistance_isExact() {
        Obstacle o;
        o.center = Vec2(1, 1);
        o.radius = 0.5;
        const SegmentDistance d = segmentDistance(o, Vec2(-1, 0), Vec2(3, 0));
        QCOMPARE(d.lower, 0.5);
        QCOMPARE(d.upper, 0.5);
        QVERIFY(!d.intersects);
    }
};

QTEST_APPLESS_MAIN(TestVerifier)
#include "tst_verifier.moc"
