#include "hppm/ui/ParameterPanel.h"

#include <QCheckBox>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QFormLayout>
#include <QGroupBox>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QPushButton>
#include <QSignalBlocker>
#include <QSlider>
#include <QSpinBox>
#include <QTableWidget>
#include <QVBoxLayout>
#include <algorithm>
#include <cmath>
#include <iterator>
#include <type_traits>

#include "hppm/method/Homotopy.h"
#include "hppm/ui/RepulsionTable.h"
#include "hppm/ui/widgets/NumberBox.h"

namespace hppm::ui {

int repulsionToSlider(double p) {
    if (p == 0 || !std::isfinite(p)) return 0;
    const double u = std::clamp((std::log10(std::abs(p)) + 7.0) / 10.0, 0.0, 1.0);
    const int mag = 1 + static_cast<int>(std::lround(u * 999));
    return p < 0 ? -mag : mag;
}

double sliderToRepulsion(int pos) {
    if (pos == 0) return 0;
    const int a = std::min(1000, std::abs(pos));
    const double mag = std::pow(10.0, -7.0 + 10.0 * (a - 1) / 999.0);
    // Round to 3 significant digits so slider values read cleanly in the spin box and the file.
    const double scale = std::pow(10.0, std::floor(std::log10(mag)) - 2);
    const double rounded = std::round(mag / scale) * scale;
    return pos < 0 ? -rounded : rounded;
}

ParameterPanel::ParameterPanel(ScenarioDocument* doc, QWidget* parent) : QWidget(parent), m_doc(doc) {
    auto* lay = new QVBoxLayout(this);
    lay->setContentsMargins(4, 4, 4, 4);

    auto* rep = new QGroupBox(tr("Repulsion P per obstacle (signed, log scale)"), this);
    auto* repLay = new QVBoxLayout(rep);
    m_repulsion = new RepulsionTable(doc, rep);
    repLay->addWidget(m_repulsion);
    lay->addWidget(rep);
    connect(m_repulsion, &RepulsionTable::locksChanged, this, &ParameterPanel::locksChanged);
    connect(m_repulsion, &RepulsionTable::sliderDragged, this, &ParameterPanel::sliderDragged);

    auto* pl = new QGroupBox(tr("Planner"), this);
    auto* form = new QFormLayout(pl);
    m_points = new StepSpinBox(pl);
    m_points->setRange(1, Limits::kMaxPointsPerLink);
    m_points->setKeyboardTracking(false);
    m_points->setToolTip(tr("Singular points on every link (sets all links)"));
    form->addRow(tr("Points per link"), m_points);
    addSettingEditors(pl, form);
    lay->addWidget(pl);

    auto* aux = new QGroupBox(tr("Aux rows a_kj (eq. 24)"), this);
    auto* auxLay = new QVBoxLayout(aux);
    m_aux = new QTableWidget(aux);
    m_aux->horizontalHeader()->setDefaultSectionSize(46);
    m_aux->horizontalHeader()->setSectionResizeMode(QHeaderView::ResizeToContents);  // values never cut
    m_aux->verticalHeader()->setDefaultSectionSize(20);
    m_aux->setMinimumHeight(80);
    m_aux->setMaximumHeight(150);
    auxLay->addWidget(m_aux);
    auto* regen = new QPushButton(tr("Regenerate (default rows)"), aux);
    regen->setToolTip(tr("Replace the rows by the default ones for the current start and goal"));
    auxLay->addWidget(regen);
    lay->addWidget(aux);
    lay->addStretch(1);

    // A run of steps (arrows, buttons, wheel) of one box is one undo step; a typed value is its own.
    connect(m_points, &QSpinBox::valueChanged, this, [this](int n) {
        // Every link gets the count (links may have had different counts).
        const auto links = static_cast<size_t>(m_doc->scenario().dof());
        editPlanner([links, n](PlannerSettings& p) { p.pointsPerLink.assign(links, n); },
                    tr("Points per link"), m_points->isStepping() ? m_points : nullptr);
    });
    connect(m_aux, &QTableWidget::cellChanged, this, [this](int r, int c) {
        bool ok = false;
        const double val = m_aux->item(r, c)->text().toDouble(&ok);
        PlannerSettings p = m_doc->scenario().planner;
        Mat a = p.aux ? *p.aux : defaultAux(m_doc->scenario().start, m_doc->scenario().goal);
        if (!ok || !std::isfinite(val) || r >= a.rows() || c >= a.cols()) {
            refresh();
            return;
        }
        a(r, c) = val;
        p.aux = a;
        m_doc->setPlanner(p, tr("Aux row %1").arg(r + 1));
    });
    connect(regen, &QPushButton::clicked, this, [this] {
        PlannerSettings p = m_doc->scenario().planner;
        p.aux = defaultAux(m_doc->scenario().start, m_doc->scenario().goal);
        m_doc->setPlanner(p, tr("Regenerate aux rows"));
    });
    connect(m_doc, &ScenarioDocument::changed, this, &ParameterPanel::refresh);
    refresh();
}

QSlider* ParameterPanel::repulsionSlider(int i) const {
    return m_repulsion->slider(i);
}

QDoubleSpinBox* ParameterPanel::repulsionSpin(int i) const {
    return m_repulsion->spin(i);
}

QCheckBox* ParameterPanel::lockBox(int i) const {
    return m_repulsion->lockBox(i);
}

std::vector<bool> ParameterPanel::repulsionLocks() const {
    return m_repulsion->locks();
}

void ParameterPanel::setRepulsionLocked(int i, bool locked) {
    m_repulsion->setLocked(i, locked);
}

namespace {

// The tracker's choices as the panel names them.
struct TrackingItem {
    Tracking tracking;
    const char* label;
};
constexpr TrackingItem kTrackingItems[] = {
    {Tracking::Plane, QT_TRANSLATE_NOOP("hppm::ui::ParameterPanel", "Plane (2 unknowns)")},
    {Tracking::FullBroyden, QT_TRANSLATE_NOOP("hppm::ui::ParameterPanel", "Full, Broyden")},
    {Tracking::FullNewton, QT_TRANSLATE_NOOP("hppm::ui::ParameterPanel", "Full, Newton")}};

// An editor's smallest value: the range's lower end, or above an open one the smallest value the row's
// `decimals` write (a sphere radius of 0.0001).
double spinMinimum(const setting::Range<double>& r) {
    return r.openLo ? r.lo + std::pow(10.0, -r.decimals) : r.lo;
}

}  // namespace

void ParameterPanel::addSettingEditors(QWidget* parent, QFormLayout* form) {
    auto* checks = new QGridLayout;  // the switches, two to a row, below the values
    int nChecks = 0;
    forEachFileSetting([&](const auto& row) {
        using T = typename std::decay_t<decltype(row)>::Type;
        const QString label = tr(row.label);
        const auto member = row.member;
        QWidget* w = nullptr;
        std::function<void(const PlannerSettings&)> show;
        if constexpr (std::is_same_v<T, double>) {
            auto* b = new NumberBox(parent);  // steps by a tenth of the value's decade
            b->setRange(spinMinimum(row.rule), row.rule.hi);
            connect(b, &QDoubleSpinBox::valueChanged, this, [this, b, member, label](double x) {
                editPlanner([&](PlannerSettings& p) { p.*member = x; }, label, b->isStepping() ? b : nullptr);
            });
            show = [b, member](const PlannerSettings& p) { b->setValue(p.*member); };
            w = b;
        } else if constexpr (std::is_same_v<T, int>) {
            auto* b = new StepSpinBox(parent);
            b->setRange(row.rule.lo, row.rule.hi);
            b->setKeyboardTracking(false);
            connect(b, &QSpinBox::valueChanged, this, [this, b, member, label](int x) {
                editPlanner([&](PlannerSettings& p) { p.*member = x; }, label, b->isStepping() ? b : nullptr);
            });
            show = [b, member](const PlannerSettings& p) { b->setValue(p.*member); };
            w = b;
        } else if constexpr (std::is_same_v<T, bool>) {
            auto* b = new QCheckBox(label, parent);
            connect(b, &QCheckBox::toggled, this, [this, member, label](bool x) {
                editPlanner([&](PlannerSettings& p) { p.*member = x; }, label);
            });
            show = [b, member](const PlannerSettings& p) { b->setChecked(p.*member); };
            w = b;
        } else {
            auto* b = new QComboBox(parent);
            for (const TrackingItem& it : kTrackingItems) b->addItem(tr(it.label));
            connect(b, &QComboBox::currentIndexChanged, this, [this, member, label](int i) {
                if (i < 0 || i >= static_cast<int>(std::size(kTrackingItems))) return;
                const Tracking t = kTrackingItems[i].tracking;
                editPlanner([&](PlannerSettings& p) { p.*member = t; }, label);
            });
            show = [b, member](const PlannerSettings& p) {
                for (int i = 0; i < static_cast<int>(std::size(kTrackingItems)); ++i)
                    if (kTrackingItems[i].tracking == p.*member) b->setCurrentIndex(i);
            };
            w = b;
        }
        w->setObjectName(QString::fromLatin1(row.key));
        w->setToolTip(QString::fromUtf8(row.help));
        if constexpr (std::is_same_v<T, bool>) {
            checks->addWidget(w, nChecks / 2, nChecks % 2);
            ++nChecks;
        } else {
            form->addRow(label, w);
        }
        m_settings.push_back({row.key, w, std::move(show)});
    });
    form->addRow(checks);
}

QWidget* ParameterPanel::settingEditor(const std::string& key) const {
    for (const SettingEditor& e : m_settings)
        if (e.key == key) return e.widget;
    return nullptr;
}

QDoubleSpinBox* ParameterPanel::radiusSpin() const {
    return qobject_cast<QDoubleSpinBox*>(settingEditor("sphere_radius"));
}

void ParameterPanel::editPlanner(const std::function<void(PlannerSettings&)>& set, const QString& text,
                                 const QObject* stepper) {
    PlannerSettings p = m_doc->scenario().planner;
    set(p);
    m_doc->setPlanner(p, text, stepper ? m_doc->stepMergeKey(stepper) : 0);
}

void ParameterPanel::rebuildAux() {
    const Scenario& s = m_doc->scenario();
    const Mat a = s.planner.aux ? *s.planner.aux : defaultAux(s.start, s.goal);
    const QSignalBlocker block(m_aux);
    m_aux->setRowCount(static_cast<int>(a.rows()));
    m_aux->setColumnCount(static_cast<int>(a.cols()));
    for (int r = 0; r < a.rows(); ++r) {
        for (int c = 0; c < a.cols(); ++c) {
            auto* it = m_aux->item(r, c);
            if (it == nullptr) {
                it = new QTableWidgetItem;
                m_aux->setItem(r, c, it);
            }
            // Round-off beside the row's other entries (7.8e-17 next to 1) reads as 0.
            const double rowMax = a.row(r).cwiseAbs().maxCoeff();
            it->setText(formatNumber(a(r, c), 6, 1e-12 * std::max(1.0, rowMax)));
            it->setForeground(s.planner.aux ? QColor(0, 0, 0) : QColor(120, 120, 120));
        }
    }
    m_aux->setToolTip(s.planner.aux ? tr("The scenario's own rows")
                                    : tr("Default rows (not stored in the file)"));
}

void ParameterPanel::refresh() {
    m_repulsion->refresh();
    const PlannerSettings& p = m_doc->scenario().planner;
    {
        const QSignalBlocker b(m_points);
        m_points->setValue(p.pointsPerLink.empty() ? 1 : p.pointsPerLink.front());
    }
    for (const SettingEditor& e : m_settings) {
        const QSignalBlocker b(e.widget);
        e.show(p);
    }
    rebuildAux();
}

}  // namespace hppm::ui
