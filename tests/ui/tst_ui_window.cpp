// The studio window, headless: plan on open, mouse editing with undo, one newest re-plan per change,
// animation <-> timeline <-> plot cursor, broken files, exports.

#include <qcustomplot.h>

#include <QDialog>
#include <QDockWidget>
#include <QDoubleSpinBox>
#include <QFileDialog>
#include <QLayout>
#include <QLineEdit>
#include <QMenu>
#include <QMessageBox>
#include <QMimeData>
#include <QPointer>
#include <QSignalSpy>
#include <QSlider>
#include <QStatusBar>
#include <QTableWidget>
#include <QTemporaryDir>
#include <QTextBrowser>
#include <QToolBar>
#include <QUndoStack>
#include <QtTest>
#include <random>

#include "../TestUtil.h"
#include "../support/TinyDisk.h"
#include "hppm/geometry/Validity.h"
#include "hppm/io/PathCsv.h"
#include "hppm/io/SafeWrite.h"
#include "hppm/model/Ik.h"
#include "hppm/model/Shape.h"
#include "hppm/ui/Animation.h"
#include "hppm/ui/MainWindow.h"
#include "hppm/ui/ParameterPanel.h"
#include "hppm/ui/PlanController.h"
#include "hppm/ui/PlanExplain.h"
#include "hppm/ui/PlotPanel.h"
#include "hppm/ui/PropertyPanel.h"
#include "hppm/ui/ScenarioDocument.h"
#include "hppm/ui/WorkspaceView.h"

using namespace hppm;
using namespace hppm::ui;

namespace {
QPoint px(const WorkspaceView* v, const Vec2& p) {
    return v->toScreen(p).toPoint();
}

QByteArray readAll(const QString& path) {
    QFile f(path);
    return f.open(QIODevice::ReadOnly) ? f.readAll() : QByteArray("<missing>");
}

// Answers the modal dialogs of File > Save As… and File > Export as a user would: the file dialog gets
// `path`, the unverified-path warning is answered Save, a message box is read and closed. A dialog is
// answered once it has been up for three polls, through a queued call (answered while exec() is still
// showing it, before its event loop runs, it would hide and exec() would wait for ever), and again at every
// poll until it closes.
class ModalDriver : public QObject {
public:
    explicit ModalDriver(QString path) : m_path(std::move(path)) {
        connect(&m_timer, &QTimer::timeout, this, &ModalDriver::poll);
        m_timer.start(10);
    }
    int fileDialogs = 0;
    QString boxTitle, boxText;

private:
    void poll() {
        QWidget* m = QApplication::activeModalWidget();
        m_seen = m != nullptr && m == m_last && m->isVisible() ? m_seen + 1 : 0;
        m_last = m;
        const bool first = m_seen == 3;
        if (m_seen < 3) return;  // and again every poll until it closes (a file dialog may not take it yet)
        if (auto* fd = qobject_cast<QFileDialog*>(m)) {
            fileDialogs += first ? 1 : 0;
            fd->setOption(QFileDialog::DontConfirmOverwrite);
            QTimer::singleShot(0, fd, [fd, path = m_path] {
                // As a user types it: the folder, then the name in the name field (selectFile() of a file in
                // another folder may leave only the folder selected while that folder loads).
                const QFileInfo target(path);
                if (fd->directory().absolutePath() != target.absolutePath())
                    fd->setDirectory(target.absolutePath());
                if (auto* name = fd->findChild<QLineEdit*>(QStringLiteral("fileNameEdit")))
                    name->setText(target.fileName());
                static_cast<QDialog*>(fd)->accept();  // QFileDialog::accept, through the public slot
            });
        } else if (auto* box = qobject_cast<QMessageBox*>(m)) {
            if (QAbstractButton* go = box->button(QMessageBox::Save)) {  // "Export an unverified path?"
                QMetaObject::invokeMethod(go, "click", Qt::QueuedConnection);
                return;
            }
            boxTitle = box->windowTitle();
            boxText = box->text();
            QMetaObject::invokeMethod(box, "done", Qt::QueuedConnection, Q_ARG(int, QMessageBox::Ok));
        }
    }
    QString m_path;
    QTimer m_timer;
    QPointer<QWidget> m_last;
    int m_seen = 0;
};

QAction* actionNamed(QWidget* w, const QString& text) {
    for (QAction* a : w->findChildren<QAction*>()) {
        if (a->text() == text) return a;
    }
    return nullptr;
}

// The status bar's result label says "Saved …" / "Exported …" after a save or an export.
bool statusClaims(MainWindow& w, const QString& word) {
    for (const QLabel* l : w.statusBar()->findChildren<QLabel*>()) {
        if (l->text().startsWith(word)) return true;
    }
    return false;
}
}  // namespace

class TestUiWindow : public QObject {
    Q_OBJECT
    std::unique_ptr<MainWindow> m_w;

    // A window on `name` whose first plan has been drawn.
    void openAndPlan(const char* name) {
        m_w = std::make_unique<MainWindow>(nullptr, false);
        m_w->setConfirmDiscard(false);
        QSignalSpy shown(m_w.get(), &MainWindow::planShown);
        if (QString::fromLatin1(name) != QLatin1String("case1"))
            QCOMPARE(m_w->openFile(QString::fromLatin1(name)), QString());
        m_w->show();
        QVERIFY(QTest::qWaitForWindowExposed(m_w.get()));
        QTRY_VERIFY_WITH_TIMEOUT(shown.count() >= 1, 30000);
        m_w->planController()->waitForIdle();
        QCoreApplication::processEvents();
    }

private slots:
    void cleanup() { m_w.reset(); }

    // Plan > Paper mode: the studio plans with the default (adaptive) radius, and in the paper's fixed-radius
    // mode when the action is checked (Case 1: 146 spheres), without editing the scenario.
    void paperModeAction_plansAtTheFixedRadius_withoutEditingTheScenario() {
        openAndPlan("case1");
        QAction* paper = m_w->paperModeAction();
        QVERIFY(paper && paper->isCheckable() && !paper->isChecked());
        QVERIFY(m_w->findChild<QMenu*>(QStringLiteral("planMenu"))->actions().contains(paper));
        QVERIFY2(m_w->lastResult().ok() && m_w->lastResult().totals.steps < 146,
                 qPrintable(QString::number(m_w->lastResult().totals.steps)));
        const int undo = m_w->document()->undoStack()->count();
        paper->setChecked(true);
        QTRY_VERIFY_WITH_TIMEOUT(m_w->shownRequest() == m_w->planController()->latestRequest() &&
                                     m_w->lastResult().totals.steps == 146,
                                 30000);
        QVERIFY(m_w->lastResult().ok());
        QCOMPARE(m_w->document()->undoStack()->count(), undo);
        QVERIFY(m_w->document()->scenario().planner.adaptiveRadius);
        paper->setChecked(false);
        QTRY_VERIFY_WITH_TIMEOUT(m_w->shownRequest() == m_w->planController()->latestRequest() &&
                                     m_w->lastResult().totals.steps < 146,
                                 30000);
    }

    void minimumSize_fitsALaptop_inEveryDockState() {
        openAndPlan("case2");
        const QList<QDockWidget*> docks = m_w->findChildren<QDockWidget*>();
        QVERIFY(docks.size() >= 3);
        auto check = [this](const QString& state) {
            QCoreApplication::processEvents();
            m_w->layout()->activate();
            const QSize m = m_w->minimumSizeHint().expandedTo(m_w->minimumSize());
            QVERIFY2(
                m.width() <= 1280 && m.height() <= 720,
                qPrintable(QStringLiteral("%1: minimum %2x%3").arg(state).arg(m.width()).arg(m.height())));
        };
        for (QDockWidget* d : docks) QVERIFY(!d->isFloating());
        check(QStringLiteral("all docks"));
        for (QDockWidget* hidden : docks) {
            for (QDockWidget* d : docks) d->setVisible(d != hidden);
            check(hidden->objectName() + QStringLiteral(" hidden"));
        }
    }

    void savedGeometry_isUsedOnlyWhenItFits() {
        const QRect laptop(0, 0, 1366, 740);
        QVERIFY(MainWindow::geometryFits(QRect(20, 30, 1200, 680), laptop));
        QVERIFY(!MainWindow::geometryFits(QRect(0, 30, 1400, 1200), laptop));   // saved on a larger screen
        QVERIFY(!MainWindow::geometryFits(QRect(1500, 30, 800, 600), laptop));  // on a monitor now gone
        const QRect d = MainWindow::defaultGeometry(laptop);
        QVERIFY(laptop.contains(d));
        QVERIFY(MainWindow::geometryFits(d, laptop));
        QCOMPARE(d.width(), 1366 * 9 / 10);
    }

    void undoToolbarButton_keepsAShortTextAndExplainsInItsTooltip() {
        openAndPlan("case1");
        auto* undo = m_w->findChild<QAction*>(QStringLiteral("toolbarUndo"));
        QVERIFY(undo);
        QVERIFY(!undo->isEnabled());
        auto* tb = m_w->findChild<QToolBar*>(QStringLiteral("mainToolBar"));
        QVERIFY(tb && tb->widgetForAction(undo));
        const int width = tb->widgetForAction(undo)->sizeHint().width();
        m_w->document()->setRepulsion(0, m_w->document()->scenario().obstacles[0].repulsion * 1.1);
        QVERIFY(undo->isEnabled());
        QCOMPARE(undo->text(), QStringLiteral("Undo"));
        QCOMPARE(tb->widgetForAction(undo)->sizeHint().width(), width);  // the toolbar does not shift
        QCOMPARE(undo->toolTip(),
                 QStringLiteral("Undo Repulsion of %1")
                     .arg(QString::fromStdString(m_w->document()->scenario().obstacles[0].name)));
        undo->trigger();
        QVERIFY(!undo->isEnabled());
    }

    void opensCase1_plansAndShowsEverything() {
        openAndPlan("case1");
        QVERIFY(m_w->workspace()->hasResult());
        const PlanResult& r = m_w->workspace()->result();
        QCOMPARE(r.status, Status::ReachedGoal);
        QCOMPARE(m_w->plotPanel()->graphCount(0), 3);  // one curve per joint
        QCOMPARE(m_w->plotPanel()->graphCount(1), 3);
        QCOMPARE(m_w->plotPanel()->graphCount(2), 1);
        QCOMPARE(m_w->timeline()->maximum(), static_cast<int>(r.path.size()) - 1);
        QVERIFY(m_w->resultSummary().contains(QStringLiteral("ReachedGoal")) ||
                m_w->resultSummary().contains(QString::fromLatin1(statusName(Status::ReachedGoal))));
        QVERIFY(m_w->windowTitle().contains(QStringLiteral("case1")));
    }

    void addCircle_byMouseDrag_isOneUndoableStep() {
        openAndPlan("case1");
        WorkspaceView* v = m_w->workspace();
        ScenarioDocument* doc = m_w->document();
        const Scenario before = doc->scenario();
        v->setTool(WorkspaceView::Tool::AddCircle);
        const Vec2 c(-1.5, 1.0), edge(-1.0, 1.0);
        QTest::mousePress(v, Qt::LeftButton, {}, px(v, c));
        QTest::mouseMove(v, px(v, Vec2(-1.2, 1.0)));
        QTest::mouseMove(v, px(v, edge));
        QTest::mouseRelease(v, Qt::LeftButton, {}, px(v, edge));
        QCOMPARE(doc->scenario().obstacles.size(), before.obstacles.size() + 1);
        const Obstacle& o = doc->scenario().obstacles.back();
        QCOMPARE(o.shape, Shape::Circle);
        QVERIFY(std::abs(o.center.x() - c.x()) < 2.0 / v->viewScale());
        QVERIFY(std::abs(o.radius - 0.5) < 3.0 / v->viewScale());
        QCOMPARE(o.name, std::string("C3"));
        QCOMPARE(v->selectedObstacle(), 2);
        QCOMPARE(v->tool(), WorkspaceView::Tool::Select);
        QCOMPARE(doc->undoStack()->count(), 1);
        doc->undoStack()->undo();
        QVERIFY(io::identical(doc->scenario(), before));
    }

    void moveObstacle_byMouseDrag_mergesIntoOneStep() {
        openAndPlan("case1");
        WorkspaceView* v = m_w->workspace();
        ScenarioDocument* doc = m_w->document();
        const Scenario before = doc->scenario();
        const Vec2 c = before.obstacles[0].center;  // C1
        QTest::mousePress(v, Qt::LeftButton, {}, px(v, c));
        QCOMPARE(v->selectedObstacle(), 0);
        for (int i = 1; i <= 5; ++i) QTest::mouseMove(v, px(v, c + Vec2(0.1 * i, 0.05 * i)));
        QTest::mouseRelease(v, Qt::LeftButton, {}, px(v, c + Vec2(0.5, 0.25)));
        const Vec2 moved = doc->scenario().obstacles[0].center;
        QVERIFY((moved - (c + Vec2(0.5, 0.25))).norm() < 3.0 / v->viewScale());
        QCOMPARE(doc->undoStack()->count(), 1);  // five mouse moves, one drag, one step
        QCOMPARE(doc->scenario().obstacles[1].center, before.obstacles[1].center);
        doc->undoStack()->undo();
        QVERIFY(io::identical(doc->scenario(), before));
        doc->undoStack()->redo();
        QCOMPARE(doc->scenario().obstacles[0].center, moved);
    }

    void resizeHandle_changesRadius() {
        openAndPlan("case1");
        WorkspaceView* v = m_w->workspace();
        ScenarioDocument* doc = m_w->document();
        const Obstacle o = doc->scenario().obstacles[1];  // C2
        v->setSelectedObstacle(1);
        const Vec2 h = o.center + Vec2(o.radius, 0);
        QTest::mousePress(v, Qt::LeftButton, {}, px(v, h));
        QTest::mouseMove(v, px(v, o.center + Vec2(0.8, 0)));
        QTest::mouseRelease(v, Qt::LeftButton, {}, px(v, o.center + Vec2(0.8, 0)));
        QVERIFY(std::abs(doc->scenario().obstacles[1].radius - 0.8) < 3.0 / v->viewScale());
        QCOMPARE(doc->scenario().obstacles[1].center, o.center);
        QCOMPARE(doc->undoStack()->count(), 1);
    }

    // Add wall: a drag from one end to the other adds a wall; its end's handle moves that end only; the
    // property table's thickness widens it without moving its ends. Each is one undo step.
    void wallTool_drawsAWall_itsEndHandleAndThicknessEditIt() {
        openAndPlan("case1");
        WorkspaceView* v = m_w->workspace();
        ScenarioDocument* doc = m_w->document();
        const Scenario before = doc->scenario();
        QAction* tool = actionNamed(m_w.get(), QStringLiteral("Add wall"));
        QVERIFY(tool);
        tool->trigger();
        QCOMPARE(v->tool(), WorkspaceView::Tool::AddWall);
        const Vec2 a(-2.0, 1.5), b(-1.0, 2.0);
        QTest::mousePress(v, Qt::LeftButton, {}, px(v, a));
        QTest::mouseMove(v, px(v, 0.5 * (a + b)));
        QTest::mouseMove(v, px(v, b));
        QTest::mouseRelease(v, Qt::LeftButton, {}, px(v, b));
        QCOMPARE(doc->scenario().obstacles.size(), before.obstacles.size() + 1);
        const auto idx = before.obstacles.size();
        const Obstacle w = doc->scenario().obstacles[idx];
        QCOMPARE(w.shape, Shape::Wall);
        QCOMPARE(w.name, std::string("W1"));
        QCOMPARE(w.vertices.size(), size_t{2});
        QVERIFY((w.vertices[0] - a).norm() < 2.0 / v->viewScale());
        QVERIFY((w.vertices[1] - b).norm() < 2.0 / v->viewScale());
        QCOMPARE(v->selectedObstacle(), static_cast<int>(idx));
        QCOMPARE(v->tool(), WorkspaceView::Tool::Select);
        // The second end's handle: that end follows the mouse, the first stays.
        const Vec2 b2(-0.8, 2.6);
        QTest::mousePress(v, Qt::LeftButton, {}, px(v, w.vertices[1]));
        QTest::mouseMove(v, px(v, 0.5 * (w.vertices[1] + b2)));
        QTest::mouseMove(v, px(v, b2));
        QTest::mouseRelease(v, Qt::LeftButton, {}, px(v, b2));
        const Obstacle moved = doc->scenario().obstacles[idx];
        QCOMPARE(moved.vertices[0], w.vertices[0]);
        QVERIFY2(
            (moved.vertices[1] - b2).norm() < 2.0 / v->viewScale(),
            qPrintable(
                QStringLiteral("end at (%1, %2)").arg(moved.vertices[1].x()).arg(moved.vertices[1].y())));
        // The property table shows the wall's fields; its thickness box sets the width, the ends stay.
        PropertyPanel* props = m_w->propertyPanel();
        QCOMPARE(props->obstacle(), static_cast<int>(idx));
        auto* thickness = props->findChild<QDoubleSpinBox*>(QStringLiteral("wallThickness"));
        auto* length = props->findChild<QDoubleSpinBox*>(QStringLiteral("wallLength"));
        QVERIFY(thickness && length);
        QVERIFY(thickness->isVisibleTo(props));
        QVERIFY(std::abs(length->value() - (moved.vertices[1] - moved.vertices[0]).norm()) < 1e-9);
        thickness->setValue(0.12);
        QCOMPARE(doc->scenario().obstacles[idx].thickness, 0.12);
        QCOMPARE(doc->scenario().obstacles[idx].vertices, moved.vertices);
        QCOMPARE(doc->undoStack()->count(), 3);  // add, drag, thickness
        while (doc->undoStack()->canUndo()) doc->undoStack()->undo();
        QVERIFY(io::identical(doc->scenario(), before));
    }

    // Add polygon: each click adds a corner, the polygon is their convex hull (a click inside is dropped),
    // Enter closes it. A corner dragged inwards far enough to make it non-convex stops at the last convex
    // shape; dragged outwards it follows. Escape drops a polygon being drawn.
    void polygonTool_clicksCorners_enterCloses_cornerDragsStayConvex() {
        openAndPlan("case1");
        WorkspaceView* v = m_w->workspace();
        ScenarioDocument* doc = m_w->document();
        const Scenario before = doc->scenario();
        QAction* tool = actionNamed(m_w.get(), QStringLiteral("Add polygon"));
        QVERIFY(tool);
        tool->trigger();
        const std::vector<Vec2> clicks{Vec2(-2.6, -1.6), Vec2(-1.6, -1.7), Vec2(-2.1, -1.2), Vec2(-1.5, -0.7),
                                       Vec2(-2.5, -0.6)};  // the third is inside the others' hull
        for (const Vec2& c : clicks) QTest::mouseClick(v, Qt::LeftButton, {}, px(v, c));
        QCOMPARE(v->polygonCorners().size(), clicks.size());
        QCOMPARE(doc->scenario().obstacles.size(), before.obstacles.size());  // nothing added yet
        QTest::keyClick(v, Qt::Key_Return);
        QCOMPARE(doc->scenario().obstacles.size(), before.obstacles.size() + 1);
        const auto idx = before.obstacles.size();
        const Obstacle poly = doc->scenario().obstacles[idx];
        QCOMPARE(poly.shape, Shape::Polygon);
        QCOMPARE(poly.name, std::string("P1"));
        QCOMPARE(poly.vertices.size(), size_t{4});
        QVERIFY(!checkShape(poly, "polygon"));
        QCOMPARE(v->selectedObstacle(), static_cast<int>(idx));
        QCOMPARE(v->tool(), WorkspaceView::Tool::Select);
        QVERIFY(v->polygonCorners().empty());
        // A corner dragged across the opposite edge: every step on the way that keeps it convex is taken,
        // the rest refused, so it ends convex and short of the drop.
        const Vec2 corner = poly.vertices[0], far = anchor(poly) + 1.5 * (anchor(poly) - corner);
        QTest::mousePress(v, Qt::LeftButton, {}, px(v, corner));
        for (int k = 1; k <= 10; ++k) QTest::mouseMove(v, px(v, corner + 0.1 * k * (far - corner)));
        QTest::mouseRelease(v, Qt::LeftButton, {}, px(v, far));
        const Obstacle dragged = doc->scenario().obstacles[idx];
        QVERIFY(!checkShape(dragged, "polygon"));
        QVERIFY((dragged.vertices[0] - corner).norm() > 1e-3);  // it moved...
        QVERIFY((dragged.vertices[0] - far).norm() > 0.1);      // ...but not across
        // Outwards it follows the mouse.
        const Vec2 out = dragged.vertices[0] + 0.4 * (dragged.vertices[0] - anchor(dragged)).normalized();
        QTest::mousePress(v, Qt::LeftButton, {}, px(v, dragged.vertices[0]));
        QTest::mouseMove(v, px(v, out));
        QTest::mouseRelease(v, Qt::LeftButton, {}, px(v, out));
        QVERIFY((doc->scenario().obstacles[idx].vertices[0] - out).norm() < 2.0 / v->viewScale());
        QCOMPARE(doc->undoStack()->count(), 3);  // add, the refused-then-convex drag, the outward drag
        // Escape drops a polygon being drawn.
        tool->trigger();
        QTest::mouseClick(v, Qt::LeftButton, {}, px(v, Vec2(-2.5, 1.0)));
        QTest::mouseClick(v, Qt::LeftButton, {}, px(v, Vec2(-2.0, 1.2)));
        QCOMPARE(v->polygonCorners().size(), size_t{2});
        QTest::keyClick(v, Qt::Key_Escape);
        QVERIFY(v->polygonCorners().empty());
        QCOMPARE(v->tool(), WorkspaceView::Tool::Select);
        QCOMPARE(doc->scenario().obstacles.size(), before.obstacles.size() + 1);
    }

    // A superellipse's round handle turns it about its centre; the property table's angle shows the turn
    // in degrees and sets it.
    void superellipse_roundHandleTurnsIt_angleFieldSetsIt() {
        openAndPlan("case1");
        WorkspaceView* v = m_w->workspace();
        ScenarioDocument* doc = m_w->document();
        Obstacle box;
        box.shape = Shape::Superellipse;
        box.center = Vec2(-2.0, -1.2);
        box.semiAxes = Vec2(0.5, 0.2);
        box.exponent = 16;
        QVERIFY(doc->addObstacle(box));
        const int idx = static_cast<int>(doc->scenario().obstacles.size()) - 1;
        v->setSelectedObstacle(idx);
        const Obstacle o = doc->scenario().obstacles[static_cast<size_t>(idx)];
        const std::vector<Handle> hs = handles(o);
        const auto turn =
            std::find_if(hs.begin(), hs.end(), [](const Handle& h) { return h.kind == HandleKind::Rotate; });
        QVERIFY(turn != hs.end());
        const double deg = 30;
        const double c = std::cos(deg * M_PI / 180), s = std::sin(deg * M_PI / 180);
        const Vec2 r = turn->at - o.center;
        const Vec2 to = o.center + Vec2(c * r.x() - s * r.y(), s * r.x() + c * r.y());
        QTest::mousePress(v, Qt::LeftButton, {}, px(v, turn->at));
        QTest::mouseMove(v, px(v, 0.5 * (turn->at + to)));
        QTest::mouseMove(v, px(v, to));
        QTest::mouseRelease(v, Qt::LeftButton, {}, px(v, to));
        const Obstacle turned = doc->scenario().obstacles[static_cast<size_t>(idx)];
        // One pixel at the handle's distance from the centre is 1 / (|r| * scale) radians.
        const double tol = 2.0 / (r.norm() * v->viewScale());
        QVERIFY2(std::abs(turned.angle - deg * M_PI / 180) < tol, qPrintable(QString::number(turned.angle)));
        QCOMPARE(turned.center, o.center);
        QCOMPARE(turned.semiAxes, o.semiAxes);
        auto* angle = m_w->propertyPanel()->findChild<QDoubleSpinBox*>(QStringLiteral("obstacleAngle"));
        QVERIFY(angle && angle->isVisibleTo(m_w->propertyPanel()));
        QVERIFY(std::abs(angle->value() - turned.angle * 180 / M_PI) < 1e-9);
        angle->setValue(-45);
        QVERIFY(std::abs(doc->scenario().obstacles[static_cast<size_t>(idx)].angle + M_PI / 4) < 1e-12);
    }

    void deleteKey_removesSelectedObstacle_undoRestores() {
        openAndPlan("case1");
        WorkspaceView* v = m_w->workspace();
        ScenarioDocument* doc = m_w->document();
        const Scenario before = doc->scenario();
        QTest::mouseClick(v, Qt::LeftButton, {}, px(v, before.obstacles[1].center));
        QCOMPARE(v->selectedObstacle(), 1);
        QTest::keyClick(v, Qt::Key_Delete);
        QCOMPARE(doc->scenario().obstacles.size(), size_t{1});
        QCOMPARE(doc->scenario().obstacles[0].name, std::string("C1"));
        doc->undoStack()->undo();
        QVERIFY(io::identical(doc->scenario(), before));
    }

    void dragGoalJoint_movesChainByIk() {
        openAndPlan("case1");
        WorkspaceView* v = m_w->workspace();
        ScenarioDocument* doc = m_w->document();
        const Scenario before = doc->scenario();
        const Vec2 tip = linkTips(before.arm, before.goal)[2];
        const Vec2 target = tip + Vec2(-0.3, -0.2);
        QTest::mousePress(v, Qt::LeftButton, {}, px(v, tip));
        QTest::mouseMove(v, px(v, tip + Vec2(-0.15, -0.1)));
        QTest::mouseMove(v, px(v, target));
        QTest::mouseRelease(v, Qt::LeftButton, {}, px(v, target));
        const Scenario& s = doc->scenario();
        QVERIFY((linkTips(s.arm, s.goal)[2] - target).norm() < 3.0 / v->viewScale());
        QVERIFY(s.start == before.start);
        QCOMPARE(doc->undoStack()->count(), 1);
    }

    void repulsionChange_triggersOneNewestReplan_andViewShowsIt() {
        openAndPlan("case2");
        ParameterPanel* pp = m_w->parameterPanel();
        // Every change cancels the running plan, and a superseded result is dropped: one result drawn.
        QSignalSpy shown(m_w.get(), &MainWindow::planShown);
        QSlider* slider = pp->repulsionSlider(2);  // E2
        QVERIFY(slider);
        const int s0 = slider->value();
        for (int i = 1; i <= 3; ++i) slider->setValue(s0 - i);
        const double p = m_w->document()->scenario().obstacles[2].repulsion;
        QCOMPARE(p, sliderToRepulsion(s0 - 3));
        QTRY_VERIFY_WITH_TIMEOUT(shown.count() >= 1, 30000);
        m_w->planController()->waitForIdle();
        QTest::qWait(20);
        QCOMPARE(shown.count(), 1);
        QCOMPARE(shown.at(0).at(0).value<quint64>(), m_w->planController()->latestRequest());
        const PlanResult direct = plan(m_w->document()->scenario());
        const PlanResult& drawn = m_w->workspace()->result();
        QCOMPARE(drawn.status, direct.status);
        QCOMPARE(drawn.path.size(), direct.path.size());
        QVERIFY(drawn.path.back() == direct.path.back());
        QCOMPARE(m_w->document()->undoStack()->count(), 3);  // three single (keyboard-like) steps
    }

    void frame_timeline_plotCursor_stayInSync() {
        openAndPlan("case1");
        Animation* a = m_w->animation();
        PlotPanel* plots = m_w->plotPanel();
        a->setFrame(10);
        QCOMPARE(m_w->workspace()->frame(), 10);
        QCOMPARE(m_w->timeline()->value(), 10);
        QCOMPARE(plots->cursorFrame(), 10);
        m_w->timeline()->setValue(40);
        QCOMPARE(a->frame(), 40);
        QCOMPARE(m_w->workspace()->frame(), 40);
        QCOMPARE(plots->cursorFrame(), 40);
        QCustomPlot* plot = plots->plot(0);
        plot->replot();
        const int x = static_cast<int>(plot->xAxis->coordToPixel(100));
        const int y = static_cast<int>(plot->yAxis->coordToPixel(plot->yAxis->range().center()));
        QTest::mouseClick(plot, Qt::LeftButton, {}, QPoint(x, y));
        QVERIFY(std::abs(a->frame() - 100) <= 1);
        QCOMPARE(m_w->timeline()->value(), a->frame());
        QCOMPARE(m_w->workspace()->frame(), a->frame());
        a->stepForward();
        QCOMPARE(plots->cursorFrame(), a->frame());
    }

    void brokenFile_keepsOpenScenario() {
        openAndPlan("case1");
        QVERIFY(m_w->document()->moveObstacle(0, Vec2(2.5, 2.4)));
        const Scenario before = m_w->document()->scenario();
        QTemporaryDir dir;
        const QString path = dir.filePath(QStringLiteral("broken.json"));
        QFile f(path);
        QVERIFY(f.open(QIODevice::WriteOnly));
        f.write(R"({"format":"hppm-scenario","version":1,"name":"x","arm":{"base":[0,0],"links":[]}})");
        f.close();
        const QString err = m_w->openFile(path);
        QVERIFY(!err.isEmpty());
        QVERIFY(io::identical(m_w->document()->scenario(), before));
        QVERIFY(m_w->document()->isModified());
        QVERIFY(m_w->windowTitle().contains(QStringLiteral("case1")));
    }

    void failedPlan_keepsLastVerifiedPath_drawsItAsGhost_andExportWarns() {
        openAndPlan("case2");
        const PlanResult good = m_w->workspace()->result();
        QVERIFY(good.ok());
        QVERIFY(m_w->exportWarning().isEmpty());
        QVERIFY(!m_w->autoTuneButton()->isVisibleTo(m_w.get()));
        // C1's repulsion +0.0002 (instead of -0.0002): the curve returns below lambda = 0.
        QSignalSpy shown(m_w.get(), &MainWindow::planShown);
        QVERIFY(m_w->document()->setRepulsion(0, 0.0002));
        QTRY_VERIFY_WITH_TIMEOUT(
            shown.count() >= 1 && m_w->shownRequest() == m_w->planController()->latestRequest(), 30000);
        QCOMPARE(m_w->lastResult().status, Status::ReturnedBelowZero);

        // The view still holds the verified path (faded) and plays it; the attempt is drawn beside it.
        WorkspaceView* v = m_w->workspace();
        QVERIFY(v->hasResult());
        QVERIFY(v->result().ok());
        QCOMPARE(v->result().path.size(), good.path.size());
        QVERIFY(v->resultStale());
        QVERIFY(v->hasFailedAttempt());
        QVERIFY(m_w->lastVerified() && m_w->lastVerified()->ok());
        QCOMPARE(m_w->timeline()->maximum(), static_cast<int>(good.path.size()) - 1);
        QVERIFY(m_w->plotPanel()->showsStale());
        QVERIFY(m_w->plotPanel()->showsFailed());
        // Drawn: pixels of the ghost's trace colour (120,150,200 at alpha 150 over white) and of the failed
        // attempt's (200,60,0 at alpha 200) are on screen.
        QImage img(v->size(), QImage::Format_RGB32);
        {
            QPainter p(&img);
            v->paintScene(p, v->size());
        }
        auto count = [&img](auto match) {
            int n = 0;
            for (int y = 0; y < img.height(); ++y) {
                for (int x = 0; x < img.width(); ++x) n += match(img.pixelColor(x, y)) ? 1 : 0;
            }
            return n;
        };
        const int ghost = count([](const QColor& q) {
            return std::abs(q.red() - 176) + std::abs(q.green() - 193) + std::abs(q.blue() - 223) < 24;
        });
        // Orange-red, thin and antialiased: neither the start pose's red nor the gripper's brown.
        const int attempt = count([](const QColor& q) {
            return q.red() > 180 && q.green() > 60 && q.green() < 170 && q.blue() < 130 &&
                   q.red() - q.blue() > 90;
        });
        QVERIFY2(ghost > 100, qPrintable(QStringLiteral("ghost pixels: %1").arg(ghost)));
        QVERIFY2(attempt > 30, qPrintable(QStringLiteral("failed-attempt pixels: %1").arg(attempt)));

        // Plain words with a next step naming the obstacle nearest the failure; Auto-tune offered.
        const QString summary = m_w->resultSummary();
        QVERIFY2(summary.contains(QStringLiteral("came back below λ = 0")), qPrintable(summary));
        QVERIFY2(summary.contains(QStringLiteral("Try Auto-tune, or change P of ")), qPrintable(summary));
        // No Auto-tune action in the bare window: the button needs one.
        auto* tune = new QAction(QStringLiteral("Auto-tune"), m_w.get());
        QSignalSpy triggered(tune, &QAction::triggered);
        m_w->setAutoTuneAction(tune);
        QVERIFY(m_w->autoTuneButton()->isVisibleTo(m_w.get()));
        m_w->autoTuneButton()->click();
        QCOMPARE(triggered.count(), 1);

        // Export: the verified path is written, with a warning that it predates the change.
        QVERIFY(!m_w->exportWarning().isEmpty());
        QTemporaryDir dir;
        const QString csv = dir.filePath(QStringLiteral("kept.csv"));
        QCOMPARE(m_w->exportPathCsv(csv), QString());
        const io::PathLoad back = io::loadPathCsv(csv);
        QVERIFY2(back.ok(), back.error.c_str());
        QCOMPARE(back.table.rows.size(), good.path.size());

        // Undo: the scene plans again and the path is current (not faded), no failed attempt.
        m_w->document()->undoStack()->undo();
        QTRY_VERIFY_WITH_TIMEOUT(
            m_w->lastResult().ok() && m_w->shownRequest() == m_w->planController()->latestRequest(), 30000);
        QVERIFY(!v->resultStale());
        QVERIFY(!v->hasFailedAttempt());
        QVERIFY(m_w->exportWarning().isEmpty());
    }

    void failedFirstPlan_hasNothingToPlay_andExportOfTheAttemptWarns() {
        openAndPlan("case2");
        QSignalSpy shown(m_w.get(), &MainWindow::planShown);
        Scenario s = m_w->document()->scenario();
        s.obstacles[0].repulsion = 0.0002;
        m_w->document()->reset(s, QString());  // as File > Open of a scene that fails
        QTRY_VERIFY_WITH_TIMEOUT(
            shown.count() >= 1 && m_w->shownRequest() == m_w->planController()->latestRequest(), 30000);
        QVERIFY(!m_w->lastResult().ok());
        QVERIFY(m_w->workspace()->hasFailedAttempt());
        QCOMPARE(m_w->timeline()->maximum(), 0);
        QVERIFY(m_w->exportWarning().contains(QStringLiteral("failed attempt")));
    }

    void everyStatus_hasAPlainSentence() {
        ScenarioDocument doc;
        QCOMPARE(doc.load(QStringLiteral("case2")), QString());
        const Scenario s = doc.scenario();
        QSet<QString> seen;
        for (Status st : {Status::ReachedGoal, Status::OtherRoot, Status::ReturnedBelowZero, Status::Diverged,
                          Status::CorrectorFailed, Status::MaxSteps, Status::Cancelled, Status::Unsafe,
                          Status::InvalidInput}) {
            PlanResult r;
            r.status = st;
            r.reason = "technical reason";
            r.path = {s.start, s.goal};
            r.lambda = {0.0, 0.5};
            const PlanExplanation e = explainPlan(s, r);
            QVERIFY2(!e.what.isEmpty(), statusName(st));
            QVERIFY2(!e.what.contains(QLatin1String(statusName(st))), statusName(st));  // no jargon
            seen.insert(e.what);
            const bool failure =
                st != Status::ReachedGoal && st != Status::Cancelled && st != Status::InvalidInput;
            QCOMPARE(e.offerAutoTune, failure);
        }
        QCOMPARE(seen.size(), 9);  // one sentence per status
        // Unsafe names the obstacle the verifier found.
        PlanResult r;
        r.status = Status::Unsafe;
        r.verify.firstCollision = ClearanceAt{-0.01, 0, 12, 0.5, 2, 1};
        const PlanExplanation e = explainPlan(s, r);
        QCOMPARE(e.obstacle, 1);
        QVERIFY2(e.what.contains(QString::fromStdString(s.obstacles[1].name)), qPrintable(e.what));
        QVERIFY2(e.what.contains(QString::fromStdString(s.arm.link(2).name)), qPrintable(e.what));
    }

    // The obstacle an explanation names is the one collision rule's nearest: the least certified distance
    // minus the safety margin (Validity::clearance: these scenes have no joint limits), on poses near the
    // obstacles of scenes with and without a margin.
    void nearestObstacle_isTheCollisionRulesNearest() {
        for (const char* name : {"case2", "case3-tuned", "crs-two-goals"}) {
            for (const double margin : {0.0, 0.15}) {
                Scenario s = test::builtin(name);
                s.planner.safetyMargin = margin;
                const Validity checker = Validity::forScenario(s);
                std::mt19937 rng(5);
                std::normal_distribution<double> nudge(0, 0.4);
                int differentFromFirst = 0;
                for (int k = 0; k < 300; ++k) {
                    Vec w = (k % 2 ? s.goal : s.start);
                    for (int i = 0; i < w.size(); ++i) w[i] += nudge(rng);
                    const int want = checker.clearance(w).obstacle;
                    QCOMPARE(nearestObstacle(s, w), want);
                    differentFromFirst += want != 0;
                }
                QVERIFY(differentFromFirst > 0);  // more than one obstacle is named
            }
        }
        Scenario none = test::builtin("two-link");
        none.obstacles.clear();
        QCOMPARE(nearestObstacle(none, none.start), -1);
    }

    void newScenario_clearsTheObstacleProperties() {
        openAndPlan("case2");
        m_w->workspace()->setSelectedObstacle(0);
        auto* name = m_w->propertyPanel()->findChild<QLineEdit*>(QStringLiteral("obstacleName"));
        QVERIFY(name);
        QCOMPARE(name->text(), QString::fromStdString(m_w->document()->scenario().obstacles[0].name));
        QAction* newAction = nullptr;
        for (QAction* a : m_w->findChildren<QAction*>()) {
            if (a->shortcut() == QKeySequence(QKeySequence::New)) newAction = a;
        }
        QVERIFY(newAction);
        QSignalSpy shown(m_w.get(), &MainWindow::planShown);
        newAction->trigger();
        const Scenario& fresh = m_w->document()->scenario();
        QVERIFY(fresh.obstacles.empty());
        QCOMPARE(m_w->propertyPanel()->obstacle(), -1);
        QVERIFY(name->text().isEmpty());
        for (QDoubleSpinBox* b : m_w->propertyPanel()->findChildren<QDoubleSpinBox*>())
            QVERIFY2(b->text().isEmpty(), qPrintable(b->text()));
        // Nothing of case2 is kept: every result the window holds or draws is a plan of the new scenario (its
        // rows start at its start pose), before its first plan arrives and after.
        auto ofFresh = [&](const PlanResult& r) {
            return !r.path.empty() && r.path.front().size() == fresh.dof() && r.path.front() == fresh.start;
        };
        QVERIFY(!m_w->workspace()->hasResult() || ofFresh(m_w->workspace()->result()));
        QVERIFY(!m_w->lastVerified() || ofFresh(*m_w->lastVerified()));
        QTRY_VERIFY_WITH_TIMEOUT(shown.count() >= 1, 30000);
        m_w->planController()->waitForIdle();
        QCoreApplication::processEvents();
        QVERIFY2(m_w->lastResult().ok() && ofFresh(m_w->lastResult()), m_w->lastResult().reason.c_str());
        QVERIFY(m_w->workspace()->hasResult() && ofFresh(m_w->workspace()->result()));
    }

    void helpMenu_andSaveAsShortcut() {
        openAndPlan("case1");
        bool saveAs = false;
        for (QAction* a : m_w->findChildren<QAction*>())
            saveAs = saveAs || a->shortcut() == QKeySequence(Qt::CTRL | Qt::SHIFT | Qt::Key_S);
        QVERIFY(saveAs);
        auto* help = m_w->findChild<QMenu*>(QStringLiteral("helpMenu"));
        QVERIFY(help);
        QStringList items;
        for (QAction* a : help->actions()) items << a->text();
        QVERIFY2(items.join(QLatin1Char(',')).contains(QStringLiteral("Keyboard shortcuts")),
                 qPrintable(items.join(',')));
        QVERIFY(items.join(QLatin1Char(',')).contains(QStringLiteral("About HPPM Studio")));
    }

    void workspaceLegend_dragsToACorner_andHides() {
        openAndPlan("case1");
        WorkspaceView* v = m_w->workspace();
        QCOMPARE(v->legendCorner(), Qt::TopRightCorner);
        const Scenario before = m_w->document()->scenario();
        const QPoint grab = v->legendRect(v->size()).center().toPoint();
        const QPoint drop(40, v->height() - 60);
        QTest::mousePress(v, Qt::LeftButton, {}, grab);
        QTest::mouseMove(v, drop);
        QTest::mouseRelease(v, Qt::LeftButton, {}, drop);
        QCOMPARE(v->legendCorner(), Qt::BottomLeftCorner);
        QVERIFY(v->legendRect(v->size()).contains(QPointF(drop.x() + 20, drop.y())));
        QVERIFY(io::identical(m_w->document()->scenario(), before));  // moving the legend edits nothing
        auto* toggle = m_w->findChild<QAction*>(QStringLiteral("legendAction"));
        QVERIFY(toggle && toggle->isChecked());
        toggle->trigger();
        QVERIFY(!v->showLegend());
    }

    void exportName_withoutExtension_getsTheFilters() {
        QCOMPARE(MainWindow::withFilterSuffix(QStringLiteral("/t/path"), QStringLiteral("CSV (*.csv)")),
                 QStringLiteral("/t/path.csv"));
        QCOMPARE(MainWindow::withFilterSuffix(QStringLiteral("/t/ws"), QStringLiteral("SVG (*.svg)")),
                 QStringLiteral("/t/ws.svg"));
        QCOMPARE(MainWindow::withFilterSuffix(QStringLiteral("/t/ws.pdf"), QStringLiteral("PNG (*.png)")),
                 QStringLiteral("/t/ws.pdf"));
    }

    void exports_writeFiles() {
        openAndPlan("case1");
        QTemporaryDir dir;
        for (const char* suf : {"png", "pdf", "svg"}) {
            const QString ws = dir.filePath(QStringLiteral("ws.") + QLatin1String(suf));
            QCOMPARE(m_w->exportWorkspace(ws), QString());
            QVERIFY(QFileInfo(ws).size() > 500);
            const QString pl = dir.filePath(QStringLiteral("plot.") + QLatin1String(suf));
            QCOMPARE(m_w->exportPlot(pl), QString());
            QVERIFY(QFileInfo(pl).size() > 500);
        }
        QVERIFY(!m_w->exportWorkspace(dir.filePath(QStringLiteral("x.bmpx"))).isEmpty());
        const QString csv = dir.filePath(QStringLiteral("path.csv"));
        QCOMPARE(m_w->exportPathCsv(csv), QString());
        const auto table = io::loadPathCsv(csv, &m_w->document()->scenario().arm);
        QVERIFY2(table.ok(), table.error.c_str());
        QCOMPARE(table.table.rows.size(), m_w->workspace()->result().path.size());
    }

    // Issue #26, end to end through File > Save As…, File > Save and File > Export > Path as CSV… (the file
    // dialog's answer, the safe write, the message box): a full disk, a read-only file system, a missing
    // folder and a permission error are told apart in words, the file and its backup stay byte-identical,
    // the title keeps its '*', and the status bar never says "Saved" or "Exported".
    void saveAsSaveAndExport_onEachFault_nameTheCause_andKeepTheFile() {
        openAndPlan("case1");
        QTemporaryDir dir;
        QVERIFY(QDir(dir.path()).mkdir(QStringLiteral("sub")));
        const QString file = dir.filePath(QStringLiteral("sub/arm.json"));
        QAction* saveAs = actionNamed(m_w.get(), QStringLiteral("Save &As…"));
        QAction* save = actionNamed(m_w.get(), QStringLiteral("&Save"));
        QAction* exportCsv = actionNamed(m_w.get(), QStringLiteral("Path as CSV…"));
        QVERIFY(saveAs && save && exportCsv);
        {  // A good Save As, then an edit saved again: arm.json.bak holds the first version.
            ModalDriver d(file);
            saveAs->trigger();
            QCOMPARE(d.fileDialogs, 1);
            QCOMPARE(d.boxText, QString());
            QVERIFY(statusClaims(*m_w, QStringLiteral("Saved")));
            QVERIFY(m_w->document()->setRepulsion(0, 0.0123));
            save->trigger();
        }
        const QByteArray saved = readAll(file), backup = readAll(file + QStringLiteral(".bak"));
        QVERIFY(saved != backup && backup != "<missing>");
        const QString csv = dir.filePath(QStringLiteral("sub/path.csv"));
        {
            ModalDriver d(csv);
            exportCsv->trigger();
            QVERIFY2(d.boxText.isEmpty(), qPrintable(d.boxText));
        }
        const QByteArray exported = readAll(csv);
        QVERIFY(exported.size() > 100);
        QVERIFY(m_w->document()->setRepulsion(0, 0.0456));
        QVERIFY(m_w->isWindowModified());
        // The re-plan's status replaces "Exported …".
        QTRY_VERIFY_WITH_TIMEOUT(!statusClaims(*m_w, QStringLiteral("Exported")), 30000);

        using S = io::fault::Step;
        const struct {
            io::fault::Injection fault;
            const char* words;
        } faults[] = {{{S::Write, ENOSPC, 0}, "the disk is full (No space left on device)"},
                      {{S::Open, EROFS, 0}, "the file system is read-only"},
                      {{S::Open, EACCES, 0}, "permission denied"}};
        for (const auto& f : faults) {
            for (QAction* a : {saveAs, exportCsv}) {
                const bool isSave = a == saveAs;
                ModalDriver d(isSave ? file : csv);
                io::fault::inject(f.fault);
                a->trigger();
                io::fault::inject(std::nullopt);
                QCOMPARE(d.fileDialogs, 1);
                QCOMPARE(d.boxTitle,
                         isSave ? QStringLiteral("Could not save") : QStringLiteral("Export failed"));
                QVERIFY2(d.boxText.contains(QLatin1String(f.words)) &&
                             d.boxText.contains(isSave ? file : csv) &&
                             d.boxText.contains(QStringLiteral("the previous version is unchanged")),
                         qPrintable(d.boxText));
                QVERIFY(!statusClaims(*m_w, QStringLiteral("Saved")));
                QVERIFY(!statusClaims(*m_w, QStringLiteral("Exported")));
                QVERIFY(m_w->isWindowModified());
                QCOMPARE(readAll(file), saved);
                QCOMPARE(readAll(file + QStringLiteral(".bak")), backup);
                QCOMPARE(readAll(csv), exported);
            }
        }
        // A folder that went away: File > Save (no dialog: the document has its file) says so.
        QVERIFY(QDir(dir.filePath(QStringLiteral("sub"))).removeRecursively());
        {
            ModalDriver d(file);
            save->trigger();
            QCOMPARE(d.fileDialogs, 0);
            QVERIFY2(d.boxText.contains(QStringLiteral("the folder ") + dir.filePath(QStringLiteral("sub")) +
                                        QStringLiteral(" does not exist")),
                     qPrintable(d.boxText));
            QVERIFY(m_w->isWindowModified());
            QVERIFY(!QFileInfo::exists(file));
        }

        // The reproduction of issue #26 in the studio: a real 16 KiB disk filled to the last byte (root, CI).
        if (!test::canMount()) QSKIP("a real full disk needs root to mount a tmpfs (CI runs as root)");
        test::TinyDisk disk(16);
        QVERIFY2(disk.mounted, disk.error.c_str());
        const QString prev = disk.path("prev.json");
        QCOMPARE(m_w->document()->saveAs(prev), QString());
        const QByteArray before = readAll(prev);
        disk.fill();
        QVERIFY(m_w->document()->setRepulsion(0, 0.0789));
        {
            ModalDriver full(prev);
            save->trigger();
            QVERIFY2(
                full.boxText.contains(prev + QStringLiteral(": not saved: the disk is full (No space left "
                                                            "on device)")),
                qPrintable(full.boxText));
            QVERIFY(m_w->isWindowModified());
            QVERIFY(!statusClaims(*m_w, QStringLiteral("Saved")));
            QCOMPARE(readAll(prev), before);
            QCOMPARE(readAll(prev + QStringLiteral(".bak")), QByteArray("<missing>"));
        }
        // The path CSV said "Writing canceled by application" on a full disk before the safe write.
        const QString fullCsv = disk.path("path.csv");
        ModalDriver exportFull(fullCsv);
        exportCsv->trigger();
        QCOMPARE(exportFull.boxTitle, QStringLiteral("Export failed"));
        QVERIFY2(exportFull.boxText.contains(fullCsv + QStringLiteral(": not saved: the disk is full")),
                 qPrintable(exportFull.boxText));
        QVERIFY(!QFileInfo::exists(fullCsv));
    }

    // File > Export at the size the user chose: the PNG has those pixels and the resolution in its header;
    // the workspace is drawn scaled into it, not cut or left blank; the CSV says what its columns are.
    void exports_atTheChosenSize_andTheCsvSaysWhatItHolds() {
        openAndPlan("case1");
        QTemporaryDir dir;
        const QSize def = m_w->defaultExportSize(1);
        QVERIFY2(def.width() >= 1200 && def.width() >= m_w->plotPanel()->currentPlot()->width(),
                 qPrintable(QStringLiteral("%1").arg(def.width())));
        const QString pl = dir.filePath(QStringLiteral("plot.png"));
        QCOMPARE(m_w->exportPlot(pl, ImageOptions{QSize(1600, 900), 300}), QString());
        const QImage plot(pl);
        QCOMPARE(plot.size(), QSize(1600, 900));
        QVERIFY(std::abs(plot.dotsPerMeterX() - 300 / 0.0254) < 2);
        const QString ws = dir.filePath(QStringLiteral("ws.png"));
        QCOMPARE(m_w->exportWorkspace(ws, ImageOptions{QSize(2000, 1000), 96}), QString());
        const QImage img(ws);
        QCOMPARE(img.size(), QSize(2000, 1000));
        QVERIFY(std::abs(img.dotsPerMeterY() - 96 / 0.0254) < 2);
        // The arm's base (origin) is drawn where the view has it, scaled: dark pixels near there, and the
        // picture is not the screen grab (a grab keeps the widget's size).
        const QSize view = m_w->workspace()->size();
        const double k = std::min(2000.0 / view.width(), 1000.0 / view.height());
        const QPointF o = m_w->workspace()->toScreen(Vec2(0, 0)) * k +
                          QPointF((2000 - k * view.width()) / 2, (1000 - k * view.height()) / 2);
        int dark = 0;
        for (int dy = -8; dy <= 8; ++dy)
            for (int dx = -8; dx <= 8; ++dx) dark += qGray(img.pixel(int(o.x()) + dx, int(o.y()) + dy)) < 128;
        QVERIFY2(dark > 5, qPrintable(QStringLiteral("%1 dark pixels at the base").arg(dark)));
        const QString svg = dir.filePath(QStringLiteral("ws.svg"));
        QCOMPARE(m_w->exportWorkspace(svg, ImageOptions{QSize(640, 480), 150}), QString());
        QFile sf(svg);
        QVERIFY(sf.open(QIODevice::ReadOnly));
        QVERIFY(sf.readAll().contains("viewBox=\"0 0 640 480\""));
        const QString csv = dir.filePath(QStringLiteral("path.csv"));
        QCOMPARE(m_w->exportPathCsv(csv), QString());
        QFile cf(csv);
        QVERIFY(cf.open(QIODevice::ReadOnly));
        const QByteArray first = cf.readLine();
        QVERIFY2(first.startsWith("# HPPM path of Case study 1") && first.contains("absolute angle") &&
                     first.contains("radians"),
                 first.constData());
        QCOMPARE(cf.readLine(), QByteArray("lambda,L1,L2,L3\n"));
    }

    // The workspace's context menu: what is under the pointer, each action one undo step.
    void contextMenu_offersWhatIsUnderThePointer() {
        openAndPlan("case1");
        WorkspaceView* v = m_w->workspace();
        ScenarioDocument* doc = m_w->document();
        auto texts = [](QMenu* m) {
            QStringList t;
            for (QAction* a : m->actions())
                if (!a->isSeparator()) t << a->text();
            delete m;
            return t;
        };
        auto trigger = [](QMenu* m, const QString& text) {
            bool found = false;
            for (QAction* a : m->actions()) {
                if (a->text() == text) {
                    a->trigger();
                    found = true;
                }
            }
            delete m;
            return found;
        };
        const Obstacle c1 = doc->scenario().obstacles[0];
        QVERIFY(texts(v->contextMenu(v->toScreen(c1.center))).contains(QStringLiteral("Delete C1")));
        QCOMPARE(v->selectedObstacle(), 0);
        const int undo = doc->undoStack()->count();
        QVERIFY(trigger(v->contextMenu(v->toScreen(c1.center)), QStringLiteral("Make C1 a superellipse")));
        const Obstacle e = doc->scenario().obstacles[0];
        QCOMPARE(e.shape, Shape::Superellipse);
        QCOMPARE(e.semiAxes, Vec2(c1.radius, c1.radius));  // about the same size
        QCOMPARE(doc->undoStack()->count(), undo + 1);
        // Empty space: add a circle there.
        const Vec2 empty(-1.5, 3.0);
        QVERIFY(trigger(v->contextMenu(v->toScreen(empty)), QStringLiteral("Add a circle here")));
        QCOMPARE(doc->scenario().obstacles.size(), size_t(3));
        QVERIFY((doc->scenario().obstacles[2].center - empty).norm() < 0.02);
        QCOMPARE(v->selectedObstacle(), 2);
        // A link of a pose: add a link after it.
        const Scenario s = doc->scenario();
        std::vector<Vec2> bases, tips;
        s.arm.linkEnds(s.start, bases, tips);
        const QPointF mid = (v->toScreen(bases[1]) + v->toScreen(tips[1])) / 2;
        const QStringList onLink = texts(v->contextMenu(mid));
        QVERIFY2(onLink.contains(QStringLiteral("Add a link after L2")), qPrintable(onLink.join(',')));
        QVERIFY(trigger(v->contextMenu(mid), QStringLiteral("Add a link after L2")));
        QCOMPARE(doc->scenario().dof(), 4);
        doc->undoStack()->undo();
        QCOMPARE(doc->scenario().dof(), 3);
    }

    // Discoverable without the toolbar: the tools in the Edit menu with one-letter keys that act in the
    // workspace only (an 'e' typed in a number field stays an 'e'); examples by name; Help > User guide.
    void menus_toolsExamplesAndGuide() {
        openAndPlan("case1");
        WorkspaceView* v = m_w->workspace();
        v->setFocus();
        QTest::keyClick(v, Qt::Key_E);
        QCOMPARE(v->tool(), WorkspaceView::Tool::AddSuperellipse);
        QTest::keyClick(v, Qt::Key_S);
        QCOMPARE(v->tool(), WorkspaceView::Tool::Select);
        auto* box = m_w->parameterPanel()->findChild<QLineEdit*>();
        QVERIFY(box);
        box->setFocus();
        QTest::keyClick(box, Qt::Key_E);
        QCOMPARE(v->tool(), WorkspaceView::Tool::Select);
        auto* table = m_w->parameterPanel()->findChild<QTableWidget*>();  // a table searches by letter
        QVERIFY(table);
        table->setFocus();
        QTest::keyClick(table, Qt::Key_C);
        QCOMPARE(v->tool(), WorkspaceView::Tool::Select);
        QMenu* examples = nullptr;
        for (QMenu* m : m_w->findChildren<QMenu*>())
            if (m->title() == QStringLiteral("E&xamples")) examples = m;
        QVERIFY(examples);
        QStringList names;
        for (QAction* a : examples->actions()) names << a->text();
        QVERIFY2(names.contains(QStringLiteral("Case study 1 — 3 links, 2 obstacles")),
                 qPrintable(names.join(',')));
        auto* guide = m_w->findChild<QAction*>(QStringLiteral("guideAction"));
        QVERIFY(guide);
        QCOMPARE(guide->shortcut(), QKeySequence(QKeySequence::HelpContents));
        guide->trigger();
        guide->trigger();  // one window, raised
        const auto windows = m_w->findChildren<QDialog*>(QStringLiteral("guideWindow"));
        QCOMPARE(windows.size(), qsizetype(1));
        auto* browser = windows[0]->findChild<QTextBrowser*>();
        QVERIFY(browser);
        QVERIFY2(browser->toPlainText().contains(QStringLiteral("HPPM Studio")),
                 qPrintable(browser->toPlainText().left(200)));
        delete windows[0];
    }

    void sliderDrag_isOneUndoStep() {
        openAndPlan("case1");
        QSlider* slider = m_w->parameterPanel()->repulsionSlider(0);
        const int s0 = slider->value();
        slider->setSliderDown(true);  // emits sliderPressed: a new merge group
        for (int i = 1; i <= 5; ++i) slider->setValue(s0 + 10 * i);
        slider->setSliderDown(false);
        QCOMPARE(m_w->document()->undoStack()->count(), 1);
        QCOMPARE(m_w->document()->scenario().obstacles[0].repulsion, sliderToRepulsion(s0 + 50));
        QCOMPARE(m_w->parameterPanel()->repulsionSpin(0)->value(), sliderToRepulsion(s0 + 50));
        m_w->document()->undoStack()->undo();
        QCOMPARE(m_w->document()->scenario().obstacles[0].repulsion, -0.1);
        QCOMPARE(slider->value(), repulsionToSlider(-0.1));
    }

    void collidingPose_isNamedInStatus() {
        openAndPlan("case1");
        WorkspaceView* v = m_w->workspace();
        QSignalSpy msg(v, &WorkspaceView::collisionMessage);
        QVERIFY(v->collisionText().isEmpty());
        // C1 onto the middle of the start pose's link L1 (from (0,0) to (2,1)).
        QVERIFY(m_w->document()->moveObstacle(0, Vec2(1.0, 0.5)));
        QCOMPARE(msg.count(), 1);
        QVERIFY2(v->collisionText().contains(QStringLiteral("start: link L1 collides with C1")),
                 qPrintable(v->collisionText()));
        m_w->document()->undoStack()->undo();
        QVERIFY(v->collisionText().isEmpty());
    }

    void propertyTable_editsLinkLengthAndAngle() {
        openAndPlan("case1");
        QTableWidget* t = m_w->propertyPanel()->linkTable();
        t->item(2, 1)->setText(QStringLiteral("0.9"));  // L3 length
        QCOMPARE(m_w->document()->scenario().arm.link(2).length, 0.9);
        t->item(0, 4)->setText(QStringLiteral("60"));  // L1 goal angle, degrees
        QVERIFY(std::abs(m_w->document()->scenario().goal[0] - M_PI / 3) < 1e-12);
        t->item(1, 1)->setText(QStringLiteral("-2"));  // refused: lengths are positive
        QCOMPARE(m_w->document()->scenario().arm.link(1).length, test::builtin("case1").arm.link(1).length);
        QCOMPARE(m_w->document()->undoStack()->count(), 2);
    }

    void dropFile_opensIt_titleTracksModified() {
        openAndPlan("case1");
        QTemporaryDir dir;
        const QString path = dir.filePath(QStringLiteral("dropped.json"));
        QVERIFY(io::saveScenario(test::builtin("case2"), path).empty());
        auto* mime = new QMimeData;
        mime->setUrls({QUrl::fromLocalFile(path)});
        QDropEvent drop(QPointF(200, 200), Qt::CopyAction, mime, Qt::LeftButton, Qt::NoModifier);
        // QApplication routes Drop only to the target of a running drag; deliver it to the window directly.
        static_cast<QObject*>(m_w.get())->event(&drop);
        delete mime;
        QCOMPARE(m_w->document()->filePath(), QFileInfo(path).absoluteFilePath());
        QVERIFY(io::identical(m_w->document()->scenario(), test::builtin("case2")));
        QVERIFY(m_w->windowTitle().startsWith(QStringLiteral("dropped.json")));
        QVERIFY(!m_w->isWindowModified());
        QVERIFY(m_w->document()->setRepulsion(0, -0.0003));
        QVERIFY(m_w->isWindowModified());
        m_w->document()->undoStack()->undo();
        QVERIFY(!m_w->isWindowModified());
    }

    void keyboard_spaceAndArrowsDriveTheAnimation() {
        openAndPlan("case1");
        m_w->activateWindow();
        QVERIFY(QTest::qWaitForWindowActive(m_w.get()));
        m_w->workspace()->setFocus();
        Animation* a = m_w->animation();
        a->setFrame(10);
        QTest::keyClick(m_w->workspace(), Qt::Key_Right);
        QCOMPARE(a->frame(), 11);
        QTest::keyClick(m_w->workspace(), Qt::Key_Left);
        QTest::keyClick(m_w->workspace(), Qt::Key_Left);
        QCOMPARE(a->frame(), 9);
        QTest::keyClick(m_w->workspace(), Qt::Key_Space);
        QVERIFY(a->isPlaying());
        QTest::keyClick(m_w->workspace(), Qt::Key_Space);
        QVERIFY(!a->isPlaying());
    }
};

QTEST_MAIN(TestUiWindow)
#include "tst_ui_window.moc"
