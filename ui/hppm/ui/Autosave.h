#pragma once
// Autosave of the open scenario to a recovery file, and the offer to restore one after a crash.

#include <QObject>
#include <QStringList>
#include <QTimer>
#include <functional>

#include "hppm/ui/RecoveryStore.h"

class QWidget;

namespace hppm::ui {

class ScenarioDocument;
class MainWindow;

/// The answer to "Recover unsaved changes to <name> from <time>?".
enum class RecoveryChoice {
    Restore,  // open it as unsaved changes; its recovery file is then deleted
    Discard,  // delete its recovery file
    Later,    // keep the file and ask again at the next start (also closing the box)
};
/// Asks about one orphaned session; the studio shows a message box, tests answer directly.
using RecoveryPrompt = std::function<RecoveryChoice(const RecoveryEntry&)>;

/// How many orphaned sessions recover() keeps: the newest that fit both bounds (always the newest one);
/// older ones are deleted and reported. Each kill of a studio with unsaved changes (and "Later" at the next
/// start) leaves one session: without a bound they pile up (164 MB after 8 kills of a 12 MB scene).
struct RecoveryLimits {
    int maxSessions = 5;
    qint64 maxBytes = qint64(100) << 20;  // the sessions' files: scenario, previous autosave, sidecar
};

/// What recover() did.
struct RecoveryOutcome {
    int offered = 0;  // sessions the prompt was asked about
    bool restored = false;
    QString restoredName;  // the restored document's name
    int discarded = 0;
    int kept = 0;               // left for a later start (Later, no prompt, or one already restored)
    QStringList problems;       // one clear message per unreadable (or damaged) recovery file
    QStringList setAsidePaths;  // where the unreadable ones were moved
    QStringList dropped;        // the older sessions deleted to keep within RecoveryLimits, one line each
    qint64 droppedBytes = 0;
    QString droppedNote;  // one sentence saying what was dropped and why ("" when nothing was)
};

/// While the document has unsaved changes, writes it every intervalMs (60 s in the studio) to this
/// session's slot of a RecoveryStore, but only if it changed since the last autosave. The file is deleted
/// as soon as the document is clean again (saved, or undone to the saved state, or another file opened) and
/// by endSession(). Nothing else deletes it: a crash or kill leaves it for recover() in the next studio.
class Autosave : public QObject {
    Q_OBJECT
public:
    /// Opens a slot in `dir` (RecoveryStore::defaultDir() in the studio) and starts the timer. If the slot
    /// cannot be opened, error() says why and nothing is autosaved (the studio still works). intervalMs <= 0
    /// turns autosave off (`--autosave 0`): no timer, but recover() still offers what earlier studios left,
    /// and a restored scenario is still written once to this session's slot, so a crash cannot lose it.
    Autosave(ScenarioDocument* doc, const QString& dir, int intervalMs = 60000, QObject* parent = nullptr);

    QString error() const { return m_error; }
    /// The autosave period; 0 = autosave is off.
    int intervalMs() const { return m_off ? 0 : m_timer.interval(); }
    void setLimits(const RecoveryLimits& limits) { m_limits = limits; }
    RecoveryStore& store() { return m_store; }
    /// This session's recovery file ("" when there is none at the moment).
    QString recoveryFile() const { return m_store.hasFile() ? m_store.scenarioFile() : QString(); }
    /// Autosaves written so far (a test and status figure).
    int writeCount() const { return m_writes; }

    /// Offers each orphaned session (newest first) through `prompt`; a null prompt asks nothing and keeps
    /// them all. After one Restore or a Later the rest are kept for the next start. Sessions beyond the
    /// limits (setLimits) are deleted first, oldest first, and listed in the outcome. A damaged recovery file
    /// whose previous autosave loads is offered from that backup (the damaged one is moved aside once the
    /// user restores or discards it); an unreadable one is moved aside (RecoveryStore::setAside) and
    /// reported in the outcome, never deleted. Call it at startup, before any edit: a Restore replaces the
    /// document.
    RecoveryOutcome recover(const RecoveryPrompt& prompt);

public slots:
    /// One timer period: writes the document if it is modified and changed since the last autosave.
    void tick();
    /// A clean end (the user saved or discarded, the studio closes): deletes the file, stops autosaving.
    void endSession();

signals:
    void autosaved(const QString& file);
    /// An autosave could not be written (it is retried at the next tick).
    void failed(const QString& error);

private:
    void onCleanChanged(bool clean);
    /// Deletes the sessions beyond m_limits (`orphans` newest first) and says so in `out`.
    void dropBeyondLimits(std::vector<RecoveryEntry>& orphans, RecoveryOutcome& out);
    /// An unreadable orphan: moved aside, and the message.
    void quarantine(const RecoveryEntry& e, RecoveryOutcome& out);

    ScenarioDocument* m_doc;
    RecoveryStore m_store;
    QTimer m_timer;
    QString m_error;
    bool m_dirty = false;  // changed since the last autosave
    bool m_ended = false;
    bool m_off = false;  // intervalMs <= 0: no timer
    RecoveryLimits m_limits;
    int m_writes = 0;
};

/// The studio's prompt: a modal message box over `parent`, "Recover unsaved changes to <name> from <time>?"
/// with Restore, Discard and Later; Esc or closing the box means Later.
RecoveryChoice askRecovery(QWidget* parent, const RecoveryEntry& e);

/// Autosaves `w`'s document into `dir` every intervalMs; a close the window accepts (after Save or Discard)
/// ends the session cleanly. Failures show in the status bar. The Autosave is a child of `w`.
Autosave* attachAutosave(MainWindow& w, const QString& dir, int intervalMs = 60000);

/// recover() for the window: a restored scenario is fitted to the view, problems are shown in the status bar
/// and, when `w` is visible and a prompt is given, in a non-modal message box.
RecoveryOutcome recoverInto(MainWindow& w, Autosave& a, const RecoveryPrompt& prompt);

}  // namespace hppm::ui
