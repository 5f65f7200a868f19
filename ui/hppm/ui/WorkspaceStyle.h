#pragma once
// The workspace view's colours and sizes (the paper's colour convention, plus a few of our own for editing),
// shared by its drawing and its editing code. Internal to hppm::ui.

#include <QColor>

#include "hppm/model/Obstacle.h"

namespace hppm::ui::workspace {

inline const QColor kCircleColor(128, 0, 160);
inline const QColor kSuperColor(120, 120, 120);
inline const QColor kWallColor(150, 75, 20);
inline const QColor kPolygonColor(0, 120, 110);

/// The colour of each obstacle shape (the repulsion panel's names too).
inline QColor shapeColor(Shape s) {
    switch (s) {
        case Shape::Circle:
            return kCircleColor;
        case Shape::Superellipse:
            return kSuperColor;
        case Shape::Wall:
            return kWallColor;
        case Shape::Polygon:
            return kPolygonColor;
    }
    return kSuperColor;
}
inline const QColor kStartColor(215, 25, 28);
inline const QColor kGoalColor(30, 80, 220);
inline const QColor kViaColor(230, 140, 0);
inline const QColor kPathColor(0, 0, 0);
inline const QColor kGripperColor(139, 69, 19);
inline const QColor kCollisionColor(255, 0, 0);
inline const QColor kSelectColor(0, 170, 220);
inline const QColor kLimitColor(214, 96, 0);          // joint limits: the range's wedge at each joint
inline const QColor kStaleColor(120, 150, 200, 150);  // the last verified path, kept as a ghost
inline const QColor kFailedColor(200, 60, 0, 200);    // a failed attempt: thin, dashed
inline constexpr double kHandlePx = 6;                // side of a resize handle
inline constexpr double kJointPickPx = 8;             // how near a joint a press picks it

}  // namespace hppm::ui::workspace
