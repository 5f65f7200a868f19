#pragma once
// Draws a CSpaceScene into a QCustomPlot: heatmap with colour scale, grey collision mask, zero set g = 0,
// tracked path, start/goal/via markers, lambda = 0 and 1 lines, aux lines, and a moving frame marker.
// Shared by the hppm cspace command (offscreen PNG) and the CSpaceView widget. GUI thread only.

#include <QMetaObject>
#include <QString>
#include <optional>

#include "hppm/scene/CSpaceScene.h"

class QCustomPlot;
class QCPColorMap;
class QCPColorScale;
class QCPGraph;
class QCPTextElement;

namespace hppm::ui {

enum class Heat { Field, GSign, None };  // log10|W|, the sign of g (plane), or no heatmap

struct CSpaceLayers {
    Heat heat = Heat::Field;
    bool mask = true;
    bool zeroSet = true;
    bool path = true;
    bool markers = true;  // start, goal, via, lambda lines
    bool aux = true;
    bool legend = true;  // the legend, below the axes (it covers nothing); CSpaceView hides it when false
    bool noteInTitle = true;  // the scene's note as a second title line (CSpaceView shows it below instead)
};

class CSpacePlot {
public:
    /// Draws into `plot` (not owned; must outlive this object).
    explicit CSpacePlot(QCustomPlot* plot);
    ~CSpacePlot();
    CSpacePlot(const CSpacePlot&) = delete;
    CSpacePlot& operator=(const CSpacePlot&) = delete;

    /// Replaces everything drawn with `scene` (kept by the caller; not referenced after the call).
    void show(const CSpaceScene& scene, const CSpaceLayers& layers);
    /// Moves the frame marker (slice coordinates), or hides it.
    void setFrame(const std::optional<Vec2>& p);
    QCustomPlot* plot() const { return m_plot; }

private:
    QCustomPlot* m_plot;
    QCPColorScale* m_scale = nullptr;
    QCPGraph* m_frame = nullptr;
    QCPTextElement* m_title = nullptr;
    QString m_titleText;             // as show() set it, before wrapping
    QString m_wrapped;               // the wrapped text fitTitle() set last
    QMetaObject::Connection m_wrap;  // beforeReplot -> fitTitle
    void fitTitle();
    /// The legend in two columns when they fit the width, else one.
    void fitLegend();
    /// The legend below the axes (two columns), or out of the layout when hidden.
    void placeLegend(bool shown);
    void drawHeat(const CSpaceScene& scene, const CSpaceLayers& layers);
};

}  // namespace hppm::ui
