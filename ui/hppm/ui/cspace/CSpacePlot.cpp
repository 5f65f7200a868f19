#include "hppm/ui/cspace/CSpacePlot.h"

#include <qcustomplot.h>

#include <algorithm>
#include <cmath>

namespace hppm::ui {

namespace {

// The grid with each cell of `sp` cut into f x f: the fine cells tile the coarse ones, the first centre a
// fine half-cell inside the coarse cell.
GridSpec finerGrid(const GridSpec& sp, int f) {
    GridSpec fine = sp;
    fine.nx = sp.nx * f;
    fine.ny = sp.ny * f;
    fine.x0 = sp.x0 - 0.5 * sp.dx() + 0.5 * sp.dx() / f;
    fine.x1 = sp.x1 + 0.5 * sp.dx() - 0.5 * sp.dx() / f;
    fine.y0 = sp.y0 - 0.5 * sp.dy() + 0.5 * sp.dy() / f;
    fine.y1 = sp.y1 + 0.5 * sp.dy() - 0.5 * sp.dy() / f;
    return fine;
}

// Pale yellow (weak field, far from every pole) to dark red (near the singular points), so the grey mask,
// the black zero set and the blue path stay readable on top of it.
QCPColorGradient fieldGradient() {
    QCPColorGradient g;
    g.clearColorStops();
    g.setColorStopAt(0.0, QColor(255, 255, 229));
    g.setColorStopAt(0.25, QColor(254, 227, 145));
    g.setColorStopAt(0.5, QColor(254, 153, 41));
    g.setColorStopAt(0.75, QColor(204, 76, 2));
    g.setColorStopAt(1.0, QColor(102, 37, 6));
    g.setNanHandling(QCPColorGradient::nhLowestColor);
    return g;
}

QCPColorGradient signGradient() {
    QCPColorGradient g;
    g.clearColorStops();
    g.setColorStopAt(0.0, QColor(198, 219, 239));
    g.setColorStopAt(0.4999, QColor(198, 219, 239));
    g.setColorStopAt(0.5001, QColor(253, 208, 162));
    g.setColorStopAt(1.0, QColor(253, 208, 162));
    g.setLevelCount(2);
    return g;
}

// Robust colour range: the 2nd to 98th percentile of the finite values (poles would wash the map out).
QCPRange percentileRange(const std::vector<float>& v) {
    std::vector<float> f;
    f.reserve(v.size());
    for (float x : v) {
        if (std::isfinite(x)) f.push_back(x);
    }
    if (f.empty()) return QCPRange(0, 1);
    const auto lo = f.begin() + static_cast<std::ptrdiff_t>(0.02 * static_cast<double>(f.size() - 1));
    const auto hi = f.begin() + static_cast<std::ptrdiff_t>(0.98 * static_cast<double>(f.size() - 1));
    std::nth_element(f.begin(), lo, f.end());
    const double a = *lo;
    std::nth_element(f.begin(), hi, f.end());
    const double b = *hi;
    return b > a ? QCPRange(a, b) : QCPRange(a - 0.5, a + 0.5);
}

QCPColorMap* newMap(QCustomPlot* plot, const GridSpec& sp) {
    auto* m = new QCPColorMap(plot->xAxis, plot->yAxis);
    m->data()->setSize(sp.nx, sp.ny);
    m->data()->setRange(QCPRange(sp.x0, sp.x1), QCPRange(sp.y0, sp.y1));
    m->setInterpolate(false);
    m->setTightBoundary(false);
    return m;
}

QCPCurve* polyline(QCustomPlot* plot, const std::vector<std::vector<Vec2>>& lines, const QPen& pen,
                   const QString& name) {
    auto* c = new QCPCurve(plot->xAxis, plot->yAxis);
    QVector<double> t, x, y;
    double k = 0;
    for (const auto& line : lines) {
        if (!x.isEmpty()) {  // NaN breaks the curve between polylines
            t << k++;
            x << qQNaN();
            y << qQNaN();
        }
        for (const Vec2& p : line) {
            t << k++;
            x << p.x();
            y << p.y();
        }
    }
    c->setData(t, x, y, true);
    c->setPen(pen);
    c->setName(name);
    c->setLineStyle(QCPCurve::lsLine);
    return c;
}

QCPGraph* marker(QCustomPlot* plot, const std::vector<Vec2>& pts, QCPScatterStyle::ScatterShape shape,
                 const QColor& fill, double size, const QString& name) {
    auto* g = plot->addGraph(plot->xAxis, plot->yAxis);
    QVector<double> x, y;
    for (const Vec2& p : pts) {
        x << p.x();
        y << p.y();
    }
    g->setData(x, y);
    g->setLineStyle(QCPGraph::lsNone);
    g->setScatterStyle(QCPScatterStyle(shape, QPen(Qt::black, 1.2), QBrush(fill), size));
    g->setName(name);
    return g;
}

// A map of one colour, fully transparent: the caller sets each cell's alpha.
QCPColorMap* flatMap(QCustomPlot* p, const GridSpec& sp, const QColor& color) {
    QCPColorMap* m = newMap(p, sp);
    QCPColorGradient flat;
    flat.clearColorStops();
    flat.setColorStopAt(0, color);
    flat.setColorStopAt(1, color);
    m->setGradient(flat);
    m->setDataRange(QCPRange(0, 1));
    m->data()->fill(1.0);
    m->data()->fillAlpha(0);
    return m;
}

// A one-colour overlay: `color` with the given alpha over the cells that `cells` marks, transparent
// elsewhere.
QCPColorMap* cellOverlay(QCustomPlot* p, const CSpaceScene& scene, const std::vector<std::uint8_t>& cells,
                         const QColor& color, int alpha) {
    const CSpaceGrid& g = scene.grid;
    const GridSpec& sp = g.spec;
    QCPColorMap* m = flatMap(p, sp, color);
    for (int iy = 0; iy < scene.rowsDone; ++iy) {
        for (int ix = 0; ix < sp.nx; ++ix) {
            if (cells[g.index(ix, iy)]) m->data()->setAlpha(ix, iy, alpha);
        }
    }
    return m;
}

// Is slice point (x, y) outside some joint's range (on the outer side of a limit line)?
bool outsideLimits(const CSpaceScene& scene, double x, double y) {
    for (const SceneLine& l : scene.limitLines)
        if (l.a * x + l.b * y + l.c <= 0) return true;
    return false;
}

// Collision mask: grey where some link is within the margin of some obstacle, transparent elsewhere. Where
// the scene refined it (along the path, at the boundary), each cell is drawn from its sub-samples. Cells
// outside a joint's range are left to drawLimits (hatched, not grey): grey is a collision.
void drawMask(QCustomPlot* p, const CSpaceScene& scene) {
    const QColor grey(115, 115, 125);
    const int k = scene.maskRefine;
    QCPColorMap* m = nullptr;
    if (!scene.limitLines.empty()) {
        const CSpaceGrid& g = scene.grid;
        const GridSpec& sp = g.spec;
        const int f = std::max(k, 1);
        const GridSpec fine = finerGrid(sp, f);
        m = flatMap(p, fine, grey);
        auto put = [&](int fx, int fy, bool collides) {
            const bool out = outsideLimits(scene, fine.x(fx), fine.y(fy));
            m->data()->setAlpha(fx, fy, collides && !out ? 225 : 0);
        };
        for (int iy = 0; iy < scene.rowsDone; ++iy) {
            for (int ix = 0; ix < sp.nx; ++ix) {
                if (!g.mask[g.index(ix, iy)]) continue;
                for (int b = 0; b < f; ++b)
                    for (int a = 0; a < f; ++a) put(ix * f + a, iy * f + b, true);
            }
        }
        if (k > 1) {
            for (const RefinedCell& c : scene.refined) {
                for (int b = 0; b < k; ++b)
                    for (int a = 0; a < k; ++a)
                        put(c.ix * k + a, c.iy * k + b, c.sub[static_cast<size_t>(b * k + a)] != 0);
            }
        }
    } else if (k > 1) {
        const CSpaceGrid& g = scene.grid;
        const GridSpec& sp = g.spec;
        const GridSpec fine = finerGrid(sp, k);
        m = flatMap(p, fine, grey);
        for (int iy = 0; iy < scene.rowsDone; ++iy) {
            for (int ix = 0; ix < sp.nx; ++ix) {
                if (!g.mask[g.index(ix, iy)]) continue;
                for (int b = 0; b < k; ++b)
                    for (int a = 0; a < k; ++a) m->data()->setAlpha(ix * k + a, iy * k + b, 225);
            }
        }
        for (const RefinedCell& c : scene.refined) {
            for (int b = 0; b < k; ++b)
                for (int a = 0; a < k; ++a)
                    m->data()->setAlpha(c.ix * k + a, c.iy * k + b,
                                        c.sub[static_cast<size_t>(b * k + a)] ? 225 : 0);
        }
    } else {
        m = cellOverlay(p, scene, scene.grid.mask, grey, 225);
    }
    m->setName(QStringLiteral("collision (exact)"));
    // Legend entry: a grey square stands for the mask.
    auto* proxy = p->addGraph();
    proxy->setLineStyle(QCPGraph::lsNone);
    proxy->setScatterStyle(QCPScatterStyle(QCPScatterStyle::ssSquare, QPen(grey), QBrush(grey), 10));
    proxy->setName(QStringLiteral("collision (exact)"));
    m->removeFromLegend();
}

// The auto-tuner's channel: translucent green over the free cells reached from the start.
void drawChannel(QCustomPlot* p, const CSpaceScene& scene) {
    QCPColorMap* m = cellOverlay(p, scene, scene.channel, QColor(60, 170, 80), 110);
    m->removeFromLegend();
    auto* proxy = p->addGraph();
    proxy->setLineStyle(QCPGraph::lsNone);
    proxy->setScatterStyle(QCPScatterStyle(QCPScatterStyle::ssSquare, QPen(QColor(60, 170, 80)),
                                           QBrush(QColor(60, 170, 80, 110)), 10));
    proxy->setName(QStringLiteral("channel (free, from the start)"));
}

// The band below lambda = 0 that the tracker passes through (planner.lambda_min <= lambda < 0): lightly
// shaded, with its floor drawn as a dotted line, so the user sees where the curve may go.
void drawBand(QCustomPlot* p, const GridSpec& sp, double bandMin) {
    const QColor tint(70, 120, 210);
    auto* band = new QCPItemRect(p);
    band->topLeft->setCoords(sp.x0 - sp.dx(), 0.0);
    band->bottomRight->setCoords(sp.x1 + sp.dx(), bandMin);
    band->setPen(Qt::NoPen);
    band->setBrush(QColor(tint.red(), tint.green(), tint.blue(), 45));
    auto* floor = new QCPItemStraightLine(p);
    floor->point1->setCoords(0, bandMin);
    floor->point2->setCoords(1, bandMin);
    floor->setPen(QPen(tint.darker(140), 1.2, Qt::DotLine));
    auto* label = new QCPItemText(p);
    label->position->setType(QCPItemPosition::ptPlotCoords);
    label->position->setCoords(sp.x0, bandMin);
    label->setPositionAlignment(Qt::AlignLeft | Qt::AlignTop);
    label->setText(QStringLiteral(" λ = λ_min = %1").arg(bandMin));
    label->setColor(tint.darker(160));
    label->setFont(QFont(p->font().family(), 10));
    auto* proxy = p->addGraph();
    proxy->setLineStyle(QCPGraph::lsNone);
    proxy->setScatterStyle(QCPScatterStyle(QCPScatterStyle::ssSquare, QPen(tint.darker(140)),
                                           QBrush(QColor(tint.red(), tint.green(), tint.blue(), 60)), 10));
    proxy->setName(QStringLiteral("band λ_min ≤ λ < 0"));
}

// The lambda = 0 and lambda = 1 lines of the plane.
void drawPlaneLines(QCustomPlot* p, const GridSpec& sp) {
    for (double lam : {0.0, 1.0}) {
        auto* line = new QCPItemStraightLine(p);
        line->point1->setCoords(0, lam);
        line->point2->setCoords(1, lam);
        line->setPen(QPen(QColor(40, 40, 40), 1.2, Qt::DashLine));
        auto* label = new QCPItemText(p);
        label->position->setType(QCPItemPosition::ptPlotCoords);
        label->position->setCoords(sp.x0, lam);
        label->setPositionAlignment(Qt::AlignLeft | Qt::AlignBottom);
        label->setText(lam == 0 ? QStringLiteral(" λ = 0") : QStringLiteral(" λ = 1"));
        label->setFont(QFont(p->font().family(), 10));
    }
}

// The part of the line a x + b y + c = 0 inside the window (false when it misses it).
bool clipToWindow(const GridSpec& sp, const SceneLine& l, Vec2& from, Vec2& to) {
    std::vector<Vec2> hits;
    if (std::abs(l.b) > 1e-12) {
        for (const double x : {sp.x0, sp.x1}) {
            const double y = -(l.a * x + l.c) / l.b;
            if (y >= sp.y0 && y <= sp.y1) hits.emplace_back(x, y);
        }
    }
    if (std::abs(l.a) > 1e-12) {
        for (const double y : {sp.y0, sp.y1}) {
            const double x = -(l.b * y + l.c) / l.a;
            if (x >= sp.x0 && x <= sp.x1) hits.emplace_back(x, y);
        }
    }
    if (hits.size() < 2) return false;
    from = hits.front();
    to = hits.front();
    for (const Vec2& h : hits)
        if ((h - hits.front()).norm() > (to - from).norm()) to = h;
    return true;
}

// The line a x + b y + c = 0 across the plot, with its label near the window's left edge (or where it
// enters the window at the top or bottom); with `along` in (0, 1), at that fraction of its visible part.
void sceneLine(QCustomPlot* p, const GridSpec& sp, const SceneLine& l, const QPen& pen, const QColor& text,
               int pointSize, double along = 0) {
    auto* line = new QCPItemStraightLine(p);
    // Two points on a x + b y + c = 0.
    const Vec2 n(l.a, l.b);
    const Vec2 p0 = -l.c * n / n.squaredNorm();
    const Vec2 p1 = p0 + Vec2(-l.b, l.a);
    line->point1->setCoords(p0.x(), p0.y());
    line->point2->setCoords(p1.x(), p1.y());
    line->setPen(pen);
    auto* label = new QCPItemText(p);
    double lx = sp.x0 + 0.06 * (sp.x1 - sp.x0);
    double ly = std::abs(l.b) > 1e-12 ? -(l.a * lx + l.c) / l.b : 0.5 * (sp.y0 + sp.y1);
    if (ly < sp.y0 || ly > sp.y1) {
        ly = ly < sp.y0 ? sp.y0 + 0.06 * (sp.y1 - sp.y0) : sp.y1 - 0.06 * (sp.y1 - sp.y0);
        lx = std::abs(l.a) > 1e-12 ? -(l.b * ly + l.c) / l.a : lx;
    }
    Vec2 from, to;
    if (along > 0 && clipToWindow(sp, l, from, to)) {
        lx = from.x() + along * (to.x() - from.x());
        ly = from.y() + along * (to.y() - from.y());
    }
    label->position->setCoords(lx, ly);
    label->setText(l.label);
    label->setColor(text);
    label->setFont(QFont(p->font().family(), pointSize, QFont::Bold));
    label->setBrush(QColor(255, 255, 255, 200));
}

// The auxiliary lines l_k = 0 with their labels.
void drawAux(QCustomPlot* p, const CSpaceScene& scene) {
    const QColor auxColor(106, 61, 154);
    for (const SceneLine& l : scene.auxLines) {
        if (l.a != 0 || l.b != 0)
            sceneLine(p, scene.grid.spec, l, QPen(auxColor, 1.6, Qt::DashDotLine), auxColor, 11);
    }
    if (!scene.auxLines.empty()) {
        auto* proxy = p->addGraph();
        proxy->setPen(QPen(auxColor, 1.6, Qt::DashDotLine));
        proxy->setName(QStringLiteral("aux lines l_k = 0"));
    }
}

// The window's part where a x + b y + c <= 0 (outside a joint's range): the window rectangle clipped by the
// half-plane (Sutherland-Hodgman with one edge), counter-clockwise; empty when the window is inside.
std::vector<Vec2> outsidePart(const GridSpec& sp, const SceneLine& l) {
    const double x0 = sp.x0 - sp.dx(), x1 = sp.x1 + sp.dx(), y0 = sp.y0 - sp.dy(), y1 = sp.y1 + sp.dy();
    const std::vector<Vec2> box{{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}};
    auto f = [&](const Vec2& q) { return l.a * q.x() + l.b * q.y() + l.c; };
    std::vector<Vec2> out;
    for (size_t i = 0; i < box.size(); ++i) {
        const Vec2& u = box[i];
        const Vec2& v = box[(i + 1) % box.size()];
        const double fu = f(u), fv = f(v);
        if (fu <= 0) out.push_back(u);
        if ((fu < 0) != (fv < 0) && fu != fv) out.push_back(u + fu / (fu - fv) * (v - u));
    }
    return out;
}

// The joint limits: each bound a dashed line with its label (spread along the lines so that they do not sit
// on each other), the side outside the range hatched (it reads over the heatmap and the mask alike).
void drawLimits(QCustomPlot* p, const CSpaceScene& scene) {
    if (scene.limitLines.empty()) return;
    const QColor limitColor(0, 110, 130);
    const QBrush hatch(QColor(limitColor.red(), limitColor.green(), limitColor.blue(), 150),
                       Qt::BDiagPattern);
    const GridSpec& sp = scene.grid.spec;
    constexpr double kAlong[] = {0.2, 0.8, 0.35, 0.65, 0.5};
    for (size_t i = 0; i < scene.limitLines.size(); ++i) {
        const SceneLine& l = scene.limitLines[i];
        const std::vector<Vec2> part = outsidePart(sp, l);
        if (part.size() >= 3) {
            std::vector<Vec2> ring = part;
            ring.push_back(part.front());
            QCPCurve* c = polyline(p, {ring}, Qt::NoPen, QString());
            c->setBrush(hatch);
            c->removeFromLegend();
        }
        sceneLine(p, sp, l, QPen(limitColor, 1.8, Qt::DashLine), limitColor.darker(120), 9, kAlong[i % 5]);
    }
    auto* proxy = p->addGraph();
    proxy->setLineStyle(QCPGraph::lsNone);
    proxy->setScatterStyle(QCPScatterStyle(QCPScatterStyle::ssSquare, QPen(limitColor, 1.5), hatch, 10));
    proxy->setName(QStringLiteral("outside the joint limits"));
}

// Via, lambda = 1 crossing, start and goal markers.
void drawMarkers(QCustomPlot* p, const CSpaceScene& scene) {
    if (!scene.via.empty()) {
        marker(p, scene.via, QCPScatterStyle::ssSquare, QColor(255, 255, 255), 10, QStringLiteral("via"));
    }
    if (!scene.crossings.empty()) {
        marker(p, scene.crossings, QCPScatterStyle::ssCircle, QColor(255, 255, 255), 9,
               QStringLiteral("λ = 1 crossings"));
    }
    if (scene.start) {
        marker(p, {*scene.start}, QCPScatterStyle::ssCircle, QColor(227, 26, 28), 13,
               QStringLiteral("start"));
    }
    if (scene.goal) {
        marker(p, {*scene.goal}, QCPScatterStyle::ssDiamond, QColor(31, 120, 220), 15,
               QStringLiteral("goal"));
    }
}

}  // namespace

CSpacePlot::CSpacePlot(QCustomPlot* plot) : m_plot(plot) {
    plot->plotLayout()->insertRow(0);
    m_title = new QCPTextElement(plot, QString(), QFont(plot->font().family(), 10, QFont::Bold));
    plot->plotLayout()->addElement(0, 0, m_title);
    // The title's lines are wrapped to the plot's width before every replot (a resize replots): no line is
    // cut at the edge.
    m_wrap = QObject::connect(plot, &QCustomPlot::beforeReplot, plot, [this] { fitTitle(); });
}

CSpacePlot::~CSpacePlot() {
    QObject::disconnect(m_wrap);
}

void CSpacePlot::fitTitle() {
    // show() sets the raw title: a text other than the one wrapped here last is a new one.
    if (m_title->text() != m_wrapped) m_titleText = m_title->text();
    const QFontMetrics fm(m_title->font());
    // The title sits in the axis rect's column: the colour scale (about 90 px) is beside it.
    const int width = std::max(200, m_plot->width() - (m_scale ? 90 : 0) - 16);
    QStringList lines;
    for (const QString& para : m_titleText.split(QLatin1Char('\n'))) {
        QString line;
        for (const QString& word : para.split(QLatin1Char(' '), Qt::SkipEmptyParts)) {
            const QString next = line.isEmpty() ? word : line + QLatin1Char(' ') + word;
            if (!line.isEmpty() && fm.horizontalAdvance(next) > width) {
                lines << line;
                line = word;
            } else {
                line = next;
            }
        }
        lines << line;
    }
    m_wrapped = lines.join(QLatin1Char('\n'));
    if (m_wrapped != m_title->text()) m_title->setText(m_wrapped);
    fitLegend();
}

void CSpacePlot::fitLegend() {
    // Two columns when they fit the plot's width, else one: no entry is ever cut ("exact geometr").
    QCPLegend* legend = m_plot->legend;
    if (!legend->visible() || legend->layout() != m_plot->plotLayout()) return;
    const QFontMetrics fm(legend->font());
    int widest = 0;
    for (int i = 0; i < legend->itemCount(); ++i) {
        if (auto* item = qobject_cast<QCPPlottableLegendItem*>(legend->item(i)))
            widest = std::max(widest, fm.horizontalAdvance(item->plottable()->name()));
    }
    const int column = widest + legend->iconSize().width() + legend->iconTextPadding() + 24;
    const int wrap = 2 * column <= m_plot->width() - 16 ? 2 : 1;
    if (legend->wrap() != wrap) {
        legend->setWrap(wrap);
        legend->setFillOrder(legend->fillOrder(), true);  // re-flows the entries
    }
}

void CSpacePlot::placeLegend(bool shown) {
    // Inside the axes the legend covered the path, the goal and the collision region: it sits below them,
    // in two columns. Hidden, it leaves the layout, so it takes no room.
    QCustomPlot* p = m_plot;
    QCPLegend* legend = p->legend;
    if (legend->layout() && legend->layout() != p->plotLayout()) legend->layout()->take(legend);
    const bool placed = legend->layout() == p->plotLayout();
    if (!shown && placed) p->plotLayout()->take(legend);
    if (!shown) {
        p->plotLayout()->simplify();
        legend->setVisible(false);
        return;
    }
    if (!placed) {
        legend->setWrap(2);
        legend->setFillOrder(QCPLayoutGrid::foColumnsFirst);
        QFont f = legend->font();
        f.setPointSize(8);
        legend->setFont(f);
        legend->setRowSpacing(-2);
        legend->setBorderPen(Qt::NoPen);
        legend->setBrush(Qt::NoBrush);
        p->plotLayout()->addElement(2, 0, legend);
        p->plotLayout()->setRowStretchFactor(2, 0.001);
    }
    legend->setVisible(true);
}

// The heatmap (log10 |W| or the sign of g) and its colour scale, when the layers ask for one.
void CSpacePlot::drawHeat(const CSpaceScene& scene, const CSpaceLayers& layers) {
    QCustomPlot* p = m_plot;
    const CSpaceGrid& g = scene.grid;
    const GridSpec& sp = g.spec;
    const bool field = layers.heat == Heat::Field && !g.logField.empty();
    const bool sign = layers.heat == Heat::GSign && !g.g.empty();
    if (field || sign) {
        QCPColorMap* m = newMap(p, sp);
        for (int iy = 0; iy < scene.rowsDone; ++iy) {
            for (int ix = 0; ix < sp.nx; ++ix) {
                const size_t k = g.index(ix, iy);
                m->data()->setCell(ix, iy,
                                   field ? static_cast<double>(g.logField[k]) : (g.g[k] < 0 ? -1.0 : 1.0));
            }
        }
        m->setName(field ? QStringLiteral("log10|W|") : QStringLiteral("sign of g"));
        m->removeFromLegend();
        m_scale = new QCPColorScale(p);
        p->plotLayout()->addElement(1, 1, m_scale);
        m_scale->setType(QCPAxis::atRight);
        m_scale->axis()->setLabel(field ? QStringLiteral("log10 |W|  (singularity field)")
                                        : QStringLiteral("sign of g (blue < 0 < orange)"));
        // The map adopts the scale's gradient and range when attached, so set them after attaching.
        m->setColorScale(m_scale);
        m->setGradient(field ? fieldGradient() : signGradient());
        m->setDataRange(field ? percentileRange(g.logField) : QCPRange(-1, 1));
        auto* group = new QCPMarginGroup(p);
        p->axisRect()->setMarginGroup(QCP::msBottom | QCP::msTop, group);
        m_scale->setMarginGroup(QCP::msBottom | QCP::msTop, group);
    }
}

void CSpacePlot::show(const CSpaceScene& scene, const CSpaceLayers& layers) {
    QCustomPlot* p = m_plot;
    p->clearPlottables();
    p->clearItems();
    m_frame = nullptr;
    if (m_scale) {
        p->plotLayout()->remove(m_scale);
        m_scale = nullptr;
    }
    p->plotLayout()->simplify();
    QString title = scene.title;
    if (scene.rowsDone < scene.grid.spec.ny) title += QStringLiteral("  (computing…)");
    if (!scene.note.isEmpty() && layers.noteInTitle) title += QLatin1Char('\n') + scene.note;
    m_title->setText(title);
    const CSpaceGrid& g = scene.grid;
    const GridSpec& sp = g.spec;
    p->xAxis->setLabel(scene.xLabel);
    p->yAxis->setLabel(scene.yLabel);
    p->xAxis->setRange(sp.x0 - 0.5 * sp.dx(), sp.x1 + 0.5 * sp.dx());
    p->yAxis->setRange(sp.y0 - 0.5 * sp.dy(), sp.y1 + 0.5 * sp.dy());
    placeLegend(layers.legend);

    const bool complete = scene.rowsDone == sp.ny;
    drawHeat(scene, layers);
    if (layers.mask && !scene.grid.mask.empty()) drawMask(p, scene);
    if (layers.mask && scene.channel.size() == static_cast<size_t>(sp.nx) * static_cast<size_t>(sp.ny)) {
        drawChannel(p, scene);
    }
    if (complete && layers.markers && scene.planeLines) {
        if (scene.bandMin < 0) drawBand(p, sp, scene.bandMin);
        drawPlaneLines(p, sp);
    }
    if (complete && layers.aux) drawAux(p, scene);
    if (layers.markers) drawLimits(p, scene);
    if (complete && layers.zeroSet && !scene.zeroSetBlocked.empty()) {
        // Branches inside the collision region (loops around the poles) drawn faintly: the free ones matter.
        polyline(p, scene.zeroSetBlocked, QPen(QColor(30, 30, 30, 90), 1.0),
                 QStringLiteral("g = 0 (in collision)"));
    }
    if (complete && layers.zeroSet && !scene.zeroSet.empty()) {
        polyline(p, scene.zeroSet, QPen(QColor(0, 0, 0), 1.4), QStringLiteral("g = 0 (free)"));
    }
    if (layers.path && !scene.targetPath.empty()) {
        polyline(p, scene.targetPath, QPen(QColor(200, 0, 160), 2.4, Qt::DashLine),
                 QStringLiteral("auto-tune target path"));
    }
    if (layers.path && !scene.path.empty()) {
        polyline(p, scene.path, QPen(QColor(31, 120, 220), 2.4), QStringLiteral("tracked path"));
    }
    // The animation's frame: a hollow ring under the start and goal markers (at the last frame it sits on
    // the goal, which stays visible inside it), named in the legend.
    m_frame = p->addGraph();
    m_frame->setLineStyle(QCPGraph::lsNone);
    m_frame->setScatterStyle(
        QCPScatterStyle(QCPScatterStyle::ssCircle, QPen(QColor(0, 160, 60), 2.5), Qt::NoBrush, 22));
    m_frame->setName(QStringLiteral("current frame"));
    if (!layers.path) m_frame->removeFromLegend();
    if (layers.markers) drawMarkers(p, scene);
    p->replot(QCustomPlot::rpQueuedReplot);
}

void CSpacePlot::setFrame(const std::optional<Vec2>& pt) {
    if (!m_frame) return;
    if (pt) {
        m_frame->setData(QVector<double>{pt->x()}, QVector<double>{pt->y()});
    } else {
        m_frame->data()->clear();
    }
    m_plot->replot(QCustomPlot::rpQueuedReplot);
}

}  // namespace hppm::ui
