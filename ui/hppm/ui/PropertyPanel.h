#pragma once
// Numeric editor of the selected obstacle and of the arm's links and pose angles (degrees or radians).

#include <QWidget>

#include "hppm/ui/ScenarioDocument.h"

class QLineEdit;
class QComboBox;
class QFormLayout;
class QStackedWidget;
class QTableWidget;
class QGroupBox;
class QCheckBox;
class QLabel;

namespace hppm::ui {

class NumberBox;
class StepSpinBox;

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
    /// `stepper`: the box whose run of steps this change belongs to (one undo step), or null.
    void makeObstacleFields();
    void layOutObstacle();
    QGroupBox* makeArmBox();
    void connectObstacleEdits();
    void applyObstacle(const QObject* stepper = nullptr);
    void showObstacle(const Obstacle& o);
    void applyLinkCell(int row, int column);

    ScenarioDocument* m_doc;
    int m_obstacle = -1;
    QGroupBox* m_obsBox;
    QFormLayout* m_form;
    // One page per shape (kShapes' order): a circle's radius; a superellipse's semi-axes, exponent and angle;
    // a wall's length, angle and thickness; a polygon's corner count (its corners are dragged in the view).
    QStackedWidget* m_shapeFields;
    QLineEdit* m_name;
    QComboBox* m_shape;
    NumberBox *m_cx, *m_cy, *m_radius, *m_a, *m_b, *m_angle, *m_rep;
    NumberBox *m_wallLength, *m_wallAngle, *m_thickness;
    QLabel* m_corners;
    StepSpinBox* m_exp;
    QTableWidget* m_links;
    QCheckBox* m_degrees;
    QCheckBox* m_selfCollision;  // the arm's self-collision rule (arm.self_collision)
};

}  // namespace hppm::ui
