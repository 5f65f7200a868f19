#pragma once
// Live tuning: every obstacle's repulsion on a signed logarithmic slider plus a spin box (RepulsionTable: a
// filterable table, one value for a selection), and the planner
// settings: one editor per setting of the scenario file, made from the settings table
// (hppm/model/PlannerSettings.h: its label, help, range and step). Every change is an undoable edit of the
// document (which triggers a re-plan) of the one value edited.

#include <QWidget>
#include <functional>
#include <string>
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
class QFormLayout;

namespace hppm::ui {

class RepulsionTable;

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
    /// The obstacle rows (filter, selection, one P for a selection).
    RepulsionTable* repulsionTable() const { return m_repulsion; }
    QSpinBox* pointsPerLinkSpin() const { return m_points; }
    /// The editor of the planner setting with file key `key` ("sphere_radius"): a QDoubleSpinBox, QSpinBox,
    /// QCheckBox or (the tracker) QComboBox; null for another key.
    QWidget* settingEditor(const std::string& key) const;
    QDoubleSpinBox* radiusSpin() const;

signals:
    /// A lock box was checked or unchecked.
    void locksChanged();
    /// A repulsion slider was pressed (true) or released (false): a drag's edits are interactive previews.
    void sliderDragged(bool down);

public slots:
    /// Re-reads the document (rebuilds the obstacle rows only when obstacles were added, removed or renamed).
    void refresh();

private:
    // One planner setting's editor: its widget and how it shows the document's value.
    struct SettingEditor {
        std::string key;
        QWidget* widget;
        std::function<void(const PlannerSettings&)> show;
    };
    void rebuildAux();
    void addSettingEditors(QWidget* parent, QFormLayout* form);
    /// Sets one planner value (an editor's edit) as an undo step named `text`. `stepper`: the box whose run
    /// of steps this edit belongs to (merged into one undo step), or null.
    void editPlanner(const std::function<void(PlannerSettings&)>& set, const QString& text,
                     const QObject* stepper = nullptr);

    ScenarioDocument* m_doc;
    RepulsionTable* m_repulsion;
    StepSpinBox* m_points;
    std::vector<SettingEditor> m_settings;  // the table's file settings, in its order
    QTableWidget* m_aux;
};

}  // namespace hppm::ui
