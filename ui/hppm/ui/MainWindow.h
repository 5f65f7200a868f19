#pragma once
// The studio's main window: workspace in the centre, parameter/property docks, plots, animation controls.

#include <QElapsedTimer>
#include <QIcon>
#include <QMainWindow>
#include <QSize>
#include <QStyle>
#include <optional>

#include "hppm/method/Planner.h"
#include "hppm/ui/DrawTimings.h"
#include "hppm/ui/RowTimer.h"

class QDockWidget;
class QLabel;
class QSlider;
class QMenu;
class QAction;
class QPushButton;
class QToolBar;
class QComboBox;
class QTimer;
class QTextBrowser;

namespace hppm::ui {

class ScenarioDocument;
class PlanController;
class Animation;
class WorkspaceView;
class ParameterPanel;
class PropertyPanel;
class PlotPanel;
class PlanHistory;

/// An exported picture's size in pixels (PDF and SVG: points) and, for PNG, its resolution (stored in the
/// file).
struct ImageOptions {
    QSize size;  // invalid: the view's size (workspace) or MainWindow::defaultExportSize (plot)
    int dpi = 150;
};

class MainWindow : public QMainWindow {
    Q_OBJECT
public:
    /// useSettings = false skips QSettings (geometry, docks, recent files): for tests and --screenshot.
    explicit MainWindow(QWidget* parent = nullptr, bool useSettings = true);
    ~MainWindow() override;

    ScenarioDocument* document() const { return m_doc; }
    PlanController* planController() const { return m_plan; }
    Animation* animation() const { return m_anim; }
    WorkspaceView* workspace() const { return m_workspace; }
    ParameterPanel* parameterPanel() const { return m_params; }
    PropertyPanel* propertyPanel() const { return m_props; }
    PlotPanel* plotPanel() const { return m_plots; }
    /// The plan results of the scenario on screen (the newest, the last verified); views observe it.
    PlanHistory* history() const { return m_history; }
    QSlider* timeline() const { return m_timeline; }
    /// File > Export (other panels add their exports to it).
    QMenu* exportMenu() const { return m_exportMenu; }
    /// The robot's time along a path (the robot panel provides it): with it, the animation plays in real time
    /// (1x = as long as the robot takes) and the plots offer a seconds axis; `what` says whose time it is
    /// (for the speed box's tooltip). Null: rows per frame, rows axis only.
    void setRowTimer(RowTimer timer, const QString& what);
    /// Times the playable path again (the row timer's profile or speed changed).
    void retimePlayback();
    /// Adds a dock (e.g. the C-space view or the robot panel) and lists it in the View menu.
    void addPanel(QDockWidget* dock, Qt::DockWidgetArea area);

    /// Opens a scenario file or built-in name. On failure the open scenario stays; the error is shown in the
    /// status bar and a non-modal message box, and returned ("" on success).
    QString openFile(const QString& pathOrName);
    /// Exports by suffix: workspace .png/.pdf/.svg; plot .png/.pdf/.svg; path .csv. Return an error or "".
    QString exportWorkspace(const QString& path, ImageOptions options = {});
    QString exportPlot(const QString& path, ImageOptions options = {});
    /// What the export dialog offers first: at least 1200 px wide, never smaller than on screen.
    QSize defaultExportSize(int what) const;
    /// The path CSV is the last verified path (while the current plan failed, that of an earlier version of
    /// the scene), or, when there is none, the failed attempt: exportWarning() says so.
    QString exportPathCsv(const QString& path);
    /// Why the path that exportPathCsv writes is not a verified path of the scene on screen ("" when it is).
    QString exportWarning() const;
    /// The last verified path of this scenario, kept while later plans fail (null: none yet).
    const hppm::PlanResult* lastVerified() const;
    /// The newest plan result, failed or not (an empty InvalidInput result before the first).
    const hppm::PlanResult& lastResult() const;
    /// `path` with the extension of `selectedFilter` ("PNG (*.png)") when it has none.
    static QString withFilterSuffix(const QString& path, const QString& selectedFilter);
    /// The result summary shown in the Result box (also copied by Edit > Copy result summary).
    QString resultSummary() const;
    /// When false, New/Open/Close discard unsaved changes without asking (tests).
    void setConfirmDiscard(bool on) { m_confirmDiscard = on; }
    /// Request id of the result on screen.
    quint64 shownRequest() const;
    /// How long the result on screen took: request -> drawn, and the GUI time of its parts (the benches).
    const DrawTimings& timings() const { return m_timings; }

    /// A drag is under way (a repulsion slider is held): re-plans run as interactive previews, which stop
    /// early when the branch is clearly lost (PlanMode::Interactive). Ending the drag re-plans in full when a
    /// preview was requested meanwhile.
    void setInteractive(bool on);
    bool isInteractive() const { return m_interactive; }

    /// The action the Result box's Auto-tune button triggers when a plan fails (Plan > Auto-tune); null hides
    /// the button.
    void setAutoTuneAction(QAction* a);
    QPushButton* autoTuneButton() const { return m_autoTuneButton; }
    /// Plan > Paper mode (checkable): plans in the paper's fixed-radius mode (setPaperMode) instead of the
    /// scenario's radius mode, without editing the scenario. Remembered across sessions.
    QAction* paperModeAction() const { return m_paperMode; }

    /// True when a window of client geometry g fits in the screen's available geometry (restored settings
    /// are used only then).
    static bool geometryFits(const QRect& g, const QRect& available);
    /// The first-start geometry: 90 % of the available geometry (at most 1600 x 1000), centred.
    static QRect defaultGeometry(const QRect& available);

signals:
    /// The newest plan result's path is drawn in the workspace (repainted); `latencyMs` = request -> now.
    /// The plots and labels follow in a later event-loop turn (planShown), and so do the docks listening
    /// here.
    void pathDrawn(quint64 requestId, double latencyMs);
    /// A plan result has been drawn completely (workspace repainted, plots replotted, labels set). Not
    /// emitted for a result that a newer one replaced before its plots were drawn.
    void planShown(quint64 requestId, double latencyMs);
    /// The window accepted a close: unsaved changes were saved or discarded (Autosave ends its session).
    void closeAccepted();

protected:
    void closeEvent(QCloseEvent* e) override;
    void dragEnterEvent(QDragEnterEvent* e) override;
    void dropEvent(QDropEvent* e) override;

private:
    void buildActions();
    void buildDocks();
    QWidget* buildResultBox(QWidget* parent);
    void buildFileMenu(QMenu* file, QToolBar* tb);
    void buildEditMenu(QMenu* edit, QToolBar* tb);
    void buildTools(QMenu* edit, QToolBar* tb);
    void buildViewMenu(QToolBar* tb);
    void buildPlanMenu(QMenu* plan);
    void buildAnimationBar(QMenu* play);
    void buildHelpMenu();
    QString shortcutsText() const;
    /// The scenario with the settings the planner runs it with (Plan > Paper mode applied).
    Scenario plannedScenario() const;
    PlanOverrides overrides() const;
    QString aboutText() const;
    QAction* stableUndoAction(QAction* stackAction, const QIcon& icon, const QString& shortText);
    QIcon icon(QStyle::StandardPixmap which) const;
    void applyGeometry(const QByteArray& saved);
    void forgetResults();
    void requestPlan();
    void holdWorkspace(bool hold);
    void onPlanFinished(const hppm::PlanResult& r, quint64 id);
    void drawPath();
    void finishShow(quint64 id);
    void updatePlots();
    void onFrame(int f);
    void showPlayablePath(const hppm::PlanResult& r);
    /// The animation's robot times for the playable path (none without a row timer).
    void timePlayback();
    void updateTitle();
    bool maybeDiscard();
    void addRecent(const QString& path);
    void rebuildRecentMenu();
    void saveFile(bool askPath);
    void exportDialog(int what);
    std::optional<ImageOptions> askImageOptions(int what, const QString& path);

    ScenarioDocument* m_doc;
    PlanController* m_plan;
    Animation* m_anim;
    WorkspaceView* m_workspace;
    ParameterPanel* m_params = nullptr;
    PropertyPanel* m_props = nullptr;
    PlotPanel* m_plots = nullptr;
    QTextBrowser* m_resultLabel = nullptr;
    QPushButton* m_autoTuneButton = nullptr;
    QAction* m_autoTuneAction = nullptr;
    QLabel* m_statusResult = nullptr;
    QLabel* m_statusCollision = nullptr;
    QLabel* m_statusCursor = nullptr;
    QSlider* m_timeline = nullptr;
    QLabel* m_frameLabel = nullptr;
    QMenu* m_viewMenu = nullptr;
    QMenu* m_recentMenu = nullptr;
    QMenu* m_exportMenu = nullptr;
    QComboBox* m_speedBox = nullptr;
    RowTimer m_rowTimer;
    QString m_rowTimerWhat;
    QAction* m_paperMode = nullptr;
    QAction* m_playAction = nullptr;
    QStringList m_recent;
    std::vector<std::string> m_linkNames;
    bool m_useSettings;
    bool m_confirmDiscard = true;
    PlanHistory* m_history;
    DrawTimings m_timings;
    static constexpr int kWorkspaceHoldMs = 40;
    bool m_workspaceHeld = false;  // an edit's paint waits for its plan (at most kWorkspaceHoldMs)
    QTimer* m_holdTimer = nullptr;
    static constexpr qint64 kDragPlotsMs = 100;
    QTimer* m_plotsTimer = nullptr;  // a drag's plots, at most every kDragPlotsMs
    QElapsedTimer m_plotsClock;
    bool m_deferPlots = false;  // drawPath runs: the plots' cursor waits for their data
    struct PlottedKey {         // what the plots show now: their data is rebuilt only when it changes
        quint64 verified = 0, failed = 0;
        std::vector<std::string> names;
        bool valid = false;
        bool operator==(const PlottedKey&) const = default;
    } m_plotted;
    bool m_interactive = false;
    bool m_previewed = false;  // an interactive request was made since the last full one
    QString m_lastDir;
    bool m_firstPlanShown = false;  // a plan has been drawn since the scenario was opened
};

}  // namespace hppm::ui
