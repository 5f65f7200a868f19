// Real-time playback and the plots' time axis in the assembled studio: at 1x the animation takes as long as
// the robot (the robot panel's profile, at the speed the path would be sent) takes to move the path; the
// joint plots switch between path rows and seconds; File > Export carries the RAPL-3 item.

#include <qcustomplot.h>

#include <QMenu>
#include <QSignalSpy>
#include <QSpinBox>
#include <QToolButton>
#include <QtTest>

#include "hppm/robot/JointPath.h"
#include "hppm/ui/Animation.h"
#include "hppm/ui/MainWindow.h"
#include "hppm/ui/PlanController.h"
#include "hppm/ui/PlotPanel.h"
#include "hppm/ui/robot/SerialPanel.h"
#include "hppm/ui/studio/StudioPanels.h"

using namespace hppm;
using namespace hppm::ui;

namespace {
constexpr double kFrame = 1.0 / 60;  // one display frame, seconds
}

class TestPlayback : public QObject {
    Q_OBJECT
    std::unique_ptr<MainWindow> m_w;
    StudioPanels m_p;
    double m_now = 100;  // the fake clock the animation reads, seconds

    void openStudio() {
        m_w = std::make_unique<MainWindow>(nullptr, false);
        m_w->setConfirmDiscard(false);
        m_p = attachStudioPanels(*m_w);
        QSignalSpy shown(m_w.get(), &MainWindow::planShown);
        m_w->show();
        QTRY_VERIFY_WITH_TIMEOUT(shown.count() >= 1, 30000);
        m_w->planController()->waitForIdle();
        QCoreApplication::processEvents();
        m_w->animation()->setClock([this] { return m_now; });
    }
    // The path on show (the last verified one).
    const std::vector<Vec>& shownPath() const {
        static const std::vector<Vec> none;
        const PlanResult* v = m_w->lastVerified();
        return v ? v->path : none;
    }
    // The robot's predicted time for the path on show, as the sender would move it.
    double robotSeconds() const {
        const robot::PrepareResult pr =
            robot::preparePath(m_p.robot->profile(), shownPath(), m_p.robot->speedPct());
        return pr.ok() ? pr.path->seconds : -1;
    }
    // Plays from frame 0 at `speed` and returns the fake-clock seconds until the last frame shows, stepping
    // the clock one display frame per timer tick.
    double playToEnd(double speed) {
        Animation* a = m_w->animation();
        a->setSpeed(speed);
        a->stop();
        a->play();
        const double t0 = m_now;
        for (int i = 0; i < 100000 && a->isPlaying(); ++i) {
            m_now += kFrame;
            a->tick();
        }
        return a->isPlaying() ? -1 : m_now - t0;
    }

private slots:
    void cleanup() { m_w.reset(); }

    void oneX_isTheRobotsOwnTime() {
        openStudio();
        Animation* a = m_w->animation();
        QVERIFY(a->isRealTime());
        const double robot = robotSeconds();
        QVERIFY2(robot > 5, qPrintable(QString::number(robot)));  // Case 1 at 20 %: about 11 s
        QVERIFY(std::abs(a->playSeconds() - robot) < 1e-9);
        // Played through: the last frame shows within a frame of the robot's time, not before.
        const double took = playToEnd(1.0);
        QVERIFY2(std::abs(took - robot) <= kFrame + 1e-9,
                 qPrintable(QStringLiteral("%1 vs %2").arg(took).arg(robot)));
        QCOMPARE(a->frame(), a->frameCount() - 1);
        // Halfway through the robot's time, the frame is the row the robot passes then.
        a->stop();
        a->play();
        m_now += robot / 2;
        a->tick();
        const int mid = a->frame();
        QVERIFY(a->timeAt(mid) <= robot / 2 && a->timeAt(mid + 1) > robot / 2);
        a->pause();
        // 2x takes half as long; 0.5x twice as long.
        QVERIFY(std::abs(playToEnd(2.0) - robot / 2) <= kFrame + 1e-9);
        QVERIFY(std::abs(playToEnd(0.5) - robot * 2) <= kFrame + 1e-9);
        // A slower send speed on the robot panel: 1x follows it.
        auto* sendSpeed = m_p.robot->findChild<QSpinBox*>();
        QVERIFY(sendSpeed);
        a->setSpeed(1.0);
        sendSpeed->setValue(10);
        QCOMPARE(m_p.robot->speedPct(), 10);
        QVERIFY(robotSeconds() > robot * 1.2);  // slower moves (the settle time per move stays)
        QVERIFY(std::abs(a->playSeconds() - robotSeconds()) < 1e-9);
        QVERIFY(std::abs(playToEnd(1.0) - robotSeconds()) <= kFrame + 1e-9);
        // The speed box says what 1x is.
        auto* speed = m_w->findChild<QComboBox*>(QStringLiteral("playbackSpeed"));
        QVERIFY(speed && speed->toolTip().contains(QStringLiteral("robot's own time")));
    }

    void withoutATimer_rowsPerFrame() {
        openStudio();
        m_w->setRowTimer(nullptr, QString());
        Animation* a = m_w->animation();
        QVERIFY(!a->isRealTime());
        const int rows = a->frameCount();
        // One row per tick at 1x: the path takes rows - 1 ticks.
        QVERIFY(std::abs(playToEnd(1.0) - (rows - 1) * kFrame) < 1e-6);
        QVERIFY(!m_w->plotPanel()->xAxisToggle()->isEnabled());
    }

    void plotAxis_togglesBetweenRowsAndSeconds() {
        openStudio();
        PlotPanel* plots = m_w->plotPanel();
        QCustomPlot* joints = plots->plot(0);
        const int rows = static_cast<int>(shownPath().size());
        QCOMPARE(joints->xAxis->label(), QStringLiteral("path row"));
        QCOMPARE(joints->xAxis->range().upper, double(rows - 1));
        QToolButton* toggle = plots->xAxisToggle();
        QVERIFY(toggle->isEnabled());
        toggle->click();
        QCOMPARE(plots->xAxis(), PlotPanel::XAxis::Seconds);
        QVERIFY(plots->showsSeconds());
        QCOMPARE(joints->xAxis->label(), QStringLiteral("robot time (s)"));
        const double robot = robotSeconds();
        QVERIFY(std::abs(joints->xAxis->range().upper - robot) < 1e-9);
        // The curves follow: the last point of a joint's graph sits at the robot's time.
        QVERIFY(std::abs((joints->graph(0)->data()->constEnd() - 1)->key - robot) < 1e-9);
        // The cursor sits at the frame's time; a click at a time jumps to the row of that time.
        Animation* a = m_w->animation();
        a->setFrame(rows / 2);
        QCOMPARE(plots->cursorFrame(), rows / 2);
        QSignalSpy asked(plots, &PlotPanel::frameRequested);
        const QPoint at(static_cast<int>(joints->xAxis->coordToPixel(a->timeAt(rows / 4))),
                        joints->axisRect()->center().y());
        QTest::mouseClick(joints, Qt::LeftButton, {}, at);
        QCOMPARE(asked.count(), 1);
        const int f = asked.first().first().toInt();
        QVERIFY2(std::abs(a->timeAt(f) - a->timeAt(rows / 4)) < 0.1, qPrintable(QString::number(f)));
        // Back to rows.
        toggle->click();
        QCOMPARE(plots->xAxis(), PlotPanel::XAxis::Rows);
        QCOMPARE(joints->xAxis->label(), QStringLiteral("path row"));
        QCOMPARE(joints->xAxis->range().upper, double(rows - 1));
    }

    void exportMenu_hasTheRapl3Item() {
        openStudio();
        QMenu* exp = m_w->exportMenu();
        QVERIFY(exp && exp->objectName() == QStringLiteral("exportMenu"));
        int rapl3 = 0;
        for (QAction* a : exp->actions()) rapl3 += a->text().contains(QStringLiteral("RAPL-3")) ? 1 : 0;
        QCOMPARE(rapl3, 1);
    }
};

QTEST_MAIN(TestPlayback)
#include "tst_playback.moc"
