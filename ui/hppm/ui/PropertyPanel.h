#pragma once
// Numeric editor of the selected obstacle and of the arm's links and pose angles (degrees or radians).

#include <QWidget>

#include "hppm/ui/ScenarioDocument.h"

class QLineEdit;
class QComboBox;
class QDoubleSpinBox;
class QSpinBox;
class QTableWidget;
class QGroupBox;
class QCheckBox;

namespace hppm::ui {

class PropertyPanel : public QWidget {
    Q_OBJECT
public:
    explicit PropertyPanel(ScenarioDocument* doc, QWidget* parent = nullptr);
    int obstacle() const { return m_obstacle; }
    QTableWidget* linkTable() const { return m_links; }

public slots:
    /// Shows obstacle `index` (-1 = none).
    void setObstacle(int index);
    void refresh();

private:
    void applyObstacle();
    void applyLinkCell(int row, int column);

    ScenarioDocument* m_doc;
    int m_obstacle = -1;
    QGroupBox* m_obsBox;
    QLineEdit* m_name;
    QComboBox* m_shape;
    QDoubleSpinBox *m_cx, *m_cy, *m_radius, *m_a, *m_b, *m_rep;
    QSpinBox* m_exp;
    QTableWidget* m_links;
    QCheckBox* m_degrees;
};

}  // namespace hppm::ui
