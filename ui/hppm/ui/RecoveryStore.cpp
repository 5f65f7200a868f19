#include "hppm/ui/RecoveryStore.h"

#include <QCoreApplication>
#include <QDir>
#include <QFile>
#include <QFileInfo>
#include <QJsonDocument>
#include <QJsonObject>
#include <QLockFile>
#include <QMutex>
#include <QSet>
#include <QStandardPaths>
#include <QSysInfo>
#include <algorithm>

#include "hppm/io/PathCsv.h"
#include "hppm/io/Save.h"

namespace hppm::ui {

namespace {

constexpr char kInfoFormat[] = "hppm-recovery";

// Sessions held by stores in this process. A lock file naming our own pid is only ours if one of these
// holds it; otherwise an earlier process had the same pid (pid reuse after a crash, common in containers).
QMutex& liveMutex() {
    static QMutex m;
    return m;
}
QSet<QString>& liveIds() {
    static QSet<QString> s;
    return s;
}

QString newSessionId() {
    // ms since the epoch, strictly increasing within the process, so two stores never share an id.
    static qint64 last = 0;
    const QMutexLocker lock(&liveMutex());
    last = std::max(last + 1, QDateTime::currentMSecsSinceEpoch());
    return QStringLiteral("session-%1-%2").arg(QCoreApplication::applicationPid()).arg(last);
}

std::unique_ptr<QLockFile> makeLock(const QString& path) {
    auto lf = std::make_unique<QLockFile>(path);
    // 0 = a lock is stale only when its process is gone. Qt's default (30 s) would call the lock of a
    // studio that has simply run for a minute stale, and a second studio would take its session.
    lf->setStaleLockTime(0);
    return lf;
}

}  // namespace

RecoveryStore::RecoveryStore(const QString& dir) : m_dir(QDir::cleanPath(dir)) {}

RecoveryStore::~RecoveryStore() {
    if (m_lock) {
        const QMutexLocker lock(&liveMutex());
        liveIds().remove(m_id);
    }
    // unique_ptr<QLockFile> unlocks (and deletes the lock file) on destruction; data files stay.
}

QString RecoveryStore::defaultDir() {
    return QStandardPaths::writableLocation(QStandardPaths::AppDataLocation) + QStringLiteral("/recovery");
}

QString RecoveryStore::pathOf(const QString& id, const char* suffix) const {
    return m_dir + QLatin1Char('/') + id + QLatin1String(suffix);
}

QString RecoveryStore::scenarioFile() const {
    return pathOf(m_id, ".json");
}

QString RecoveryStore::open() {
    if (m_lock) return {};
    if (!QDir().mkpath(m_dir)) return QStringLiteral("%1: cannot create the recovery directory").arg(m_dir);
    const QString id = newSessionId();
    auto lf = makeLock(pathOf(id, ".lock"));
    if (!lf->tryLock(0)) {
        return QStringLiteral("%1: cannot take the autosave lock (error %2)")
            .arg(lf->fileName())
            .arg(static_cast<int>(lf->error()));
    }
    m_id = id;
    m_lock = std::move(lf);
    const QMutexLocker lock(&liveMutex());
    liveIds().insert(m_id);
    return {};
}

QString RecoveryStore::write(const Scenario& s, const QString& originalPath, const QString& name) {
    if (!m_lock) return QStringLiteral("the recovery store is not open");
    const std::string err = io::saveScenario(s, scenarioFile());
    if (!err.empty()) return QString::fromStdString(err);
    // The sidecar comes second: a crash between the two leaves the new scenario with the previous sidecar,
    // whose path and name are still right (only its time is a minute old).
    QJsonObject info;
    info[QStringLiteral("format")] = QLatin1String(kInfoFormat);
    info[QStringLiteral("version")] = 1;
    info[QStringLiteral("originalPath")] = originalPath;
    info[QStringLiteral("name")] = name;
    info[QStringLiteral("savedAt")] = QDateTime::currentDateTimeUtc().toString(Qt::ISODateWithMs);
    info[QStringLiteral("pid")] = QCoreApplication::applicationPid();
    info[QStringLiteral("app")] =
        QCoreApplication::applicationName() + QLatin1Char(' ') + QCoreApplication::applicationVersion();
    return QString::fromStdString(io::saveJson(QJsonDocument(info).toJson(), pathOf(m_id, ".info")));
}

bool RecoveryStore::hasFile() const {
    return m_lock && QFileInfo::exists(scenarioFile());
}

void RecoveryStore::removeFiles(const QString& id) const {
    for (const char* suffix : {".json", ".json.bak", ".info"}) QFile::remove(pathOf(id, suffix));
}

void RecoveryStore::clear() {
    if (m_lock) removeFiles(m_id);
}

std::vector<RecoveryEntry> RecoveryStore::claimOrphans() {
    std::vector<RecoveryEntry> out;
    const QDir d(m_dir);
    if (!d.exists()) return out;
    QSet<QString> ids;
    for (const QFileInfo& fi :
         d.entryInfoList({QStringLiteral("session-*.json"), QStringLiteral("session-*.lock"),
                          QStringLiteral("session-*.info")},
                         QDir::Files)) {
        ids.insert(fi.completeBaseName());
    }
    const qint64 myPid = QCoreApplication::applicationPid();
    for (const QString& id : ids) {
        if (id == m_id || m_claimed.count(id) != 0) continue;
        {
            const QMutexLocker lock(&liveMutex());
            if (liveIds().contains(id)) continue;  // another store in this process (tests) owns it
        }
        auto lf = makeLock(pathOf(id, ".lock"));
        if (!lf->tryLock(0)) {
            qint64 pid = 0;
            QString host, app;
            const bool mine = lf->error() == QLockFile::LockFailedError &&
                              lf->getLockInfo(&pid, &host, &app) && pid == myPid &&
                              host == QSysInfo::machineHostName();
            if (!mine || !lf->removeStaleLockFile() || !lf->tryLock(0)) continue;  // a live owner
        }
        const QString json = pathOf(id, ".json");
        if (!QFileInfo::exists(json)) {
            removeFiles(id);  // a session that crashed before its first autosave: nothing to recover
            continue;         // lf unlocks and removes the stale lock
        }
        RecoveryEntry e;
        e.id = id;
        e.scenarioFile = json;
        e.savedAt = QFileInfo(json).lastModified().toUTC();
        e.pid = id.section(QLatin1Char('-'), 1, 1).toLongLong();
        QFile infoFile(pathOf(id, ".info"));
        if (infoFile.open(QIODevice::ReadOnly)) {
            // The sidecar is a convenience: without it (or with a damaged one) the scenario is still offered.
            const QJsonObject info = QJsonDocument::fromJson(infoFile.readAll()).object();
            if (info.value(QStringLiteral("format")).toString() == QLatin1String(kInfoFormat)) {
                e.originalPath = info.value(QStringLiteral("originalPath")).toString();
                e.name = info.value(QStringLiteral("name")).toString();
                const QDateTime t = QDateTime::fromString(info.value(QStringLiteral("savedAt")).toString(),
                                                          Qt::ISODateWithMs);
                if (t.isValid()) e.savedAt = t.toUTC();
                const qint64 pid = info.value(QStringLiteral("pid")).toInteger();
                if (pid > 0) e.pid = pid;
            }
        }
        // Collisions in the start or goal are allowed, as in the editor (ScenarioDocument::load).
        e.load = io::loadScenario(json, false);
        const QString bak = pathOf(id, ".json.bak");
        if (!e.load.ok() && QFileInfo::exists(bak)) {
            // The last autosave is damaged (a disk that filled up or failed under it): the one before it
            // may still be whole.
            io::ScenarioLoad older = io::loadScenario(bak, false);
            if (older.ok()) {
                e.fromBackup = true;
                e.damage = e.load.error;
                e.load = std::move(older);
                e.savedAt = QFileInfo(bak).lastModified().toUTC();
            }
        }
        for (const char* suffix : {".json", ".json.bak", ".info"})
            e.bytes += QFileInfo(pathOf(id, suffix)).size();
        if (e.name.isEmpty() && e.load.ok()) {  // no sidecar: the scenario's own name
            e.name = e.load.scenario->name.empty() ? QStringLiteral("untitled")
                                                   : QString::fromStdString(e.load.scenario->name);
        }
        m_claimed[id] = std::move(lf);
        out.push_back(std::move(e));
    }
    std::sort(out.begin(), out.end(), [](const RecoveryEntry& a, const RecoveryEntry& b) {
        return a.savedAt != b.savedAt ? a.savedAt > b.savedAt : a.id > b.id;
    });
    return out;
}

void RecoveryStore::discard(const RecoveryEntry& e) {
    if (m_claimed.count(e.id) == 0) return;  // only what this store holds
    removeFiles(e.id);
    m_claimed.erase(e.id);
}

QString RecoveryStore::setAside(const RecoveryEntry& e, QString* error) {
    if (m_claimed.count(e.id) == 0) {
        if (error) *error = QStringLiteral("%1: not claimed by this studio").arg(e.id);
        return {};
    }
    const QString dest = m_dir + QStringLiteral("/corrupt");
    const QString stem = dest + QLatin1Char('/') + e.id + QLatin1Char('-') +
                         QDateTime::currentDateTimeUtc().toString(QStringLiteral("yyyyMMdd'T'HHmmss"));
    QString moved;
    if (!QDir().mkpath(dest) || !QFile::rename(e.scenarioFile, stem + QStringLiteral(".json"))) {
        if (error) *error = QStringLiteral("%1: cannot move it into %2").arg(e.scenarioFile, dest);
    } else {
        moved = stem + QStringLiteral(".json");
        QFile::rename(pathOf(e.id, ".json.bak"), stem + QStringLiteral(".json.bak"));
        QFile::rename(pathOf(e.id, ".info"), stem + QStringLiteral(".info"));
    }
    m_claimed.erase(e.id);  // on failure the files stay where they were and are reported again next time
    return moved;
}

void RecoveryStore::release(const RecoveryEntry& e) {
    m_claimed.erase(e.id);
}

}  // namespace hppm::ui
