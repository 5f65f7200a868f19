// The field kernel's building blocks: the inline sin/cos, the pair values the step guard compares, and the
// Lipschitz bound that lets the guard reuse the corrector's last evaluation.

#include <QtTest>
#include <cmath>
#include <limits>
#include <numbers>
#include <random>

#include "../TestUtil.h"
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

    void pairValues_data() {
        QTest::addColumn<QString>("name");
        for (const QString& n : io::builtinScenarioNames()) QTest::newRow(qPrintable(n)) << n;
    }
    // pairValues holds the same numbers as implicitValues (another order); a field evaluation asked for them
    // gives exactly pairValues at its angles (its explicit output); and no value moves faster than its
    // Lipschitz bound says.
    void pairValues() {
        QFETCH(QString, name);
        const Scenario s = test::builtin(qPrintable(name));
        const Homotopy h = segmentHomotopy(s, 0);
        const int v = h.dim();
        const auto np = static_cast<size_t>(h.pairCount());
        std::mt19937 rng(99);
        std::uniform_real_distribution<double> ang(-3.1, 3.1), nudge(-0.05, 0.05);
        std::vector<double> a(np), b(np), implicit;
        double worstRatio = 0;
        for (int trial = 0; trial < 50; ++trial) {
            Vec w(v), w2(v);
            for (int i = 0; i < v; ++i) w[i] = ang(rng);
            for (int i = 0; i < v; ++i) w2[i] = w[i] + (trial % 2 ? nudge(rng) : ang(rng));
            h.pairValues(w.data(), a.data());
            h.implicitValues(w, implicit);
            QCOMPARE(implicit.size(), np);
            std::vector<double> x = a, y = implicit;
            std::sort(x.begin(), x.end());
            std::sort(y.begin(), y.end());
            QVERIFY(x == y);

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
            const int points = h.singularPointCount();
            for (size_t i = 0; i < np; ++i) {
                const double il = h.pairInverseLipschitz()[i / static_cast<size_t>(points)];
                worstRatio = std::max(worstRatio, std::abs(b[i] - a[i]) * il / motion);
            }
        }
        qInfo("%s: largest |dC| / (Lipschitz * motion) = %.3g", qPrintable(name), worstRatio);
        QVERIFY2(worstRatio <= 1.0, qPrintable(QString::number(worstRatio)));
    }
};

QTEST_APPLESS_MAIN(TestKernel)
#include "tst_kernel.moc"
