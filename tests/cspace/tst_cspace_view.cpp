// The C-space widget: coarse then refined passes, the newest request wins, hover and click give poses.

#include <qcustomplot.h>

#include <QSignalSpy>
#include <QtTest>

#include "../TestUtil.h"
#include "hppm/ui/cspace/CSpaceView.h"

using namespace hppm;

class TestCSpaceView : public QObject {
    Q_OBJECT
private slots:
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
        for (double band : {PlannerSettings::kDefaultLambdaMin, -2.0, 0.0}) {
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
