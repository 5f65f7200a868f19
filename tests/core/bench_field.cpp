// Micro-benchmarks of the field kernel (Qt's QBENCHMARK; no timing is asserted). Per built-in scenario: one
// W + gradient pass on the homotopy plane (Homotopy::gGrad, what the plane tracker's corrector pays per
// iteration), the step guard's pair values, and sin/cos of all link angles.
//   ./build/tests/bench_field              (ctest runs it once, as a smoke test)
//   ./build/tests/bench_field -minimumvalue 200   (stable figures: repeat until 200 ms per benchmark)

#include <QtTest>

#include "../TestUtil.h"
#include "hppm/method/Planner.h"
#include "hppm/model/SinCos.h"

using namespace hppm;

class BenchField : public QObject {
    Q_OBJECT
    static void scenarios() {
        QTest::addColumn<QString>("name");
        for (const char* n : {"case1", "case2", "case3-tuned"}) QTest::newRow(n) << n;
    }
private slots:
    void gGrad_data() { scenarios(); }
    void gGrad() {
        QFETCH(QString, name);
        const Scenario s = test::builtin(qPrintable(name));
        const Homotopy h = segmentHomotopy(s, 0);
        HomotopyWorkspace ws(h);
        PairSample pairs;  // the tracker's corrector asks for them (the step guard's values)
        pairs.resize(h);
        double gs = 0, gl = 0, acc = 0, lambda = 0.3;
        QBENCHMARK {
            lambda += 1e-9;  // a new point every call, as in the corrector
            acc += h.gGrad(0.01, lambda, gs, gl, ws, &pairs) + gs + gl;
        }
        QVERIFY(std::isfinite(acc));
    }
    void pairValues_data() { scenarios(); }
    void pairValues() {
        QFETCH(QString, name);
        const Scenario s = test::builtin(qPrintable(name));
        const Homotopy h = segmentHomotopy(s, 0);
        Vec w = s.start;
        std::vector<double> out(static_cast<size_t>(h.pairCount()));
        HomotopyWorkspace ws(h);
        QBENCHMARK {
            w[0] += 1e-9;
            h.pairValues(w.data(), out.data(), ws);
        }
        QVERIFY(std::isfinite(out.front()));
    }
    void sinCosAllLinks_data() { scenarios(); }
    void sinCosAllLinks() {
        QFETCH(QString, name);
        const Scenario s = test::builtin(qPrintable(name));
        Vec w = s.start;
        const auto v = static_cast<size_t>(w.size());
        std::vector<double> sn(v), cs(v);
        QBENCHMARK {
            w[0] += 1e-9;
            sinCos(w.data(), sn.data(), cs.data(), static_cast<int>(v));
        }
        QVERIFY(std::abs(sn[0] * sn[0] + cs[0] * cs[0] - 1) < 1e-15);
    }
};

QTEST_APPLESS_MAIN(BenchField)
#include "bench_field.moc"
