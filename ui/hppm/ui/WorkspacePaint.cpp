// The workspace view's drawing: grid, obstacles, poses, path, failed attempt, overlays and the legend.
#include <Eigen/Core>
#include <QPainter>
#include <QPainterPath>
#include <algorithm>
#include <cmath>

#include "hppm/geometry/TipGoal.h"
#include "hppm/geometry/Validity.h"
#include "hppm/model/Ik.h"
#include "hppm/model/Shape.h"
#include "hppm/ui/WorkspaceStyle.h"
#include "hppm/ui/WorkspaceView.h"

namespace hppm::ui {

using namespace workspace;

namespace {
double niceStep(double raw) {
    const double e = std::pow(10.0, std::floor(std::log10(raw)));
    const double m = raw / e;
    return (m < 1.5 ? 1 : m < 3.5 ? 2 : m < 7.5 ? 5 : 10) * e;
}

}  // namespace

std::vector<JointArc> jointLimitArcs(const Scenario& s, const Vec& w) {
    std::vector<JointArc> arcs;
    if (w.size() != s.dof() || !s.arm.hasLimits()) return arcs;
    std::vector<Vec2> bases, tips;
    s.arm.linkEnds(w, bases, tips);
    for (int k = 0; k < s.dof(); ++k) {
        const Link& l = s.arm.link(k);
        if (!l.limits) continue;
        const double ref = l.parent < 0 ? 0.0 : w[l.parent];
        const double r = s.arm.relativeAngle(w, k);
        arcs.push_back({k, bases[static_cast<size_t>(k)], ref + l.limits->lo, ref + l.limits->hi, w[k],
                        r > l.limits->lo && r < l.limits->hi});
    }
    return arcs;
}

void WorkspaceView::drawJointLimits(QPainter& p) const {
    const Scenario& s = m_doc->scenario();
    if (!s.arm.hasLimits()) return;
    const Vec* w = &s.start;
    if (m_drag == Drag::Pose) {
        w = m_dragPose == PoseKind::Start                ? &s.start
            : m_dragPose == PoseKind::Goal               ? &s.goal
            : m_dragVia < static_cast<int>(s.via.size()) ? &s.via[static_cast<size_t>(m_dragVia)]
                                                         : &s.start;
    } else if (m_result && !m_result->path.empty()) {
        w = &m_result->path[static_cast<size_t>(
            std::clamp<int>(m_frame, 0, static_cast<int>(m_result->path.size()) - 1))];
    }
    for (const JointArc& a : jointLimitArcs(s, *w)) {
        // A wedge at the joint, a third of the link long (16 to 40 px), out to the range's two ends.
        const double px = std::clamp(0.33 * s.arm.link(a.link).length * m_scale, 16.0, 40.0);
        const double r = px / m_scale;
        const int n = std::clamp(static_cast<int>(std::ceil((a.to - a.from) / 0.05)), 2, 400);
        QPainterPath wedge(toScreen(a.centre));
        for (int i = 0; i <= n; ++i) {
            const double t = a.from + (a.to - a.from) * i / n;
            wedge.lineTo(toScreen(a.centre + r * Vec2(std::cos(t), std::sin(t))));
        }
        wedge.closeSubpath();
        const QColor c = a.inside ? kLimitColor : kCollisionColor;
        QColor fill = c;
        fill.setAlpha(45);
        p.setPen(QPen(c, 1.2));
        p.setBrush(fill);
        p.drawPath(wedge);
        p.setBrush(Qt::NoBrush);
    }
}

void WorkspaceView::drawOverlays(QPainter& p) const {
    // The guide path and the planned approach: the arm at each given row (thin) and the end-effector trace of
    // the joint-space-linear motions between them (dashed); the live robot pose as a teal ghost.
    const Scenario& s = m_doc->scenario();
    auto draw = [&](const std::vector<Vec>& rows, const QColor& color, bool everyRow) {
        if (rows.empty()) return;
        std::vector<Vec> dense;
        for (size_t i = 0; i + 1 < rows.size(); ++i) {
            const Vec d = rows[i + 1] - rows[i];
            const int n = std::clamp(static_cast<int>(std::ceil(d.lpNorm<Eigen::Infinity>() / 0.05)), 1, 400);
            for (int k = 0; k < n; ++k) dense.push_back(rows[i] + (static_cast<double>(k) / n) * d);
        }
        dense.push_back(rows.back());
        QPolygonF line;
        for (const Vec2& t : tipTrace(dense)) line << toScreen(t);
        p.setPen(QPen(color, 1.6, Qt::DashLine));
        p.drawPolyline(line);
        QColor faint = color;
        faint.setAlpha(110);
        const size_t step = everyRow ? 1 : std::max<size_t>(1, rows.size() / 12);
        for (size_t i = 0; i < rows.size(); i += step) {
            if (rows[i].size() == s.dof()) drawArm(p, rows[i], faint, 1.2, false, false);
        }
    };
    draw(m_guide, QColor(190, 0, 170), true);
    draw(m_approach, QColor(30, 90, 220), false);
    if (m_robotPose.size() == s.dof()) drawArm(p, m_robotPose, QColor(0, 150, 150, 170), 3.0, false, false);
}

void WorkspaceView::drawArm(QPainter& p, const Vec& w, const QColor& color, double width, bool checkCollision,
                            bool fingersBrown) const {
    const Scenario& s = m_doc->scenario();
    if (w.size() != s.dof()) return;
    std::vector<Vec2> bases, tips;
    s.arm.linkEnds(w, bases, tips);
    std::vector<char> bad;
    if (checkCollision) bad = m_doc->validity().violatingLinks(w);  // the validity seam
    for (int l = 0; l < s.dof(); ++l) {
        const auto a = bases[static_cast<size_t>(l)], b = tips[static_cast<size_t>(l)];
        QColor c = fingersBrown && isFinger(s.arm, l) ? kGripperColor : color;
        double lw = width;
        if (checkCollision && bad[static_cast<size_t>(l)]) {
            c = kCollisionColor;
            lw = width + 1;
        }
        if (c == kCollisionColor) {
            // A yellow halo under a dashed red line: distinct from the (solid red) start pose.
            p.setPen(QPen(QColor(255, 220, 0), lw + 5, Qt::SolidLine, Qt::RoundCap));
            p.drawLine(toScreen(a), toScreen(b));
        }
        QPen pen(c, lw, c == kCollisionColor ? Qt::DashLine : Qt::SolidLine, Qt::RoundCap);
        p.setPen(pen);
        p.drawLine(toScreen(a), toScreen(b));
    }
    if (width >= 2) {
        p.setPen(QPen(color, 1.2));
        p.setBrush(Qt::white);
        const double r = std::max(2.0, width);
        p.drawEllipse(toScreen(s.arm.base()), r + 1, r + 1);
        for (int l = 0; l < s.dof(); ++l) p.drawEllipse(toScreen(tips[static_cast<size_t>(l)]), r, r);
        p.setBrush(Qt::NoBrush);
    }
}

void WorkspaceView::paintEvent(QPaintEvent*) {
    QPainter p(this);
    paintScene(p, size());
}

void WorkspaceView::paintScene(QPainter& p, const QSize& size) const {
    p.setRenderHint(QPainter::Antialiasing);
    p.fillRect(QRect(QPoint(0, 0), size), Qt::white);
    QFont small = p.font();
    small.setPointSizeF(8);
    p.setFont(small);
    drawGrid(p, size);
    drawObstacles(p);
    drawFailedAttempt(p);
    drawPath(p);
    drawOverlays(p);
    drawJointLimits(p);
    drawPosesAndFrame(p);
    drawTipTarget(p);
    drawAddShape(p);
    if (m_showLegend) drawLegend(p, size);
}

void WorkspaceView::drawGrid(QPainter& p, const QSize& size) const {
    // Grid and axes with labels in scenario units.
    const double step = niceStep(70.0 / m_scale);
    const Vec2 lo = toWorld(QPointF(0, size.height())), hi = toWorld(QPointF(size.width(), 0));
    for (double x = std::ceil(lo.x() / step) * step; x <= hi.x(); x += step) {
        const double sx = toScreen(Vec2(x, 0)).x();
        p.setPen(QPen(std::abs(x) < step * 1e-6 ? QColor(150, 150, 150) : QColor(232, 232, 232), 1));
        p.drawLine(QPointF(sx, 0), QPointF(sx, size.height() - 20));
        p.setPen(QColor(90, 90, 90));
        p.drawText(QRectF(sx - 30, size.height() - 18, 60, 16), Qt::AlignCenter,
                   QString::number(std::abs(x) < step * 1e-6 ? 0.0 : x, 'g', 4));
    }
    for (double y = std::ceil(lo.y() / step) * step; y <= hi.y(); y += step) {
        const double sy = toScreen(Vec2(0, y)).y();
        if (sy > size.height() - 28) continue;  // keep clear of the x labels
        p.setPen(QPen(std::abs(y) < step * 1e-6 ? QColor(150, 150, 150) : QColor(232, 232, 232), 1));
        p.drawLine(QPointF(34, sy), QPointF(size.width(), sy));
        p.setPen(QColor(90, 90, 90));
        p.drawText(QRectF(0, sy - 8, 31, 16), Qt::AlignRight | Qt::AlignVCenter,
                   QString::number(std::abs(y) < step * 1e-6 ? 0.0 : y, 'g', 4));
    }
    p.drawText(QRectF(size.width() - 160, size.height() - 34, 155, 14), Qt::AlignRight,
               tr("x, y in scenario units"));
}

void WorkspaceView::drawObstacles(QPainter& p) const {
    // Obstacles: the inflated margin dashed, the body filled; names in the middle.
    const Scenario& s = m_doc->scenario();
    for (size_t i = 0; i < s.obstacles.size(); ++i) {
        const Obstacle& o = s.obstacles[i];
        const QColor c = shapeColor(o.shape);
        QPolygonF poly;
        for (const Vec2& q : obstacleOutline(o, 0)) poly << toScreen(q);
        QColor fill = c;
        fill.setAlpha(90);
        p.setPen(QPen(c, o.shape == Shape::Wall ? 2.5 : 1.5));  // a wall of width 0 is its outline
        p.setBrush(fill);
        p.drawPolygon(poly);
        p.setBrush(Qt::NoBrush);
        if (s.planner.safetyMargin > 0) {
            QPolygonF infl;
            for (const Vec2& q : obstacleOutline(o, s.planner.safetyMargin)) infl << toScreen(q);
            p.setPen(QPen(c, 1, Qt::DashLine));
            p.drawPolygon(infl);
        }
        if (static_cast<int>(i) == m_selected) {
            p.setPen(QPen(kSelectColor, 2, Qt::DashLine));
            p.drawPolygon(poly);
            p.setPen(QPen(kSelectColor, 1));
            p.setBrush(Qt::white);
            // A round handle turns the obstacle; a square one resizes it or moves a corner or an end.
            for (const Handle& h : handles(static_cast<int>(i))) {
                const QPointF q = toScreen(h.at);
                const QRectF r(q.x() - kHandlePx / 2, q.y() - kHandlePx / 2, kHandlePx, kHandlePx);
                if (h.kind == HandleKind::Rotate) {
                    p.drawEllipse(r);
                } else {
                    p.drawRect(r);
                }
            }
            p.setBrush(Qt::NoBrush);
        }
        p.setPen(c.darker(150));
        const QPointF sc = toScreen(anchor(o));
        p.drawText(QRectF(sc.x() - 40, sc.y() - 8, 80, 16), Qt::AlignCenter, QString::fromStdString(o.name));
    }
}

void WorkspaceView::drawFailedAttempt(QPainter& p) const {
    // The failed attempt: its end-effector trace thin and dashed, and the pose it ended at, dashed. Not
    // animated. The trace is clipped to a generous box around the scene, so a wild curve stays a few lines.
    if (m_failedTrace.size() < 2) return;
    QPolygonF line;
    for (const Vec2& t : m_failedTrace) line << toScreen(t);
    p.save();
    p.setClipRect(QRectF(-0.5 * width(), -0.5 * height(), 2.0 * width(), 2.0 * height()));
    p.setPen(QPen(kFailedColor, 1.0, Qt::DashLine));
    p.drawPolyline(line);
    p.restore();
    if (m_failed && !m_failed->path.empty()) {
        const Scenario& s = m_doc->scenario();
        const Vec& w = m_failed->path.back();
        if (w.size() != s.dof()) return;
        std::vector<Vec2> bases, tips;
        s.arm.linkEnds(w, bases, tips);
        p.setPen(QPen(kFailedColor, 1.2, Qt::DashLine, Qt::RoundCap));
        for (int l = 0; l < s.dof(); ++l)
            p.drawLine(toScreen(bases[static_cast<size_t>(l)]), toScreen(tips[static_cast<size_t>(l)]));
    }
}

void WorkspaceView::drawPath(QPainter& p) const {
    // Trail of ghost poses every k rows (the paper's figures), then the end-effector trace. A stale path (the
    // last verified one, kept while the current plan failed) is drawn faded.
    const QColor trail = m_stale ? QColor(215, 225, 240) : QColor(185, 185, 185);
    if (m_result && m_showTrail && m_result->path.size() > 1) {
        const int n = static_cast<int>(m_result->path.size());
        const int k = std::max(1, n / 14);
        for (int r = 0; r < n; r += k)
            drawArm(p, m_result->path[static_cast<size_t>(r)], trail, 1.0, false, false);
    }
    if (m_trace.size() > 1) {
        QPolygonF line;
        for (const Vec2& t : m_trace) line << toScreen(t);
        p.setPen(QPen(m_stale ? kStaleColor : kPathColor, m_stale ? 2.4 : 1.6));
        p.drawPolyline(line);
    }
}

void WorkspaceView::drawPosesAndFrame(QPainter& p) const {
    // Poses: start red, goal blue, via orange; links in collision red and thicker.
    // Wider than the frame arm drawn on top, so the goal stays visible when the arm reaches it.
    const Scenario& s = m_doc->scenario();
    drawArm(p, s.start, kStartColor, 4.0, true, false);
    for (const Vec& w : s.via) drawArm(p, w, kViaColor, 4.0, true, false);
    drawArm(p, s.goal, kGoalColor, 4.0, true, false);

    // The animation frame: black links, brown gripper fingers, with its singular points (faded when stale).
    if (m_result && !m_result->path.empty()) {
        const Vec& w = m_result->path[static_cast<size_t>(
            std::clamp<int>(m_frame, 0, static_cast<int>(m_result->path.size()) - 1))];
        drawArm(p, w, m_stale ? kStaleColor : kPathColor, 2.0, !m_stale, !m_stale);
        if (m_showSingular && w.size() == s.dof()) {
            std::vector<Vec2> bases, tips;
            s.arm.linkEnds(w, bases, tips);
            p.setPen(Qt::NoPen);
            p.setBrush(m_stale ? QColor(0, 150, 60, 90) : QColor(0, 150, 60));
            for (int l = 0; l < s.dof(); ++l) {
                const int n = l < static_cast<int>(s.planner.pointsPerLink.size())
                                  ? s.planner.pointsPerLink[static_cast<size_t>(l)]
                                  : 1;
                for (int k = 1; k <= n; ++k) {
                    const Vec2 q = bases[static_cast<size_t>(l)] +
                                   (static_cast<double>(k) / n) *
                                       (tips[static_cast<size_t>(l)] - bases[static_cast<size_t>(l)]);
                    p.drawEllipse(toScreen(q), 2.2, 2.2);
                }
            }
            p.setBrush(Qt::NoBrush);
        }
    }
    if (m_ghost) drawArm(p, *m_ghost, QColor(0, 160, 200, 160), 2.5, false, false);
}

void WorkspaceView::drawTipTarget(QPainter& p) const {
    const Scenario& s = m_doc->scenario();
    const TipTarget* t = s.goalTip();
    if (t == nullptr || s.goal.size() != s.dof()) return;
    const QPointF at = toScreen(t->tip);
    const int link = targetLink(s.arm, *t);
    const QPointF reached = toScreen(linkTips(s.arm, s.goal)[static_cast<size_t>(link)]);
    const bool met = QLineF(at, reached).length() < 1.0;
    if (!met) {  // out of reach: the goal pose points at it
        p.setPen(QPen(kCollisionColor, 1.5, Qt::DashLine));
        p.drawLine(reached, at);
    }
    const QColor c = met ? kGoalColor : kCollisionColor;
    p.setPen(QPen(c, 2));
    p.setBrush(Qt::NoBrush);
    p.drawEllipse(at, 7, 7);
    p.drawLine(at - QPointF(11, 0), at - QPointF(4, 0));
    p.drawLine(at + QPointF(4, 0), at + QPointF(11, 0));
    p.drawLine(at - QPointF(0, 11), at - QPointF(0, 4));
    p.drawLine(at + QPointF(0, 4), at + QPointF(0, 11));
    if (t->heading) {  // the fixed heading: a short arrow along the link's angle
        const QPointF d(std::cos(*t->heading), -std::sin(*t->heading));
        p.drawLine(at, at + 18 * d);
    }
}

void WorkspaceView::drawAddShape(QPainter& p) const {
    // The shape being added.
    if (m_tool == Tool::AddPolygon && !m_polygonClicks.empty()) {
        // The corners so far and the cursor, and the polygon they would make (their convex hull).
        std::vector<Vec2> pts = m_polygonClicks;
        pts.push_back(m_dragWorld);
        QPolygonF hull;
        for (const Vec2& q : convexHull(pts)) hull << toScreen(q);
        p.setPen(QPen(kSelectColor, 1.5, Qt::DashLine));
        p.drawPolygon(hull);
        p.setPen(QPen(kSelectColor, 1));
        p.setBrush(Qt::white);
        for (const Vec2& q : m_polygonClicks) {
            const QPointF c = toScreen(q);
            p.drawRect(QRectF(c.x() - kHandlePx / 2, c.y() - kHandlePx / 2, kHandlePx, kHandlePx));
        }
        p.setBrush(Qt::NoBrush);
        return;
    }
    if (m_drag != Drag::Add) return;
    QPolygonF poly;
    for (const Vec2& q : outline(drawnShape(toolShape(), m_pressWorld, m_dragWorld), 0)) poly << toScreen(q);
    p.setPen(QPen(kSelectColor, 1.5, Qt::DashLine));
    p.drawPolygon(poly);
}

std::vector<WorkspaceView::LegendItem> WorkspaceView::legendItems() const {
    std::vector<LegendItem> items{
        {kCircleColor, tr("circle obstacle"), true, false},
        {kSuperColor, tr("superellipse obstacle"), true, false},
        {kStartColor, tr("start pose"), false, false},
        {kGoalColor, m_doc->scenario().goalTip() ? tr("goal pose (⊕ tip target)") : tr("goal pose"), false,
         false},
        {kPathColor, tr("arm at frame / path"), false, false},
        {kGripperColor, tr("gripper"), false, false},
        {QColor(0, 150, 60), tr("singular points"), true, false},
        {kCollisionColor, tr("collision (dashed)"), false, true}};
    // Walls and polygons only when the scene has some (the paper's scenes keep the paper's legend).
    const auto& obs = m_doc->scenario().obstacles;
    auto has = [&](Shape k) {
        return std::any_of(obs.begin(), obs.end(), [k](const Obstacle& o) { return o.shape == k; });
    };
    const bool walls = has(Shape::Wall);
    if (walls) items.insert(items.begin() + 2, {kWallColor, tr("wall"), false, false});
    if (has(Shape::Polygon))
        items.insert(items.begin() + (walls ? 3 : 2), {kPolygonColor, tr("polygon obstacle"), true, false});
    if (m_doc->scenario().arm.hasLimits()) items.push_back({kLimitColor, tr("joint limits"), true, false});
    if (m_stale) items.push_back({kStaleColor, tr("last verified path"), false, false});
    if (m_failed) items.push_back({kFailedColor, tr("failed attempt"), false, true});
    if (!m_guide.empty()) items.push_back({QColor(190, 0, 170), tr("Auto-tune guide path"), false, true});
    if (!m_approach.empty()) items.push_back({QColor(30, 90, 220), tr("planned approach"), false, true});
    if (m_robotPose.size() > 0) items.push_back({QColor(0, 150, 150), tr("robot (live)"), false, false});
    return items;
}

QRectF WorkspaceView::legendRect(const QSize& size) const {
    const QFontMetrics fm(legendFont());
    const double lw = 150, lh = 8 + static_cast<double>(legendItems().size()) * (fm.height() + 2);
    const bool left = m_legendCorner == Qt::TopLeftCorner || m_legendCorner == Qt::BottomLeftCorner;
    const bool bottom = m_legendCorner == Qt::BottomLeftCorner || m_legendCorner == Qt::BottomRightCorner;
    // Clear of the axis labels on the left and at the bottom.
    const double x = left ? 40 : size.width() - lw - 8;
    const double y = bottom ? size.height() - lh - 40 : 8;
    return {x, y, lw, lh};
}

QFont WorkspaceView::legendFont() const {
    QFont small = font();
    small.setPointSizeF(8);
    return small;
}

void WorkspaceView::drawLegend(QPainter& p, const QSize& size) const {
    const std::vector<LegendItem> items = legendItems();
    const QFontMetrics fm(legendFont());
    p.setFont(legendFont());
    const QRectF box = legendRect(size);
    p.setPen(QColor(200, 200, 200));
    p.setBrush(QColor(255, 255, 255, 225));
    p.drawRect(box);
    p.setBrush(Qt::NoBrush);
    double y = box.top() + 4;
    for (const LegendItem& it : items) {
        const double cy = y + fm.height() / 2.0;
        if (it.fill) {
            QColor f = it.color;
            f.setAlpha(110);
            p.setPen(it.color);
            p.setBrush(f);
            p.drawEllipse(QPointF(box.left() + 14, cy), 5, 5);
            p.setBrush(Qt::NoBrush);
        } else {
            p.setPen(QPen(it.color, it.dashed ? 1.5 : 3, it.dashed ? Qt::DashLine : Qt::SolidLine));
            p.drawLine(QPointF(box.left() + 6, cy), QPointF(box.left() + 22, cy));
        }
        p.setPen(QColor(40, 40, 40));
        p.drawText(QRectF(box.left() + 28, y, box.width() - 30, fm.height()), Qt::AlignVCenter, it.text);
        y += fm.height() + 2;
    }
}

}  // namespace hppm::ui
