// The workspace view's editing with the mouse and the keyboard (every edit an undoable document change).
#include <QKeyEvent>
#include <QMenu>
#include <QMouseEvent>
#include <QWheelEvent>
#include <cmath>

#include "hppm/geometry/TipGoal.h"
#include "hppm/model/Ik.h"
#include "hppm/model/Shape.h"
#include "hppm/ui/WorkspaceStyle.h"
#include "hppm/ui/WorkspaceView.h"

namespace hppm::ui {

using namespace workspace;

namespace {
// Within `slack` (a few pixels) counts: a wall of zero width has no inside.
bool insideObstacle(const Obstacle& o, const Vec2& p, double slack) {
    return contains(o, p, slack);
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
    if (m_tool == Tool::AddPolygon) {
        // A click on the first corner closes the polygon; any other adds a corner.
        if (m_polygonClicks.size() >= 3 &&
            QLineF(toScreen(m_polygonClicks.front()), e->position()).length() <= kHandlePx) {
            finishPolygon();
        } else {
            m_polygonClicks.push_back(m_pressWorld);
        }
        update();
        return;
    }
    if (m_tool != Tool::Select) {
        m_drag = Drag::Add;
        return;
    }
    // 1. The handles of the selected obstacle: resize, turn, move a wall's end or a polygon's corner.
    for (const Handle& h : handles(m_selected)) {
        if (QLineF(toScreen(h.at), e->position()).length() <= kHandlePx) {
            m_drag = Drag::Handle;
            m_dragHandle = h;
            m_dragOrigin = s.obstacles[static_cast<size_t>(m_selected)];
            m_mergeKey = m_doc->newMergeKey();
            return;
        }
    }
    // 2. The goal's tip target and the joints of the poses.
    if (startPoseDrag(e->position())) return;
    // 3. An obstacle body: select it and move it. The topmost (last drawn) wins.
    if (const int i = obstacleAt(m_pressWorld); i >= 0) {
        setSelectedObstacle(i);
        m_drag = Drag::MoveObstacle;
        m_grabOffset = anchor(s.obstacles[static_cast<size_t>(i)]) - m_pressWorld;
        m_mergeKey = m_doc->newMergeKey();
        return;
    }
    // 4. Empty space: deselect and pan.
    setSelectedObstacle(-1);
    m_drag = Drag::Pan;
    m_pressCenter = m_center;
}

bool WorkspaceView::startPoseDrag(const QPointF& pos) {
    const Scenario& s = m_doc->scenario();
    // The goal's tip target: dragging it moves the target, the goal pose re-solved by the IK.
    if (const TipTarget* t = s.goalTip(); t && QLineF(toScreen(t->tip), pos).length() <= kJointPickPx) {
        m_drag = Drag::Tip;
        m_mergeKey = m_doc->newMergeKey();
        return true;
    }
    // Joints of the start, via and goal poses (dragging moves the chain by inverse kinematics).
    auto pickJoint = [&](const Vec& w, PoseKind kind, int via) {
        if (w.size() != s.dof()) return false;
        const auto tips = linkTips(s.arm, w);
        for (int l = s.dof() - 1; l >= 0; --l) {
            if (QLineF(toScreen(tips[static_cast<size_t>(l)]), pos).length() <= kJointPickPx) {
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
    if (pickJoint(s.goal, PoseKind::Goal, 0) || pickJoint(s.start, PoseKind::Start, 0)) return true;
    for (size_t i = 0; i < s.via.size(); ++i) {
        if (pickJoint(s.via[i], PoseKind::Via, static_cast<int>(i))) return true;
    }
    return false;
}

void WorkspaceView::mouseMoveEvent(QMouseEvent* e) {
    const Vec2 w = toWorld(e->position());
    emit cursorMoved(w.x(), w.y());
    m_dragWorld = w;
    const Scenario& s = m_doc->scenario();
    switch (m_drag) {
        case Drag::None:
            if (m_tool == Tool::AddPolygon && !m_polygonClicks.empty()) update();  // the rubber band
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
        case Drag::Handle: {
            if (m_selected < 0) return;
            // From the obstacle as the drag found it; a drag that would make it invalid (a polygon that stops
            // being convex, a wall of zero length) keeps the last valid one.
            const std::optional<Obstacle> o = dragHandle(m_dragOrigin, m_dragHandle, w);
            if (!o) return;
            const QString what = m_dragHandle.kind == HandleKind::Rotate   ? tr("Turn %1")
                                 : m_dragHandle.kind == HandleKind::Vertex ? tr("Move a corner of %1")
                                                                           : tr("Resize %1");
            m_doc->setObstacle(m_selected, *o, what.arg(QString::fromStdString(o->name)), m_mergeKey);
            return;
        }
        case Drag::Tip: {
            const TipTarget* t = s.goalTip();
            if (t == nullptr) return;
            TipTarget moved = *t;
            moved.tip = w;
            m_doc->setTipTarget(s.via.size(), moved, tr("Move the goal's tip target"), m_mergeKey);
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
    // A right click (no drag) opens the context menu of what is under it; a right drag pans.
    if (e->button() == Qt::RightButton && QLineF(m_pressPos, e->position()).length() < 4) {
        showContextMenu(e->position());
        return;
    }
    if (d == Drag::Legend) {
        const bool left = e->position().x() < width() / 2.0, top = e->position().y() < height() / 2.0;
        setLegendCorner(top ? (left ? Qt::TopLeftCorner : Qt::TopRightCorner)
                            : (left ? Qt::BottomLeftCorner : Qt::BottomRightCorner));
        setCursor(m_tool == Tool::Select ? Qt::ArrowCursor : Qt::CrossCursor);
    }
    if (d == Drag::Add) {
        // A click without a drag adds a default-size obstacle; a drag sizes it.
        const bool click = QLineF(m_pressPos, e->position()).length() < 4;
        addObstacleAt(toolShape(), m_pressWorld,
                      click ? std::nullopt : std::optional<Vec2>(toWorld(e->position())));
        setTool(Tool::Select);
    }
    update();
}

int WorkspaceView::obstacleAt(const Vec2& w) const {
    const Scenario& s = m_doc->scenario();
    for (int i = static_cast<int>(s.obstacles.size()) - 1; i >= 0; --i) {  // the topmost (last drawn) wins
        if (insideObstacle(s.obstacles[static_cast<size_t>(i)], w, 3.0 / m_scale)) return i;
    }
    return -1;
}

int WorkspaceView::linkAt(const QPointF& pos) const {
    const Scenario& s = m_doc->scenario();
    std::vector<Vec> poses{s.start, s.goal};
    poses.insert(poses.end(), s.via.begin(), s.via.end());
    for (const Vec& w : poses) {
        if (w.size() != s.dof()) continue;
        std::vector<Vec2> bases, tips;
        s.arm.linkEnds(w, bases, tips);
        for (int l = s.dof() - 1; l >= 0; --l) {
            const QPointF a = toScreen(bases[static_cast<size_t>(l)]),
                          b = toScreen(tips[static_cast<size_t>(l)]);
            const Vec2 pa(a.x(), a.y()), pb(b.x(), b.y()), pp(pos.x(), pos.y());
            if (pointSegmentDistance(pp, pa, pb) <= kJointPickPx) return l;
        }
    }
    return -1;
}

QMenu* WorkspaceView::contextMenu(const QPointF& pos) {
    const Scenario& s = m_doc->scenario();
    const Vec2 w = toWorld(pos);
    auto* menu = new QMenu(this);
    menu->setAttribute(Qt::WA_DeleteOnClose);
    if (const int i = obstacleAt(w); i >= 0) {
        setSelectedObstacle(i);
        const Obstacle& o = s.obstacles[static_cast<size_t>(i)];
        const QString name = QString::fromStdString(o.name);
        menu->addAction(tr("Duplicate %1").arg(name), this, [this, i] {
            if (m_doc->duplicateObstacle(i))
                setSelectedObstacle(static_cast<int>(m_doc->scenario().obstacles.size()) - 1);
        });
        // Another shape in the same place, of about the same size (the shape table's reshaped: a circle's
        // radius becomes the superellipse's semi-axes).
        for (const Shape k : kShapes) {
            if (k == o.shape) continue;
            menu->addAction(tr("Make %1 a %2").arg(name, tr(shapeName(k))), this, [this, i, k] {
                const Obstacle c = reshaped(m_doc->scenario().obstacles[static_cast<size_t>(i)], k);
                m_doc->setObstacle(i, c, tr("Change the shape of %1").arg(QString::fromStdString(c.name)));
            });
        }
        menu->addAction(tr("Edit %1 in Properties…").arg(name), this,
                        [this, i] { emit propertiesRequested(i); });
        menu->addSeparator();
        menu->addAction(tr("Delete %1").arg(name), this, [this, i] {
            setSelectedObstacle(-1);
            m_doc->removeObstacle(i);
        });
    } else if (const int l = linkAt(pos); l >= 0) {
        const QString name = QString::fromStdString(s.arm.link(l).name);
        menu->addAction(tr("Add a link after %1").arg(name), this, [this, l] { m_doc->addLink(l, 0.5); });
        QAction* del =
            menu->addAction(tr("Remove link %1").arg(name), this, [this, l] { m_doc->removeLink(l); });
        del->setEnabled(s.dof() > 1);
        menu->addAction(tr("Edit the links in Properties…"), this, [this] { emit propertiesRequested(-1); });
    } else {
        for (const Shape k : kShapes)
            menu->addAction(tr("Add a %1 here").arg(tr(shapeName(k))), this,
                            [this, w, k] { addObstacleAt(k, w); });
    }
    addGoalActions(menu);
    menu->addSeparator();
    menu->addAction(tr("Fit to view"), this, &WorkspaceView::fitToView);
    return menu;
}

void WorkspaceView::addGoalActions(QMenu* menu) {
    const Scenario& s = m_doc->scenario();
    const size_t end = s.via.size();
    menu->addSeparator();
    const TipTarget* t = s.goalTip();
    if (t == nullptr) {
        menu->addAction(
            tr("Make the goal a tip target (drag its marker; the IK picks the pose)"), this, [this, end] {
                const Scenario& now = m_doc->scenario();
                TipTarget target;
                target.tip = linkTips(now.arm, now.goal)[static_cast<size_t>(mainChainTip(now.arm))];
                m_doc->setTipTarget(end, target, tr("Make the goal a tip target"));
            });
        return;
    }
    menu->addAction(tr("Make the goal a pose again (keep this one)"), this,
                    [this, end] { m_doc->setTipTarget(end, std::nullopt, tr("Make the goal a pose")); });
    const int link = targetLink(s.arm, *t);
    TipTarget flipped = *t;
    if (t->heading) {
        flipped.heading.reset();
    } else {
        flipped.heading = s.goal[link];
    }
    menu->addAction(t->heading ? tr("Free the goal's heading")
                               : tr("Keep the goal's heading (%1's angle now)")
                                     .arg(QString::fromStdString(s.arm.link(link).name)),
                    this, [this, end, flipped] {
                        m_doc->setTipTarget(end, flipped, tr("Heading of the goal's tip target"));
                    });
}

void WorkspaceView::showContextMenu(const QPointF& pos) {
    contextMenu(pos)->popup(mapToGlobal(pos.toPoint()));
}

void WorkspaceView::addObstacleAt(Shape shape, const Vec2& center, std::optional<Vec2> corner) {
    // The shape table's drawn shape: without a corner, one of the default size (a circle of radius 0.3, a
    // superellipse of semi-axes 0.5 and 0.2, a wall of length 0.5, a hexagon of radius 0.3).
    Obstacle o = drawnShape(shape, center, corner.value_or(center));
    o.repulsion = 0.1;
    if (m_doc->addObstacle(o)) setSelectedObstacle(static_cast<int>(m_doc->scenario().obstacles.size()) - 1);
}

void WorkspaceView::mouseDoubleClickEvent(QMouseEvent* e) {
    // The press before this event has added the double click's point already.
    if (m_tool == Tool::AddPolygon && e->button() == Qt::LeftButton) {
        finishPolygon();
        return;
    }
    QWidget::mouseDoubleClickEvent(e);
}

void WorkspaceView::finishPolygon() {
    std::vector<Vec2> clicks;
    clicks.swap(m_polygonClicks);
    Obstacle o;
    o.shape = Shape::Polygon;
    o.vertices = convexHull(clicks);
    o.repulsion = 0.1;
    // Fewer than three distinct corners (or a sliver): nothing is added.
    if (!checkShape(o, "polygon") && m_doc->addObstacle(o))
        setSelectedObstacle(static_cast<int>(m_doc->scenario().obstacles.size()) - 1);
    setTool(Tool::Select);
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
    if (e->key() == Qt::Key_Menu) {
        const QPoint at = mapFromGlobal(QCursor::pos());
        showContextMenu(rect().contains(at) ? QPointF(at) : QPointF(width() / 2.0, height() / 2.0));
        return;
    }
    if ((e->key() == Qt::Key_Return || e->key() == Qt::Key_Enter) && m_tool == Tool::AddPolygon) {
        finishPolygon();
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
