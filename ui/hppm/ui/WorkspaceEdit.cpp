// The workspace view's editing with the mouse and the keyboard (every edit an undoable document change).
#include <QKeyEvent>
#include <QMouseEvent>
#include <QWheelEvent>
#include <cmath>

#include "hppm/model/Ik.h"
#include "hppm/ui/WorkspaceStyle.h"
#include "hppm/ui/WorkspaceView.h"

namespace hppm::ui {

using namespace workspace;

namespace {
bool insideObstacle(const Obstacle& o, const Vec2& p) {
    return ImplicitObstacle::from(o, 0.0).value(p.x(), p.y()) <= 0;
}

}  // namespace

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
