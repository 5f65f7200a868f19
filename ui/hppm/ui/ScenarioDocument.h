#pragma once
// The open scenario: a core Scenario value, its file, the modified flag and the undo stack of every edit.

#include <QElapsedTimer>
#include <QObject>
#include <QString>
#include <QUndoStack>
#include <memory>

#include "hppm/geometry/Validity.h"
#include "hppm/model/Scenario.h"

namespace hppm::ui {

/// Which pose an edit addresses.
enum class PoseKind { Start, Goal, Via };

/// Holds the current scenario. Views read scenario() and redraw on changed(); every change goes through
/// edit() (or a helper that calls it), which pushes one QUndoCommand. Edits that share a non-zero mergeKey
/// merge into one undo step (one mouse drag or one slider drag = one step).
class ScenarioDocument : public QObject {
    Q_OBJECT
public:
    explicit ScenarioDocument(QObject* parent = nullptr);
    ~ScenarioDocument() override;

    const Scenario& scenario() const { return m_scenario; }
    /// The validity seam of the current scenario revision (built on first use after each change; GUI thread).
    const Validity& validity() const;
    QString filePath() const { return m_filePath; }
    /// File name for titles: the file's name, or the built-in's name, or "untitled"; "(recovered)" added
    /// while the document holds an unsaved recovered autosave.
    QString displayName() const;
    /// displayName() without the recovered mark (what an autosave records).
    QString baseName() const;
    /// Opened by restoreRecovered() and not saved (or replaced) since.
    bool isRecovered() const { return m_recovered; }
    bool isModified() const { return !m_undo.isClean(); }
    QUndoStack* undoStack() { return &m_undo; }

    /// Replaces the whole scenario as one undoable edit. Refuses (returns false, sets lastError()) a scenario
    /// whose structure is invalid (validateStructure), so the document always holds a drawable scenario.
    /// An edit that changes nothing pushes nothing.
    bool edit(const Scenario& after, const QString& text, int mergeKey = 0);
    QString lastError() const { return m_lastError; }
    /// A fresh key for a merge group (call on mouse press / slider press).
    int newMergeKey() { return ++m_mergeCounter; }
    /// The merge key for a run of small steps of one control (spin-box arrows and buttons, wheel ticks,
    /// slider keys): the same key while the steps of `source` come less than kStepMergeMs apart, a fresh one
    /// after a pause or from another control. A run of steps is then one undo step, as a drag is.
    int stepMergeKey(const QObject* source);
    static constexpr qint64 kStepMergeMs = 1000;

    // Convenience edits; each is one undo step (or merges under mergeKey).
    bool addObstacle(const Obstacle& o);
    bool removeObstacle(int index);
    bool duplicateObstacle(int index);
    bool setObstacle(int index, const Obstacle& o, const QString& text, int mergeKey = 0);
    /// Moves the obstacle so that its anchor (hppm/model/Shape.h: a centre, a wall's middle) is at `center`.
    bool moveObstacle(int index, const Vec2& center, int mergeKey = 0);
    /// Sets obstacle `index`'s repulsion P (the signed strength of its poles).
    bool setRepulsion(int index, double repulsion, int mergeKey = 0);
    /// Sets a pose (absolute link angles, radians); viaIndex only for PoseKind::Via. A goal or via given as a
    /// tip target becomes this pose (the target is dropped: the user set the pose).
    bool setPose(PoseKind kind, const Vec& w, int viaIndex = 0, int mergeKey = 0);
    /// Gives segment end `end` (via[end], or the goal at end == via.size()) a tip target, or none (it keeps
    /// its pose). Every edit solves the tip targets again (hppm/geometry/TipGoal.h): the pose is the IK's
    /// choice.
    bool setTipTarget(size_t end, const std::optional<TipTarget>& target, const QString& text,
                      int mergeKey = 0);
    bool setPlanner(const PlannerSettings& p, const QString& text, int mergeKey = 0);
    /// Appends a link (length in scenario units) at the tip of link `parent` (-1 = base); in every pose it
    /// takes its parent's angle, so it continues straight. Resets custom aux rows (their size changes).
    bool addLink(int parent, double length);
    /// Removes link `index` (and re-parents its children to its parent). Refuses to remove the last link.
    bool removeLink(int index);
    bool setLinkLength(int index, double length, int mergeKey = 0);

    /// Replaces the scenario without undo history (New/Open): clears the stack, sets file and clean state.
    void reset(const Scenario& s, const QString& filePath);
    /// Loads a file or built-in name. On failure the current scenario stays as it was; the error is returned
    /// ("" on success).
    QString load(const QString& pathOrName);
    /// Opens an autosaved scenario after a crash as unsaved changes belonging to `filePath` ("" = none;
    /// then `name` titles it). If that file still loads (or, with no file, `name` is a built-in) it becomes
    /// the undo base, so Undo shows the file as saved and the recovery is one undo step; either way the
    /// document is modified until it is saved.
    void restoreRecovered(const Scenario& s, const QString& filePath, const QString& name);
    /// Saves atomically to path (and adopts it as the file path). Returns an error or "".
    QString saveAs(const QString& path);

    /// Only ScenarioEdit calls this (redo/undo).
    void applyFromCommand(const Scenario& s);

signals:
    /// The scenario changed (edit, undo, redo, load).
    void changed();
    /// The whole scenario was replaced (New, Open, recovery): results of the previous one no longer apply.
    /// Emitted just before changed().
    void replaced();
    /// File path or modified flag changed (for the window title).
    void titleChanged();

private:
    void setScenario(const Scenario& s);

    Scenario m_scenario;
    mutable std::unique_ptr<const Validity> m_validity;  // of m_scenario; null until asked for
    QString m_filePath;
    QString m_builtinName;
    QString m_lastError;
    QUndoStack m_undo;
    int m_mergeCounter = 0;
    const QObject* m_stepSource = nullptr;  // the control of the last step run (stepMergeKey)
    int m_stepKey = 0;
    QElapsedTimer m_stepClock;
    bool m_recovered = false;
};

/// Pads or cuts per-link vectors (poses, points per link) after the link count changed.
void resizeForLinks(Scenario& s, int oldCount);

}  // namespace hppm::ui
