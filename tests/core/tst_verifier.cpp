// The exact verifier: independent of singular points, continuous between rows, with honest bounds.

#include <QtTest>
#include <numbers>
#include <random>

#include "../TestUtil.h"
#include "hppm/Planner.h"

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
