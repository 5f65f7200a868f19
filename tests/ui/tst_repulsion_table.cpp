// The Parameters dock's repulsion table with many obstacles (issue #22): OMPL's horn of 20 links (38 walls)
// plus a circle and a polygon, 40 rows. The filter shows the rows whose name or shape matches; rows select as
// in a list (click, Shift+click, Ctrl+click, Ctrl+A) and one P typed once goes to every selected row that is
// shown, as one undo step. Driven by mouse and keyboard events on the real widgets.

#include <QCheckBox>
#include <QDoubleSpinBox>
#include <QHeaderView>
#include <QLabel>
#include <QLineEdit>
#include <QPushButton>
#include <QScrollBar>
#include <QSlider>
#include <QTableWidget>
#include <QtTest>

#include "../TestUtil.h"
#include "hppm/ui/ParameterPanel.h"
#include "hppm/ui/RepulsionTable.h"
#include "hppm/ui/ScenarioDocument.h"
#include "hppm/ui/widgets/NumberBox.h"

using namespace hppm;
using namespace hppm::ui;

namespace {

// chain-horn-20's 38 walls (outer1..19 = 0..18, inner1..19 = 19..37), then C1 (38) and P1 (39).
Scenario fortyObstacles() {
    Scenario s = test::builtin("chain-horn-20");
    for (size_t i = 0; i < s.obstacles.size(); ++i)
        s.obstacles[i].repulsion = 0.001 * (1 + static_cast<int>(i));
    Obstacle c;
    c.name = "C1";
    c.center = Vec2(-0.8, 0.8);
    c.radius = 0.05;
    c.repulsion = 0.5;
    Obstacle p;
    p.name = "P1";
    p.shape = Shape::Polygon;
    p.vertices = {Vec2(-0.8, -0.8), Vec2(-0.7, -0.8), Vec2(-0.75, -0.7)};
    p.repulsion = 0.7;
    s.obstacles.push_back(c);
    s.obstacles.push_back(p);
    return s;
}

QList<int> range(int b, int e) {
    QList<int> v;
    for (int i = b; i < e; ++i) v.push_back(i);
    return v;
}

QList<int> asList(const std::vector<int>& v) {
    return QList<int>(v.begin(), v.end());
}

}  // namespace

class TestRepulsionTable : public QObject {
    Q_OBJECT
    std::unique_ptr<ScenarioDocument> m_doc;
    std::unique_ptr<ParameterPanel> m_panel;
    RepulsionTable* t() const { return m_panel->repulsionTable(); }

    // A user's click on obstacle i's name (scrolled into view first), with modifiers.
    void clickRow(int i, Qt::KeyboardModifiers mods = Qt::NoModifier) {
        QTableWidget* table = t()->table();
        QTableWidgetItem* item = table->item(i, RepulsionTable::NameColumn);
        table->scrollToItem(item);
        QTest::mouseClick(table->viewport(), Qt::LeftButton, mods, table->visualItemRect(item).center());
    }
    void typeFilter(const QString& text) {
        t()->filterBox()->clear();
        QTest::keyClicks(t()->filterBox(), text);
    }
    void typeValue(const QString& text) {
        NumberBox* box = t()->selectionValueBox();
        box->setFocus();
        box->selectAll();
        QTest::keyClicks(box, text);
    }
    std::vector<double> repulsions() const {
        std::vector<double> p;
        for (const Obstacle& o : m_doc->scenario().obstacles) p.push_back(o.repulsion);
        return p;
    }

private slots:
    void init() {
        m_doc = std::make_unique<ScenarioDocument>();
        m_doc->reset(fortyObstacles(), QString());
        m_panel = std::make_unique<ParameterPanel>(m_doc.get());
        m_panel->resize(360, 900);
        m_panel->show();
        QVERIFY(QTest::qWaitForWindowExposed(m_panel.get()));
    }
    void cleanup() {
        m_panel.reset();
        m_doc.reset();
    }

    // 40 rows, one per obstacle in document order; the table shows kVisibleRows of them and scrolls.
    void rows_areTheObstacles_andScroll() {
        QTableWidget* table = t()->table();
        QCOMPARE(table->rowCount(), 40);
        QCOMPARE(table->item(0, RepulsionTable::NameColumn)->text(), QStringLiteral("outer1"));
        QCOMPARE(table->item(39, RepulsionTable::NameColumn)->text(), QStringLiteral("P1"));
        QCOMPARE(m_panel->repulsionSpin(38)->value(), 0.5);
        QCOMPARE(m_panel->repulsionSlider(39)->value(), repulsionToSlider(0.7));
        QVERIFY(table->verticalScrollBar()->maximum() > 0);
        const int rowsSeen = table->viewport()->height() / table->verticalHeader()->defaultSectionSize();
        QCOMPARE(rowsSeen, RepulsionTable::kVisibleRows);
    }

    void filter_byNameOrShape_data() {
        QTest::addColumn<QString>("filter");
        QTest::addColumn<QList<int>>("shown");
        QTest::newRow("name") << "outer" << range(0, 19);
        QTest::newRow("two words") << "inner 1" << QList<int>{19} + range(28, 38);  // inner1, inner10 .. 19
        QTest::newRow("shape, any case") << "WALL" << range(0, 38);
        QTest::newRow("polygon") << "polygon" << QList<int>{39};
        QTest::newRow("shape's part") << "circ" << QList<int>{38};
        QTest::newRow("none") << "nothing" << QList<int>{};
        QTest::newRow("empty") << "" << range(0, 40);
    }
    void filter_byNameOrShape() {
        QFETCH(QString, filter);
        QFETCH(QList<int>, shown);
        typeFilter(filter);
        QCOMPARE(asList(t()->shownObstacles()), shown);
        for (int i = 0; i < 40; ++i) QCOMPARE(!t()->table()->isRowHidden(i), shown.contains(i));
        QCOMPARE(t()->selectShownButton()->isEnabled(), !shown.isEmpty());
    }

    // Click, Shift+click and Ctrl+click select rows; one P typed once goes to all of them: one undo step,
    // every other obstacle untouched, the rows' own boxes and sliders show it; undo gives every value back.
    void oneValue_forASelection_isOneUndoStep() {
        typeFilter(QStringLiteral("inner"));
        clickRow(19);                       // inner1
        clickRow(23, Qt::ShiftModifier);    // .. inner5
        clickRow(27, Qt::ControlModifier);  // and inner9
        const QList<int> want{19, 20, 21, 22, 23, 27};
        QCOMPARE(asList(t()->selectedObstacles()), want);
        QVERIFY(t()->setSelectionButton()->isEnabled());
        const std::vector<double> before = repulsions();
        const int undo = m_doc->undoStack()->count();
        typeValue(QStringLiteral("2.5e-3"));
        QTest::mouseClick(t()->setSelectionButton(), Qt::LeftButton);
        QCOMPARE(m_doc->undoStack()->count(), undo + 1);
        const std::vector<double> after = repulsions();
        for (int i = 0; i < 40; ++i) {
            const bool set = want.contains(i);
            QCOMPARE(after[static_cast<size_t>(i)], set ? 2.5e-3 : before[static_cast<size_t>(i)]);
            if (set) {
                QCOMPARE(m_panel->repulsionSpin(i)->value(), 2.5e-3);
                QCOMPARE(m_panel->repulsionSlider(i)->value(), repulsionToSlider(2.5e-3));
            }
        }
        QCOMPARE(asList(t()->selectedObstacles()), want);  // the selection stays for the next value
        m_doc->undoStack()->undo();
        QCOMPARE(repulsions(), before);
        QCOMPARE(m_panel->repulsionSpin(19)->value(), before[19]);
    }

    // Ctrl+A selects every row; the filter then hides some, and what is hidden is not changed: Return in the
    // value box sets the shown selection only. "Select shown" selects exactly the shown rows.
    void hiddenRows_areNeverSet() {
        QTableWidget* table = t()->table();
        table->setFocus();
        QTest::keyClick(table, Qt::Key_A, Qt::ControlModifier);
        QCOMPARE(asList(t()->selectedObstacles()), range(0, 40));
        typeFilter(QStringLiteral("outer"));
        QCOMPARE(asList(t()->selectedObstacles()), range(0, 19));
        const std::vector<double> before = repulsions();
        typeValue(QStringLiteral("-4e-2"));
        QTest::keyClick(t()->selectionValueBox(), Qt::Key_Return);
        const std::vector<double> after = repulsions();
        for (int i = 0; i < 40; ++i)
            QCOMPARE(after[static_cast<size_t>(i)], i < 19 ? -4e-2 : before[static_cast<size_t>(i)]);
        typeFilter(QStringLiteral("polygon"));
        QVERIFY(t()->selectedObstacles().empty());
        QVERIFY(!t()->setSelectionButton()->isEnabled());
        QTest::mouseClick(t()->selectShownButton(), Qt::LeftButton);
        QCOMPARE(asList(t()->selectedObstacles()), QList<int>{39});
    }

    // Locks are the auto-tuner's, per row, and follow their obstacle when another is removed.
    void locks_followTheirObstacle() {
        m_panel->setRepulsionLocked(20, true);
        QVERIFY(m_doc->removeObstacle(0));
        QCOMPARE(t()->table()->rowCount(), 39);
        std::vector<bool> want(39, false);
        want[19] = true;  // inner2, one row up
        QCOMPARE(m_panel->repulsionLocks(), want);
    }
};

QTEST_MAIN(TestRepulsionTable)
#include "tst_repulsion_table.moc"
