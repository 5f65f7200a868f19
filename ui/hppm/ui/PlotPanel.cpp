#include "hppm/ui/PlotPanel.h"

#include <qcustomplot.h>

#include <QStyle>
#include <QTabWidget>
#include <QToolButton>
#include <QVBoxLayout>
#include <algorithm>
#include <cmath>

namespace hppm::ui {

namespace {

QColor seriesColor(int i) {
    static const QColor colors[] = {QColor(31, 119, 180),  QColor(255, 127, 14),  QColor(44, 160, 44),
                                    QColor(214, 39, 40),   QColor(148, 103, 189), QColor(140, 86, 75),
                                    QColor(227, 119, 194), QColor(127, 127, 127), QColor(188, 189, 34),
                                    QColor(23, 190, 207)};
    return colors[i % 10];
}

}  // namespace

PlotPanel::PlotPanel(QWidget* parent) : QWidget(parent), m_tabs(new QTabWidget(this)) {
    auto* lay = new QVBoxLayout(this);
    lay->setContentsMargins(0, 0, 0, 0);
    lay->addWidget(m_tabs);
    const QStringList titles{tr("Joint angles"), tr("Per-step change"), tr("λ along the path")};
    const QStringList ylabels{tr("w_k (rad)"), tr("|Δw_k| per sphere (rad)"), tr("λ")};
    for (int i = 0; i < 3; ++i) {
        auto* p = new QCustomPlot(m_tabs);
        p->setMinimumHeight(160);
        p->xAxis->setLabel(tr("path row"));  // rebuild() relabels for the seconds axis
        p->yAxis->setLabel(ylabels[i]);
        p->legend->setVisible(i < 2);
        QFont lf = p->legend->font();
        lf.setPointSize(7);
        p->legend->setFont(lf);
        p->legend->setRowSpacing(-3);
        if (i < 2) {
            // The legend sits right of the axes so it never hides a curve.
            p->axisRect()->insetLayout()->take(p->legend);
            p->axisRect()->insetLayout()->simplify();
            p->plotLayout()->addElement(0, 1, p->legend);
            p->plotLayout()->setColumnStretchFactor(1, 0.001);
        }
        p->setPlottingHint(QCP::phFastPolylines, true);
        auto* line = new QCPItemStraightLine(p);
        line->setPen(QPen(QColor(200, 0, 0), 1.2, Qt::DashLine));
        line->point1->setCoords(0, 0);
        line->point2->setCoords(0, 1);
        connect(p, &QCustomPlot::mousePress, this, [this, p](QMouseEvent* e) {
            if (m_rows == 0) return;
            const int f = frameAt(p->xAxis->pixelToCoord(e->position().x()));
            setCursorFrame(f);
            emit frameRequested(f);
        });
        m_plots.push_back(p);
        m_lines.push_back(line);
        m_tabs->addTab(p, titles[i]);
    }
    m_dirty.assign(m_plots.size(), false);
    m_axisToggle = new QToolButton(m_tabs);
    m_axisToggle->setObjectName(QStringLiteral("plotXAxisToggle"));
    m_axisToggle->setCheckable(true);
    // A button that looks like one (a raised frame and an icon), not a label in the tab bar's corner.
    m_axisToggle->setAutoRaise(false);
    m_axisToggle->setToolButtonStyle(Qt::ToolButtonTextBesideIcon);
    m_axisToggle->setIcon(style()->standardIcon(QStyle::SP_BrowserReload));
    connect(m_axisToggle, &QToolButton::toggled, this,
            [this](bool on) { setXAxis(on ? XAxis::Seconds : XAxis::Rows); });
    m_tabs->setCornerWidget(m_axisToggle, Qt::TopRightCorner);
    updateToggle();
    // Hidden plots are replotted when their tab is shown, so a new result costs one replot, not three.
    connect(m_tabs, &QTabWidget::currentChanged, this, [this](int i) {
        if (i >= 0 && m_dirty[static_cast<size_t>(i)]) {
            m_dirty[static_cast<size_t>(i)] = false;
            m_plots[static_cast<size_t>(i)]->replot();
        }
    });
}

void PlotPanel::replotShown(bool immediate) {
    for (size_t i = 0; i < m_plots.size(); ++i) {
        if (static_cast<int>(i) == m_tabs->currentIndex()) {
            m_plots[i]->replot(immediate ? QCustomPlot::rpImmediateRefresh : QCustomPlot::rpQueuedReplot);
            m_dirty[i] = false;
        } else {
            m_dirty[i] = true;
        }
    }
}

QCustomPlot* PlotPanel::currentPlot() const {
    return m_plots[static_cast<size_t>(std::max(0, m_tabs->currentIndex()))];
}

int PlotPanel::graphCount(int i) const {
    int n = 0;
    QCustomPlot* p = plot(i);
    for (int g = 0; g < p->graphCount(); ++g) n += p->graph(g)->dataCount() > 0 ? 1 : 0;
    return n;
}

void PlotPanel::clear() {
    for (QCustomPlot* p : m_plots) p->clearGraphs();
    m_shown.reset();
    m_failed.reset();
    m_shownTimes.clear();
    m_failedTimes.clear();
    m_rows = 0;
    m_hasFailed = false;
    m_stale = false;
    replotShown(true);
}

void PlotPanel::setResult(const PlanResult& r, const std::vector<std::string>& names) {
    setResults(&r, false, nullptr, names);
}

void PlotPanel::setRowTimer(RowTimer timer) {
    m_timer = std::move(timer);
    updateToggle();
    if (m_axis == XAxis::Seconds) rebuild();
}

void PlotPanel::setXAxis(XAxis axis) {
    if (axis == m_axis) return;
    m_axis = axis;
    updateToggle();
    rebuild();
}

void PlotPanel::updateToggle() {
    const QSignalBlocker b(m_axisToggle);
    const bool secs = m_axis == XAxis::Seconds;
    m_axisToggle->setChecked(secs);
    m_axisToggle->setEnabled(static_cast<bool>(m_timer));
    m_axisToggle->setText(secs ? tr("x: seconds") : tr("x: rows"));
    m_axisToggle->setIcon(style()->standardIcon(QStyle::SP_BrowserReload));
    m_axisToggle->setToolTip(
        !m_timer ? tr("The x axis is the path row (no robot profile to time the path)")
        : secs
            ? tr("x axis: the robot's time along the path, seconds (as the robot panel's profile moves it). "
                 "Click for path rows.")
            : tr("x axis: path rows (spheres). Click for the robot's time in seconds."));
}

void PlotPanel::addGraphs(int pi, const PlanResult& r, const std::vector<double>& times, Style style) {
    QCustomPlot* p = m_plots[static_cast<size_t>(pi)];
    const int rows = static_cast<int>(r.path.size());
    const int v = r.path.empty() ? 0 : static_cast<int>(r.path.front().size());
    QVector<double> x(rows);
    for (int i = 0; i < rows; ++i) x[i] = times.empty() ? i : times[static_cast<size_t>(i)];
    const int graphs = pi == 2 ? (rows > 0 ? 1 : 0) : v;
    for (int k = 0; k < graphs; ++k) {
        QVector<double> y(rows);
        for (int i = 0; i < rows; ++i) {
            const auto& row = r.path[static_cast<size_t>(i)];
            if (pi == 0) y[i] = row[k];
            if (pi == 1) y[i] = i == 0 ? 0.0 : std::abs(row[k] - r.path[static_cast<size_t>(i) - 1][k]);
            if (pi == 2) y[i] = r.lambda[static_cast<size_t>(i)];
        }
        QCPGraph* g = p->addGraph();
        g->setData(x, y, true);
        QColor c = pi == 2 ? QColor(0, 0, 0) : seriesColor(k);
        if (style != Style::Current) c.setAlpha(style == Style::Stale ? 90 : 170);
        g->setPen(style == Style::Failed ? QPen(c, 1.0, Qt::DashLine) : QPen(c, 1.4));
        g->setName(pi == 2 ? QStringLiteral("λ")
                           : (k < static_cast<int>(m_names.size())
                                  ? QString::fromStdString(m_names[static_cast<size_t>(k)])
                                  : QStringLiteral("w%1").arg(k + 1)));
        if (style == Style::Failed) g->setName(g->name() + tr(" (failed)"));
        // One legend entry per link. (Never an empty legend: QCustomPlot then squashes the plot's row.)
        if (style == Style::Failed && p->legend->itemCount() > k + 1) g->removeFromLegend();
    }
}

void PlotPanel::setResults(const PlanResult* shown, bool stale, const PlanResult* failed,
                           const std::vector<std::string>& names) {
    m_shown = shown ? std::optional<PlanResult>(*shown) : std::nullopt;
    m_failed = failed ? std::optional<PlanResult>(*failed) : std::nullopt;
    m_names = names;
    m_stale = shown && stale;
    rebuild();
}

void PlotPanel::rangeAxes(int pi, bool failedOnly, double xMax) {
    QCustomPlot* p = m_plots[static_cast<size_t>(pi)];
    if (failedOnly) {
        // A diverged curve: keep the picture readable.
        const QCPRange yr = p->yAxis->range();
        const double cap = pi == 2 ? 3.0 : 4 * M_PI;
        p->yAxis->setRange(std::max(yr.lower, -cap), std::min(yr.upper, cap));
    }
    if (pi == 2) {
        // λ = 1 is the goal line; show it even when the curve overshoots.
        p->yAxis->setRange(std::min(0.0, p->yAxis->range().lower) - 0.05,
                           std::max(1.0, p->yAxis->range().upper) + 0.05);
    } else {
        const QCPRange yr = p->yAxis->range();
        const double pad = std::max(1e-3, 0.06 * yr.size());
        p->yAxis->setRange(yr.lower - pad, yr.upper + pad);
    }
    p->xAxis->setRange(0, xMax);
}

void PlotPanel::rebuild() {
    const PlanResult* shown = m_shown ? &*m_shown : nullptr;
    const PlanResult* failed = m_failed ? &*m_failed : nullptr;
    m_rows = shown ? static_cast<int>(shown->path.size()) : 0;
    m_hasFailed = failed != nullptr;
    m_shownTimes.clear();
    m_failedTimes.clear();
    if (m_axis == XAxis::Seconds && m_timer && shown) {
        m_shownTimes = m_timer(shown->path);
        if (m_shownTimes.size() != shown->path.size()) m_shownTimes.clear();
        if (failed && !m_shownTimes.empty()) m_failedTimes = m_timer(failed->path);
        if (failed && m_failedTimes.size() != failed->path.size()) m_failedTimes.clear();
    }
    const bool secs = showsSeconds();
    const int failedRows = failed ? static_cast<int>(failed->path.size()) : 0;
    // In seconds, a failed attempt the profile cannot time is left out (it has no place on that axis).
    const bool drawFailed = failed && (!secs || !m_failedTimes.empty());
    const double xMax =
        secs ? std::max(m_shownTimes.back(), m_failedTimes.empty() ? 0.0 : m_failedTimes.back())
             : std::max({1, m_rows - 1, failedRows - 1});
    const PlanResult* any = shown ? shown : failed;
    const int v = any && !any->path.empty() ? static_cast<int>(any->path.front().size()) : 0;
    for (int pi = 0; pi < 3; ++pi) {
        QCustomPlot* p = m_plots[static_cast<size_t>(pi)];
        p->clearGraphs();
        p->xAxis->setLabel(secs ? tr("robot time (s)") : tr("path row"));
        if (shown) addGraphs(pi, *shown, m_shownTimes, m_stale ? Style::Stale : Style::Current);
        p->rescaleAxes();  // to the path the animation plays: a wild failed curve does not squash it
        if (drawFailed) addGraphs(pi, *failed, m_failedTimes, Style::Failed);
        if (!shown && failed) p->rescaleAxes();
        rangeAxes(pi, !shown && failed, std::max(xMax, 1e-3));
        p->legend->setVisible(pi < 2 && v <= 10 && v > 0);
    }
    moveCursor(std::max(0, m_rows - 1));
    replotShown(true);
}

double PlotPanel::xOf(int frame) const {
    if (m_shownTimes.empty()) return frame;
    return m_shownTimes[static_cast<size_t>(std::clamp(frame, 0, static_cast<int>(m_shownTimes.size()) - 1))];
}

int PlotPanel::frameAt(double x) const {
    if (m_rows == 0) return 0;
    if (m_shownTimes.empty()) return std::clamp(static_cast<int>(std::lround(x)), 0, m_rows - 1);
    // The row whose time is nearest x.
    const auto it = std::lower_bound(m_shownTimes.begin(), m_shownTimes.end(), x);
    int f = static_cast<int>(it - m_shownTimes.begin());
    if (f >= m_rows) return m_rows - 1;
    if (f > 0 && x - m_shownTimes[static_cast<size_t>(f) - 1] < m_shownTimes[static_cast<size_t>(f)] - x) --f;
    return f;
}

void PlotPanel::moveCursor(int frame) {
    m_cursor = frame;
    const double x = xOf(frame);
    for (QCPItemStraightLine* line : m_lines) {
        line->point1->setCoords(x, 0);
        line->point2->setCoords(x, 1);
    }
}

void PlotPanel::setCursorFrame(int frame) {
    moveCursor(frame);
    replotShown(false);  // queued: many frame changes per event-loop turn cost one replot
}

}  // namespace hppm::ui
