#include "hppm/ui/cspace/CSpaceView.h"

#include <qcustomplot.h>

#include <QCheckBox>
#include <QComboBox>
#include <QElapsedTimer>
#include <QHBoxLayout>
#include <QLabel>
#include <QTimer>
#include <QVBoxLayout>
#include <QtConcurrent/QtConcurrentRun>

namespace hppm::ui {

CSpaceView::CSpaceView(QWidget* parent) : QWidget(parent) {
    auto* lay = new QVBoxLayout(this);
    lay->setContentsMargins(4, 4, 4, 4);
    makeControls(lay);
    makePlot(lay);
    connectControls();
    rebuildControls();
}

// The two rows of controls (mode, segment, angles; the layers), into `lay`.
void CSpaceView::makeControls(QVBoxLayout* lay) {
    auto* top = new QHBoxLayout;
    m_mode = new QComboBox(this);
    m_mode->addItem(tr("Homotopy plane"));
    m_mode->addItem(tr("Joint pair"));
    m_mode->setToolTip(tr("The (s, λ) plane that holds the homotopy curve, or two joint angles"));
    m_segmentBox = new QComboBox(this);
    m_segmentBox->setToolTip(tr("Segment of the path (start → via … → goal)"));
    m_iBox = new QComboBox(this);
    m_jBox = new QComboBox(this);
    m_iBox->setToolTip(tr("Angle on the horizontal axis"));
    m_jBox->setToolTip(tr("Angle on the vertical axis"));
    m_heat = new QComboBox(this);
    m_heat->addItem(tr("log10 |W|"));
    m_heat->addItem(tr("sign of g"));
    m_heat->addItem(tr("no heatmap"));
    m_maskBox = new QCheckBox(tr("Collision"), this);
    m_zeroBox = new QCheckBox(tr("g = 0"), this);
    m_pathBox = new QCheckBox(tr("Path"), this);
    m_auxBox = new QCheckBox(tr("Aux lines"), this);
    m_legendBox = new QCheckBox(tr("Legend"), this);
    m_legendBox->setToolTip(tr("Show or hide the plot's legend"));
    for (auto* c : {m_maskBox, m_zeroBox, m_pathBox, m_auxBox, m_legendBox}) c->setChecked(true);
    m_layers.noteInTitle =
        false;  // the note goes in the status line below the plot: the plane keeps its room
    // Two rows of controls, each as wide in both modes: the dock keeps its width when the mode changes.
    for (QComboBox* b : {m_segmentBox, m_iBox, m_jBox}) {
        b->setSizeAdjustPolicy(QComboBox::AdjustToMinimumContentsLengthWithIcon);
        b->setMinimumContentsLength(9);
        QSizePolicy sp = b->sizePolicy();
        sp.setRetainSizeWhenHidden(true);
        b->setSizePolicy(sp);
    }
    top->addWidget(m_mode);
    top->addWidget(m_segmentBox);
    top->addWidget(m_iBox);
    top->addWidget(m_jBox);
    top->addStretch(1);
    auto* layersRow = new QHBoxLayout;
    layersRow->addWidget(m_heat);
    for (auto* c : {m_maskBox, m_zeroBox, m_pathBox, m_auxBox, m_legendBox}) layersRow->addWidget(c);
    layersRow->addStretch(1);
    lay->addLayout(top);
    lay->addLayout(layersRow);
}

// The plot and its status line below, into `lay`.
void CSpaceView::makePlot(QVBoxLayout* lay) {
    m_plot = new QCustomPlot(this);
    // Room for the title, the legend below the axes and a plane at least ~240 px tall.
    m_plot->setMinimumSize(320, 370);
    m_plot->setMouseTracking(true);
    m_drawer = std::make_unique<CSpacePlot>(m_plot);
    m_status = new QLabel(this);
    m_status->setObjectName(QStringLiteral("cspaceStatus"));
    m_status->setTextInteractionFlags(Qt::TextSelectableByMouse);
    m_status->setWordWrap(true);
    // Two lines kept: the plot does not move when a longer status comes.
    m_status->setFixedHeight(2 * m_status->fontMetrics().lineSpacing() + 4);
    m_status->setAlignment(Qt::AlignLeft | Qt::AlignTop);

    lay->addWidget(m_plot, 1);
    lay->addWidget(m_status);
}

// The controls' signals, the background pass's watcher and the frame timer.
void CSpaceView::connectControls() {
    m_watcher = new QFutureWatcher<CSpaceScene>(this);
    connect(m_watcher, &QFutureWatcher<CSpaceScene>::finished, this, &CSpaceView::passFinished);
    m_frameTimer = new QTimer(this);
    m_frameTimer->setSingleShot(true);
    m_frameTimer->setInterval(40);
    connect(m_frameTimer, &QTimer::timeout, this, &CSpaceView::requestCompute);

    connect(m_mode, &QComboBox::currentIndexChanged, this, [this](int k) {
        if (m_updatingControls) return;
        m_plane = k == 0;
        rebuildControls();
        requestCompute();
    });
    connect(m_segmentBox, &QComboBox::currentIndexChanged, this, [this](int k) {
        if (m_updatingControls || k < 0) return;
        m_segment = k;
        requestCompute();
    });
    auto jointChanged = [this] {
        if (m_updatingControls) return;
        const int i = m_iBox->currentIndex(), j = m_jBox->currentIndex();
        if (i < 0 || j < 0 || i == j) {
            m_status->setText(tr("Choose two different angles."));
            return;
        }
        m_i = i;
        m_j = j;
        requestCompute();
    };
    connect(m_iBox, &QComboBox::currentIndexChanged, this, jointChanged);
    connect(m_jBox, &QComboBox::currentIndexChanged, this, jointChanged);
    auto layersChanged = [this] {
        m_layers.heat = m_heat->currentIndex() == 0   ? Heat::Field
                        : m_heat->currentIndex() == 1 ? Heat::GSign
                                                      : Heat::None;
        m_layers.mask = m_maskBox->isChecked();
        m_layers.zeroSet = m_zeroBox->isChecked();
        m_layers.path = m_pathBox->isChecked();
        m_layers.aux = m_auxBox->isChecked();
        m_layers.legend = m_legendBox->isChecked();
        redraw();
    };
    connect(m_heat, &QComboBox::currentIndexChanged, this, layersChanged);
    for (auto* c : {m_maskBox, m_zeroBox, m_pathBox, m_auxBox, m_legendBox})
        connect(c, &QCheckBox::toggled, this, layersChanged);
    connect(m_plot, &QCustomPlot::beforeReplot, this, [this] { m_replotClock.start(); });
    connect(m_plot, &QCustomPlot::afterReplot, this,
            [this] { m_lastReplotMs = static_cast<double>(m_replotClock.nsecsElapsed()) * 1e-6; });
    connect(m_plot, &QCustomPlot::mouseMove, this, &CSpaceView::onMouseMove);
    connect(m_plot, &QCustomPlot::mousePress, this, &CSpaceView::onMousePress);
}

CSpaceView::~CSpaceView() {
    if (m_cancel) *m_cancel = true;
    m_watcher->disconnect(this);
    m_watcher->waitForFinished();
}

// The scenario becomes the view's: a sampler for it, and the segment and joint pair kept where they still
// fit.
void CSpaceView::adoptScenario(const hppm::Scenario& s) {
    m_scenario = s;
    m_sampler.emplace(CSpaceSampler::forScenario(s));
    const int nseg = static_cast<int>(s.waypoints().size()) - 1;
    m_segment = std::clamp(m_segment, 0, std::max(nseg - 1, 0));
    if (m_i >= s.dof() || m_j >= s.dof() || m_i == m_j) {
        m_i = 0;
        m_j = std::min(1, s.dof() - 1);
    }
}

void CSpaceView::setScenario(const hppm::Scenario& s) {
    adoptScenario(s);
    m_plan.reset();
    m_frame = -1;
    rebuildControls();
    requestCompute();
}

namespace {
bool samePath(const hppm::PlanResult& a, const hppm::PlanResult& b) {
    if (a.path.size() != b.path.size() || a.lambda != b.lambda || a.segment != b.segment) return false;
    for (size_t i = 0; i < a.path.size(); ++i)
        if (a.path[i].size() != b.path[i].size() || a.path[i] != b.path[i]) return false;
    return a.status == b.status;
}
}  // namespace

bool CSpaceView::controlsMatch(const hppm::Scenario& s) const {
    if (!m_scenario || m_scenario->dof() != s.dof() || m_scenario->waypoints().size() != s.waypoints().size())
        return false;
    for (int k = 0; k < s.dof(); ++k)
        if (m_scenario->arm.link(k).name != s.arm.link(k).name) return false;
    return true;
}

void CSpaceView::setInputs(const hppm::Scenario& s, const hppm::PlanResult& plan, bool scenarioChanged) {
    const bool same = !scenarioChanged && m_scenario && m_plan && samePath(*m_plan, plan) && m_scene;
    const bool wasSuspended = m_suspended;
    m_suspended = false;
    if (same && !wasSuspended) return;  // nothing the grid depends on changed
    if (same && !m_watcher->isRunning() && m_scene->complete() && m_scene->grid.spec.nx >= m_resolution) {
        updateFrameMarker();  // the drawn refined scene is still right; only frame moves may be pending
        return;
    }
    if (scenarioChanged || !m_scenario) {
        const bool rebuild = !controlsMatch(s);
        adoptScenario(s);
        if (rebuild) rebuildControls();
    }
    m_plan = plan;
    if (m_frame >= static_cast<int>(plan.path.size())) m_frame = -1;
    requestCompute();
}

void CSpaceView::suspend() {
    m_suspended = true;
    ++m_generation;                  // a pass in flight is of an older edit
    if (m_cancel) *m_cancel = true;  // it stops at its next row and frees the cores for the planner
    m_frameTimer->stop();
}

void CSpaceView::setPlan(const hppm::PlanResult& plan) {
    m_plan = plan;
    requestCompute();
}

void CSpaceView::clearPlan() {
    m_plan.reset();
    m_frame = -1;
    requestCompute();
}

void CSpaceView::setFrame(int row) {
    m_frame = row;
    if (m_suspended) return;  // the next scene draws it
    updateFrameMarker();
    // A joint pair of a longer arm holds the other angles at the frame: the slice itself moves.
    if (!m_plane && m_scenario && m_scenario->dof() > 2 && m_plan) m_frameTimer->start();
}

void CSpaceView::showPlane(int segment) {
    m_plane = true;
    m_segment = std::max(segment, 0);
    rebuildControls();
    requestCompute();
}

void CSpaceView::showJoints(int i, int j) {
    m_plane = false;
    m_i = i;
    m_j = j;
    rebuildControls();
    requestCompute();
}

void CSpaceView::setResolution(int nodes) {
    m_resolution = std::clamp(nodes, 2, kMaxGridSide);
    requestCompute();
}

void CSpaceView::setLayers(const CSpaceLayers& layers) {
    m_layers = layers;
    m_layers.noteInTitle = false;
    m_updatingControls = true;
    m_heat->setCurrentIndex(layers.heat == Heat::Field ? 0 : layers.heat == Heat::GSign ? 1 : 2);
    m_maskBox->setChecked(layers.mask);
    m_zeroBox->setChecked(layers.zeroSet);
    m_pathBox->setChecked(layers.path);
    m_auxBox->setChecked(layers.aux);
    m_legendBox->setChecked(layers.legend);
    m_updatingControls = false;
    redraw();
}

void CSpaceView::rebuildControls() {
    m_updatingControls = true;
    m_mode->setCurrentIndex(m_plane ? 0 : 1);
    m_segmentBox->clear();
    m_iBox->clear();
    m_jBox->clear();
    if (m_scenario) {
        const int nseg = static_cast<int>(m_scenario->waypoints().size()) - 1;
        for (int k = 0; k < nseg; ++k) m_segmentBox->addItem(tr("Segment %1").arg(k + 1));
        for (int k = 0; k < m_scenario->dof(); ++k) {
            const QString name =
                tr("w%1 (%2)").arg(k + 1).arg(QString::fromStdString(m_scenario->arm.link(k).name));
            m_iBox->addItem(name);
            m_jBox->addItem(name);
        }
        m_segmentBox->setCurrentIndex(m_segment);
        m_iBox->setCurrentIndex(m_i);
        m_jBox->setCurrentIndex(m_j);
    }
    m_segmentBox->setVisible(m_plane);
    m_iBox->setVisible(!m_plane);
    m_jBox->setVisible(!m_plane);
    m_zeroBox->setEnabled(m_plane);
    m_auxBox->setEnabled(!m_plane);
    m_updatingControls = false;
}

CSpaceRequest CSpaceView::currentRequest(bool refined) const {
    CSpaceRequest r;
    r.plane = m_plane;
    r.segment = m_segment;
    r.i = m_i;
    r.j = m_j;
    r.size = refined ? m_resolution : std::min(kCoarseNodes, m_resolution);
    if (!m_plane && m_plan && m_frame >= 0 && m_frame < static_cast<int>(m_plan->path.size())) {
        r.at = m_plan->path[static_cast<size_t>(m_frame)];
    }
    return r;
}

void CSpaceView::requestCompute() {
    ++m_generation;
    m_suspended = false;
    if (!m_scenario) return;
    if (m_cancel) *m_cancel = true;  // the running pass stops at its next row
    if (m_watcher->isRunning()) {
        m_pending = true;  // passFinished starts the newest request
        return;
    }
    startPass(false);
}

void CSpaceView::startPass(bool refined) {
    const CSpaceRequest req = currentRequest(refined);
    if (const std::string err = checkRequest(*m_scenario, req); !err.empty()) {
        m_status->setText(QString::fromStdString(err));
        return;
    }
    m_cancel = std::make_shared<std::atomic<bool>>(false);
    m_passGeneration = m_generation;
    m_passRefined = refined || req.size >= m_resolution;
    if (!m_overlay) m_status->setText(refined ? tr("Refining (%1 × %1)…").arg(req.size) : tr("Computing…"));
    m_passMs = std::make_shared<double>(0.0);
    auto job = [s = *m_scenario, plan = m_plan, req, cancel = m_cancel, ms = m_passMs] {
        QElapsedTimer clock;
        clock.start();
        CSpaceScene sc =
            computeScene(s, plan ? &*plan : nullptr, req, 2, [cancel] { return cancel->load(); });
        *ms = static_cast<double>(clock.nsecsElapsed()) * 1e-6;
        return sc;
    };
    m_watcher->setFuture(QtConcurrent::run(job));
}

void CSpaceView::passFinished() {
    const CSpaceScene result = m_watcher->result();
    if (m_pending || m_passGeneration != m_generation) {
        m_pending = false;
        if (!m_suspended) startPass(false);  // suspended: the next setInputs starts the newest
        return;
    }
    if (!result.complete()) return;  // cancelled without a newer request (widget shutting down)
    m_scene = result;
    m_lastPassMs = *m_passMs;
    QElapsedTimer drawClock;
    drawClock.start();
    redraw();
    m_lastRedrawMs = static_cast<double>(drawClock.nsecsElapsed()) * 1e-6;
    const bool refined = m_passRefined;
    emit sceneShown(refined);
    if (!refined) {
        startPass(true);
    } else if (!m_overlay) {  // the overlay keeps its own status line
        long hits = 0;
        for (auto m : m_scene->grid.mask) hits += m;
        QString text = tr("%1 × %2 nodes, %3 % in collision")
                           .arg(m_scene->grid.spec.nx)
                           .arg(m_scene->grid.spec.ny)
                           .arg(100.0 * static_cast<double>(hits) /
                                    static_cast<double>(std::max<size_t>(m_scene->grid.mask.size(), 1)),
                                0, 'f', 1);
        // The plane's note (the tracked status, the start-goal connectivity) leads; then the grid.
        if (m_plane && !m_scene->note.isEmpty()) text = m_scene->note + QStringLiteral(" · ") + text;
        m_status->setText(text);
    }
}

void CSpaceView::redraw() {
    if (!shown()) return;
    m_drawer->show(*shown(), m_layers);
    m_plot->legend->setVisible(m_layers.legend);  // before show()'s queued replot
    updateFrameMarker();
}

void CSpaceView::showOverlay(const CSpaceScene& scene) {
    m_overlay = scene;
    m_status->setText(scene.note);
    redraw();
}

void CSpaceView::clearOverlay() {
    if (!m_overlay) return;
    m_overlay.reset();
    m_status->clear();
    redraw();
}

void CSpaceView::updateFrameMarker() {
    if (m_overlay || !m_scene || !m_plan || m_frame < 0 || m_frame >= static_cast<int>(m_plan->path.size())) {
        m_drawer->setFrame(std::nullopt);
        return;
    }
    const auto row = static_cast<size_t>(m_frame);
    if (m_scene->request.plane && m_plan->segment[row] != m_scene->request.segment) {
        m_drawer->setFrame(std::nullopt);
        return;
    }
    m_drawer->setFrame(sliceCoordinates(*m_scene, m_plan->path[row], m_plan->lambda[row]));
}

hppm::Vec CSpaceView::poseAt(double x, double y) const {
    if (!shown()) return {};
    return shown()->slice.point(x, y);
}

void CSpaceView::onMouseMove(QMouseEvent* e) {
    const CSpaceScene* sc = shown();
    if (!sc || !m_sampler) return;
    const double x = m_plot->xAxis->pixelToCoord(e->position().x());
    const double y = m_plot->yAxis->pixelToCoord(e->position().y());
    const GridSpec& sp = sc->grid.spec;
    if (x < sp.x0 || x > sp.x1 || y < sp.y0 || y > sp.y1) return;
    const Vec pose = poseAt(x, y);
    const bool hit = m_sampler->collides(pose);
    m_status->setText(tr("%1 = %2, %3 = %4: %5")
                          .arg(sc->request.plane ? QStringLiteral("s") : tr("w%1").arg(sc->request.i + 1))
                          .arg(x, 0, 'f', 3)
                          .arg(sc->request.plane ? QStringLiteral("λ") : tr("w%1").arg(sc->request.j + 1))
                          .arg(y, 0, 'f', 3)
                          .arg(hit ? tr("collision") : tr("free (click to add as a via pose)")));
    emit hovered(pose);
}

void CSpaceView::leaveEvent(QEvent* e) {
    emit hovered(Vec());
    QWidget::leaveEvent(e);
}

void CSpaceView::onMousePress(QMouseEvent* e) {
    // The overlay is the tuner's plane, not the scenario's: clicks there add nothing.
    if (m_overlay || !m_scene || !m_sampler || e->button() != Qt::LeftButton) return;
    const double x = m_plot->xAxis->pixelToCoord(e->position().x());
    const double y = m_plot->yAxis->pixelToCoord(e->position().y());
    const GridSpec& sp = m_scene->grid.spec;
    if (x < sp.x0 || x > sp.x1 || y < sp.y0 || y > sp.y1) return;
    const Vec pose = poseAt(x, y);
    if (m_sampler->collides(pose)) return;
    emit cellClicked(pose);
}

}  // namespace hppm::ui
