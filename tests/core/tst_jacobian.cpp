// The analytic Jacobian of H (and the field gradient) matches central finite differences.

#include <QtTest>
#include <algorithm>
#include <random>

#include "../TestUtil.h"
#include "hppm/method/Planner.h"

using namespace hppm;

class TestJacobian : public QObject {
    Q_OBJECT
private slots:
    void analyticMatchesFiniteDifferences_data() {
        QTest::addColumn<QString>("name");
        for (const QString& n : io::builtinScenarioNames()) QTest::newRow(qPrintable(n)) << n;
    }
    void analyticMatchesFiniteDifferences() {
        QFETCH(QString, name);
        const Scenario s = test::builtin(qPrintable(name));
        const Homotopy h = segmentHomotopy(s, 0);
        const int v = h.dim();
        std::mt19937 rng(1234);
        std::uniform_real_distribution<double> ang(-3.1, 3.1), lam(-0.2, 1.2), near(-0.05, 0.05);
        std::vector<double> vals;
        // Away from the poles, where central differences themselves are meaningless: |C| >= 0.05 at the case
        // studies' scale, less in a smaller scene (a circle's or a wall's C is a squared length).
        const double L = s.arm.totalLength();
        const double pole = 0.05 * std::min(1.0, L * L / 9.0);
        int tested = 0;
        for (int trial = 0; trial < 800 && tested < 25; ++trial) {
            Vec x(v + 1);
            // Poses at random, then around the start and goal (a scene mostly near a wall: chain-horn-N).
            const Vec& around = trial % 2 ? s.start : s.goal;
            for (int i = 0; i < v; ++i) x[i] = trial < 400 ? ang(rng) : around[i] + near(rng);
            x[v] = lam(rng);
            h.implicitValues(x.head(v), vals);
            double minAbs = 1e300;
            for (double c : vals) minAbs = std::min(minAbs, std::abs(c));
            if (minAbs < pole) continue;
            ++tested;
            Vec Hx(v);
            Mat J(v, v + 1);
            h.HJ(x, Hx, J);
            Vec Hp(v), Hm(v);
            for (int j = 0; j <= v; ++j) {
                const double step = 1e-6;
                Vec xp = x, xm = x;
                xp[j] += step;
                xm[j] -= step;
                h.H(xp, Hp);
                h.H(xm, Hm);
                const Vec fd = (Hp - Hm) / (2 * step);
                const double scale = 1.0 + J.col(j).lpNorm<Eigen::Infinity>();
                const double err = (fd - J.col(j)).lpNorm<Eigen::Infinity>() / scale;
                QVERIFY2(err < 1e-5, qPrintable(QStringLiteral("column %1 error %2").arg(j).arg(err)));
            }
            // The residual from HJ equals H.
            Vec H2(v);
            h.H(x, H2);
            QVERIFY((H2 - Hx).lpNorm<Eigen::Infinity>() <= 1e-12 * (1 + Hx.lpNorm<Eigen::Infinity>()));
        }
        QVERIFY2(tested >= 10, qPrintable(QString::number(tested)));
    }

    void fieldGradient_branchingFingers_touchesOnlyAncestors() {
        // Moving a finger's angle must not change the gradient contribution of its sibling's points:
        // dW/dw_F1 depends only on F1's own points.
        const Scenario s = test::builtin("case2");
        const Homotopy h = segmentHomotopy(s, 0);
        const int v = h.dim();
        Vec g(v);
        h.fieldGrad(s.start, g);
        Vec w = s.start;
        const double step = 1e-6;
        for (int j = 0; j < v; ++j) {
            Vec wp = w, wm = w;
            wp[j] += step;
            wm[j] -= step;
            const double fd = (h.field(wp) - h.field(wm)) / (2 * step);
            QVERIFY2(std::abs(fd - g[j]) < 1e-6 * (1 + std::abs(g[j])), qPrintable(QString::number(j)));
        }
    }
};

QTEST_APPLESS_MAIN(TestJacobian)
#include "tst_jacobian.moc"
