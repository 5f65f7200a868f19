#include "hppm/ui/PropertyPanel.h"

#include <QCheckBox>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QFormLayout>
#include <QGroupBox>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QLineEdit>
#include <QPushButton>
#include <QSignalBlocker>
#include <QSpinBox>
#include <QStackedWidget>
#include <QTableWidget>
#include <QVBoxLayout>
#include <algorithm>
#include <cmath>

#include "hppm/model/Shape.h"
#include "hppm/ui/widgets/NumberBox.h"

namespace hppm::ui {

namespace {
NumberBox* number(QWidget* parent, double lo, double hi) {
    auto* s = new NumberBox(parent);
    s->setRange(lo, hi);
    return s;
}
enum Col { kName, kLength, kParent, kStart, kGoal, kCols };

// A wall's length and direction (radians, first end to second); zeros for other shapes.
struct WallFields {
    double length = 0, angle = 0;
};
WallFields wallFields(const Obstacle& o) {
    if (o.shape != Shape::Wall || o.vertices.size() != 2) return {};
    const Vec2 d = o.vertices[1] - o.vertices[0];
    return {d.norm(), std::atan2(d.y(), d.x())};
}
// Whether a box's value is another number than the one it was shown (beyond its rounding).
bool differs(double box, double shown) {
    return std::abs(box - shown) > 1e-6 * std::max(1.0, std::abs(shown));
}
}  // namespace

PropertyPanel::PropertyPanel(ScenarioDocument* doc, QWidget* parent) : QWidget(parent), m_doc(doc) {
    auto* lay = new QVBoxLayout(this);
    lay->setContentsMargins(4, 4, 4, 4);
    m_obsBox = new QGroupBox(tr("Obstacle"), this);
    makeObstacleFields();
    layOutObstacle();
    lay->addWidget(m_obsBox);
    lay->addWidget(makeArmBox(), 1);
    connectObstacleEdits();
    connect(m_doc, &ScenarioDocument::changed, this, &PropertyPanel::refresh);
    refresh();
}

// The obstacle box's editors (every shape's; layOutObstacle puts them on the shape's page).
void PropertyPanel::makeObstacleFields() {
    m_name = new QLineEdit(m_obsBox);
    m_name->setObjectName(QStringLiteral("obstacleName"));
    m_shape = new QComboBox(m_obsBox);
    for (const Shape k : kShapes) m_shape->addItem(tr(shapeName(k)));
    m_shape->setObjectName(QStringLiteral("obstacleShape"));
    const double big = Limits::kMaxCoordinate;
    m_cx = number(m_obsBox, -big, big);
    m_cy = number(m_obsBox, -big, big);
    m_radius = number(m_obsBox, 1e-4, big);
    m_a = number(m_obsBox, 1e-4, big);
    m_b = number(m_obsBox, 1e-4, big);
    m_exp = new StepSpinBox(m_obsBox);
    m_exp->setRange(2, Limits::kMaxExponent);
    m_exp->setSingleStep(2);
    m_exp->setKeyboardTracking(false);
    m_angle = number(m_obsBox, -360, 360);
    m_angle->setToolTip(tr("The superellipse's axes turned counter-clockwise, degrees"));
    m_wallLength = number(m_obsBox, 1e-4, big);
    m_wallAngle = number(m_obsBox, -360, 360);
    m_wallAngle->setToolTip(tr("The wall's direction from its first end to its second, degrees"));
    m_thickness = number(m_obsBox, 0, big);
    m_thickness->setToolTip(tr("The wall's full width (0: a segment)"));
    m_angle->setObjectName(QStringLiteral("obstacleAngle"));
    m_wallLength->setObjectName(QStringLiteral("wallLength"));
    m_wallAngle->setObjectName(QStringLiteral("wallAngle"));
    m_thickness->setObjectName(QStringLiteral("wallThickness"));
    m_corners = new QLabel(m_obsBox);
    m_corners->setWordWrap(true);
    m_rep = number(m_obsBox, -1e3, 1e3);
}

// The obstacle box's form: name, shape, centre, the shape's own page, repulsion; one label column.
void PropertyPanel::layOutObstacle() {
    auto* form = new QFormLayout(m_obsBox);
    m_form = form;
    form->addRow(tr("Name"), m_name);
    form->addRow(tr("Shape"), m_shape);
    form->addRow(tr("Centre x"), m_cx);
    form->addRow(tr("Centre y"), m_cy);
    // The shape's own fields, on pages as tall as the tallest: choosing another obstacle moves nothing.
    m_shapeFields = new QStackedWidget(m_obsBox);
    auto* circlePage = new QWidget(m_shapeFields);
    auto* circleForm = new QFormLayout(circlePage);
    circleForm->addRow(tr("Radius"), m_radius);
    auto* superPage = new QWidget(m_shapeFields);
    auto* superForm = new QFormLayout(superPage);
    superForm->addRow(tr("Semi-axis a"), m_a);
    superForm->addRow(tr("Semi-axis b"), m_b);
    superForm->addRow(tr("Exponent (even)"), m_exp);
    superForm->addRow(tr("Angle (deg)"), m_angle);
    auto* wallPage = new QWidget(m_shapeFields);
    auto* wallForm = new QFormLayout(wallPage);
    wallForm->addRow(tr("Length"), m_wallLength);
    wallForm->addRow(tr("Angle (deg)"), m_wallAngle);
    wallForm->addRow(tr("Thickness"), m_thickness);
    auto* polygonPage = new QWidget(m_shapeFields);
    auto* polygonForm = new QFormLayout(polygonPage);
    polygonForm->addRow(m_corners);
    form->addRow(tr("Repulsion P"), m_rep);
    form->insertRow(4, m_shapeFields);
    m_shapeFields->addWidget(circlePage);
    m_shapeFields->addWidget(superPage);
    m_shapeFields->addWidget(wallPage);
    m_shapeFields->addWidget(polygonPage);
    // One label column for the three forms.
    int labelWidth = 0;
    for (const QString& t : {tr("Centre x"), tr("Semi-axis a"), tr("Exponent (even)"), tr("Repulsion P")})
        labelWidth = std::max(labelWidth, fontMetrics().horizontalAdvance(t) + 8);
    for (QFormLayout* f : {form, circleForm, superForm, wallForm, polygonForm}) {
        f->setContentsMargins(f == form ? f->contentsMargins() : QMargins());
        for (int r = 0; r < f->rowCount(); ++r) {
            if (QLayoutItem* l = f->itemAt(r, QFormLayout::LabelRole)) {
                if (QWidget* w = l->widget()) w->setMinimumWidth(labelWidth);
            }
        }
    }
}

// The links-and-poses box: degrees, self-collision, the links table and its buttons.
QGroupBox* PropertyPanel::makeArmBox() {
    auto* arm = new QGroupBox(tr("Links and poses"), this);
    auto* armLay = new QVBoxLayout(arm);
    m_degrees = new QCheckBox(tr("Angles in degrees"), arm);
    m_degrees->setChecked(true);
    armLay->addWidget(m_degrees);
    m_selfCollision = new QCheckBox(tr("Links may not cross each other (self-collision)"), arm);
    m_selfCollision->setToolTip(
        tr("Links that share no joint must stay more than the safety margin apart: "
           "validation, planning, verification and the C-space views all check it"));
    armLay->addWidget(m_selfCollision);
    m_links = new QTableWidget(0, kCols, arm);
    m_links->setHorizontalHeaderLabels({tr("name"), tr("length"), tr("parent"), tr("start"), tr("goal")});
    m_links->horizontalHeader()->setDefaultSectionSize(62);
    // Columns as wide as their contents (names and angles are never cut); the table scrolls sideways.
    m_links->horizontalHeader()->setSectionResizeMode(QHeaderView::ResizeToContents);
    m_links->verticalHeader()->setDefaultSectionSize(20);
    armLay->addWidget(m_links);
    auto* buttons = new QHBoxLayout;
    auto* add = new QPushButton(tr("Add link"), arm);
    auto* del = new QPushButton(tr("Remove link"), arm);
    buttons->addWidget(add);
    buttons->addWidget(del);
    armLay->addLayout(buttons);
    connect(m_links, &QTableWidget::cellChanged, this, &PropertyPanel::applyLinkCell);
    connect(m_degrees, &QCheckBox::toggled, this, &PropertyPanel::refresh);
    connect(m_selfCollision, &QCheckBox::toggled, this, [this](bool on) {
        Scenario s = m_doc->scenario();
        if (s.arm.selfCollision() == on) return;
        s.arm = Arm(s.arm.base(), s.arm.links(), on);
        if (!m_doc->edit(s, on ? tr("Links may not cross") : tr("Links may cross"))) refresh();
    });
    connect(add, &QPushButton::clicked, this, [this] {
        const int row = m_links->currentRow();
        const int at = row >= 0 ? row : m_doc->scenario().dof() - 1;
        m_doc->addLink(at, 0.5);
    });
    connect(del, &QPushButton::clicked, this, [this] {
        const int row = m_links->currentRow();
        m_doc->removeLink(row >= 0 ? row : m_doc->scenario().dof() - 1);
    });
    return arm;
}

// Every obstacle editor applies its value (a run of steps of one box is one undo step).
void PropertyPanel::connectObstacleEdits() {
    connect(m_name, &QLineEdit::editingFinished, this, [this] { applyObstacle(); });
    connect(m_shape, &QComboBox::currentIndexChanged, this, [this] { applyObstacle(); });
    // A run of steps (arrows, buttons, wheel) of one box is one undo step; a typed value is its own.
    for (NumberBox* b :
         {m_cx, m_cy, m_radius, m_a, m_b, m_angle, m_wallLength, m_wallAngle, m_thickness, m_rep}) {
        connect(b, &QDoubleSpinBox::valueChanged, this,
                [this, b] { applyObstacle(b->isStepping() ? b : nullptr); });
    }
    connect(m_exp, &QSpinBox::valueChanged, this,
            [this] { applyObstacle(m_exp->isStepping() ? m_exp : nullptr); });
}

void PropertyPanel::setObstacle(int index) {
    m_obstacle = index;
    refresh();
}

void PropertyPanel::refresh() {
    const Scenario& s = m_doc->scenario();
    if (m_obstacle >= static_cast<int>(s.obstacles.size())) m_obstacle = -1;
    m_obsBox->setEnabled(m_obstacle >= 0);
    {
        const QSignalBlocker b0(m_name), b1(m_shape), b2(m_cx), b3(m_cy), b4(m_radius), b5(m_a), b6(m_b),
            b7(m_exp), b8(m_rep), b9(m_angle), b10(m_wallLength), b11(m_wallAngle), b12(m_thickness);
        if (m_obstacle >= 0) {
            showObstacle(s.obstacles[static_cast<size_t>(m_obstacle)]);
        } else {
            // No obstacle (none selected, or a new scenario): empty fields, not the last one's values.
            m_obsBox->setTitle(tr("Obstacle (click one in the workspace)"));
            m_name->clear();
            m_shape->setCurrentIndex(-1);
            for (QAbstractSpinBox* b :
                 std::initializer_list<QAbstractSpinBox*>{m_cx, m_cy, m_radius, m_a, m_b, m_exp, m_angle,
                                                          m_wallLength, m_wallAngle, m_thickness, m_rep})
                b->clear();
            m_shapeFields->setCurrentIndex(0);
        }
    }
    {
        const QSignalBlocker bs(m_selfCollision);
        m_selfCollision->setChecked(s.arm.selfCollision());
    }
    const QSignalBlocker bl(m_links);
    const bool degrees = m_degrees->isChecked();
    m_links->setRowCount(s.dof());
    for (int i = 0; i < s.dof(); ++i) {
        const Link& l = s.arm.link(i);
        const QString parent = l.parent < 0 ? tr("base") : QString::fromStdString(s.arm.link(l.parent).name);
        // Angles to a thousandth of a degree (or 1e-5 rad): what a user reads and types.
        const QString cells[kCols] = {QString::fromStdString(l.name), formatNumber(l.length), parent,
                                      formatAngle(s.start[i], degrees), formatAngle(s.goal[i], degrees)};
        for (int c = 0; c < kCols; ++c) {
            auto* it = m_links->item(i, c);
            if (it == nullptr) {
                it = new QTableWidgetItem;
                m_links->setItem(i, c, it);
            }
            it->setText(cells[c]);
        }
    }
}

void PropertyPanel::showObstacle(const Obstacle& o) {
    m_obsBox->setTitle(tr("Obstacle %1").arg(QString::fromStdString(o.name)));
    m_name->setText(QString::fromStdString(o.name));
    m_shape->setCurrentIndex(
        static_cast<int>(std::find(kShapes.begin(), kShapes.end(), o.shape) - kShapes.begin()));
    // A wall's or polygon's "centre" is its anchor (its middle, its vertex centroid): editing it moves it.
    const Vec2 c = anchor(o);
    m_cx->setValue(c.x());
    m_cy->setValue(c.y());
    m_radius->setValue(o.radius);
    m_a->setValue(o.semiAxes.x());
    m_b->setValue(o.semiAxes.y());
    m_exp->setValue(o.exponent);
    m_rep->setValue(o.repulsion);
    m_angle->setValue(o.angle * 180.0 / M_PI);
    const WallFields wf = wallFields(o);
    m_wallLength->setValue(wf.length);
    m_wallAngle->setValue(wf.angle * 180.0 / M_PI);
    m_thickness->setValue(o.thickness);
    m_corners->setText(o.shape == Shape::Polygon ? tr("%n corners: drag them in the view (the round handle "
                                                      "turns it, the other square one scales it)",
                                                      nullptr, static_cast<int>(o.vertices.size()))
                                                 : QString());
    // Only the fields of its shape: a circle has a radius, no semi-axes and no exponent.
    m_shapeFields->setCurrentIndex(
        static_cast<int>(std::find(kShapes.begin(), kShapes.end(), o.shape) - kShapes.begin()));
}

void PropertyPanel::applyObstacle(const QObject* stepper) {
    const Scenario& s = m_doc->scenario();
    if (m_obstacle < 0 || m_obstacle >= static_cast<int>(s.obstacles.size())) return;
    Obstacle o = s.obstacles[static_cast<size_t>(m_obstacle)];
    const std::string name = m_name->text().trimmed().toStdString();
    if (!name.empty()) o.name = name;
    const int k = m_shape->currentIndex();
    const Shape shape =
        k >= 0 && k < static_cast<int>(kShapes.size()) ? kShapes[static_cast<size_t>(k)] : o.shape;
    if (shape != o.shape) {
        o = reshaped(o, shape);  // one of that shape in the same place; the fields refresh from it
    } else {
        translate(o, Vec2(m_cx->value(), m_cy->value()) - anchor(o));
        o.radius = m_radius->value();
        o.semiAxes = Vec2(m_a->value(), m_b->value());
        o.exponent = m_exp->value() % 2 == 0 ? m_exp->value() : m_exp->value() + 1;
        switch (o.shape) {
            case Shape::Superellipse:
                if (differs(m_angle->value(), o.angle * 180.0 / M_PI))
                    o.angle = m_angle->value() * M_PI / 180.0;
                break;
            case Shape::Wall: {
                // The ends follow the length and angle about the middle only when one of them was edited
                // (the boxes show rounded values: rewriting the ends from them would move them).
                const WallFields wf = wallFields(o);
                const double len = m_wallLength->value(), angle = m_wallAngle->value() * M_PI / 180.0;
                if (differs(len, wf.length) || differs(angle, wf.angle)) {
                    const Vec2 mid = anchor(o), half = 0.5 * len * Vec2(std::cos(angle), std::sin(angle));
                    o.vertices = {mid - half, mid + half};
                }
                o.thickness = m_thickness->value();
                break;
            }
            case Shape::Circle:
            case Shape::Polygon:
                break;
        }
    }
    o.repulsion = m_rep->value();
    const int key = stepper ? m_doc->stepMergeKey(stepper) : 0;
    if (!m_doc->setObstacle(m_obstacle, o, tr("Edit %1").arg(QString::fromStdString(o.name)), key)) refresh();
}

void PropertyPanel::applyLinkCell(int row, int column) {
    Scenario s = m_doc->scenario();
    if (row < 0 || row >= s.dof()) return;
    const QString text = m_links->item(row, column)->text().trimmed();
    bool ok = true;
    const double value = text.toDouble(&ok);
    std::vector<Link> links = s.arm.links();
    const double k = m_degrees->isChecked() ? M_PI / 180.0 : 1.0;
    switch (column) {
        case kName:
            ok = !text.isEmpty();
            links[static_cast<size_t>(row)].name = text.toStdString();
            break;
        case kLength:
            ok = ok && value > 0;
            links[static_cast<size_t>(row)].length = value;
            break;
        case kParent: {
            ok = false;
            if (text == tr("base") || text == QLatin1String("-1")) {
                links[static_cast<size_t>(row)].parent = -1;
                ok = true;
            }
            for (int j = 0; j < s.dof() && !ok; ++j) {
                if (QString::fromStdString(links[static_cast<size_t>(j)].name) == text && j != row) {
                    links[static_cast<size_t>(row)].parent = j;
                    ok = true;
                }
            }
            break;
        }
        case kStart:
            s.start[row] = value * k;
            break;
        case kGoal:
            s.goal[row] = value * k;
            break;
        default:
            break;
    }
    if (ok && (column == kName || column == kLength || column == kParent)) {
        if (validateStructure([&] {
                Scenario t = s;
                t.arm = t.arm.withLinks(links);
                return t;
            }())) {
            ok = false;  // e.g. a parent cycle: Arm's constructor expects a valid forest
        } else {
            s.arm = s.arm.withLinks(links);
        }
    }
    if (!ok || !m_doc->edit(
                   s, tr("Edit link %1").arg(QString::fromStdString(links[static_cast<size_t>(row)].name)))) {
        refresh();
    }
}

}  // namespace hppm::ui
