#include "hppm/ui/PlotPanel.h"

#include <qcustomplot.h>

#include <QTabWidget>
#include <QVBoxLayout>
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
        p->xAxis->setLabel(tr("path row (sphere)"));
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
            const double x = p->xAxis->pixelToCoord(e->position().x());
            const int f = std::clamp(static_cast<int>(std::lround(x)), 0, m_rows - 1);
            setCursorFrame(f);
            emit frameRequested(f);
        });
        m_plots.push_back(p);
        m_lines.push_back(line);
        m_tabs->addTab(p, titles[i]);
    }
    m_dirty.assign(m_plots.size(), false);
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
    m_rows = 0;
    m_hasFailed = false;
    m_stale = false;
    replotShown(true);
}

void PlotPanel::setResult(const PlanResult& r, const std::vector<std::string>& names) {
    setResults(&r, false, nullptr, names);
}

void PlotPanel::addGraphs(int pi, const PlanResult& r, const std::vector<std::string>& names, Style style) {
    QCustomPlot* p = m_plots[static_cast<size_t>(pi)];
    const int rows = static_cast<int>(r.path.size());
    const int v = r.path.empty() ? 0 : static_cast<int>(r.path.front().size());
    QVector<double> x(rows);
    for (int i = 0; i < rows; ++i) x[i] = i;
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
                           : (k < static_cast<int>(names.size())
                                  ? QString::fromStdString(names[static_cast<size_t>(k)])
                                  : QStringLiteral("w%1").arg(k + 1)));
        if (style == Style::Failed) g->setName(g->name() + tr(" (failed)"));
        // One legend entry per link. (Never an empty legend: QCustomPlot then squashes the plot's row.)
        if (style == Style::Failed && p->legend->itemCount() > k + 1) g->removeFromLegend();
    }
}

void PlotPanel::setResults(const PlanResult* shown, bool stale, const PlanResult* failed,
                           const std::vector<std::string>& names) {
    m_rows = shown ? static_cast<int>(shown->path.size()) : 0;
    m_hasFailed = failed != nullptr;
    m_stale = shown && stale;
    const int failedRows = failed ? static_cast<int>(failed->path.size()) : 0;
    const PlanResult* any = shown ? shown : failed;
    const int v = any && !any->path.empty() ? static_cast<int>(any->path.front().size()) : 0;
    for (int pi = 0; pi < 3; ++pi) {
        QCustomPlot* p = m_plots[static_cast<size_t>(pi)];
        p->clearGraphs();
        if (shown) addGraphs(pi, *shown, names, stale ? Style::Stale : Style::Current);
        p->rescaleAxes();  // to the path the animation plays: a wild failed curve does not squash it
        if (failed) addGraphs(pi, *failed, names, Style::Failed);
        if (!shown && failed) {
            p->rescaleAxes();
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
        p->xAxis->setRange(0, std::max({1, m_rows - 1, failedRows - 1}));
        p->legend->setVisible(pi < 2 && v <= 10 && v > 0);
    }
    moveCursor(std::max(0, m_rows - 1));
    replotShown(true);
}

void PlotPanel::moveCursor(int frame) {
    m_cursor = frame;
    for (QCPItemStraightLine* line : m_lines) {
        line->point1->setCoords(frame, 0);
        line->point2->setCoords(frame, 1);
    }
}

void PlotPanel::setCursorFrame(int frame) {
    moveCursor(frame);
    replotShown(false);  // queued: many frame changes per event-loop turn cost one replot
}

}  // namespace hppm::ui
