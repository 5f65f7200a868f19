// The assembled studio fits a laptop screen: with every dock open (and with each one hidden) the main
// window's minimum size is at most 1280 x 720, so the animation bar and the status bar stay on screen.

#include <qcustomplot.h>

#include <QCheckBox>
#include <QComboBox>
#include <QDockWidget>
#include <QLabel>
#include <QLayout>
#include <QStatusBar>
#include <QToolBar>
#include <QtTest>

#include "hppm/ui/MainWindow.h"
#include "hppm/ui/studio/StudioPanels.h"

using namespace hppm;

namespace {
const QSize kLaptop(1280, 720);

QString describeDocks(const QMainWindow& w) {
    QStringList parts;
    for (const QDockWidget* d : w.findChildren<QDockWidget*>()) {
        const QSize m = d->minimumSizeHint();
        parts << QStringLiteral("%1%2 %3x%4")
                     .arg(d->objectName(), d->isVisible() ? QString() : QStringLiteral(" (hidden)"))
                     .arg(m.width())
                     .arg(m.height());
    }
    return parts.join(QStringLiteral(", "));
}

// The minimum the window manager is told: the layout's minimum size (what QWidget::minimumSizeHint reports
// for a QMainWindow), and the explicit minimum size if one was set.
QSize windowMinimum(QMainWindow& w) {
    QCoreApplication::processEvents();
    w.layout()->activate();
    return w.minimumSizeHint().expandedTo(w.minimumSize());
}
}  // namespace

class TestStudioLayout : public QObject {
    Q_OBJECT
    std::unique_ptr<ui::MainWindow> m_w;

private slots:
    void init() {
        m_w = std::make_unique<ui::MainWindow>(nullptr, false);
        m_w->setConfirmDiscard(false);
        ui::attachStudioPanels(*m_w);
        QCOMPARE(m_w->openFile(QStringLiteral("case2")), QString());
        m_w->show();
        QVERIFY(QTest::qWaitForWindowExposed(m_w.get()));
    }
    void cleanup() { m_w.reset(); }

    void everyDockOpen_fitsALaptop() {
        const QList<QDockWidget*> docks = m_w->findChildren<QDockWidget*>();
        QVERIFY2(docks.size() >= 5, "parameters, properties, plots, C-space and robot docks");
        for (QDockWidget* d : docks) {
            d->show();
            QVERIFY(!d->isFloating());
        }
        const QSize m = windowMinimum(*m_w);
        qInfo("every dock open: minimum %dx%d", m.width(), m.height());
        QVERIFY2(m.width() <= kLaptop.width() && m.height() <= kLaptop.height(),
                 qPrintable(QStringLiteral("minimum %1x%2; docks: %3")
                                .arg(m.width())
                                .arg(m.height())
                                .arg(describeDocks(*m_w))));
        // The animation bar and the status bar are part of that minimum: always shown.
        auto* anim = m_w->findChild<QToolBar*>(QStringLiteral("animationToolBar"));
        QVERIFY(anim && anim->isVisible());
        QVERIFY(m_w->statusBar()->isVisible());
    }

    void eachDockHidden_fitsALaptop() {
        const QList<QDockWidget*> docks = m_w->findChildren<QDockWidget*>();
        for (QDockWidget* hidden : docks) {
            for (QDockWidget* d : docks) d->setVisible(d != hidden);
            const QSize m = windowMinimum(*m_w);
            QVERIFY2(m.width() <= kLaptop.width() && m.height() <= kLaptop.height(),
                     qPrintable(QStringLiteral("%1 hidden: minimum %2x%3; docks: %4")
                                    .arg(hidden->objectName())
                                    .arg(m.width())
                                    .arg(m.height())
                                    .arg(describeDocks(*m_w))));
        }
    }

    void cspaceLegend_hasAToggle() {
        auto* cs = m_w->findChild<QDockWidget*>(QStringLiteral("cspaceDock"));
        QVERIFY(cs);
        QCheckBox* legend = nullptr;
        for (QCheckBox* c : cs->findChildren<QCheckBox*>()) {
            if (c->text() == QStringLiteral("Legend")) legend = c;
        }
        QVERIFY(legend && legend->isChecked());
        auto* plot = cs->findChild<QCustomPlot*>();
        QVERIFY(plot);
        QTRY_VERIFY_WITH_TIMEOUT(plot->legend->visible(), 30000);  // once a scene is drawn
        legend->setChecked(false);
        QVERIFY(!plot->legend->visible());
        legend->setChecked(true);
        QVERIFY(plot->legend->visible());
    }

    void cspaceTitle_linesFitThePlot() {
        auto* cs = m_w->findChild<QDockWidget*>(QStringLiteral("cspaceDock"));
        QVERIFY(cs);
        m_w->resizeDocks({cs}, {1}, Qt::Horizontal);  // as narrow as it goes: the note line must wrap
        QTRY_VERIFY(cs->width() <= cs->minimumSizeHint().width() + 10);
        auto* plot = cs->findChild<QCustomPlot*>();
        QVERIFY(plot);
        auto* title = qobject_cast<QCPTextElement*>(plot->plotLayout()->element(0, 0));
        QVERIFY(title);
        // The note (status, connectivity) is the status line under the plot, which wraps; the title wraps
        // too.
        auto* status = cs->findChild<QLabel*>(QStringLiteral("cspaceStatus"));
        QVERIFY(status);
        QTRY_VERIFY_WITH_TIMEOUT(status->text().contains(QStringLiteral("reached_goal")), 30000);
        QVERIFY(status->wordWrap());
        QCoreApplication::processEvents();
        plot->replot();  // wraps to the width the plot has now
        const QFontMetrics fm(title->font());
        const int room = plot->axisRect()->outerRect().width();
        const QStringList lines = title->text().split(QLatin1Char('\n'));
        QVERIFY(!lines.isEmpty());
        for (const QString& line : lines)
            QVERIFY2(fm.horizontalAdvance(line) <= room,
                     qPrintable(QStringLiteral("'%1' is %2 px, the plot column %3 px")
                                    .arg(line)
                                    .arg(fm.horizontalAdvance(line))
                                    .arg(room)));
    }

    void cspaceModeChange_keepsTheDockWidth() {
        auto* cs = m_w->findChild<QDockWidget*>(QStringLiteral("cspaceDock"));
        QVERIFY(cs);
        auto* mode = cs->findChild<QComboBox*>();
        QVERIFY(mode);
        const int before = cs->minimumSizeHint().width();
        mode->setCurrentIndex(1);  // joint pair
        QCoreApplication::processEvents();
        QCOMPARE(cs->minimumSizeHint().width(), before);
        mode->setCurrentIndex(0);
        QCoreApplication::processEvents();
        QCOMPARE(cs->minimumSizeHint().width(), before);
    }
};

QTEST_MAIN(TestStudioLayout)
#include "tst_studio_layout.moc"
