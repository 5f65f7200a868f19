#pragma once
// Live tuning: every obstacle's repulsion on a signed logarithmic slider plus a spin box, and the planner
// settings. Every change is an undoable edit of the document (which triggers a re-plan).

#include <QWidget>
#include <vector>

#include "hppm/ui/ScenarioDocument.h"
#include "hppm/ui/widgets/NumberBox.h"

class QSlider;
class QDoubleSpinBox;
class QSpinBox;
class QComboBox;
class QCheckBox;
class QTableWidget;
class QVBoxLayout;
class QGridLayout;

namespace hppm::ui {

class RepulsionSlider;

/// Slider position (-1000 .. 1000) of a repulsion P: sign(P) * (1 + 999 (log10|P| + 7) / 10), so the useful
/// range 1e-7 .. 1e3 spans each half (one tick = 2.3 %); 0 is P = 0.
int repulsionToSlider(double p);
/// The inverse of repulsionToSlider (0 -> 0; +-1 .. +-1000 -> +-1e-7 .. +-1e3).
double sliderToRepulsion(int pos);

class ParameterPanel : public QWidget {
    Q_OBJECT
public:
    explicit ParameterPanel(ScenarioDocument* doc, QWidget* parent = nullptr);

    QSlider* repulsionSlider(int obstacle) const;
    QDoubleSpinBox* repulsionSpin(int obstacle) const;
    /// The obstacle's "lock" box: a checked P is kept by the auto-tuner (TuneOptions::lockRepulsion).
    QCheckBox* lockBox(int obstacle) const;
    /// Per obstacle (document order): is its repulsion locked? UI state, not stored in the scenario; a lock
    /// follows its obstacle by name when obstacles are added or removed.
    std::vector<bool> repulsionLocks() const;
    void setRepulsionLocked(int obstacle, bool locked);
    QSpinBox* pointsPerLinkSpin() const { return m_points; }
    QDoubleSpinBox* radiusSpin() const { return m_radius; }

signals:
    /// A lock box was checked or unchecked.
    void locksChanged();
    /// A repulsion slider was pressed (true) or released (false): a drag's edits are interactive previews.
    void sliderDragged(bool down);

public slots:
    /// Re-reads the document (rebuilds the obstacle rows only when obstacles were added or removed).
    void refresh();

private:
    struct Row {
        RepulsionSlider* slider;
        NumberBox* spin;
        QCheckBox* lock;
        int mergeKey = 0;
    };
    void rebuildRows();
    void connectRow(int idx);
    void rebuildAux();
    /// `stepper`: the box whose step run this change belongs to (merged into one undo step), or null.
    void applyPlanner(const QString& text, const QObject* stepper = nullptr);

    ScenarioDocument* m_doc;
    QGridLayout* m_rowsLayout;
    QWidget* m_rowsHost;
    std::vector<Row> m_rows;
    std::vector<std::string> m_rowNames;
    StepSpinBox* m_points;
    NumberBox* m_radius;
    QComboBox* m_corrector;
    QCheckBox* m_adaptive;
    QCheckBox* m_guard;
    NumberBox* m_margin;
    StepSpinBox* m_maxSteps;
    QTableWidget* m_aux;
};

}  // namespace hppm::ui
