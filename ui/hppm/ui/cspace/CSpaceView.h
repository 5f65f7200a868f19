#pragma once
// The C-space view: a joint-pair slice or the homotopy (s, lambda) plane of a segment, drawn with
// QCustomPlot. Grids are computed on worker threads (QtConcurrent), a coarse pass first and then the refined
// one; a new request cancels the running one (the newest wins). Only the GUI thread touches the widgets.

#include <QElapsedTimer>
#include <QFutureWatcher>
#include <QWidget>
#include <atomic>
#include <memory>
#include <optional>

#include "hppm/scene/CSpaceScene.h"
#include "hppm/ui/cspace/CSpacePlot.h"

class QCheckBox;
class QComboBox;
class QLabel;
class QMouseEvent;
class QTimer;
class QVBoxLayout;

namespace hppm::ui {

/// Nodes per side of the coarse pass (a quarter of the default refined 256).
constexpr int kCoarseNodes = 64;

class CSpaceView : public QWidget {
    Q_OBJECT
public:
    explicit CSpaceView(QWidget* parent = nullptr);
    ~CSpaceView() override;  // cancels the running grid and waits for it

    /// Shows a new scenario (clears the plan); recomputes. The scenario must pass validateStructure.
    void setScenario(const hppm::Scenario& s);
    /// Draws this plan's path; a joint pair then holds the other angles at the current frame's row.
    void setPlan(const hppm::PlanResult& plan);
    void clearPlan();
    /// The studio's entry, called once the newest plan's path is drawn: the scenario and its plan together.
    /// Nothing is recomputed when neither changed (`scenarioChanged` false and the same path); otherwise the
    /// grid is computed again on a worker, coarse (at most kCoarseNodes per side) and then refined, each
    /// pass drawn when it arrives (sceneShown).
    void setInputs(const hppm::Scenario& s, const hppm::PlanResult& plan, bool scenarioChanged);
    /// A newer edit arrived: stops the running grid pass at its next row and starts nothing until the next
    /// setInputs (the scene drawn stays; frame moves are kept and drawn with the next scene).
    void suspend();
    bool isSuspended() const { return m_suspended; }
    /// Moves the frame marker to path row `row` (an out-of-range row hides it).
    void setFrame(int row);

    /// Shows the (s, lambda) plane of `segment` (0-based).
    void showPlane(int segment);
    /// Shows the joint pair (i, j) (0-based angles).
    void showJoints(int i, int j);
    /// Nodes per side of the refined pass (the coarse pass uses kCoarseNodes); 2..kMaxGridSide.
    void setResolution(int nodes);
    void setLayers(const CSpaceLayers& layers);

    /// Draws `scene` (e.g. the auto-tuner's candidate plane) instead of the computed scene until
    /// clearOverlay(); scenario and plan updates meanwhile are computed and shown after it is cleared.
    void showOverlay(const CSpaceScene& scene);
    void clearOverlay();
    /// The overlay drawn now (null when the computed scene is shown).
    const CSpaceScene* overlay() const { return m_overlay ? &*m_overlay : nullptr; }

    /// The computed scene (null before the first pass arrives; an overlay does not replace it).
    const CSpaceScene* scene() const { return m_scene ? &*m_scene : nullptr; }
    /// True while a grid is being computed.
    bool isComputing() const { return m_watcher->isRunning(); }
    /// Worker milliseconds of the last pass that was shown, and GUI-thread milliseconds drawing it (bench).
    double lastPassMs() const { return m_lastPassMs; }
    double lastRedrawMs() const { return m_lastRedrawMs; }
    /// GUI-thread milliseconds of the plot's last replot (the drawing itself; show() queues it).
    double lastReplotMs() const { return m_lastReplotMs; }
    /// The configuration under slice coordinates (x, y) of the current scene (dim v; empty without a scene).
    hppm::Vec poseAt(double x, double y) const;

signals:
    /// The pose under the cursor (absolute link angles, rad), for a ghost arm in the workspace.
    void hovered(hppm::Vec pose);
    /// The user clicked a collision-free cell: its pose (absolute link angles, rad), e.g. to add a via pose.
    void cellClicked(hppm::Vec pose);
    /// A pass finished and is drawn; `refined` false for the coarse pass.
    void sceneShown(bool refined);

protected:
    /// Leaving the view clears the hovered pose (hovered() with an empty vector).
    void leaveEvent(QEvent* e) override;

private:
    void adoptScenario(const hppm::Scenario& s);
    void makeControls(QVBoxLayout* lay);
    void makePlot(QVBoxLayout* lay);
    void connectControls();
    void rebuildControls();
    bool controlsMatch(const hppm::Scenario& s) const;
    void requestCompute();
    void startPass(bool refined);
    void passFinished();
    void redraw();
    void updateFrameMarker();
    void onMouseMove(QMouseEvent* e);
    void onMousePress(QMouseEvent* e);
    CSpaceRequest currentRequest(bool refined) const;

    std::optional<hppm::Scenario> m_scenario;
    std::optional<hppm::PlanResult> m_plan;
    std::optional<CSpaceSampler> m_sampler;
    std::optional<CSpaceScene> m_scene;
    std::optional<CSpaceScene> m_overlay;
    const CSpaceScene* shown() const { return m_overlay ? &*m_overlay : m_scene ? &*m_scene : nullptr; }
    CSpaceLayers m_layers;
    bool m_plane = true;
    int m_segment = 0, m_i = 0, m_j = 1;
    int m_frame = -1;
    int m_resolution = 256;
    int m_generation = 0;  // incremented by every request; a pass of an older generation is discarded
    int m_passGeneration = 0;
    bool m_passRefined = false;
    std::shared_ptr<std::atomic<bool>> m_cancel;
    bool m_pending = false;    // a request arrived while a pass was still winding down
    bool m_suspended = false;  // suspend(): a newer edit is being planned; no pass starts until setInputs
    std::shared_ptr<double> m_passMs;  // written by the running pass's worker before it returns
    double m_lastPassMs = 0, m_lastRedrawMs = 0, m_lastReplotMs = 0;
    QElapsedTimer m_replotClock;

    QCustomPlot* m_plot = nullptr;
    std::unique_ptr<CSpacePlot> m_drawer;
    QFutureWatcher<CSpaceScene>* m_watcher = nullptr;
    QTimer* m_frameTimer = nullptr;  // joint pairs follow the frame, debounced
    QComboBox* m_mode = nullptr;
    QComboBox* m_segmentBox = nullptr;
    QComboBox* m_iBox = nullptr;
    QComboBox* m_jBox = nullptr;
    QComboBox* m_heat = nullptr;
    QCheckBox* m_maskBox = nullptr;
    QCheckBox* m_zeroBox = nullptr;
    QCheckBox* m_pathBox = nullptr;
    QCheckBox* m_auxBox = nullptr;
    QCheckBox* m_legendBox = nullptr;
    QLabel* m_status = nullptr;
    bool m_updatingControls = false;
};

}  // namespace hppm::ui
