// The field kernel against eq. (23) written out plainly in the test (tests/support/PlainField.h: the paper's
// Cases 1 and 2 from case-studies.md's data, and every built-in with and without a safety margin), and its
// building blocks: the inline sin/cos, the pair values the step guard compares, and the Lipschitz bound that
// lets the guard reuse the corrector's last evaluation.

#include <QtTest>
#include <cmath>
#include <limits>
#include <numbers>
#include <random>

#include "../TestUtil.h"
#include "../support/PlainField.h"
#include "hppm/method/Planner.h"
#include "hppm/model/SinCos.h"

using namespace hppm;

class TestKernel : public QObject {
    Q_OBJECT
private slots:
    // Within about one ulp of the libm values everywhere the tracker goes, and exactly libm's beyond.
    void sinCos_matchesLibm() {
        std::mt19937_64 rng(7);
        std::vector<double> xs = {0.0,
                                  -0.0,
                                  1e-300,
                                  -1e-300,
                                  std::numbers::pi / 4,
                                  -std::numbers::pi / 4,
                                  std::numbers::pi / 2,
                                  std::numbers::pi,
                                  3 * std::numbers::pi / 2,
                                  1e3,
                                  -1e3};
        for (int k = -40; k <= 40; ++k) xs.push_back(k * std::numbers::pi / 4);  // quadrant edges
        std::uniform_real_distribution<double> small(-4, 4), big(-1e3, 1e3);
        for (int i = 0; i < 20000; ++i) xs.push_back(i % 2 ? small(rng) : big(rng));
        double worst = 0;
        for (const double x : xs) {
            double s, c;
            sinCos(x, s, c);
            worst = std::max({worst, std::abs(s - std::sin(x)), std::abs(c - std::cos(x))});
        }
        qInfo("worst absolute difference from libm over %zu arguments: %.3g", xs.size(), worst);
        QVERIFY2(worst <= 2.3e-16, qPrintable(QString::number(worst)));
        // Beyond the fast range, and for non-finite input, the libm functions answer.
        for (const double x : {2e5, -7.5e9, std::numeric_limits<double>::infinity()}) {
            double s, c;
            sinCos(x, s, c);
            QCOMPARE(std::isnan(s), std::isnan(std::sin(x)));
            if (!std::isnan(s)) {
                QCOMPARE(s, std::sin(x));
                QCOMPARE(c, std::cos(x));
            }
        }
        double s, c;
        sinCos(std::numeric_limits<double>::quiet_NaN(), s, c);
        QVERIFY(std::isnan(s) && std::isnan(c));
    }

    // The two-lane batch gives bit-identical results to the scalar call, for odd and even counts and with a
    // lane beyond the fast range.
    void sinCosBatch_equalsScalar() {
        std::mt19937_64 rng(11);
        std::uniform_real_distribution<double> ang(-50, 50);
        for (const int n : {0, 1, 2, 3, 8, 21}) {
            std::vector<double> x(static_cast<size_t>(n)), s(x.size()), c(x.size());
            for (auto& v : x) v = ang(rng);
            if (n > 2) x[1] = 3e5;
            sinCos(x.data(), s.data(), c.data(), n);
            for (size_t i = 0; i < x.size(); ++i) {
                double s1, c1;
                sinCos(x[i], s1, c1);
                QCOMPARE(s[i], s1);
                QCOMPARE(c[i], c1);
            }
        }
    }

    // W of the paper's Cases 1 and 2 from the data of case-studies.md, typed in here (not read from the
    // built-ins): Case 1's chain of three links and two circles; Case 2's six links and two fingers on the
    // tip of link 6, the object C1 and the bars E1, E2 as R = (x - xc)^4 / alpha + (y - yc)^4 / beta - 1.
    void field_isThePlainSumOfEq23_onThePapersCases_data() {
        QTest::addColumn<QString>("name");
        QTest::newRow("case1") << "case1";
        QTest::newRow("case2") << "case2";
    }
    void field_isThePlainSumOfEq23_onThePapersCases() {
        QFETCH(QString, name);
        const Scenario s = test::builtin(qPrintable(name));
        const double r2 = std::sqrt(2.0), rh = std::sqrt(0.5);
        test::PlainArm arm;
        std::vector<test::PlainObstacle> obs;
        // A circle (x - xc)^2 + (y - yc)^2 - r^2, a bar (x - xc)^4 / alpha + (y - yc)^4 / beta - 1 (eta = 2).
        auto circle = [](double x, double y, double r, double P) {
            return test::PlainObstacle{.circle = true, .xc = x, .yc = y, .r = r, .P = P};
        };
        auto bar = [](double x, double y, double alpha, double beta, double P) {
            return test::PlainObstacle{
                .circle = false, .xc = x, .yc = y, .alpha = alpha, .beta = beta, .twoEta = 4, .P = P};
        };
        if (name == "case1") {
            arm.length = {std::sqrt(5.0), r2, rh};
            arm.parent = {-1, 0, 1};
            arm.points = {5, 5, 5};
            obs = {circle(2.4, 2.5, 0.58, -0.1), circle(1.6, 3.5, 0.58, 0.1)};
        } else {
            arm.length = {r2, r2, r2, r2, r2, r2, rh, rh};
            arm.parent = {-1, 0, 1, 2, 3, 4, 5, 5};  // both fingers on the tip of link 6
            arm.points = {4, 4, 4, 4, 4, 4, 2, 2};   // ceil(L / 0.4), the object's diameter
            obs = {circle(4.0, 6.5, 0.2, -0.0002), bar(4.5, 5.5, 15, 0.05, -0.8),
                   bar(4.5, 7.5, 15, 0.05, 0.8)};
        }
        QCOMPARE(s.planner.pointsPerLink, arm.points);
        const Homotopy h = segmentHomotopy(s, 0);
        std::mt19937 rng(23);
        std::uniform_real_distribution<double> ang(-3.1, 3.1);
        std::vector<Vec> poses = {s.start, s.goal};
        for (int k = 0; k < 300; ++k) {
            Vec w(s.dof());
            for (int i = 0; i < s.dof(); ++i) w[i] = ang(rng);
            poses.push_back(w);
        }
        double worst = 0;
        for (const Vec& w : poses) {
            double scale = 0;
            const double want = test::plainField(arm, obs, w, &scale);
            worst = std::max(worst, std::abs(h.field(w) - want) / scale);
        }
        qInfo("%s: largest |W - plain sum| / its rounding scale = %.3g over %zu poses", qPrintable(name),
              worst, poses.size());
        QVERIFY2(worst < 1e-13, qPrintable(QString::number(worst)));
        QCOMPARE(h.Q(), h.field(s.goal));
        QVERIFY(std::abs(h.Q() - test::plainField(arm, obs, s.goal)) <= 1e-12 * std::abs(h.Q()) + 1e-15);
    }

    // The same on every built-in, from the scenario's own values, with and without a safety margin (the
    // margin inflates r and the semi-axes).
    void field_isThePlainSumOfEq23_onEveryBuiltin_data() {
        QTest::addColumn<QString>("name");
        QTest::addColumn<double>("margin");
        for (const QString& n : io::builtinScenarioNames()) {
            QTest::newRow(qPrintable(n)) << n << 0.0;
            QTest::newRow(qPrintable(n + "+margin")) << n << 0.05;
        }
    }
    void field_isThePlainSumOfEq23_onEveryBuiltin() {
        QFETCH(QString, name);
        QFETCH(double, margin);
        Scenario s = test::builtin(qPrintable(name));
        s.planner.safetyMargin = margin;
        const Homotopy h = segmentHomotopy(s, 0);
        const test::PlainArm arm = test::plainArm(s);
        const auto obs = test::plainObstacles(s, margin);
        std::mt19937 rng(29);
        std::uniform_real_distribution<double> ang(-3.1, 3.1);
        double worst = 0;
        for (int k = 0; k < 200; ++k) {
            Vec w(s.dof());
            for (int i = 0; i < s.dof(); ++i) w[i] = ang(rng);
            double scale = 0;
            const double want = test::plainField(arm, obs, w, &scale) + test::plainLimitField(s, w, &scale);
            worst = std::max(worst, scale > 0 ? std::abs(h.field(w) - want) / scale : std::abs(h.field(w)));
        }
        qInfo("%s: largest |W - plain sum| / its rounding scale = %.3g", qPrintable(name), worst);
        QVERIFY2(worst < 1e-13, qPrintable(QString::number(worst)));
    }

    void pairValues_data() {
        QTest::addColumn<QString>("name");
        for (const QString& n : io::builtinScenarioNames()) {
            if (test::plainShapesOnly(test::builtin(qPrintable(n)))) QTest::newRow(qPrintable(n)) << n;
        }
    }
    // implicitValues gives C_j(p_i) of every pair as the plain formulas do, point-major in the obstacles'
    // order; pairValues holds the same numbers in the kernel's order (block j = obstacle pairSlot(j)); a
    // field evaluation asked for them gives exactly pairValues at its angles (its explicit output); and no
    // value moves faster than its Lipschitz bound says.
    void pairValues() {
        QFETCH(QString, name);
        const Scenario s = test::builtin(qPrintable(name));
        const Homotopy h = segmentHomotopy(s, 0);
        const test::PlainArm arm = test::plainArm(s);
        const auto obs = test::plainObstacles(s, s.planner.safetyMargin);
        const int v = h.dim();
        const auto np = static_cast<size_t>(h.pairCount());
        const auto m = s.obstacles.size();
        const auto points = static_cast<size_t>(h.singularPointCount());
        std::mt19937 rng(99);
        std::uniform_real_distribution<double> ang(-3.1, 3.1), nudge(-0.05, 0.05);
        std::vector<double> a(np), b(np), implicit;
        double worstRatio = 0, worstValue = 0;
        for (int trial = 0; trial < 50; ++trial) {
            Vec w(v), w2(v);
            for (int i = 0; i < v; ++i) w[i] = ang(rng);
            for (int i = 0; i < v; ++i) w2[i] = w[i] + (trial % 2 ? nudge(rng) : ang(rng));
            h.pairValues(w.data(), a.data());
            h.implicitValues(w, implicit);
            const std::vector<double> want = test::plainPairValues(arm, obs, w);
            QCOMPARE(implicit.size(), want.size());
            QCOMPARE(implicit.size(), np);
            for (size_t i = 0; i < points; ++i) {
                for (size_t j = 0; j < m; ++j) {
                    const double x = want[i * m + j];
                    worstValue = std::max(worstValue, std::abs(implicit[i * m + j] - x) / (1 + std::abs(x)));
                    // pairValues' block of obstacle j, point i.
                    size_t block = 0;
                    while (static_cast<size_t>(h.fieldModel().pairSlot(static_cast<int>(block))) != j)
                        ++block;
                    QCOMPARE(a[block * points + i], implicit[i * m + j]);
                }
            }

            Vec grad(v);
            HomotopyWorkspace ws(h);
            PairSample sample;
            sample.resize(h);
            const double W = h.fieldGrad(w2, grad, ws, &sample);
            QCOMPARE(W, h.field(w2));  // asking for the pair values does not change the field
            QVERIFY(sample.angles == w2);
            h.pairValues(sample.angles.data(), b.data());
            for (size_t i = 0; i < np; ++i) QCOMPARE(sample.values[i], b[i]);

            double motion = 0;
            for (int t = 0; t < v; ++t) motion += s.arm.link(t).length * std::abs(w2[t] - w[t]);
            for (size_t i = 0; i < np; ++i) {
                const double il = h.pairInverseLipschitz()[i / points];
                worstRatio = std::max(worstRatio, std::abs(b[i] - a[i]) * il / motion);
            }
        }
        qInfo("%s: largest |C - plain C| / (1 + |C|) = %.3g, |dC| / (Lipschitz * motion) = %.3g",
              qPrintable(name), worstValue, worstRatio);
        QVERIFY2(worstValue < 1e-12, qPrintable(QString::number(worstValue)));
        QVERIFY2(worstRatio <= 1.0, qPrintable(QString::number(worstRatio)));
    }
};

QTEST_APPLESS_MAIN(TestKernel)
#include "tst_kernel.moc"
