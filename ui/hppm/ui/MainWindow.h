#pragma once
// The studio's main window: workspace in the centre, parameter/property docks, plots, animation controls.

#include <QIcon>
#include <QMainWindow>
#include <QStyle>
#include <optional>

#include "hppm/Planner.h"

class QDockWidget;
class QLabel;
class QSlider;
class QMenu;
class QAction;
class QPushButton;
class QToolBar;

namespace hppm::ui {

class ScenarioDocument;
class PlanController;
class Animation;
class WorkspaceView;
class ParameterPanel;
class PropertyPanel;
class PlotPanel;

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
    QSlider* timeline() const { return m_timeline; }
    /// Adds a dock (e.g. the C-space view or the robot panel) and lists it in the View menu.
    void addPanel(QDockWidget* dock, Qt::DockWidgetArea area);

    /// Opens a scenario file or built-in name. On failure the open scenario stays; the error is shown in the
    /// status bar and a non-modal message box, and returned ("" on success).
    QString openFile(const QString& pathOrName);
    /// Exports by suffix: workspace .png/.pdf/.svg; plot .png/.pdf/.svg; path .csv. Return an error or "".
    QString exportWorkspace(const QString& path);
    QString exportPlot(const QString& path);
    /// The path CSV is the last verified path (while the current plan failed, that of an earlier version of
    /// the scene), or, when there is none, the failed attempt: exportWarning() says so.
    QString exportPathCsv(const QString& path);
    /// Why the path that exportPathCsv writes is not a verified path of the scene on screen ("" when it is).
    QString exportWarning() const;
    /// The last verified path of this scenario, kept while later plans fail (null: none yet).
    const hppm::PlanResult* lastVerified() const { return m_verified ? &*m_verified : nullptr; }
    /// The newest plan result, failed or not (an empty InvalidInput result before the first).
    const hppm::PlanResult& lastResult() const { return m_result; }
    /// `path` with the extension of `selectedFilter` ("PNG (*.png)") when it has none.
    static QString withFilterSuffix(const QString& path, const QString& selectedFilter);
    /// The result summary shown in the Result box (also copied by Edit > Copy result summary).
    QString resultSummary() const;
    /// When false, New/Open/Close discard unsaved changes without asking (tests).
    void setConfirmDiscard(bool on) { m_confirmDiscard = on; }
    /// Request id of the result on screen, and ms from that request to the result drawn.
    quint64 shownRequest() const { return m_shownRequest; }
    double shownLatencyMs() const { return m_shownLatencyMs; }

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
    /// A plan result has been drawn (workspace repainted, plots replotted).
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
    void buildTools(QToolBar* tb);
    void buildViewMenu(QToolBar* tb);
    void buildPlanMenu(QMenu* plan);
    void buildAnimationBar(QMenu* play);
    void buildHelpMenu();
    QString shortcutsText() const;
    QString aboutText() const;
    QAction* stableUndoAction(QAction* stackAction, const QIcon& icon, const QString& shortText);
    QIcon icon(QStyle::StandardPixmap which) const;
    void applyGeometry(const QByteArray& saved);
    void forgetResults();
    void requestPlan();
    void onPlanFinished(const hppm::PlanResult& r, quint64 id);
    void onFrame(int f);
    void showPlayablePath(const hppm::PlanResult& r);
    QString failureSummary() const;
    const hppm::PlanResult* exportedPath() const;
    void updateTitle();
    bool maybeDiscard();
    void addRecent(const QString& path);
    void rebuildRecentMenu();
    void saveFile(bool askPath);
    void exportDialog(int what);

    ScenarioDocument* m_doc;
    PlanController* m_plan;
    Animation* m_anim;
    WorkspaceView* m_workspace;
    ParameterPanel* m_params = nullptr;
    PropertyPanel* m_props = nullptr;
    PlotPanel* m_plots = nullptr;
    QLabel* m_resultLabel = nullptr;
    QPushButton* m_autoTuneButton = nullptr;
    QAction* m_autoTuneAction = nullptr;
    QLabel* m_statusResult = nullptr;
    QLabel* m_statusCollision = nullptr;
    QLabel* m_statusCursor = nullptr;
    QSlider* m_timeline = nullptr;
    QLabel* m_frameLabel = nullptr;
    QMenu* m_viewMenu = nullptr;
    QMenu* m_recentMenu = nullptr;
    QAction* m_paperMode = nullptr;
    QAction* m_playAction = nullptr;
    QStringList m_recent;
    std::vector<std::string> m_linkNames;
    bool m_useSettings;
    bool m_confirmDiscard = true;
    quint64 m_shownRequest = 0;
    double m_shownLatencyMs = 0;
    QString m_lastDir;
    bool m_hasResult = false;
    bool m_firstPlanShown = false;  // a plan has been drawn since the scenario was opened
    hppm::PlanResult m_result;
    std::optional<hppm::PlanResult> m_verified;  // the last verified path, kept while later plans fail
};

}  // namespace hppm::ui
