// Micro-benchmarks of the field kernel (Qt's QBENCHMARK; no timing is asserted). Per built-in scenario: one
// W + gradient pass on the homotopy plane (Homotopy::gGrad, what the plane tracker's corrector pays per
// iteration), the step guard's pair values, and sin/cos of all link angles; and per shape, one W + gradient
// pass of the kernel (FieldModel::eval) over case 2's arm with 1 or 8 obstacles of that shape, at the same
// places, so that a wall's or a polygon's cost reads against a circle's (docs/bench.md, "Field cost per
// shape").
//   ./build/tests/bench_field              (ctest runs it once, as a smoke test)
//   ./build/tests/bench_field -minimumvalue 200   (stable figures: repeat until 200 ms per benchmark)

#include <QtTest>

#include "../TestUtil.h"
#include "hppm/method/Field.h"
#include "hppm/method/Planner.h"
#include "hppm/model/SinCos.h"

using namespace hppm;

namespace {

// Obstacle k of `count` of one shape, all of about the same size (0.3 across its centre), on a ring of
// radius 2.5 about case 2's base: circles, the walls of OMPL's benchmarks (zero width) and thick ones, turned
// boxes (superellipses of exponent 4, and 16), and regular polygons.
Obstacle shapeAt(const QString& shape, int k, int count) {
    const double a = 2 * M_PI * k / count, r = 0.3;
    const Vec2 c(2.5 * std::cos(a), 2.5 * std::sin(a));
    Obstacle o;
    o.name = QStringLiteral("O%1").arg(k).toStdString();  // ("O" + std::to_string: GCC 12 -Wrestrict)
    o.repulsion = 0.01;
    o.center = c;
    if (shape == "circle") {
        o.radius = r;
    } else if (shape.startsWith("wall")) {
        o.shape = Shape::Wall;
        o.vertices = {c - Vec2(r, 0.1), c + Vec2(r, 0.1)};
        o.thickness = shape == "wall" ? 0.0 : 0.1;
    } else if (shape.startsWith("box")) {
        o.shape = Shape::Superellipse;
        o.semiAxes = Vec2(r, 0.5 * r);
        o.exponent = shape == "box4" ? 4 : 16;
        o.angle = 0.5;
    } else {
        o.shape = Shape::Polygon;
        const int n = shape == "polygon4" ? 4 : 6;
        for (int i = 0; i < n; ++i) {
            const double t = 0.3 + 2 * M_PI * i / n;
            o.vertices.push_back(c + r * Vec2(std::cos(t), std::sin(t)));
        }
    }
    return o;
}

}  // namespace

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
    void evalPerShape_data() {
        QTest::addColumn<QString>("shape");
        QTest::addColumn<int>("count");
        QTest::newRow("none") << QString("circle") << 0;
        for (const char* shape : {"circle", "wall", "wall-thick", "polygon4", "polygon6", "box4", "box16"})
            for (const int count : {1, 8})
                QTest::newRow(qPrintable(QStringLiteral("%1 x%2").arg(shape).arg(count))) << shape << count;
    }
    // W and dW/dw (what the plane tracker's corrector pays per iteration, through Homotopy::gGrad) of case
    // 2's arm (8 links, 4 singular points each) against `count` obstacles of one shape.
    void evalPerShape() {
        QFETCH(QString, shape);
        QFETCH(int, count);
        const Scenario s = test::builtin("case2");
        std::vector<Obstacle> obs;
        for (int k = 0; k < count; ++k) obs.push_back(shapeAt(shape, k, count));
        const FieldModel f(s.arm, obs, s.planner.pointsPerLink, 0.0);
        QCOMPARE(f.pointCount(), 28);  // case 2: 4 points on each of 6 links, 2 on each of the last two
        FieldScratch sc(f);
        Vec w = s.start;
        std::vector<double> grad(static_cast<size_t>(w.size()));
        FieldOut out;
        out.grad = grad.data();
        double acc = 0;
        QBENCHMARK {
            w[0] += 1e-9;  // a new pose every call
            acc += f.eval(w.data(), sc, out) + grad[0];
        }
        QVERIFY(std::isfinite(acc));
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
