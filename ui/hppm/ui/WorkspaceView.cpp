#include "hppm/ui/WorkspaceView.h"

#include <Eigen/Geometry>
#include <cmath>

#include "hppm/geometry/Validity.h"
#include "hppm/io/ScenarioJson.h"
#include "hppm/model/Ik.h"
#include "hppm/model/Shape.h"
#include "hppm/ui/WorkspaceStyle.h"

namespace hppm::ui {

using namespace workspace;

std::vector<Vec2> obstacleOutline(const Obstacle& o, double margin, int segments) {
    return outline(o, margin, segments);  // the shape table's (hppm/model/Shape.h)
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
    m_polygonClicks.clear();  // another tool drops a polygon being drawn
    setCursor(t == Tool::Select ? Qt::ArrowCursor : Qt::CrossCursor);
    update();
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
        const Box2 b = extents(o, s.planner.safetyMargin);
        box.extend(b.lo);
        box.extend(b.hi);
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

std::vector<Handle> WorkspaceView::handles(int obstacle) const {
    const auto& obs = m_doc->scenario().obstacles;
    if (obstacle < 0 || obstacle >= static_cast<int>(obs.size())) return {};
    return hppm::handles(obs[static_cast<size_t>(obstacle)]);
}

Shape WorkspaceView::toolShape() const {
    switch (m_tool) {
        case Tool::AddCircle:
            return Shape::Circle;
        case Tool::AddWall:
            return Shape::Wall;
        case Tool::AddPolygon:
            return Shape::Polygon;
        case Tool::Select:
        case Tool::AddSuperellipse:
            break;
    }
    return Shape::Superellipse;
}

}  // namespace hppm::ui
