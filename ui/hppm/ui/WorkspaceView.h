#pragma once
// The central view: draws the workspace (grid, obstacles, poses, path, animation frame) and edits it with the
// mouse (every edit goes to the ScenarioDocument as an undoable command).

#include <QColor>
#include <QFont>
#include <QPointF>
#include <QRectF>
#include <QWidget>
#include <optional>

#include "hppm/method/Planner.h"
#include "hppm/model/Shape.h"
#include "hppm/ui/ScenarioDocument.h"

class QMenu;

namespace hppm::ui {

class WorkspaceView : public QWidget {
    Q_OBJECT
public:
    /// AddWall: drag from one end to the other. AddPolygon: each click adds a corner (the polygon is their
    /// convex hull); a double click, Enter or a click on the first corner closes it, Escape drops it.
    enum class Tool { Select, AddCircle, AddSuperellipse, AddWall, AddPolygon };

    explicit WorkspaceView(ScenarioDocument* doc, QWidget* parent = nullptr);

    /// The path overlay (a failed run shows its partial curve). Resets the frame to the last row.
    void setResult(const PlanResult& r);
    void clearResult();
    bool hasResult() const { return m_result.has_value(); }
    /// true: the result on screen is not the current scenario's plan (the last verified path, kept while the
    /// current plan failed): it is drawn faded, as a ghost.
    void setResultStale(bool stale);
    bool resultStale() const { return m_stale; }
    /// A failed attempt, drawn thin and dashed (not animated) next to the result; cleared by clearFailed().
    void setFailedAttempt(const PlanResult& r);
    void clearFailedAttempt();
    bool hasFailedAttempt() const { return m_failed.has_value(); }
    /// The result on screen (an empty InvalidInput result before the first one arrives).
    const PlanResult& result() const {
        static const PlanResult kNone;
        return m_result ? *m_result : kNone;
    }
    int frame() const { return m_frame; }
    /// A configuration drawn translucent on top (e.g. the pose under the cursor in another view).
    /// Joint-space paths drawn over the scene as an end-effector trace with the arm at each given row: the
    /// auto-tuner's guide path (magenta) and the robot's planned approach (blue). Empty rows = none.
    enum class Overlay { Guide, Approach };
    void setOverlay(Overlay which, std::vector<hppm::Vec> rows);
    const std::vector<hppm::Vec>& overlay(Overlay which) const;
    /// The live robot's pose (link angles) as a teal ghost while a robot is connected; size 0 = none.
    void setRobotPose(const hppm::Vec& w);
    const hppm::Vec& robotPose() const { return m_robotPose; }
    void setGhostPose(const hppm::Vec& w);
    void clearGhostPose();
    bool hasGhostPose() const { return m_ghost.has_value(); }

    Tool tool() const { return m_tool; }
    void setTool(Tool t);
    int selectedObstacle() const { return m_selected; }
    void setSelectedObstacle(int index);
    void setShowSingularPoints(bool on);
    bool showSingularPoints() const { return m_showSingular; }
    void setShowTrail(bool on);
    void setShowLegend(bool on);
    bool showLegend() const { return m_showLegend; }
    /// The corner the legend sits in; dragging the legend moves it to the corner nearest the drop.
    Qt::Corner legendCorner() const { return m_legendCorner; }
    void setLegendCorner(Qt::Corner c);
    /// Where the legend is drawn in a view of `size` (widget coordinates).
    QRectF legendRect(const QSize& size) const;

    /// Zooms and pans so that poses, obstacles and the path fill the view.
    void fitToView();
    /// Pixels per scenario unit.
    double viewScale() const { return m_scale; }
    QPointF toScreen(const Vec2& p) const;
    Vec2 toWorld(const QPointF& p) const;

    /// The context menu at `pos` (widget coordinates) for what is there: an obstacle (duplicate, change
    /// shape, properties, delete), a link of a pose (add a link after it, remove it), or empty space (add a
    /// circle or a superellipse there); then the goal's tip target (make the goal one, whose marker a drag
    /// moves, or a pose again). A right click or the Menu key opens it. The caller owns the menu.
    QMenu* contextMenu(const QPointF& pos);

    /// Draws the whole scene into any painter (exports use it for PDF and SVG).
    void paintScene(QPainter& p, const QSize& size) const;
    /// The collision text for the current scenario ("" when start, goal and via poses are clear).
    QString collisionText() const { return m_collisionText; }
    /// The corners of the polygon being drawn (Tool::AddPolygon), in scenario units.
    const std::vector<Vec2>& polygonCorners() const { return m_polygonClicks; }

public slots:
    void setFrame(int f);

signals:
    void selectionChanged(int obstacle);
    void toolChanged(hppm::ui::WorkspaceView::Tool tool);
    /// Collisions of the start/goal/via poses, naming link and obstacle; "" when none.
    void collisionMessage(const QString& text);
    void cursorMoved(double x, double y);
    /// "Edit in Properties…" from the context menu: obstacle `index` (-1: the links).
    void propertiesRequested(int obstacle);

protected:
    void paintEvent(QPaintEvent*) override;
    void resizeEvent(QResizeEvent*) override;
    void mousePressEvent(QMouseEvent* e) override;
    void mouseMoveEvent(QMouseEvent* e) override;
    void mouseReleaseEvent(QMouseEvent* e) override;
    void mouseDoubleClickEvent(QMouseEvent* e) override;
    void wheelEvent(QWheelEvent* e) override;
    void keyPressEvent(QKeyEvent* e) override;

private:
    enum class Drag { None, Pan, MoveObstacle, Handle, Pose, Tip, Add, Legend };
    struct LegendItem {
        QColor color;
        QString text;
        bool fill;
        bool dashed;
    };
    void onDocumentChanged();
    int obstacleAt(const Vec2& world) const;
    int linkAt(const QPointF& pos) const;
    /// A press at `pos` on the goal's tip target or a joint of a pose starts that drag (true).
    bool startPoseDrag(const QPointF& pos);
    void showContextMenu(const QPointF& pos);
    /// A new obstacle centred at `center`, sized by a drag to `corner` or of a default size; selected.
    void addObstacleAt(Shape shape, const Vec2& center, std::optional<Vec2> corner = std::nullopt);
    void updateCollisions();
    void drawArm(QPainter& p, const Vec& w, const QColor& color, double width, bool checkCollision,
                 bool fingersBrown) const;
    /// The obstacle's editor handles (hppm/model/Shape.h), none for another index.
    std::vector<Handle> handles(int obstacle) const;
    /// The shape the active Add tool draws.
    Shape toolShape() const;
    /// Adds the polygon of the corners clicked so far (their convex hull) and returns to Select.
    void finishPolygon();
    std::vector<Vec2> tipTrace(const PlanResult& r) const;
    std::vector<Vec2> tipTrace(const std::vector<Vec>& rows) const;
    void drawOverlays(QPainter& p) const;
    void drawGrid(QPainter& p, const QSize& size) const;
    void drawObstacles(QPainter& p) const;
    void drawFailedAttempt(QPainter& p) const;
    void drawPath(QPainter& p) const;
    void drawPosesAndFrame(QPainter& p) const;
    /// The joint limits' arcs at the pose the user works on: the one being dragged, else the frame's.
    void drawJointLimits(QPainter& p) const;
    void drawAddShape(QPainter& p) const;
    /// The goal's tip target (when it has one): a cross-hair ring, and a dashed line from the goal's tip
    /// to it when the goal pose does not reach it.
    void drawTipTarget(QPainter& p) const;
    /// The context menu's goal items: make the goal a tip target (at its tip), or a pose again; fix or free
    /// the heading.
    void addGoalActions(QMenu* menu);
    void drawLegend(QPainter& p, const QSize& size) const;
    std::vector<LegendItem> legendItems() const;
    QFont legendFont() const;

    ScenarioDocument* m_doc;
    std::optional<PlanResult> m_result;
    std::vector<Vec2> m_trace;  // end-effector tip per path row
    bool m_stale = false;
    std::optional<PlanResult> m_failed;
    std::vector<Vec2> m_failedTrace;
    Qt::Corner m_legendCorner = Qt::TopRightCorner;
    std::optional<Vec> m_ghost;
    std::vector<Vec> m_guide, m_approach;  // overlays (joint rows)
    Vec m_robotPose;
    int m_frame = 0;
    Tool m_tool = Tool::Select;
    int m_selected = -1;
    bool m_showSingular = true;
    bool m_showTrail = true;
    bool m_showLegend = true;
    bool m_userView = false;  // the user zoomed or panned: stop auto-fitting on resize
    Vec2 m_center = Vec2::Zero();
    double m_scale = 60;
    QString m_collisionText;
    std::optional<Scenario> m_drawnGeometry;  // the scenario last drawn, repulsions zeroed

    Drag m_drag = Drag::None;
    int m_mergeKey = 0;
    QPointF m_pressPos;
    Vec2 m_pressWorld = Vec2::Zero();
    Vec2 m_grabOffset = Vec2::Zero();
    Vec2 m_pressCenter = Vec2::Zero();
    Vec2 m_dragWorld = Vec2::Zero();
    PoseKind m_dragPose = PoseKind::Start;
    int m_dragVia = 0;
    int m_dragLink = -1;
    Handle m_dragHandle{HandleKind::Radius, 0, Vec2::Zero()};
    Obstacle m_dragOrigin;              // the obstacle as it was when a handle drag began
    std::vector<Vec2> m_polygonClicks;  // Tool::AddPolygon: the corners clicked so far
};

/// A joint's range at a pose, as the workspace draws it (an arc at the joint): link `link`'s absolute angle
/// may lie strictly between `from` and `to` (radians from +x: its parent's angle at the pose plus the
/// limits); `angle` is its angle at the pose, `inside` whether that is within the range.
struct JointArc {
    int link = -1;
    Vec2 centre = Vec2::Zero();
    double from = 0, to = 0, angle = 0;
    bool inside = true;
};
/// The arcs of every link with limits at pose w (dim of the arm), link order; none without limits.
std::vector<JointArc> jointLimitArcs(const Scenario& s, const Vec& w);

/// Outline of an obstacle inflated by margin, as a polygon in scenario units.
std::vector<Vec2> obstacleOutline(const Obstacle& o, double margin, int segments = 96);

/// The first violated constraint of pose w (the validity seam's firstViolation), or nothing.
using PoseCollision = Violation;
std::optional<PoseCollision> poseCollision(const Scenario& s, const Vec& w);
/// What a violation means, for the status line: "link L2 collides with C1".
QString violationText(const Scenario& s, const Violation& v);

}  // namespace hppm::ui
