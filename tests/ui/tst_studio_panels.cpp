// The assembled studio: the C-space dock follows the document and the plan, and its hover/click edit the
// scenario the way a user expects.

#include <QDockWidget>
#include <QSignalSpy>
#include <QtTest>

#include "hppm/ui/MainWindow.h"
#include "hppm/ui/ScenarioDocument.h"
#include "hppm/ui/WorkspaceView.h"
#include "hppm/ui/cspace/CSpaceView.h"
#include "hppm/ui/robot/SerialPanel.h"
#include "hppm/ui/studio/StudioPanels.h"

using namespace hppm;

class TestStudioPanels : public QObject {
    Q_OBJECT
private slots:
    void cspaceDock_isAdded_andWired() {
        ui::MainWindow w(nullptr, false);
        w.setConfirmDiscard(false);
        const ui::StudioPanels p = ui::attachStudioPanels(w);
        QVERIFY(p.cspace);
        QVERIFY(w.findChild<QDockWidget*>(QStringLiteral("cspaceDock")));
        QSignalSpy shown(p.cspace, &ui::CSpaceView::sceneShown);
        w.show();
        QVERIFY(shown.wait(30000));

        // Hover: the pose becomes the workspace's ghost; leaving clears it.
        const Scenario s = w.document()->scenario();
        emit p.cspace->hovered(s.goal);
        QVERIFY(w.workspace()->hasGhostPose());
        emit p.cspace->hovered(Vec());
        QVERIFY(!w.workspace()->hasGhostPose());

        // Click on a free cell: one undoable edit that adds a via pose.
        const int before = w.document()->undoStack()->count();
        const Vec mid = 0.5 * (s.start + s.goal);
        emit p.cspace->cellClicked(mid);
        QCOMPARE(static_cast<int>(w.document()->scenario().via.size()), 1);
        QVERIFY((w.document()->scenario().via[0] - mid).norm() == 0);
        QCOMPARE(w.document()->undoStack()->count(), before + 1);
        w.document()->undoStack()->undo();
        QCOMPARE(static_cast<int>(w.document()->scenario().via.size()), 0);

        // Teach from the robot panel: one undoable edit of the goal pose.
        QVERIFY(p.robot);
        const int n = w.document()->undoStack()->index();
        emit p.robot->teachRequested(mid, true);
        QVERIFY((w.document()->scenario().goal - mid).norm() == 0);
        QCOMPARE(w.document()->undoStack()->index(), n + 1);
        w.document()->undoStack()->undo();
        QVERIFY((w.document()->scenario().goal - s.goal).norm() == 0);
    }
};

QTEST_MAIN(TestStudioPanels)
#include "tst_studio_panels.moc"
