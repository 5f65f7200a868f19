// Micro-benchmarks of the validity seam (Qt's QBENCHMARK; no timing is asserted): Validity::isValid
// and blockingObstacle per pose, on the poses the auto-tuner rasterises (a 64 x 64 grid over the homotopy
// plane of the first segment, s in [-pi, pi], lambda in [-0.25, 1.25]), one pose per call. For comparison,
// the tuner's own test as it is today (AutoTune.cpp's blockingObstacle, copied here: per-call half extents,
// then segmentDistance for every pair whose boxes overlap).
//   ./build/tests/bench_collision                       (ctest runs it once, as a smoke test)
//   ./build/tests/bench_collision -minimumvalue 200     (stable figures)

#include <QtTest>

#include "../TestUtil.h"
#include "hppm/geometry/Validity.h"
#include "hppm/method/Planner.h"
#include "hppm/model/Shape.h"
#include "hppm/tools/CSpace.h"

using namespace hppm;

namespace {

std::vector<Vec> planePoses(const Scenario& s) {
    const Homotopy h = segmentHomotopy(s, 0);
    const HomotopyPlane& p = h.plane();
    std::vector<Vec> poses;
    constexpr int kSide = 64;
    for (int k = 0; k < kSide; ++k) {
        const double lambda = -0.25 + 1.5 * k / (kSide - 1);
        for (int i = 0; i < kSide; ++i) {
            const double sv = -M_PI + 2 * M_PI * i / (kSide - 1);
            poses.push_back(p.goal + (1.0 - lambda) * p.toStart + sv * p.d);
        }
    }
    return poses;
}

// AutoTune.cpp's blockingObstacle before the checker (the reference the checker replaces).
int tunerReference(const Arm& arm, const std::vector<Obstacle>& obs, double margin, const Vec& w,
                   std::vector<Vec2>& bases, std::vector<Vec2>& tips) {
    arm.linkEnds(w, bases, tips);
    for (int t = 0; t < arm.size(); ++t) {
        const Vec2& a = bases[static_cast<size_t>(t)];
        const Vec2& b = tips[static_cast<size_t>(t)];
        const Vec2 lo = a.cwiseMin(b), hi = a.cwiseMax(b);
        for (size_t j = 0; j < obs.size(); ++j) {
            const Obstacle& o = obs[j];
            const Box2 box = extents(o, margin);
            if (lo.x() > box.hi.x() || hi.x() < box.lo.x() || lo.y() > box.hi.y() || hi.y() < box.lo.y())
                continue;
            const SegmentDistance d = segmentDistance(o, a, b);
            if (d.intersects || d.lower <= margin) return static_cast<int>(j);
        }
    }
    return -1;
}

}  // namespace

class BenchCollision : public QObject {
    Q_OBJECT
    static void scenarios() {
        QTest::addColumn<QString>("name");
        for (const char* n : {"case1", "case2", "case3", "case3-tuned"}) QTest::newRow(n) << n;
    }
private slots:
    void isValid_data() { scenarios(); }
    void isValid() {
        QFETCH(QString, name);
        const Scenario s = test::builtin(qPrintable(name));
        const Validity c = Validity::forScenario(s);
        const std::vector<Vec> poses = planePoses(s);
        int valid = 0;
        for (const Vec& w : poses) valid += c.isValid(w);
        static QSet<QString> told;  // QBENCHMARK runs the function again until the figures are stable
        if (!told.contains(name))
            qInfo("%s: %d of %zu plane poses valid", qPrintable(name), valid, poses.size());
        told.insert(name);
        QVERIFY(valid > 0 && valid < static_cast<int>(poses.size()));  // both sides: a meaningful mix
        size_t k = 0;
        long long acc = 0;
        QBENCHMARK {
            acc += c.isValid(poses[k]);
            k = k + 1 == poses.size() ? 0 : k + 1;
        }
        QVERIFY(acc >= 0);
    }
    void blockingObstacle_data() { scenarios(); }
    void blockingObstacle() {
        QFETCH(QString, name);
        const Scenario s = test::builtin(qPrintable(name));
        const Validity c = Validity::forScenario(s);
        const std::vector<Vec> poses = planePoses(s);
        // The tuner's raster owner is unchanged on these poses: the same obstacle (or -1) as its own test.
        std::vector<Vec2> bases, tips;
        int differ = 0;
        for (const Vec& w : poses)
            differ += c.blockingObstacle(w) !=
                      ::tunerReference(s.arm, s.obstacles, s.planner.safetyMargin, w, bases, tips);
        QCOMPARE(differ, 0);
        size_t k = 0;
        long long acc = 0;
        QBENCHMARK {
            acc += c.blockingObstacle(poses[k]);
            k = k + 1 == poses.size() ? 0 : k + 1;
        }
        QVERIFY(acc != 0x7fffffffffffffff);  // keeps the calls
    }
    void tunerReference_data() { scenarios(); }
    void tunerReference() {
        QFETCH(QString, name);
        const Scenario s = test::builtin(qPrintable(name));
        const std::vector<Vec> poses = planePoses(s);
        std::vector<Vec2> bases, tips;
        size_t k = 0;
        long long acc = 0;
        QBENCHMARK {
            acc += ::tunerReference(s.arm, s.obstacles, s.planner.safetyMargin, poses[k], bases, tips);
            k = k + 1 == poses.size() ? 0 : k + 1;
        }
        QVERIFY(acc != 0x7fffffffffffffff);  // keeps the calls
    }
};

QTEST_GUILESS_MAIN(BenchCollision)
#include "bench_collision.moc"
