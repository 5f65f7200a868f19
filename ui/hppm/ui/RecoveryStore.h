#pragma once
// The recovery directory: one autosave slot per running studio, guarded by a lock file, and the slots that
// crashed or killed studios left behind.

#include <QDateTime>
#include <QString>
#include <map>
#include <memory>
#include <vector>

#include "hppm/io/ScenarioJson.h"

class QLockFile;

namespace hppm::ui {

/// One session found in the recovery directory whose owner is gone.
struct RecoveryEntry {
    QString id;             // "session-<pid>-<ms since epoch>"
    QString scenarioFile;   // <dir>/<id>.json, the autosaved scenario
    QString originalPath;   // the file the document belonged to; "" for an untitled or built-in scenario
    QString name;           // the document's name for titles ("arm.json", "case1"); "" if unknown
    QDateTime savedAt;      // when the autosave was written (UTC)
    qint64 pid = 0;         // the studio process that wrote it
    io::ScenarioLoad load;  // the autosaved scenario, or why it cannot be read
    /// The last autosave could not be read but the one before it (<id>.json.bak) could: `load` and
    /// `savedAt` are the backup's, `damage` says what is wrong with the last one.
    bool fromBackup = false;
    std::string damage;
    qint64 bytes = 0;  // the session's files on disk (scenario, backup, sidecar)
};

/// Files of session <id> in the directory: <id>.lock (a QLockFile held while the studio runs), <id>.json
/// (the scenario, written with io::saveScenario: atomic, previous autosave in <id>.json.bak) and <id>.info
/// (JSON sidecar: original path, name, time, pid). The pid and start time in the id keep two studios apart;
/// the lock tells a live owner from a dead one: a session is orphaned when its lock is missing or stale (its
/// process is not running). Everything here is synchronous work on a few small files.
class RecoveryStore {
public:
    /// Uses `dir` (created on demand) for every file.
    explicit RecoveryStore(const QString& dir);
    /// Releases this session's lock and every claimed orphan's lock; keeps all files (only clear() and
    /// discard() delete), so a studio that ends without a clean shutdown leaves its autosave behind.
    ~RecoveryStore();
    RecoveryStore(const RecoveryStore&) = delete;
    RecoveryStore& operator=(const RecoveryStore&) = delete;

    /// The studio's directory: <QStandardPaths::AppDataLocation>/recovery.
    static QString defaultDir();
    QString dir() const { return m_dir; }

    /// Claims this process's own slot: creates the directory and takes the session lock. Error or "".
    QString open();
    bool isOpen() const { return m_lock != nullptr; }
    QString sessionId() const { return m_id; }
    /// <dir>/<id>.json of this session (whether or not it exists yet).
    QString scenarioFile() const;
    /// Writes `s` atomically to this session's slot, then its sidecar. Error or "". Needs open().
    QString write(const Scenario& s, const QString& originalPath, const QString& name);
    /// Whether this session's recovery file exists.
    bool hasFile() const;
    /// Deletes this session's files (scenario, backup, sidecar); the lock stays while the session goes on.
    void clear();

    /// Sessions whose owner is gone, newest first, each with its scenario loaded (or the load error; when
    /// the last autosave is damaged its backup is tried, see RecoveryEntry::fromBackup). Each one returned
    /// stays locked by this store until discard(), setAside() or release(), so a second studio starting
    /// meanwhile does not offer it too. Stale locks without a scenario file are removed.
    std::vector<RecoveryEntry> claimOrphans();
    /// Deletes an orphan's files and releases it.
    void discard(const RecoveryEntry& e);
    /// Moves an orphan's files into <dir>/corrupt/ (out of the way of future scans, never deleted) and
    /// releases it. Returns the new path of its scenario file, or "" with *error set.
    QString setAside(const RecoveryEntry& e, QString* error);
    /// Keeps an orphan's files for a later start and releases its lock.
    void release(const RecoveryEntry& e);

private:
    QString pathOf(const QString& id, const char* suffix) const;
    void removeFiles(const QString& id) const;

    QString m_dir;
    QString m_id;
    std::unique_ptr<QLockFile> m_lock;
    std::map<QString, std::unique_ptr<QLockFile>> m_claimed;
};

}  // namespace hppm::ui
