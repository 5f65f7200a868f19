#include "hppm/ui/WorkspaceView.h"

#include <Eigen/Geometry>
#include <QKeyEvent>
#include <QMouseEvent>
#include <QPainter>
#include <QPainterPath>
#include <QWheelEvent>
#include <cmath>

#include "hppm/geometry/Validity.h"
#include "hppm/io/ScenarioJson.h"
#include "hppm/model/Ik.h"

namespace hppm::ui {

namespace {

// The paper's colour convention, plus a few of our own for editing.
const QColor kCircleColor(128, 0, 160);
const QColor kSuperColor(120, 120, 120);
const QColor kStartColor(215, 25, 28);
const QColor kGoalColor(30, 80, 220);
const QColor kViaColor(230, 140, 0);
const QColor kPathColor(0, 0, 0);
const QColor kGripperColor(139, 69, 19);
const QColor kCollisionColor(255, 0, 0);
const QColor kSelectColor(0, 170, 220);
const QColor kStaleColor(120, 150, 200, 150);  // the last verified path, kept as a ghost
const QColor kFailedColor(200, 60, 0, 200);    // a failed attempt: thin, dashed
constexpr double kHandlePx = 6;
constexpr double kJointPickPx = 8;

double niceStep(double raw) {
    const double e = std::pow(10.0, std::floor(std::log10(raw)));
    const double m = raw / e;
    return (m < 1.5 ? 1 : m < 3.5 ? 2 : m < 7.5 ? 5 : 10) * e;
}

bool insideObstacle(const Obstacle& o, const Vec2& p) {
    return ImplicitObstacle::from(o, 0.0).value(p.x(), p.y()) <= 0;
}

}  // namespace

std::vector<Vec2> obstacleOutline(const Obstacle& o, double margin, int segments) {
    std::vector<Vec2> pts;
    pts.reserve(static_cast<size_t>(segments));
    for (int i = 0; i < segments; ++i) {
        const double t = 2 * M_PI * i / segments;
        const double c = std::cos(t), s = std::sin(t);
        if (o.shape == Shape::Circle) {
            pts.emplace_back(o.center + (o.radius + margin) * Vec2(c, s));
        } else {
            // x = a sgn(cos t)|cos t|^(2/e): the standard parametrisation of |x/a|^e + |y/b|^e = 1.
            const double k = 2.0 / o.exponent;
            pts.emplace_back(
                o.center.x() + (o.semiAxes.x() + margin) * std::copysign(std::pow(std::abs(c), k), c),
                o.center.y() + (o.semiAxes.y() + margin) * std::copysign(std::pow(std::abs(s), k), s));
        }
    }
    return pts;
}

std::optional<PoseCollision> poseCollision(const Scenario& s, const Vec& w) {
    if (w.size() != s.dof()) return std::nullopt;
    // The validity seam: what validation rejects is drawn in collision.
    const Violation v = Validity::forScenario(s).firstViolation(w);
    if (v.valid()) return std::nullopt;
    return v;
}

QString violationText(const Scenario& s, const Violation& v) {
    auto link = [&](int t) {
        return t >= 0 && t < s.dof() ? QString::fromStdString(s.arm.link(t).name) : QStringLiteral("?");
    };
    switch (v.kind) {
        case Constraint::None:
            return {};
        case Constraint::Obstacle:
            return QObject::tr("link %1 collides with %2")
                .arg(link(v.link),
                     v.obstacle >= 0 && static_cast<size_t>(v.obstacle) < s.obstacles.size()
                         ? QString::fromStdString(s.obstacles[static_cast<size_t>(v.obstacle)].name)
                         : QStringLiteral("?"));
        case Constraint::JointMin:
            return QObject::tr("joint %1 is below its minimum").arg(link(v.link));
        case Constraint::JointMax:
            return QObject::tr("joint %1 is above its maximum").arg(link(v.link));
        case Constraint::Links:
            return QObject::tr("links %1 and %2 collide").arg(link(v.link), link(v.otherLink));
    }
    return {};
}

WorkspaceView::WorkspaceView(ScenarioDocument* doc, QWidget* parent) : QWidget(parent), m_doc(doc) {
    setMinimumSize(320, 240);
    setMouseTracking(true);
    setFocusPolicy(Qt::StrongFocus);
    setAttribute(Qt::WA_OpaquePaintEvent);
    connect(m_doc, &ScenarioDocument::changed, this, &WorkspaceView::onDocumentChanged);
    onDocumentChanged();
}

void WorkspaceView::onDocumentChanged() {
    if (m_selected >= static_cast<int>(m_doc->scenario().obstacles.size())) setSelectedObstacle(-1);
    // A repulsion change alters nothing drawn until its re-plan arrives: skip the repaint, which would
    // compete with the worker for the CPU and delay the result.
    Scenario now = m_doc->scenario();
    for (Obstacle& o : now.obstacles) o.repulsion = 0;
    if (m_drawnGeometry && io::identical(*m_drawnGeometry, now)) return;
    m_drawnGeometry = std::move(now);
    updateCollisions();
    update();
}

void WorkspaceView::updateCollisions() {
    const Scenario& s = m_doc->scenario();
    QStringList parts;
    auto check = [&](const Vec& w, const QString& what) {
        if (w.size() != s.dof()) return;
        const Violation v = m_doc->validity().firstViolation(w);
        if (!v.valid()) parts << tr("%1: %2").arg(what, violationText(s, v));
    };
    check(s.start, tr("start"));
    check(s.goal, tr("goal"));
    for (size_t i = 0; i < s.via.size(); ++i) check(s.via[i], tr("via %1").arg(i + 1));
    const QString text = parts.join(QStringLiteral("; "));
    if (text != m_collisionText) {
        m_collisionText = text;
        emit collisionMessage(text);
    }
}

std::vector<Vec2> WorkspaceView::tipTrace(const PlanResult& r) const {
    return tipTrace(r.path);
}

std::vector<Vec2> WorkspaceView::tipTrace(const std::vector<Vec>& rows) const {
    const Scenario& s = m_doc->scenario();
    const int ee = endEffectorLink(s.arm);
    std::vector<Vec2> trace;
    trace.reserve(rows.size());
    for (const Vec& w : rows) {
        if (w.size() != s.dof() || !w.allFinite()) continue;
        trace.push_back(linkTips(s.arm, w)[static_cast<size_t>(ee)]);
    }
    return trace;
}

void WorkspaceView::setResult(const PlanResult& r) {
    m_result = r;
    m_trace = tipTrace(r);
    m_frame = std::max(0, static_cast<int>(r.path.size()) - 1);
    update();
}

void WorkspaceView::clearResult() {
    m_result.reset();
    m_trace.clear();
    m_frame = 0;
    m_stale = false;
    clearFailedAttempt();
    update();
}

void WorkspaceView::setResultStale(bool stale) {
    if (stale == m_stale) return;
    m_stale = stale;
    update();
}

void WorkspaceView::setFailedAttempt(const PlanResult& r) {
    m_failed = r;
    m_failedTrace = tipTrace(r);
    update();
}

void WorkspaceView::clearFailedAttempt() {
    if (!m_failed && m_failedTrace.empty()) return;
    m_failed.reset();
    m_failedTrace.clear();
    update();
}

void WorkspaceView::setLegendCorner(Qt::Corner c) {
    m_legendCorner = c;
    update();
}

void WorkspaceView::setFrame(int f) {
    if (!m_result) return;
    const int c = std::clamp(f, 0, std::max(0, static_cast<int>(m_result->path.size()) - 1));
    if (c == m_frame) return;
    m_frame = c;
    update();
}

void WorkspaceView::setOverlay(Overlay which, std::vector<hppm::Vec> rows) {
    (which == Overlay::Guide ? m_guide : m_approach) = std::move(rows);
    update();
}

const std::vector<hppm::Vec>& WorkspaceView::overlay(Overlay which) const {
    return which == Overlay::Guide ? m_guide : m_approach;
}

void WorkspaceView::setRobotPose(const hppm::Vec& w) {
    m_robotPose = w;
    update();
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

void WorkspaceView::setGhostPose(const hppm::Vec& w) {
    m_ghost = w;
    update();
}

void WorkspaceView::clearGhostPose() {
    m_ghost.reset();
    update();
}

void WorkspaceView::setTool(Tool t) {
    if (t == m_tool) return;
    m_tool = t;
    setCursor(t == Tool::Select ? Qt::ArrowCursor : Qt::CrossCursor);
    emit toolChanged(t);
}

void WorkspaceView::setSelectedObstacle(int index) {
    if (index >= static_cast<int>(m_doc->scenario().obstacles.size())) index = -1;
    if (index == m_selected) return;
    m_selected = index;
    emit selectionChanged(index);
    update();
}

void WorkspaceView::setShowSingularPoints(bool on) {
    m_showSingular = on;
    update();
}

void WorkspaceView::setShowTrail(bool on) {
    m_showTrail = on;
    update();
}

void WorkspaceView::setShowLegend(bool on) {
    m_showLegend = on;
    update();
}

void WorkspaceView::fitToView() {
    const Scenario& s = m_doc->scenario();
    Eigen::AlignedBox2d box;
    box.extend(s.arm.base());
    auto addPose = [&](const Vec& w) {
        if (w.size() != s.dof()) return;
        for (const Vec2& t : linkTips(s.arm, w)) box.extend(t);
    };
    addPose(s.start);
    addPose(s.goal);
    for (const Vec& w : s.via) addPose(w);
    for (const Vec2& t : m_trace) box.extend(t);
    for (const Obstacle& o : s.obstacles) {
        const Vec2 h = halfExtents(o) + Vec2::Constant(s.planner.safetyMargin);
        box.extend(o.center - h);
        box.extend(o.center + h);
    }
    const Vec2 size = box.sizes().cwiseMax(Vec2(1.0, 1.0));
    m_center = box.center();
    const double w = std::max(100, width() - 70), h = std::max(100, height() - 50);
    m_scale = 0.9 * std::min(w / size.x(), h / size.y());
    m_userView = false;
    update();
}

QPointF WorkspaceView::toScreen(const Vec2& p) const {
    // Leave room on the left and bottom for the axis labels.
    const double cx = 35 + (width() - 35) / 2.0, cy = (height() - 25) / 2.0;
    return {cx + (p.x() - m_center.x()) * m_scale, cy - (p.y() - m_center.y()) * m_scale};
}

Vec2 WorkspaceView::toWorld(const QPointF& p) const {
    const double cx = 35 + (width() - 35) / 2.0, cy = (height() - 25) / 2.0;
    return {m_center.x() + (p.x() - cx) / m_scale, m_center.y() - (p.y() - cy) / m_scale};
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

std::vector<QPointF> WorkspaceView::handles(int obstacle) const {
    const auto& obs = m_doc->scenario().obstacles;
    if (obstacle < 0 || obstacle >= static_cast<int>(obs.size())) return {};
    const Obstacle& o = obs[static_cast<size_t>(obstacle)];
    if (o.shape == Shape::Circle) return {toScreen(o.center + Vec2(o.radius, 0))};
    return {toScreen(o.center + Vec2(o.semiAxes.x(), 0)), toScreen(o.center + Vec2(0, o.semiAxes.y()))};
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
    drawPosesAndFrame(p);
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
        const QColor c = o.shape == Shape::Circle ? kCircleColor : kSuperColor;
        QPolygonF poly;
        for (const Vec2& q : obstacleOutline(o, 0)) poly << toScreen(q);
        QColor fill = c;
        fill.setAlpha(90);
        p.setPen(QPen(c, 1.5));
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
            for (const QPointF& h : handles(static_cast<int>(i))) {
                p.drawRect(QRectF(h.x() - kHandlePx / 2, h.y() - kHandlePx / 2, kHandlePx, kHandlePx));
            }
            p.setBrush(Qt::NoBrush);
        }
        p.setPen(c.darker(150));
        const QPointF sc = toScreen(o.center);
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

void WorkspaceView::drawAddShape(QPainter& p) const {
    // The shape being added.
    if (m_drag != Drag::Add) return;
    Obstacle o;
    o.shape = m_tool == Tool::AddCircle ? Shape::Circle : Shape::Superellipse;
    o.center = m_pressWorld;
    o.radius = std::max(1e-3, (m_dragWorld - m_pressWorld).norm());
    o.semiAxes = (m_dragWorld - m_pressWorld).cwiseAbs().cwiseMax(Vec2(1e-3, 1e-3));
    QPolygonF poly;
    for (const Vec2& q : obstacleOutline(o, 0)) poly << toScreen(q);
    p.setPen(QPen(kSelectColor, 1.5, Qt::DashLine));
    p.drawPolygon(poly);
}

std::vector<WorkspaceView::LegendItem> WorkspaceView::legendItems() const {
    std::vector<LegendItem> items{{kCircleColor, tr("circle obstacle"), true, false},
                                  {kSuperColor, tr("superellipse obstacle"), true, false},
                                  {kStartColor, tr("start pose"), false, false},
                                  {kGoalColor, tr("goal pose"), false, false},
                                  {kPathColor, tr("arm at frame / path"), false, false},
                                  {kGripperColor, tr("gripper"), false, false},
                                  {QColor(0, 150, 60), tr("singular points"), true, false},
                                  {kCollisionColor, tr("collision (dashed)"), false, true}};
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

void WorkspaceView::resizeEvent(QResizeEvent*) {
    if (!m_userView) fitToView();
}

void WorkspaceView::mousePressEvent(QMouseEvent* e) {
    setFocus();
    m_pressPos = e->position();
    m_pressWorld = toWorld(e->position());
    m_dragWorld = m_pressWorld;
    if (e->button() == Qt::MiddleButton || (e->button() == Qt::RightButton)) {
        m_drag = Drag::Pan;
        m_pressCenter = m_center;
        return;
    }
    if (e->button() != Qt::LeftButton) return;
    const Scenario& s = m_doc->scenario();
    if (m_showLegend && legendRect(size()).contains(e->position())) {
        m_drag = Drag::Legend;  // dropped in the nearest corner on release
        setCursor(Qt::ClosedHandCursor);
        return;
    }
    if (m_tool != Tool::Select) {
        m_drag = Drag::Add;
        return;
    }
    // 1. Resize handles of the selected obstacle.
    const auto hs = handles(m_selected);
    for (size_t i = 0; i < hs.size(); ++i) {
        if (QLineF(hs[i], e->position()).length() <= kHandlePx) {
            const Obstacle& o = s.obstacles[static_cast<size_t>(m_selected)];
            m_drag = o.shape == Shape::Circle ? Drag::ResizeRadius : (i == 0 ? Drag::ResizeA : Drag::ResizeB);
            m_mergeKey = m_doc->newMergeKey();
            return;
        }
    }
    // 2. Joints of the start, via and goal poses (dragging moves the chain by inverse kinematics).
    auto pickJoint = [&](const Vec& w, PoseKind kind, int via) {
        if (w.size() != s.dof()) return false;
        const auto tips = linkTips(s.arm, w);
        for (int l = s.dof() - 1; l >= 0; --l) {
            if (QLineF(toScreen(tips[static_cast<size_t>(l)]), e->position()).length() <= kJointPickPx) {
                m_drag = Drag::Pose;
                m_dragPose = kind;
                m_dragVia = via;
                m_dragLink = l;
                m_mergeKey = m_doc->newMergeKey();
                return true;
            }
        }
        return false;
    };
    if (pickJoint(s.goal, PoseKind::Goal, 0) || pickJoint(s.start, PoseKind::Start, 0)) return;
    for (size_t i = 0; i < s.via.size(); ++i) {
        if (pickJoint(s.via[i], PoseKind::Via, static_cast<int>(i))) return;
    }
    // 3. An obstacle body: select it and move it. The topmost (last drawn) wins.
    for (int i = static_cast<int>(s.obstacles.size()) - 1; i >= 0; --i) {
        if (insideObstacle(s.obstacles[static_cast<size_t>(i)], m_pressWorld)) {
            setSelectedObstacle(i);
            m_drag = Drag::MoveObstacle;
            m_grabOffset = s.obstacles[static_cast<size_t>(i)].center - m_pressWorld;
            m_mergeKey = m_doc->newMergeKey();
            return;
        }
    }
    // 4. Empty space: deselect and pan.
    setSelectedObstacle(-1);
    m_drag = Drag::Pan;
    m_pressCenter = m_center;
}

void WorkspaceView::mouseMoveEvent(QMouseEvent* e) {
    const Vec2 w = toWorld(e->position());
    emit cursorMoved(w.x(), w.y());
    m_dragWorld = w;
    const Scenario& s = m_doc->scenario();
    switch (m_drag) {
        case Drag::None:
            return;
        case Drag::Pan: {
            const QPointF d = e->position() - m_pressPos;
            m_center = m_pressCenter - Vec2(d.x(), -d.y()) / m_scale;
            m_userView = true;
            update();
            return;
        }
        case Drag::Add:
        case Drag::Legend:
            update();
            return;
        case Drag::MoveObstacle:
            m_doc->moveObstacle(m_selected, w + m_grabOffset, m_mergeKey);
            return;
        case Drag::ResizeRadius:
        case Drag::ResizeA:
        case Drag::ResizeB: {
            if (m_selected < 0) return;
            Obstacle o = s.obstacles[static_cast<size_t>(m_selected)];
            const Vec2 d = w - o.center;
            if (m_drag == Drag::ResizeRadius) o.radius = std::max(0.01, d.norm());
            if (m_drag == Drag::ResizeA) o.semiAxes.x() = std::max(0.01, std::abs(d.x()));
            if (m_drag == Drag::ResizeB) o.semiAxes.y() = std::max(0.01, std::abs(d.y()));
            m_doc->setObstacle(m_selected, o, tr("Resize %1").arg(QString::fromStdString(o.name)),
                               m_mergeKey);
            return;
        }
        case Drag::Pose: {
            if (m_dragPose == PoseKind::Via && m_dragVia >= static_cast<int>(s.via.size())) return;
            const Vec& cur = m_dragPose == PoseKind::Start  ? s.start
                             : m_dragPose == PoseKind::Goal ? s.goal
                                                            : s.via[static_cast<size_t>(m_dragVia)];
            m_doc->setPose(m_dragPose, dragTipIk(s.arm, cur, m_dragLink, w), m_dragVia, m_mergeKey);
            return;
        }
    }
}

void WorkspaceView::mouseReleaseEvent(QMouseEvent* e) {
    const Drag d = m_drag;
    m_drag = Drag::None;
    if (d == Drag::Legend) {
        const bool left = e->position().x() < width() / 2.0, top = e->position().y() < height() / 2.0;
        setLegendCorner(top ? (left ? Qt::TopLeftCorner : Qt::TopRightCorner)
                            : (left ? Qt::BottomLeftCorner : Qt::BottomRightCorner));
        setCursor(m_tool == Tool::Select ? Qt::ArrowCursor : Qt::CrossCursor);
    }
    if (d == Drag::Add) {
        const Vec2 w = toWorld(e->position());
        Obstacle o;
        o.shape = m_tool == Tool::AddCircle ? Shape::Circle : Shape::Superellipse;
        o.center = m_pressWorld;
        // A click without a drag adds a default-size obstacle.
        const bool click = QLineF(m_pressPos, e->position()).length() < 4;
        o.radius = click ? 0.3 : std::max(0.01, (w - m_pressWorld).norm());
        o.semiAxes = click ? Vec2(0.5, 0.2) : (w - m_pressWorld).cwiseAbs().cwiseMax(Vec2(0.01, 0.01));
        o.exponent = 4;
        o.repulsion = 0.1;
        if (m_doc->addObstacle(o))
            setSelectedObstacle(static_cast<int>(m_doc->scenario().obstacles.size()) - 1);
        setTool(Tool::Select);
    }
    update();
}

void WorkspaceView::wheelEvent(QWheelEvent* e) {
    const Vec2 before = toWorld(e->position());
    m_scale = std::clamp(m_scale * std::pow(1.15, e->angleDelta().y() / 120.0), 1e-3, 1e6);
    const Vec2 after = toWorld(e->position());
    m_center += before - after;  // keep the point under the cursor fixed
    m_userView = true;
    update();
}

void WorkspaceView::keyPressEvent(QKeyEvent* e) {
    if ((e->key() == Qt::Key_Delete || e->key() == Qt::Key_Backspace) && m_selected >= 0) {
        const int i = m_selected;
        setSelectedObstacle(-1);
        m_doc->removeObstacle(i);
        return;
    }
    if (e->key() == Qt::Key_Escape) {
        setTool(Tool::Select);
        setSelectedObstacle(-1);
        return;
    }
    QWidget::keyPressEvent(e);
}

}  // namespace hppm::ui
