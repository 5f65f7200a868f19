#pragma once
// The Parameters dock's obstacle rows: one row per obstacle (its name after an icon of its shape in the
// workspace's colour, the repulsion P on a signed logarithmic slider and in a number box, the auto-tuner's
// lock), usable with many obstacles (OMPL's horn has 38 walls, a workcell more): a filter box that shows only
// the rows whose name or shape matches, rows that select like a list's (click, Ctrl+click, Shift+click,
// Ctrl+A), and one P typed once for every selected row that is shown, applied as ONE undo step. Every change
// is an undoable edit of the document.

#include <QWidget>
#include <string>
#include <vector>

#include "hppm/model/Obstacle.h"

class QCheckBox;
class QDoubleSpinBox;
class QLabel;
class QLineEdit;
class QPushButton;
class QSlider;
class QTableWidget;

namespace hppm::ui {

class NumberBox;
class RepulsionSlider;
class ScenarioDocument;

/// Does obstacle `o` pass the filter text? Every word of `filter` (split at white space, case-insensitive)
/// must occur in its name or in its shape's file name ("circle", "superellipse", "wall", "polygon"); an
/// empty filter passes everything.
bool matchesRepulsionFilter(const Obstacle& o, const QString& filter);

class RepulsionTable : public QWidget {
    Q_OBJECT
public:
    /// The columns of the table.
    enum Column { NameColumn, SliderColumn, ValueColumn, LockColumn, ColumnCount };
    /// Rows shown before the table scrolls.
    static constexpr int kVisibleRows = 12;

    explicit RepulsionTable(ScenarioDocument* doc, QWidget* parent = nullptr);

    QSlider* slider(int obstacle) const;
    QDoubleSpinBox* spin(int obstacle) const;
    QCheckBox* lockBox(int obstacle) const;
    /// Per obstacle (document order): locked? A lock follows its obstacle by name across rebuilds.
    std::vector<bool> locks() const;
    void setLocked(int obstacle, bool locked);

    QLineEdit* filterBox() const { return m_filter; }
    QTableWidget* table() const { return m_table; }
    /// The box of the value for the selection, and its button.
    NumberBox* selectionValueBox() const { return m_value; }
    QPushButton* setSelectionButton() const { return m_set; }
    QPushButton* selectShownButton() const { return m_selectShown; }
    /// Obstacles (document order) that are selected and shown (what the Set button changes).
    std::vector<int> selectedObstacles() const;
    /// Obstacles (document order) the filter shows.
    std::vector<int> shownObstacles() const;
    /// Sets P of every selected, shown obstacle as one undo step; false when none is selected or the
    /// document refused the edit.
    bool setSelectedRepulsion(double p);

signals:
    /// A lock box was checked or unchecked.
    void locksChanged();
    /// A slider was pressed (true) or released (false): a drag's edits are interactive previews.
    void sliderDragged(bool down);

public slots:
    /// Re-reads the document (rebuilds the rows only when obstacles were added, removed or renamed).
    void refresh();
    /// Shows the rows that match `text` (matchesRepulsionFilter) and selects none of the others.
    void applyFilter();

private:
    struct Row {
        RepulsionSlider* slider;
        NumberBox* spin;
        QCheckBox* lock;
        int mergeKey = 0;
    };
    bool eventFilter(QObject* watched, QEvent* event) override;  // Return in the selection's box sets it
    QWidget* buildFilterBar();
    QWidget* buildSelectionBar();
    void rebuildRows();
    void addRow(int idx, const Obstacle& o, bool locked);
    void showShape(int idx, const Obstacle& o);  // the name's icon and tooltip
    void connectRow(int idx);
    void fitHeight();
    void updateSelectionBar();

    ScenarioDocument* m_doc;
    QLineEdit* m_filter;
    QLabel* m_shown;
    QTableWidget* m_table;
    QPushButton* m_selectShown;
    QLabel* m_selected;
    NumberBox* m_value;
    QPushButton* m_set;
    std::vector<Row> m_rows;
    std::vector<std::string> m_rowNames;
};

}  // namespace hppm::ui
