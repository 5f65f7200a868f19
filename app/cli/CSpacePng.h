#pragma once
// The PNG of `hppm cspace`: drawn by hppm-cspace-png (CSpacePng.cpp, QCustomPlot) so that hppm itself links
// no Qt Widgets; hppm runs that tool when --png is given.

#include <QString>
#include <string>

#include "hppm/scene/CSpaceScene.h"

namespace hppm::cli {

/// The heatmap under the mask: log10|W|, the sign of g (plane), or none (CSpacePlot's Heat).
enum class CSpaceHeat { Field, GSign, None };

/// Draws the scene as the studio's C-space dock does and writes a width x height PNG; "" or the error.
std::string writeCSpacePng(const CSpaceScene& scene, CSpaceHeat heat, int width, int height,
                           const QString& file);

}  // namespace hppm::cli
