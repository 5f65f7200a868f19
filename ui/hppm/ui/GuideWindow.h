#pragma once
// Help > User guide: the studio's and the robot's guides (docs/studio.md, docs/robot.md, compiled into the
// binary) in a browser window, with their links between each other and their pictures when the source tree's
// docs/images is at hand.

#include <QString>

class QWidget;

namespace hppm::ui {

/// Shows the guide `page` ("studio.md" or "robot.md") in a window of `parent` (not null): one per parent,
/// raised and turned to `page` when open already.
void showGuide(QWidget* parent, const QString& page = QStringLiteral("studio.md"));

}  // namespace hppm::ui
