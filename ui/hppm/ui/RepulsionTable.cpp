#include "hppm/ui/RepulsionTable.h"

// The table's shape icons are one case per shape (hppm/model/Shape.h): a missed shape is an error.
#pragma GCC diagnostic error "-Wswitch-enum"

#include <QCheckBox>
#include <QEvent>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QKeyEvent>
#include <QLabel>
#include <QLineEdit>
#include <QPainter>
#include <QPainterPath>
#include <QPixmap>
#include <QPushButton>
#include <QRegularExpression>
#include <QSignalBlocker>
#include <QTableWidget>
#include <QVBoxLayout>
#include <algorithm>
#include <cmath>

#include "hppm/model/Shape.h"
#include "hppm/ui/ParameterPanel.h"
#include "hppm/ui/RepulsionSlider.h"
#include "hppm/ui/ScenarioDocument.h"
#include "hppm/ui/WorkspaceStyle.h"
#include "hppm/ui/widgets/NumberBox.h"

namespace hppm::ui {

bool matchesRepulsionFilter(const Obstacle& o, const QString& filter) {
    const QString name = QString::fromStdString(o.name);
    const QString shape = QString::fromLatin1(shapeName(o.shape));
    const QStringList words = filter.split(QRegularExpression(QStringLiteral("\\s+")), Qt::SkipEmptyParts);
    return std::all_of(words.begin(), words.end(), [&](const QString& w) {
        return name.contains(w, Qt::CaseInsensitive) || shape.contains(w, Qt::CaseInsensitive);
    });
}

namespace {

// A 14 px outline of the shape in the workspace's colour for it (the legend's).
QIcon shapeIcon(Shape shape) {
    QPixmap pm(14, 14);
    pm.fill(Qt::transparent);
    QPainter p(&pm);
    p.setRenderHint(QPainter::Antialiasing);
    const QColor ink = workspace::shapeColor(shape);
    QColor fill = ink;
    fill.setAlpha(90);
    p.setPen(QPen(ink, 1.5));
    p.setBrush(fill);
    switch (shape) {
        case Shape::Circle:
            p.drawEllipse(QRectF(1.5, 1.5, 11, 11));
            break;
        case Shape::Superellipse:
            p.drawRoundedRect(QRectF(1.5, 3.5, 11, 7), 3, 3);
            break;
        case Shape::Wall:
            p.setPen(QPen(ink, 2.5, Qt::SolidLine, Qt::RoundCap));
            p.drawLine(QPointF(2, 12), QPointF(12, 2));
            break;
        case Shape::Polygon: {
            QPolygonF hex;
            for (int k = 0; k < 5; ++k) {
                const double a = -M_PI / 2 + 2 * M_PI * k / 5;
                hex << QPointF(7 + 5.5 * std::cos(a), 7.5 + 5.5 * std::sin(a));
            }
            p.drawPolygon(hex);
            break;
        }
    }
    return QIcon(pm);
}

}  // namespace

RepulsionTable::RepulsionTable(ScenarioDocument* doc, QWidget* parent) : QWidget(parent), m_doc(doc) {
    auto* lay = new QVBoxLayout(this);
    lay->setContentsMargins(0, 0, 0, 0);
    lay->setSpacing(3);
    lay->addWidget(buildFilterBar());
    m_table = new QTableWidget(0, ColumnCount, this);
    m_table->setObjectName(QStringLiteral("repulsionTable"));
    m_table->setHorizontalHeaderLabels({tr("Obstacle"), tr("P (log scale)"), tr("P"), tr("Lock")});
    m_table->horizontalHeaderItem(LockColumn)
        ->setToolTip(tr("Auto-tune keeps a locked P (it tunes only the unlocked obstacles)"));
    m_table->verticalHeader()->hide();
    m_table->setSelectionBehavior(QAbstractItemView::SelectRows);
    m_table->setSelectionMode(QAbstractItemView::ExtendedSelection);
    m_table->setEditTriggers(QAbstractItemView::NoEditTriggers);
    m_table->setHorizontalScrollBarPolicy(Qt::ScrollBarAlwaysOff);
    m_table->setWordWrap(false);
    m_table->setIconSize(QSize(14, 14));
    QHeaderView* h = m_table->horizontalHeader();
    h->setSectionResizeMode(NameColumn, QHeaderView::ResizeToContents);
    h->setSectionResizeMode(SliderColumn, QHeaderView::Stretch);
    h->setSectionResizeMode(ValueColumn, QHeaderView::ResizeToContents);
    h->setSectionResizeMode(LockColumn, QHeaderView::ResizeToContents);
    lay->addWidget(m_table);
    lay->addWidget(buildSelectionBar());
    m_table->verticalHeader()->setSectionResizeMode(QHeaderView::Fixed);
    m_table->verticalHeader()->setDefaultSectionSize(std::max(22, m_value->sizeHint().height()));
    connect(m_table->selectionModel(), &QItemSelectionModel::selectionChanged, this,
            &RepulsionTable::updateSelectionBar);
    refresh();
}

QWidget* RepulsionTable::buildFilterBar() {
    auto* bar = new QWidget(this);
    auto* lay = new QHBoxLayout(bar);
    lay->setContentsMargins(0, 0, 0, 0);
    m_filter = new QLineEdit(bar);
    m_filter->setObjectName(QStringLiteral("repulsionFilter"));
    m_filter->setPlaceholderText(tr("Filter by name or shape (outer, wall ...)"));
    m_filter->setToolTip(
        tr("Shows the obstacles whose name or shape (circle, superellipse, wall, polygon) "
           "contains every word typed"));
    m_filter->setClearButtonEnabled(true);
    m_shown = new QLabel(bar);
    lay->addWidget(m_filter, 1);
    lay->addWidget(m_shown);
    connect(m_filter, &QLineEdit::textChanged, this, &RepulsionTable::applyFilter);
    return bar;
}

QWidget* RepulsionTable::buildSelectionBar() {
    auto* bar = new QWidget(this);
    auto* lay = new QHBoxLayout(bar);
    lay->setContentsMargins(0, 0, 0, 0);
    m_selectShown = new QPushButton(tr("Select shown"), bar);
    m_selectShown->setToolTip(tr("Select every row the filter shows (Ctrl+A in the table)"));
    m_selected = new QLabel(bar);
    m_value = new NumberBox(bar);
    m_value->setObjectName(QStringLiteral("selectionRepulsion"));
    m_value->setRange(-1000, 1000);
    m_value->setMinimumWidth(80);
    m_value->setToolTip(tr("One P for every selected row: type it, then Set (or Return)"));
    m_value->installEventFilter(this);
    m_set = new QPushButton(tr("Set"), bar);
    m_set->setToolTip(tr("Give every selected row that is shown this P (one undo step)"));
    lay->addWidget(m_selectShown);
    lay->addWidget(m_selected, 1);
    lay->addWidget(m_value);
    lay->addWidget(m_set);
    connect(m_selectShown, &QPushButton::clicked, this, [this] {
        m_table->clearSelection();
        for (const int i : shownObstacles())
            m_table->selectionModel()->select(m_table->model()->index(i, 0),
                                              QItemSelectionModel::Select | QItemSelectionModel::Rows);
    });
    connect(m_set, &QPushButton::clicked, this, [this] { setSelectedRepulsion(m_value->value()); });
    return bar;
}

bool RepulsionTable::eventFilter(QObject* watched, QEvent* event) {
    if (watched == m_value && event->type() == QEvent::KeyPress) {
        const int key = static_cast<QKeyEvent*>(event)->key();
        if (key == Qt::Key_Return || key == Qt::Key_Enter) {
            m_value->interpretText();
            setSelectedRepulsion(m_value->value());
        }
    }
    return QWidget::eventFilter(watched, event);
}

QSlider* RepulsionTable::slider(int i) const {
    return i >= 0 && i < static_cast<int>(m_rows.size()) ? m_rows[static_cast<size_t>(i)].slider : nullptr;
}

QDoubleSpinBox* RepulsionTable::spin(int i) const {
    return i >= 0 && i < static_cast<int>(m_rows.size()) ? m_rows[static_cast<size_t>(i)].spin : nullptr;
}

QCheckBox* RepulsionTable::lockBox(int i) const {
    return i >= 0 && i < static_cast<int>(m_rows.size()) ? m_rows[static_cast<size_t>(i)].lock : nullptr;
}

std::vector<bool> RepulsionTable::locks() const {
    std::vector<bool> locks;
    for (const Row& r : m_rows) locks.push_back(r.lock->isChecked());
    return locks;
}

void RepulsionTable::setLocked(int i, bool locked) {
    if (QCheckBox* b = lockBox(i)) b->setChecked(locked);
}

std::vector<int> RepulsionTable::shownObstacles() const {
    std::vector<int> shown;
    for (int i = 0; i < m_table->rowCount(); ++i)
        if (!m_table->isRowHidden(i)) shown.push_back(i);
    return shown;
}

std::vector<int> RepulsionTable::selectedObstacles() const {
    std::vector<int> rows;
    for (const QModelIndex& ix : m_table->selectionModel()->selectedRows())
        if (!m_table->isRowHidden(ix.row())) rows.push_back(ix.row());
    std::sort(rows.begin(), rows.end());
    return rows;
}

bool RepulsionTable::setSelectedRepulsion(double p) {
    const std::vector<int> rows = selectedObstacles();
    if (rows.empty()) return false;
    Scenario s = m_doc->scenario();
    for (const int i : rows) s.obstacles[static_cast<size_t>(i)].repulsion = p;
    const QString text =
        rows.size() == 1 ? tr("Repulsion of %1")
                               .arg(QString::fromStdString(s.obstacles[static_cast<size_t>(rows[0])].name))
                         : tr("Repulsion of %1 obstacles").arg(rows.size());
    return m_doc->edit(s, text);
}

void RepulsionTable::rebuildRows() {
    std::vector<std::string> lockedNames;  // locks follow their obstacle across the rebuild
    for (size_t i = 0; i < m_rows.size() && i < m_rowNames.size(); ++i) {
        if (m_rows[i].lock->isChecked()) lockedNames.push_back(m_rowNames[i]);
    }
    // A held slider is deleted below without a release: end its drag.
    for (const Row& r : m_rows)
        if (r.slider->isSliderDown()) emit sliderDragged(false);
    m_table->clearSelection();
    m_table->setRowCount(0);  // deletes the rows' widgets
    m_rows.clear();
    m_rowNames.clear();
    const auto& obs = m_doc->scenario().obstacles;
    m_table->setRowCount(static_cast<int>(obs.size()));
    for (size_t i = 0; i < obs.size(); ++i) {
        const bool locked =
            std::find(lockedNames.begin(), lockedNames.end(), obs[i].name) != lockedNames.end();
        addRow(static_cast<int>(i), obs[i], locked);
    }
    fitHeight();
}

void RepulsionTable::addRow(int idx, const Obstacle& o, bool locked) {
    const QString name = QString::fromStdString(o.name);
    m_table->setItem(idx, NameColumn, new QTableWidgetItem(name));
    showShape(idx, o);
    auto* slider = new RepulsionSlider;
    slider->setMinimumWidth(70);
    m_table->setCellWidget(idx, SliderColumn, slider);
    auto* spin = new NumberBox;
    spin->setRange(-1000, 1000);
    spin->setMinimumWidth(95);
    spin->setFrame(false);
    spin->setToolTip(tr("Repulsion P: any value from -1000 to 1000, e.g. 1e-7 or -3.1e-6"));
    m_table->setCellWidget(idx, ValueColumn, spin);
    auto* lockCell = new QWidget;  // the box centred in its cell
    auto* lockLay = new QHBoxLayout(lockCell);
    lockLay->setContentsMargins(0, 0, 0, 0);
    auto* lock = new QCheckBox(lockCell);
    lock->setToolTip(tr("Auto-tune keeps this P (it tunes only the unlocked obstacles)"));
    lock->setChecked(locked);
    lockLay->addWidget(lock, 0, Qt::AlignCenter);
    m_table->setCellWidget(idx, LockColumn, lockCell);
    m_rows.push_back({slider, spin, lock, 0});
    m_rowNames.push_back(o.name);
    connect(lock, &QCheckBox::toggled, this, &RepulsionTable::locksChanged);
    connectRow(idx);
}

void RepulsionTable::showShape(int idx, const Obstacle& o) {
    QTableWidgetItem* item = m_table->item(idx, NameColumn);
    item->setIcon(shapeIcon(o.shape));
    item->setData(Qt::UserRole, static_cast<int>(o.shape));
    item->setToolTip(
        tr("%1: %2").arg(QString::fromStdString(o.name), QString::fromLatin1(shapeName(o.shape))));
}

void RepulsionTable::connectRow(int idx) {
    const Row& row = m_rows[static_cast<size_t>(idx)];
    RepulsionSlider* slider = row.slider;
    NumberBox* spin = row.spin;
    connect(slider, &QSlider::sliderPressed, this, [this, idx] {
        m_rows[static_cast<size_t>(idx)].mergeKey = m_doc->newMergeKey();
        emit sliderDragged(true);
    });
    connect(slider, &QSlider::sliderReleased, this, [this] { emit sliderDragged(false); });
    connect(slider, &RepulsionSlider::edited, this, [this, idx, slider](double p, bool step) {
        // One slider drag = one undo step, and so is a run of key or wheel steps; a set value is its own.
        const int key = slider->isSliderDown() ? m_rows[static_cast<size_t>(idx)].mergeKey
                        : step                 ? m_doc->stepMergeKey(slider)
                                               : 0;
        m_doc->setRepulsion(idx, p, key);
    });
    connect(spin, &QDoubleSpinBox::valueChanged, this, [this, idx, spin](double v) {
        m_doc->setRepulsion(idx, v, spin->isStepping() ? m_doc->stepMergeKey(spin) : 0);
    });
}

void RepulsionTable::fitHeight() {
    // Every row up to kVisibleRows, then the table scrolls (the Planner settings below stay in reach).
    const int rows = std::min(m_table->rowCount(), kVisibleRows);
    const int h = m_table->horizontalHeader()->sizeHint().height() +
                  rows * m_table->verticalHeader()->defaultSectionSize() + 2 * m_table->frameWidth();
    m_table->setFixedHeight(h);
}

void RepulsionTable::applyFilter() {
    const auto& obs = m_doc->scenario().obstacles;
    const QString text = m_filter->text();
    for (int i = 0; i < m_table->rowCount() && i < static_cast<int>(obs.size()); ++i) {
        const bool hide = !matchesRepulsionFilter(obs[static_cast<size_t>(i)], text);
        m_table->setRowHidden(i, hide);
        if (hide)
            m_table->selectionModel()->select(m_table->model()->index(i, 0),
                                              QItemSelectionModel::Deselect | QItemSelectionModel::Rows);
    }
    updateSelectionBar();
}

void RepulsionTable::updateSelectionBar() {
    const auto shown = shownObstacles().size();
    const auto selected = selectedObstacles().size();
    m_shown->setText(tr("%1 of %2").arg(shown).arg(m_table->rowCount()));
    m_selected->setText(tr("%1 selected").arg(selected));
    m_set->setEnabled(selected > 0);
    m_selectShown->setEnabled(shown > 0);
}

void RepulsionTable::refresh() {
    const Scenario& s = m_doc->scenario();
    bool same = m_rowNames.size() == s.obstacles.size();
    for (size_t i = 0; same && i < s.obstacles.size(); ++i) same = m_rowNames[i] == s.obstacles[i].name;
    if (!same) rebuildRows();
    for (size_t i = 0; i < s.obstacles.size(); ++i) {
        Row& r = m_rows[i];
        const int idx = static_cast<int>(i);
        if (m_table->item(idx, NameColumn)->data(Qt::UserRole).toInt() !=
            static_cast<int>(s.obstacles[i].shape))
            showShape(idx, s.obstacles[i]);  // the property table turned it into another shape
        const double p = s.obstacles[i].repulsion;
        if (sliderToRepulsion(r.slider->value()) != p && !r.slider->isSliderDown())
            r.slider->showRepulsion(p);
        if (r.spin->value() != p) {
            const QSignalBlocker b(r.spin);
            r.spin->setValue(p);
        }
    }
    applyFilter();  // a shape may have changed, and the filter reads shapes
}

}  // namespace hppm::ui
