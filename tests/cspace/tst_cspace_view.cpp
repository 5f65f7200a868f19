// The C-space widget: coarse then refined passes, the newest request wins, hover and click give poses.

#include <qcustomplot.h>

#include <QSignalSpy>
#include <QtTest>
#include <map>

#include "../TestUtil.h"
#include "hppm/ui/cspace/CSpaceView.h"

using namespace hppm;

class TestCSpaceView : public QObject {
    Q_OBJECT
    // Is slice point p grey in the picture: the refined sub-cell where the scene refined that cell, else the
    // grid's node?
    static bool drawnCollision(const CSpaceScene& sc,
                               const std::map<std::pair<int, int>, const RefinedCell*>& fine, const Vec2& p) {
        const GridSpec& sp = sc.grid.spec;
        const int ix = std::clamp(int(std::lround((p.x() - sp.x0) / sp.dx())), 0, sp.nx - 1);
        const int iy = std::clamp(int(std::lround((p.y() - sp.y0) / sp.dy())), 0, sp.ny - 1);
        const auto it = fine.find({ix, iy});
        if (it == fine.end()) return sc.grid.mask[sc.grid.index(ix, iy)] != 0;
        const int k = sc.maskRefine;
        const int a = std::clamp(int(std::floor(((p.x() - sp.x(ix)) / sp.dx() + 0.5) * k)), 0, k - 1);
        const int b = std::clamp(int(std::floor(((p.y() - sp.y(iy)) / sp.dy() + 0.5) * k)), 0, k - 1);
        return it->second->sub[size_t(b * k + a)] != 0;
    }

private slots:
    // Case 1's verified path runs through a free slit about a 500th of the plane wide: drawn from the 64-node
    // grid alone (the dock's first pass) it crosses grey. As drawn now (the mask refined along the path), no
    // point of it is grey, and the refined samples elsewhere are the exact collision rule at their centres.
    void verifiedPath_isNeverDrawnOverCollision_data() {
        QTest::addColumn<int>("size");
        QTest::addColumn<bool>("coarseCrossesGrey");
        QTest::newRow("coarse pass, 64 nodes") << 64 << true;  // what the dock draws first
        QTest::newRow("refined pass, 256 nodes") << 256 << false;
    }
    void verifiedPath_isNeverDrawnOverCollision() {
        QFETCH(int, size);
        QFETCH(bool, coarseCrossesGrey);
        const Scenario s = test::builtin("case1");
        const PlanResult r = plan(s);
        QVERIFY(r.ok());
        CSpaceRequest req;
        req.plane = true;
        req.size = size;
        const CSpaceScene sc = computeScene(s, &r, req, 2);
        QCOMPARE(sc.maskRefine, kMaskRefine);
        std::map<std::pair<int, int>, const RefinedCell*> fine;
        for (const RefinedCell& c : sc.refined) fine[{c.ix, c.iy}] = &c;
        const GridSpec& sp = sc.grid.spec;
        int coarseHits = 0, drawnHits = 0, points = 0;
        for (const auto& piece : sc.path) {
            for (size_t i = 0; i + 1 < piece.size(); ++i) {
                for (int j = 0; j < 64; ++j) {
                    const Vec2 p = piece[i] + (j / 64.0) * (piece[i + 1] - piece[i]);
                    const int ix = std::clamp(int(std::lround((p.x() - sp.x0) / sp.dx())), 0, sp.nx - 1);
                    const int iy = std::clamp(int(std::lround((p.y() - sp.y0) / sp.dy())), 0, sp.ny - 1);
                    coarseHits += sc.grid.mask[sc.grid.index(ix, iy)] ? 1 : 0;
                    drawnHits += drawnCollision(sc, fine, p) ? 1 : 0;
                    ++points;
                }
            }
        }
        qInfo(
            "%d path points: %d on grey grid cells, %d on grey as drawn; %zu cells refined, %d sub-cells "
            "witnessed free by the path",
            points, coarseHits, drawnHits, sc.refined.size(), sc.witnessedFree);
        if (coarseCrossesGrey)
            QVERIFY2(coarseHits > 0, "the grid alone draws the path over grey (the case this guards)");
        QCOMPARE(drawnHits, 0);
        const CSpaceSampler sampler = CSpaceSampler::forScenario(s);
        const int k = sc.maskRefine;
        int checked = 0, witnessed = 0;
        for (size_t c = 0; c < sc.refined.size(); ++c) {
            const RefinedCell& cell = sc.refined[c];
            for (int b = 0; b < k; ++b) {
                for (int a = 0; a < k; ++a) {
                    const double x = sp.x(cell.ix) + ((a + 0.5) / k - 0.5) * sp.dx();
                    const double y = sp.y(cell.iy) + ((b + 0.5) / k - 0.5) * sp.dy();
                    const bool hit = sampler.collides(sc.slice.point(x, y));
                    // Only a sub-cell the verified path crosses may be drawn free over a collision sample.
                    if (hit && !cell.sub[size_t(b * k + a)]) {
                        ++witnessed;
                        continue;
                    }
                    QCOMPARE(bool(cell.sub[size_t(b * k + a)]), hit);
                    ++checked;
                }
            }
        }
        QVERIFY(checked > 1000);
        QCOMPARE(witnessed, sc.witnessedFree);
    }

    void coarsePassFirst_thenRefined() {
        ui::CSpaceView view;
        view.resize(800, 600);
        view.setResolution(128);
        QSignalSpy shown(&view, &ui::CSpaceView::sceneShown);
        view.setScenario(test::builtin("case1"));
        QTRY_VERIFY_WITH_TIMEOUT(shown.count() >= 2, 20000);
        QCOMPARE(shown.at(0).at(0).toBool(), false);
        QCOMPARE(shown.at(1).at(0).toBool(), true);
        QVERIFY(view.scene());
        QCOMPARE(view.scene()->grid.spec.nx, 128);
        QVERIFY(view.scene()->request.plane);
    }

    void newestRequestWins() {
        ui::CSpaceView view;
        view.setResolution(96);
        QSignalSpy shown(&view, &ui::CSpaceView::sceneShown);
        view.setScenario(test::builtin("case3"));
        view.setScenario(test::builtin("case2"));
        view.showJoints(1, 3);
        QTRY_VERIFY_WITH_TIMEOUT(!shown.isEmpty() && shown.last().at(0).toBool() && !view.isComputing(),
                                 30000);
        // Only the last request's scene is ever shown: case 2 (8 angles), joints w2 and w4.
        QCOMPARE(view.scene()->slice.origin.size(), 8);
        QVERIFY(!view.scene()->request.plane);
        QCOMPARE(view.scene()->request.i, 1);
        QCOMPARE(view.scene()->request.j, 3);
        QCOMPARE(view.scene()->grid.spec.nx, 96);
    }

    void hoverAndClick_givePoses() {
        ui::CSpaceView view;
        view.resize(900, 700);
        view.setResolution(64);
        view.show();
        QSignalSpy shown(&view, &ui::CSpaceView::sceneShown);
        const Scenario s = test::builtin("two-link");
        view.setScenario(s);
        QTRY_VERIFY_WITH_TIMEOUT(!shown.isEmpty() && shown.last().at(0).toBool(), 20000);
        view.showJoints(0, 1);
        shown.clear();
        QTRY_VERIFY_WITH_TIMEOUT(!shown.isEmpty() && shown.last().at(0).toBool(), 20000);
        auto* plot = view.findChild<QCustomPlot*>();
        QVERIFY(plot);
        plot->replot();
        QSignalSpy hovered(&view, &ui::CSpaceView::hovered);
        QSignalSpy clicked(&view, &ui::CSpaceView::cellClicked);
        // The start pose is free: hovering and clicking there gives (about) the start angles.
        const QPoint at(static_cast<int>(plot->xAxis->coordToPixel(s.start[0])),
                        static_cast<int>(plot->yAxis->coordToPixel(s.start[1])));
        QMouseEvent move(QEvent::MouseMove, QPointF(at), plot->mapToGlobal(QPointF(at)), Qt::NoButton,
                         Qt::NoButton, Qt::NoModifier);
        QCoreApplication::sendEvent(plot, &move);
        QCOMPARE(hovered.count(), 1);
        const Vec pose = hovered.at(0).at(0).value<Vec>();
        QCOMPARE(pose.size(), 2);
        QVERIFY((pose - s.start).lpNorm<Eigen::Infinity>() < 0.05);
        QTest::mouseClick(plot, Qt::LeftButton, Qt::NoModifier, at);
        QCOMPARE(clicked.count(), 1);
        QVERIFY((clicked.at(0).at(0).value<Vec>() - s.start).lpNorm<Eigen::Infinity>() < 0.05);
    }

    void drawsMaskPathAndMarkers() {
        ui::CSpaceView view;
        view.resize(1000, 750);
        view.setResolution(192);
        view.show();
        QSignalSpy shown(&view, &ui::CSpaceView::sceneShown);
        const Scenario s = test::builtin("case2");
        view.setScenario(s);
        view.setPlan(plan(s));
        QTRY_VERIFY_WITH_TIMEOUT(!shown.isEmpty() && shown.last().at(0).toBool() && !view.isComputing(),
                                 30000);
        view.setFrame(200);
        auto* plot = view.findChild<QCustomPlot*>();
        plot->replot();
        const QImage img = view.grab().toImage().convertToFormat(QImage::Format_RGB32);
        img.save(QDir::temp().filePath(QStringLiteral("hppm-cspace-view.png")));  // for a human to look at
        int grey = 0, blue = 0;
        for (int y = 0; y < img.height(); ++y) {
            for (int x = 0; x < img.width(); ++x) {
                const QColor c = img.pixelColor(x, y);
                if (std::abs(c.red() - c.green()) < 12 && std::abs(c.blue() - c.green()) < 16 &&
                    c.green() > 90 && c.green() < 140) {
                    ++grey;
                }
                if (c.blue() > 180 && c.red() < 80 && c.green() > 90 && c.green() < 150) ++blue;
            }
        }
        // The mask covers about 13 % of the plane; the path is a few hundred pixels long and 3 wide.
        QVERIFY2(grey > 20000, qPrintable(QString::number(grey)));
        QVERIFY2(blue > 500, qPrintable(QString::number(blue)));
    }

    void frameMarker_followsThePlan() {
        ui::CSpaceView view;
        view.setResolution(64);
        QSignalSpy shown(&view, &ui::CSpaceView::sceneShown);
        const Scenario s = test::builtin("case1");
        view.setScenario(s);
        view.setPlan(plan(s));
        QTRY_VERIFY_WITH_TIMEOUT(!shown.isEmpty() && shown.last().at(0).toBool() && !view.isComputing(),
                                 20000);
        QVERIFY(!view.scene()->path.empty());
        view.setFrame(10);  // must not crash; the marker is drawn at the row's plane coordinates
        auto* plot = view.findChild<QCustomPlot*>();
        bool found = false;
        int frameIndex = -1, goalIndex = -1;
        for (int k = 0; k < plot->graphCount(); ++k) {
            if (plot->graph(k)->name() == QLatin1String("current frame")) {
                found = plot->graph(k)->dataCount() == 1;
                frameIndex = k;
                QVERIFY(plot->legend->hasItemWithPlottable(plot->graph(k)));            // named in the legend
                QCOMPARE(plot->graph(k)->scatterStyle().brush().style(), Qt::NoBrush);  // a ring
            }
            if (plot->graph(k)->name() == QLatin1String("goal")) goalIndex = k;
        }
        QVERIFY(found);
        QVERIFY2(goalIndex > frameIndex, "the goal is drawn over the frame marker");
        view.setFrame(-1);
    }
    // The plane view shades the band lambda_min <= lambda < 0 the tracker passes through and draws its floor;
    // a deep band widens the window to show it whole; without a band nothing is drawn.
    void planeView_drawsTheBandBelowZero() {
        for (double band : {PlannerSettings{}.lambdaMin, -2.0, 0.0}) {
            ui::CSpaceView view;
            view.setResolution(48);
            QSignalSpy shown(&view, &ui::CSpaceView::sceneShown);
            Scenario s = test::builtin("case1");
            s.planner.lambdaMin = band;
            view.setScenario(s);
            view.setPlan(plan(s));
            QTRY_VERIFY_WITH_TIMEOUT(!shown.isEmpty() && shown.last().at(0).toBool() && !view.isComputing(),
                                     20000);
            QCOMPARE(view.scene()->bandMin, band);
            QVERIFY(view.scene()->grid.spec.y0 < band);
            auto* plot = view.findChild<QCustomPlot*>();
            int rects = 0;
            for (int k = 0; k < plot->itemCount(); ++k) {
                if (auto* r = qobject_cast<QCPItemRect*>(plot->item(k))) {
                    ++rects;
                    QCOMPARE(r->topLeft->coords().y(), 0.0);
                    QCOMPARE(r->bottomRight->coords().y(), band);
                }
            }
            bool legend = false;
            for (int k = 0; k < plot->graphCount(); ++k)
                legend = legend || plot->graph(k)->name().startsWith(QStringLiteral("band"));
            QCOMPARE(rects, band < 0 ? 1 : 0);
            QCOMPARE(legend, band < 0);
        }
    }
};

QTEST_MAIN(TestCSpaceView)
#include "tst_cspace_view.moc"
