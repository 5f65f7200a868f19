// C-space grids: the mask is the exact verifier's answer, the field is eq. (23)'s plain sum, the zero set is
// the tracked curve, cancelling stops between rows, and the flood fill finds the printed planes of Cases 1-2.

#include <QtTest>
#include <atomic>
#include <random>

#include "../TestUtil.h"
#include "../support/PlainField.h"
#include "hppm/method/Planner.h"
#include "hppm/tools/CSpace.h"

using namespace hppm;

namespace {

// Distance from p to the nearest zero-set segment.
double distanceToZeroSet(const std::vector<ZeroSegment>& zs, const Vec2& p) {
    double best = 1e300;
    for (const auto& z : zs) best = std::min(best, pointSegmentDistance(p, z[0], z[1]));
    return best;
}

}  // namespace

class TestCSpace : public QObject {
    Q_OBJECT
private slots:
    void mask_agreesWithTheExactVerifier_data() {
        QTest::addColumn<QString>("name");
        QTest::addColumn<bool>("plane");
        QTest::addColumn<double>("margin");
        for (const char* n : {"case1", "case2", "case3", "two-link"}) {
            QTest::newRow((std::string(n) + " plane").c_str()) << QString::fromLatin1(n) << true << 0.0;
            QTest::newRow((std::string(n) + " joints").c_str()) << QString::fromLatin1(n) << false << 0.0;
            QTest::newRow((std::string(n) + " plane margin").c_str())
                << QString::fromLatin1(n) << true << 0.05;
        }
    }
    void mask_agreesWithTheExactVerifier() {
        QFETCH(QString, name);
        QFETCH(bool, plane);
        QFETCH(double, margin);
        Scenario s = test::builtin(name.toLatin1().constData());
        s.planner.safetyMargin = margin;
        const CSpaceSampler sampler = CSpaceSampler::forScenario(s);
        const Homotopy h = segmentHomotopy(s, 0);
        const CSpaceSlice slice =
            plane ? CSpaceSlice::homotopyPlane(h)
                  : CSpaceSlice::jointPair(s.goal, 0, 1);  // the goal is near the obstacles
        GridSpec spec;
        spec.nx = 97;
        spec.ny = 83;
        if (plane) {
            spec.x0 = -4;
            spec.x1 = 4;
            spec.y0 = -0.5;
            spec.y1 = 1.5;
        }
        CSpaceGrid grid;
        QCOMPARE(computeGrid(sampler, slice, spec, kLayerMask, grid, 2), spec.ny);
        std::mt19937 rng(42);
        std::uniform_int_distribution<int> ix(0, spec.nx - 1), iy(0, spec.ny - 1);
        int hits = 0, frees = 0;
        for (int k = 0; k < 1500; ++k) {
            const int x = ix(rng), y = iy(rng);
            const Vec w = slice.point(spec.x(x), spec.y(y));
            const bool exact = configurationClearance(s.arm, s.obstacles, w, margin).clearance <= 0;
            QVERIFY2(bool(grid.mask[grid.index(x, y)]) == exact,
                     qPrintable(QStringLiteral("cell (%1, %2): mask %3, verifier %4")
                                    .arg(x)
                                    .arg(y)
                                    .arg(grid.mask[grid.index(x, y)])
                                    .arg(exact)));
            (exact ? hits : frees)++;
        }
        // Both answers occur, so agreement is not trivial.
        QVERIFY2(hits > 20 && frees > 20,
                 qPrintable(QStringLiteral("%1 hits, %2 free").arg(hits).arg(frees)));
    }

    // The grid's g and field layers against eq. (23) written out in the test (tests/support/PlainField.h):
    // g(s, lambda) = c s + W(w) - Q - (1 - lambda) (W(start) - Q) at w = the slice's point, with W, Q =
    // W(goal) and W(start) the plain sums, c from the homotopy's plane. With and without a safety margin.
    void fieldAndG_matchThePlainSum() {
        for (const char* n : {"case1", "case2", "case3"}) {
            for (const double margin : {0.0, 0.05}) {
                Scenario s = test::builtin(n);
                s.planner.safetyMargin = margin;
                const CSpaceSampler sampler = CSpaceSampler::forScenario(s);
                const Homotopy h = segmentHomotopy(s, 0);
                const CSpaceSlice slice = CSpaceSlice::homotopyPlane(h);
                const test::PlainArm arm = test::plainArm(s);
                const auto obs = test::plainObstacles(s, margin);
                double eQ = 0, eW0 = 0;
                const double Q = test::plainField(arm, obs, s.goal, &eQ);
                const double W0 = test::plainField(arm, obs, s.start, &eW0);
                GridSpec spec;
                spec.nx = spec.ny = 9;
                spec.x0 = -2;
                spec.x1 = 2;
                spec.y0 = -0.2;
                spec.y1 = 1.2;
                CSpaceGrid grid;
                QCOMPARE(computeGrid(sampler, slice, spec, kLayerAll, grid, 1), spec.ny);
                for (int y = 0; y < spec.ny; ++y) {
                    for (int x = 0; x < spec.nx; ++x) {
                        const double sx = spec.x(x), lambda = spec.y(y);
                        double scale = 0;
                        const double W = test::plainField(arm, obs, slice.point(sx, lambda), &scale);
                        const double want = h.plane().c * sx + W - Q - (1 - lambda) * (W0 - Q);
                        const double got = grid.g[grid.index(x, y)];
                        const double tol =
                            1e-13 * (scale + eQ + eW0) +
                            1e-14 * (1 + std::abs(h.plane().c * sx) + std::abs(Q) + std::abs(W0));
                        QVERIFY2(std::abs(got - want) <= tol,
                                 qPrintable(QStringLiteral("%1 margin %2 (%3, %4): g %5, plain %6")
                                                .arg(n)
                                                .arg(margin)
                                                .arg(x)
                                                .arg(y)
                                                .arg(got)
                                                .arg(want)));
                        QVERIFY(std::abs(grid.logField[grid.index(x, y)] - std::log10(std::abs(W))) < 1e-4);
                    }
                }
            }
        }
    }

    void zeroSet_passesThroughEveryTrackedPoint_data() {
        QTest::addColumn<QString>("name");
        QTest::newRow("case1") << QStringLiteral("case1");
        QTest::newRow("case2") << QStringLiteral("case2");
        QTest::newRow("two-link") << QStringLiteral("two-link");
    }
    void zeroSet_passesThroughEveryTrackedPoint() {
        QFETCH(QString, name);
        const Scenario s = test::builtin(name.toLatin1().constData());
        // The paper's fixed radius: every row is a tracked point (the default's adaptive spheres get rows on
        // the chords between them, which are the motion but not points of the curve).
        PlanOverrides paper;
        setPaperMode(paper);
        const PlanResult r = plan(s, paper);
        QVERIFY2(r.ok(), r.reason.c_str());
        const Homotopy h = segmentHomotopy(s, 0);
        const GridSpec spec = defaultPlaneSpec(h.plane(), r.path, r.lambda, 256, 256);
        CSpaceGrid grid;
        const CSpaceSampler sampler = CSpaceSampler::forScenario(s);
        QCOMPARE(computeGrid(sampler, CSpaceSlice::homotopyPlane(h), spec, kLayerG, grid, 2), spec.ny);
        const auto zs = zeroSet(grid);
        QVERIFY(!zs.empty());
        // Distances in cells (the axes have different units).
        std::vector<ZeroSegment> scaled;
        for (const auto& z : zs) {
            scaled.push_back({Vec2(z[0].x() / spec.dx(), z[0].y() / spec.dy()),
                              Vec2(z[1].x() / spec.dx(), z[1].y() / spec.dy())});
        }
        double worst = 0;
        for (size_t i = 0; i < r.path.size(); ++i) {
            const Vec2 p(h.plane().sOf(r.path[i], r.lambda[i]) / spec.dx(), r.lambda[i] / spec.dy());
            worst = std::max(worst, distanceToZeroSet(scaled, p));
        }
        QVERIFY2(worst <= 1.0, qPrintable(QStringLiteral("worst distance %1 cells").arg(worst)));
    }

    void cancelling_stopsBetweenRows() {
        const Scenario s = test::builtin("case3");
        const CSpaceSampler sampler = CSpaceSampler::forScenario(s);
        const CSpaceSlice slice = CSpaceSlice::homotopyPlane(segmentHomotopy(s, 0));
        GridSpec spec;
        spec.nx = spec.ny = 128;
        for (int threads : {1, 2}) {
            std::atomic<int> calls{0};
            const int allowed = 10;
            CSpaceGrid grid;
            const int rows = computeGrid(sampler, slice, spec, kLayerAll, grid, threads,
                                         [&] { return calls.fetch_add(1) >= allowed; });
            // Every worker stops at its first stop check after the request: at most `allowed` rows done.
            QVERIFY2(rows <= allowed && rows >= allowed - threads,
                     qPrintable(QStringLiteral("%1 rows with %2 threads").arg(rows).arg(threads)));
        }
        // fillRows reports the rows it completed.
        CSpaceGrid grid;
        grid.allocate(spec, kLayerMask);
        int n = 0;
        QCOMPARE(sampler.fillRows(slice, grid, 0, spec.ny, [&] { return ++n > 3; }), 3);
    }

    void planeConnects_forThePrintedRowsOfCases1And2() {
        for (const char* n : {"case1", "case2"}) {
            const Scenario s = test::builtin(n);
            const Homotopy h = segmentHomotopy(s, 0);
            const PlanResult r = plan(s);
            GridSpec spec = defaultPlaneSpec(h.plane(), r.path, r.lambda, 301, 141);
            QVERIFY2(planeConnects(CSpaceSampler::forScenario(s), h, spec, 2), n);
        }
    }

    void gridConnects_isBlockedByAWall() {
        CSpaceGrid grid;
        GridSpec spec;
        spec.x0 = -1;
        spec.x1 = 1;
        spec.y0 = 0;
        spec.y1 = 1;
        spec.nx = spec.ny = 21;
        grid.allocate(spec, kLayerMask);
        QVERIFY(gridConnects(grid, Vec2(0, 0), Vec2(0, 1)));
        for (int x = 0; x < spec.nx; ++x) grid.mask[grid.index(x, 10)] = 1;
        QVERIFY(!gridConnects(grid, Vec2(0, 0), Vec2(0, 1)));
        grid.mask[grid.index(20, 10)] = 0;  // a gap at the edge reopens it
        QVERIFY(gridConnects(grid, Vec2(0, 0), Vec2(0, 1)));
        QVERIFY(!gridConnects(grid, Vec2(0, 0), Vec2(0, 5)));  // outside the grid
    }

    void badGrid_isHandled() {
        const Scenario s = test::builtin("case1");
        const CSpaceSampler sampler = CSpaceSampler::forScenario(s);
        GridSpec spec;
        spec.nx = 0;
        spec.ny = 0;
        CSpaceGrid grid;
        QCOMPARE(computeGrid(sampler, CSpaceSlice::jointPair(s.start, 0, 1), spec, kLayerAll, grid, 2), 0);
        QVERIFY(zeroSet(grid).empty());
        QVERIFY(!gridConnects(grid, Vec2(0, 0), Vec2(0, 1)));
    }
};

QTEST_GUILESS_MAIN(TestCSpace)
#include "tst_cspace.moc"
