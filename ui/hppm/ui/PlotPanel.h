#pragma once
// Plots of a planned path (QCustomPlot): joint angles w_k, their per-step change and lambda along the path,
// with a cursor at the animation frame. Clicking a plot asks to jump there. The x axis is the path row, or
// the robot's time in seconds (the toggle above the plots) when a RowTimer can time the path.

#include <QWidget>
#include <optional>

#include "hppm/method/Planner.h"
#include "hppm/ui/RowTimer.h"

class QCustomPlot;
class QCPItemStraightLine;
class QTabWidget;
class QToolButton;

namespace hppm::ui {

class PlotPanel : public QWidget {
    Q_OBJECT
public:
    enum class XAxis { Rows, Seconds };

    explicit PlotPanel(QWidget* parent = nullptr);

    /// Times the paths for the seconds axis; null (the default) leaves only the rows axis.
    void setRowTimer(RowTimer timer);
    /// The axis asked for. Seconds falls back to rows while the path on show cannot be timed.
    void setXAxis(XAxis axis);
    XAxis xAxis() const { return m_axis; }
    /// True when the plots are drawn against the robot's time now.
    bool showsSeconds() const { return !m_shownTimes.empty(); }
    /// The rows / seconds toggle above the plots.
    QToolButton* xAxisToggle() const { return m_axisToggle; }

    /// Replots from a result; `names` are the link names (one graph each).
    void setResult(const PlanResult& r, const std::vector<std::string>& names);
    /// Replots `shown` (the path the animation plays; faded when `stale`: the last verified path kept while
    /// the current plan failed) and `failed` (thin, dashed, not clickable). Either may be null.
    void setResults(const PlanResult* shown, bool stale, const PlanResult* failed,
                    const std::vector<std::string>& names);
    /// A failed attempt is drawn / the path shown is stale.
    bool showsFailed() const { return m_hasFailed; }
    bool showsStale() const { return m_stale; }
    void clear();
    /// Path row under the cursor line (the animation frame).
    int cursorFrame() const { return m_cursor; }
    /// The three plots: 0 joint angles, 1 per-step change, 2 lambda.
    QCustomPlot* plot(int i) const { return m_plots[static_cast<size_t>(i)]; }
    int plotCount() const { return static_cast<int>(m_plots.size()); }
    QCustomPlot* currentPlot() const;
    /// Number of graphs with data in plot i (for tests and checks).
    int graphCount(int i) const;

public slots:
    void setCursorFrame(int frame);

signals:
    /// The user clicked at path row `frame`.
    void frameRequested(int frame);

private:
    enum class Style { Current, Stale, Failed };
    void addGraphs(int plot, const PlanResult& r, const std::vector<double>& times, Style style);
    /// Draws the stored results against the current axis.
    void rebuild();
    void rangeAxes(int plot, bool failedOnly, double xMax);
    void updateToggle();
    /// The x coordinate of row `frame` of the path on show, and back (nearest row).
    double xOf(int frame) const;
    int frameAt(double x) const;
    void moveCursor(int frame);
    /// Replots the visible plot and marks the others for a replot when their tab is shown.
    void replotShown(bool immediate);

    QTabWidget* m_tabs;
    QToolButton* m_axisToggle = nullptr;
    RowTimer m_timer;
    XAxis m_axis = XAxis::Rows;
    std::optional<PlanResult> m_shown;
    std::optional<PlanResult> m_failed;
    std::vector<std::string> m_names;
    std::vector<double> m_shownTimes;   // robot time of each shown row while the axis is seconds, else empty
    std::vector<double> m_failedTimes;  // the same for the failed attempt
    std::vector<QCustomPlot*> m_plots;
    std::vector<QCPItemStraightLine*> m_lines;
    std::vector<bool> m_dirty;
    int m_cursor = 0;
    int m_rows = 0;
    bool m_hasFailed = false;
    bool m_stale = false;
};

}  // namespace hppm::ui
