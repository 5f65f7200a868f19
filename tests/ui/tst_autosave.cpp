// Autosave and crash recovery: writes only when modified and changed, on the timer; a killed studio's
// autosave is offered at the next start and restores the identical modified scenario; clean saves remove
// it; unreadable ones are moved aside with a message; two studios keep to their own files.
//
// `tst_autosave --crash-child DIR SCENARIO` is the "studio" that crashes: it opens SCENARIO, edits it,
// autosaves into DIR, prints the recovery file and waits to be killed (SIGKILL: no cleanup at all).

#include <QApplication>
#include <QFile>
#include <QJsonDocument>
#include <QJsonObject>
#include <QLockFile>
#include <QMessageBox>
#include <QProcess>
#include <QPushButton>
#include <QRegularExpression>
#include <QSignalSpy>
#include <QStatusBar>
#include <QSysInfo>
#include <QTemporaryDir>
#include <QtTest>
#include <cstdio>
#include <map>

#include "../TestUtil.h"
#include "../support/DeadPid.h"
#include "hppm/io/SafeWrite.h"
#include "hppm/ui/Autosave.h"
#include "hppm/ui/MainWindow.h"
#include "hppm/ui/ScenarioDocument.h"

using namespace hppm;
using namespace hppm::ui;

namespace {

constexpr int kNoTimer = 3600 * 1000;  // the timer never fires during a test; tick() is called directly

// The edit every "crashed studio" makes: two undo steps, so the result differs from the file clearly.
void modify(ScenarioDocument& doc) {
    doc.setRepulsion(0, 0.123456789);
    const Vec2 c = doc.scenario().obstacles[0].center;
    doc.moveObstacle(0, Vec2(c.x() + 0.0625, c.y() - 0.03125));
}

Scenario modified(const QString& file) {
    ScenarioDocument doc;
    if (!doc.load(file).isEmpty()) qFatal("cannot load %s", qPrintable(file));
    modify(doc);
    return doc.scenario();
}

QByteArray readAll(const QString& path) {
    QFile f(path);
    return f.open(QIODevice::ReadOnly) ? f.readAll() : QByteArray();
}

QStringList sessionFiles(const QString& dir) {
    return QDir(dir).entryList({QStringLiteral("session-*")}, QDir::Files, QDir::Name);
}

void writeLock(const QString& path, qint64 pid, const QString& app) {
    QFile f(path);
    if (!f.open(QIODevice::WriteOnly | QIODevice::Truncate)) qFatal("cannot write %s", qPrintable(path));
    f.write(QByteArray::number(pid) + '\n' + app.toUtf8() + '\n' + QSysInfo::machineHostName().toUtf8() +
            '\n');
}

int crashChild(const QString& dir, const QString& scenario) {
    ScenarioDocument doc;
    if (!doc.load(scenario).isEmpty()) return 3;
    Autosave a(&doc, dir, kNoTimer);
    if (!a.error().isEmpty()) return 4;
    modify(doc);
    a.tick();
    std::printf("%s\n", qPrintable(a.recoveryFile()));
    std::fflush(stdout);
    return QCoreApplication::exec();  // until SIGKILL
}

}  // namespace

using hppm::test::deadPid;

class TestAutosave : public QObject {
    Q_OBJECT
    QTemporaryDir m_tmp;
    QString m_dir;       // the recovery directory of this test
    QString m_scenario;  // a scenario file (case1) the documents belong to
    QProcess* m_child = nullptr;

    // A studio that opened m_scenario, edited it, autosaved and ended without a clean shutdown (its
    // session is left behind, as after a crash); returns its recovery file.
    QString leaveModifiedSession() {
        ScenarioDocument doc;
        if (!doc.load(m_scenario).isEmpty()) return {};
        Autosave a(&doc, m_dir, kNoTimer);
        modify(doc);
        a.tick();
        return a.recoveryFile();
    }

    // Starts a crash child and waits for its first autosave; returns its recovery file.
    QString startChild() {
        m_child = new QProcess(this);
        QProcessEnvironment env = QProcessEnvironment::systemEnvironment();
        env.insert(QStringLiteral("QT_QPA_PLATFORM"), QStringLiteral("offscreen"));
        m_child->setProcessEnvironment(env);
        m_child->start(QCoreApplication::applicationFilePath(),
                       {QStringLiteral("--crash-child"), m_dir, m_scenario});
        if (!m_child->waitForStarted(10000)) return {};
        while (!m_child->canReadLine() && m_child->state() == QProcess::Running)
            m_child->waitForReadyRead(200);
        return QString::fromLocal8Bit(m_child->readLine()).trimmed();
    }
    void killChild() {
        m_child->kill();  // SIGKILL: no destructors, the lock file stays with a dead pid
        m_child->waitForFinished(10000);
        delete m_child;
        m_child = nullptr;
    }

private slots:
    void init() {
        QVERIFY(m_tmp.isValid());
        m_dir = m_tmp.filePath(QStringLiteral("recovery-%1").arg(QTest::currentTestFunction()));
        m_scenario = m_tmp.filePath(QStringLiteral("arm-%1.json").arg(QTest::currentTestFunction()));
        QCOMPARE(QString::fromStdString(io::saveScenario(test::builtin("case1"), m_scenario)), QString());
    }
    void cleanup() {
        if (m_child) killChild();
    }

    void tick_writesOnlyWhenModifiedAndChangedSinceTheLastAutosave() {
        ScenarioDocument doc;
        QCOMPARE(doc.load(m_scenario), QString());
        Autosave a(&doc, m_dir, kNoTimer);
        QCOMPARE(a.error(), QString());
        a.tick();
        QCOMPARE(a.writeCount(), 0);  // clean: nothing to recover
        QCOMPARE(a.recoveryFile(), QString());

        modify(doc);
        QCOMPARE(a.writeCount(), 0);  // an edit alone writes nothing: only the timer does
        a.tick();
        QCOMPARE(a.writeCount(), 1);
        const QString file = a.recoveryFile();
        QVERIFY(QFileInfo::exists(file));
        QVERIFY(
            file.startsWith(m_dir + QStringLiteral("/session-%1-").arg(QCoreApplication::applicationPid())));
        const io::ScenarioLoad back = io::loadScenario(file, false);
        QVERIFY2(back.ok(), back.error.c_str());
        QVERIFY(io::identical(*back.scenario, doc.scenario()));

        a.tick();
        a.tick();
        QCOMPARE(a.writeCount(), 1);  // no change since: no write

        doc.setRepulsion(1, 0.5);
        a.tick();
        QCOMPARE(a.writeCount(), 2);
        QVERIFY(io::identical(*io::loadScenario(file, false).scenario, doc.scenario()));

        // The sidecar names the document's file, its name, the time and this process.
        const QJsonObject info =
            QJsonDocument::fromJson(
                readAll(QString(file).replace(QStringLiteral(".json"), QStringLiteral(".info"))))
                .object();
        QCOMPARE(info.value(QStringLiteral("originalPath")).toString(),
                 QFileInfo(m_scenario).absoluteFilePath());
        QCOMPARE(info.value(QStringLiteral("name")).toString(), QFileInfo(m_scenario).fileName());
        QCOMPARE(info.value(QStringLiteral("pid")).toInteger(), QCoreApplication::applicationPid());
        QVERIFY(QDateTime::fromString(info.value(QStringLiteral("savedAt")).toString(), Qt::ISODateWithMs)
                    .isValid());
    }

    void fullDisk_autosaveFails_withASignal_andKeepsTheLastGoodRecoveryFile() {
        // Issue #26: with HOME full, the session file and its .bak became 0 bytes without a warning.
        ScenarioDocument doc;
        QCOMPARE(doc.load(m_scenario), QString());
        Autosave a(&doc, m_dir, kNoTimer);
        modify(doc);
        a.tick();
        doc.setRepulsion(1, 0.5);
        a.tick();
        QCOMPARE(a.writeCount(), 2);
        const QString file = a.recoveryFile();
        const QByteArray good = readAll(file), goodBak = readAll(file + QStringLiteral(".bak"));
        QVERIFY(!good.isEmpty() && !goodBak.isEmpty());
        QSignalSpy failed(&a, &Autosave::failed);
        doc.setRepulsion(1, 0.25);
        io::fault::inject(io::fault::Injection{io::fault::Step::Write, ENOSPC, 0});
        a.tick();
        io::fault::inject(std::nullopt);
        QCOMPARE(failed.count(), 1);
        QVERIFY2(failed.at(0).at(0).toString().contains(QStringLiteral("the disk is full")),
                 qPrintable(failed.at(0).at(0).toString()));
        QCOMPARE(a.writeCount(), 2);
        QCOMPARE(readAll(file), good);
        QCOMPARE(readAll(file + QStringLiteral(".bak")), goodBak);
        // The next tick, with space again, writes the edit that failed.
        a.tick();
        QCOMPARE(a.writeCount(), 3);
        QVERIFY(io::identical(*io::loadScenario(file, false).scenario, doc.scenario()));
    }

    void timer_writesAfterTheInterval() {
        ScenarioDocument doc;
        QCOMPARE(doc.load(m_scenario), QString());
        Autosave a(&doc, m_dir, 50);
        QCOMPARE(a.intervalMs(), 50);
        QSignalSpy spy(&a, &Autosave::autosaved);
        modify(doc);
        QCOMPARE(spy.count(), 0);  // not at the edit
        QVERIFY(spy.wait(10000));  // at the next timer period
        QCOMPARE(spy.first().first().toString(), a.recoveryFile());
        QVERIFY(io::identical(*io::loadScenario(a.recoveryFile(), false).scenario, doc.scenario()));
        // Further periods without changes write nothing.
        QTest::qWait(200);
        QCOMPARE(a.writeCount(), 1);
    }

    void cleanSave_undoToSaved_andEndSession_removeTheRecoveryFile() {
        ScenarioDocument doc;
        QCOMPARE(doc.load(m_scenario), QString());
        Autosave a(&doc, m_dir, kNoTimer);
        modify(doc);
        a.tick();
        const QString file = a.recoveryFile();
        QVERIFY(QFileInfo::exists(file));
        QCOMPARE(doc.saveAs(m_scenario), QString());
        QVERIFY(!QFileInfo::exists(file));  // at once, not at the next tick
        QVERIFY(sessionFiles(m_dir).filter(QStringLiteral(".json")).isEmpty());  // the .bak too
        a.tick();
        QVERIFY(!QFileInfo::exists(file));

        doc.setRepulsion(0, 2.0);
        a.tick();
        QVERIFY(QFileInfo::exists(file));  // modified again after the save: written again
        doc.undoStack()->undo();           // back to the saved state
        QVERIFY(!doc.isModified());
        QVERIFY(!QFileInfo::exists(file));

        doc.setRepulsion(0, 3.0);
        a.tick();
        QVERIFY(QFileInfo::exists(file));
        a.endSession();  // closed after Discard
        QVERIFY(!QFileInfo::exists(file));
        a.tick();
        QVERIFY(!QFileInfo::exists(file));
    }

    void killedStudio_isOfferedAtTheNextStart_andRestoresTheIdenticalModifiedScenario() {
        const QString childFile = startChild();
        QVERIFY2(!childFile.isEmpty(), qPrintable(QString::fromLocal8Bit(m_child->readAllStandardError())));
        QVERIFY(QFileInfo::exists(childFile));
        const qint64 childPid = m_child->processId();

        {  // While the child runs, its session is not an orphan: a second studio leaves it alone.
            RecoveryStore other(m_dir);
            QCOMPARE(other.open(), QString());
            QCOMPARE(other.claimOrphans().size(), size_t(0));
        }
        QVERIFY(QFileInfo::exists(childFile));
        killChild();
        const QString lockPath = QString(childFile).replace(QStringLiteral(".json"), QStringLiteral(".lock"));
        QVERIFY(QFileInfo::exists(lockPath));  // the kill left its lock, naming a dead process
        {
            QLockFile probe(lockPath);
            qint64 pid = 0;
            QString host, app;
            QVERIFY(probe.getLockInfo(&pid, &host, &app));
            QCOMPARE(pid, childPid);
        }

        ScenarioDocument doc;
        QCOMPARE(doc.load(QStringLiteral("case2")), QString());  // what the new studio opened meanwhile
        Autosave a(&doc, m_dir, kNoTimer);
        std::vector<RecoveryEntry> asked;
        const RecoveryOutcome out = a.recover([&](const RecoveryEntry& e) {
            asked.push_back(e);
            return RecoveryChoice::Restore;
        });
        QCOMPARE(out.offered, 1);
        QVERIFY(out.restored);
        QVERIFY(out.problems.isEmpty());
        QCOMPARE(asked.size(), size_t(1));
        QCOMPARE(asked[0].pid, childPid);
        QCOMPARE(asked[0].name, QFileInfo(m_scenario).fileName());
        QCOMPARE(asked[0].originalPath, QFileInfo(m_scenario).absoluteFilePath());
        QVERIFY(asked[0].savedAt.isValid());
        QVERIFY(asked[0].savedAt <= QDateTime::currentDateTimeUtc());

        // The modified content, as a modified document of the original file, marked recovered.
        const Scenario expect = modified(m_scenario);
        QVERIFY(io::identical(doc.scenario(), expect));
        QVERIFY(!io::identical(doc.scenario(), *io::loadScenario(m_scenario, false).scenario));
        QCOMPARE(doc.filePath(), QFileInfo(m_scenario).absoluteFilePath());
        QVERIFY(doc.isModified());
        QVERIFY(doc.isRecovered());
        QCOMPARE(doc.displayName(), QFileInfo(m_scenario).fileName() + QStringLiteral(" (recovered)"));

        // The orphan is gone; this session holds the recovered content now.
        QVERIFY(!QFileInfo::exists(childFile));
        QVERIFY(!QFileInfo::exists(lockPath));
        QVERIFY(io::identical(*io::loadScenario(a.recoveryFile(), false).scenario, expect));

        // Undo shows the file as it is on disk; saving makes it an ordinary document again.
        doc.undoStack()->undo();
        QVERIFY(io::identical(doc.scenario(), *io::loadScenario(m_scenario, false).scenario));
        doc.undoStack()->redo();
        QCOMPARE(doc.saveAs(m_scenario), QString());
        QVERIFY(!doc.isRecovered());
        QVERIFY(io::identical(*io::loadScenario(m_scenario, false).scenario, expect));
        QCOMPARE(a.recoveryFile(), QString());
    }

    void staleLockOfADeadProcess_isOffered_andDiscardDeletesIt() {
        QString id;
        {
            RecoveryStore s(m_dir);
            QCOMPARE(s.open(), QString());
            id = s.sessionId();
            QCOMPARE(s.write(modified(m_scenario), m_scenario, QStringLiteral("arm.json")), QString());
        }
        // What a crash leaves: the files plus a lock naming a process that no longer runs.
        writeLock(m_dir + QLatin1Char('/') + id + QStringLiteral(".lock"), deadPid(),
                  QStringLiteral("hppm-studio"));
        ScenarioDocument doc;
        Autosave a(&doc, m_dir, kNoTimer);
        int calls = 0;
        const RecoveryOutcome out = a.recover([&](const RecoveryEntry& e) {
            ++calls;
            [&] { QCOMPARE(e.id, id); }();
            return RecoveryChoice::Discard;
        });
        QCOMPARE(calls, 1);
        QCOMPARE(out.discarded, 1);
        QVERIFY(!out.restored);
        QVERIFY(!doc.isModified());
        QVERIFY(sessionFiles(m_dir).filter(id).isEmpty());
        QCOMPARE(a.recover([](const RecoveryEntry&) { return RecoveryChoice::Restore; }).offered, 0);
    }

    void lockWithThisProcessPid_fromAnEarlierProcess_isStale() {
        // After a crash the next studio can get the same pid (containers start at low pids).
        QString id;
        {
            RecoveryStore s(m_dir);
            QCOMPARE(s.open(), QString());
            id = s.sessionId();
            QCOMPARE(s.write(modified(m_scenario), m_scenario, QStringLiteral("arm.json")), QString());
        }
        writeLock(m_dir + QLatin1Char('/') + id + QStringLiteral(".lock"), QCoreApplication::applicationPid(),
                  QCoreApplication::applicationName());
        RecoveryStore s(m_dir);
        QCOMPARE(s.open(), QString());
        const auto orphans = s.claimOrphans();
        QCOMPARE(orphans.size(), size_t(1));
        QCOMPARE(orphans[0].id, id);
        QVERIFY(orphans[0].load.ok());
        s.release(orphans[0]);
    }

    void endWithoutCleanShutdown_leavesItForLater_whichKeepsIt() {
        {
            ScenarioDocument doc;
            QCOMPARE(doc.load(m_scenario), QString());
            Autosave a(&doc, m_dir, kNoTimer);
            modify(doc);
            a.tick();
        }  // destroyed without endSession(): as if the studio died
        for (int round = 0; round < 2; ++round) {
            ScenarioDocument doc;
            Autosave a(&doc, m_dir, kNoTimer);
            const RecoveryOutcome out = a.recover([](const RecoveryEntry&) { return RecoveryChoice::Later; });
            QCOMPARE(out.offered, 1);  // asked again every start until answered
            QCOMPARE(out.kept, 1);
            QVERIFY(!doc.isModified());
        }
        ScenarioDocument doc;
        Autosave a(&doc, m_dir, kNoTimer);
        const RecoveryOutcome none = a.recover({});  // no prompt (headless): asks nothing, keeps everything
        QCOMPARE(none.offered, 0);
        QCOMPARE(none.kept, 1);
        const RecoveryOutcome out = a.recover([](const RecoveryEntry&) { return RecoveryChoice::Restore; });
        QVERIFY(out.restored);
        QVERIFY(io::identical(doc.scenario(), modified(m_scenario)));
    }

    void corruptRecoveryFile_isMovedAsideWithAMessage_neverOfferedOrDeleted() {
        const QString file = leaveModifiedSession();
        QVERIFY(!file.isEmpty());
        const QByteArray garbage = "{\"format\": \"hppm-scenario\", \"version\": 1, \"arm\": [tr";
        {
            QFile f(file);
            QVERIFY(f.open(QIODevice::WriteOnly | QIODevice::Truncate));
            f.write(garbage);
        }
        ScenarioDocument doc;
        Autosave a(&doc, m_dir, kNoTimer);
        const RecoveryOutcome out = a.recover([](const RecoveryEntry&) -> RecoveryChoice {
            qFatal("an unreadable recovery file must not be offered");
        });
        QCOMPARE(out.offered, 0);
        QCOMPARE(out.problems.size(), 1);
        QCOMPARE(out.setAsidePaths.size(), 1);
        const QString moved = out.setAsidePaths.first();
        QVERIFY2(out.problems.first().contains(QFileInfo(m_scenario).fileName()),
                 qPrintable(out.problems.first()));
        QVERIFY2(out.problems.first().contains(moved), qPrintable(out.problems.first()));
        QVERIFY2(out.problems.first().contains(QStringLiteral("cannot be read")),
                 qPrintable(out.problems.first()));
        QVERIFY(moved.startsWith(m_dir + QStringLiteral("/corrupt/")));
        QCOMPARE(readAll(moved), garbage);  // kept byte for byte
        QVERIFY(QFileInfo::exists(QString(moved).replace(QStringLiteral(".json"), QStringLiteral(".info"))));
        QVERIFY(!QFileInfo::exists(file));
        QVERIFY(!doc.isModified());
        const RecoveryOutcome again = a.recover([](const RecoveryEntry&) { return RecoveryChoice::Restore; });
        QCOMPARE(again.offered, 0);
        QVERIFY(again.problems.isEmpty());
    }

    void withoutSidecar_theScenarioIsStillOffered_andGarbageIsReportedWithoutAName() {
        QVERIFY(QDir().mkpath(m_dir));
        const Scenario s = modified(m_scenario);
        const QString good = m_dir + QStringLiteral("/session-%1-5.json").arg(deadPid());
        QCOMPARE(QString::fromStdString(io::saveScenario(s, good)), QString());
        const QString bad = m_dir + QStringLiteral("/session-%1-6.json").arg(deadPid());
        {
            QFile f(bad);
            QVERIFY(f.open(QIODevice::WriteOnly));
            f.write("not json");
        }
        ScenarioDocument doc;
        Autosave a(&doc, m_dir, kNoTimer);
        RecoveryEntry seen;
        const RecoveryOutcome out = a.recover([&](const RecoveryEntry& e) {
            seen = e;
            return RecoveryChoice::Restore;
        });
        QCOMPARE(out.offered, 1);
        QCOMPARE(seen.scenarioFile, good);
        QCOMPARE(seen.name, QString::fromStdString(s.name));
        QCOMPARE(seen.originalPath, QString());
        QCOMPARE(seen.pid, good.section(QLatin1Char('-'), -2, -2).toLongLong());
        QVERIFY(io::identical(doc.scenario(), s));
        QCOMPARE(out.problems.size(), 1);
        QVERIFY2(
            out.problems.first().startsWith(QStringLiteral("An autosaved scenario cannot be read: ") + bad),
            qPrintable(out.problems.first()));
        QCOMPARE(readAll(out.setAsidePaths.value(0)), QByteArray("not json"));
    }

    void twoStudiosAtOnce_keepToTheirOwnFiles() {
        ScenarioDocument d1, d2;
        QCOMPARE(d1.load(m_scenario), QString());
        QCOMPARE(d2.load(QStringLiteral("case2")), QString());
        Autosave a1(&d1, m_dir, kNoTimer), a2(&d2, m_dir, kNoTimer);
        modify(d1);
        modify(d2);
        a1.tick();
        a2.tick();
        QVERIFY(!a1.recoveryFile().isEmpty());
        QVERIFY(!a2.recoveryFile().isEmpty());
        QVERIFY(a1.recoveryFile() != a2.recoveryFile());
        QVERIFY(io::identical(*io::loadScenario(a1.recoveryFile(), false).scenario, d1.scenario()));
        QVERIFY(io::identical(*io::loadScenario(a2.recoveryFile(), false).scenario, d2.scenario()));
        auto never = [](const RecoveryEntry&) -> RecoveryChoice {
            qFatal("a live studio's file was offered");
        };
        QCOMPARE(a1.recover(never).offered, 0);
        QCOMPARE(a2.recover(never).offered, 0);
        const QString f2 = a2.recoveryFile();
        a1.endSession();
        QVERIFY(a1.recoveryFile().isEmpty());
        QVERIFY(QFileInfo::exists(f2));
        QVERIFY(io::identical(*io::loadScenario(f2, false).scenario, d2.scenario()));
    }

    void builtinScenario_restoresUnderItsName() {
        {
            ScenarioDocument doc;
            QCOMPARE(doc.load(QStringLiteral("case1")), QString());
            Autosave a(&doc, m_dir, kNoTimer);
            modify(doc);
            a.tick();
        }
        ScenarioDocument doc;
        Autosave a(&doc, m_dir, kNoTimer);
        QString name;
        const RecoveryOutcome out = a.recover([&](const RecoveryEntry& e) {
            name = e.name;
            return RecoveryChoice::Restore;
        });
        QVERIFY(out.restored);
        QCOMPARE(name, QStringLiteral("case1"));
        QCOMPARE(doc.filePath(), QString());
        QCOMPARE(doc.displayName(), QStringLiteral("case1 (recovered)"));
        QVERIFY(doc.isModified());
        QVERIFY(io::identical(doc.scenario(), modified(QStringLiteral("case1"))));
        // Issue #26: Undo was disabled after restoring a built-in. The built-in is the undo base, as a file
        // on disk is for a file's recovery: Undo shows it, Redo brings the recovery back.
        QVERIFY(doc.undoStack()->canUndo());
        doc.undoStack()->undo();
        QVERIFY(io::identical(doc.scenario(), test::builtin("case1")));
        doc.undoStack()->redo();
        QVERIFY(io::identical(doc.scenario(), modified(QStringLiteral("case1"))));
    }

    // Issue #26: a corrupt recovery file was quarantined although its .bak (the autosave before) was whole.
    void damagedRecoveryFile_offersItsBackup_andKeepsTheDamagedOneAside() {
        QString file;
        Scenario older;
        {
            ScenarioDocument doc;
            QCOMPARE(doc.load(m_scenario), QString());
            Autosave a(&doc, m_dir, kNoTimer);
            modify(doc);
            a.tick();
            older = doc.scenario();
            doc.setRepulsion(1, 0.5);
            a.tick();  // the first autosave is now the .bak
            QCOMPARE(a.writeCount(), 2);
            file = a.recoveryFile();
        }
        QFile::resize(file, 10);  // the last autosave cut short
        const QByteArray damaged = readAll(file);
        ScenarioDocument doc;
        Autosave a(&doc, m_dir, kNoTimer);
        RecoveryEntry seen;
        const RecoveryOutcome out = a.recover([&](const RecoveryEntry& e) {
            seen = e;
            return RecoveryChoice::Restore;
        });
        QCOMPARE(out.offered, 1);
        QVERIFY(out.restored);
        QVERIFY(seen.fromBackup);
        QVERIFY2(!seen.damage.empty(), seen.damage.c_str());
        QVERIFY(io::identical(doc.scenario(), older));
        QVERIFY(io::identical(*io::loadScenario(a.recoveryFile(), false).scenario, older));
        QCOMPARE(out.problems.size(), 1);
        QVERIFY2(out.problems.first().contains(QStringLiteral("was offered instead")) &&
                     out.problems.first().contains(QStringLiteral("was moved to")),
                 qPrintable(out.problems.first()));
        QCOMPARE(out.setAsidePaths.size(), 1);
        QCOMPARE(readAll(out.setAsidePaths.first()), damaged);  // kept byte for byte, never deleted
        QVERIFY(!QFileInfo::exists(file));
        // Both files damaged: nothing to offer, and both are kept aside.
        QString second;
        {
            ScenarioDocument d2;
            QCOMPARE(d2.load(m_scenario), QString());
            Autosave b(&d2, m_dir + QStringLiteral("-2"), kNoTimer);
            modify(d2);
            b.tick();
            d2.setRepulsion(1, 0.5);
            b.tick();
            second = b.recoveryFile();
        }
        QFile::resize(second, 10);
        QFile::resize(second + QStringLiteral(".bak"), 7);
        ScenarioDocument d3;
        Autosave c(&d3, m_dir + QStringLiteral("-2"), kNoTimer);
        const RecoveryOutcome none = c.recover([](const RecoveryEntry&) -> RecoveryChoice {
            qFatal("an unreadable recovery file must not be offered");
        });
        QCOMPARE(none.offered, 0);
        QCOMPARE(none.setAsidePaths.size(), 1);
        QVERIFY(QFileInfo::exists(none.setAsidePaths.first() + QStringLiteral(".bak")));
    }

    // Issue #26: 8 kills of a studio, "Later" each time, left 8 sessions (164 MB for a 12 MB scene). The
    // newest sessions within the bounds are kept; older ones are deleted and named.
    void orphans_stayBoundedByCountAndSize_oldestDroppedWithANote() {
        const RecoveryLimits limits;  // the studio's: 5 sessions, 100 MB
        QStringList droppedAll;
        for (int kill = 0; kill < 8; ++kill) {
            {  // a studio that dies with unsaved changes
                ScenarioDocument doc;
                QCOMPARE(doc.load(m_scenario), QString());
                Autosave a(&doc, m_dir, kNoTimer);
                modify(doc);
                doc.setRepulsion(1, 0.01 * (kill + 1));
                a.tick();
            }
            ScenarioDocument doc;  // the next start: "Later"
            Autosave a(&doc, m_dir, kNoTimer);
            const RecoveryOutcome out = a.recover([](const RecoveryEntry&) { return RecoveryChoice::Later; });
            QCOMPARE(out.offered, 1);
            QCOMPARE(out.dropped.size(), kill < limits.maxSessions ? 0 : 1);
            droppedAll << out.dropped;
            if (!out.dropped.isEmpty()) {
                QVERIFY2(out.droppedNote.contains(QStringLiteral("1 older unsaved session deleted")) &&
                             out.droppedNote.contains(QStringLiteral("at most 5 sessions")) &&
                             out.droppedNote.contains(QFileInfo(m_scenario).fileName()),
                         qPrintable(out.droppedNote));
            }
            QCOMPARE(sessionFiles(m_dir).filter(QRegularExpression(QStringLiteral("\\.json$"))).size(),
                     std::min(kill + 1, limits.maxSessions));
        }
        QCOMPARE(droppedAll.size(), 3);
        // The ones kept are the newest: the last kill's edit is what the next start offers first.
        ScenarioDocument doc;
        Autosave a(&doc, m_dir, kNoTimer);
        const RecoveryOutcome out = a.recover([](const RecoveryEntry&) { return RecoveryChoice::Restore; });
        QVERIFY(out.restored);
        QCOMPARE(doc.scenario().obstacles[1].repulsion, 0.01 * 8);
        // The size bound: room for the two newest of the 4 left and half of the third -> 2 kept, 2 dropped.
        a.endSession();                    // the restored document's slot is not an orphan anyway
        std::map<qint64, qint64> bytesOf;  // session start (ms, from its id) -> its files' bytes
        for (const QString& f : sessionFiles(m_dir)) {
            if (!f.endsWith(QStringLiteral(".lock")))
                bytesOf[f.section('-', 2, 2).section('.', 0, 0).toLongLong()] +=
                    QFileInfo(m_dir + '/' + f).size();
        }
        QCOMPARE(bytesOf.size(), size_t(4));
        auto newest = bytesOf.rbegin();
        const qint64 two = newest->second + std::next(newest)->second;
        ScenarioDocument d2;
        Autosave b(&d2, m_dir, kNoTimer);
        b.setLimits({10, two + std::next(newest, 2)->second / 2});
        const RecoveryOutcome sized = b.recover([](const RecoveryEntry&) { return RecoveryChoice::Later; });
        QCOMPARE(sized.dropped.size(), 2);
        QVERIFY2(sized.droppedNote.contains(QStringLiteral("2 older unsaved sessions deleted")),
                 qPrintable(sized.droppedNote));
        QCOMPARE(sessionFiles(m_dir).filter(QRegularExpression(QStringLiteral("\\.json$"))).size(), 2);
    }

    // Issue #26: `--autosave 0` also skipped the recovery offer. Off means no timer; what earlier studios
    // left is still offered, and a restored scenario is kept in this session's slot until it is saved.
    void autosaveOff_stillOffersOrphans_andNeverTicksOnItsOwn() {
        {
            ScenarioDocument doc;
            QCOMPARE(doc.load(m_scenario), QString());
            Autosave a(&doc, m_dir, kNoTimer);
            modify(doc);
            a.tick();
        }
        ScenarioDocument doc;
        Autosave a(&doc, m_dir, 0);
        QCOMPARE(a.error(), QString());
        QCOMPARE(a.intervalMs(), 0);
        const RecoveryOutcome out = a.recover([](const RecoveryEntry&) { return RecoveryChoice::Restore; });
        QCOMPARE(out.offered, 1);
        QVERIFY(out.restored);
        QVERIFY(io::identical(doc.scenario(), modified(m_scenario)));
        const QString kept = a.recoveryFile();
        QVERIFY(QFileInfo::exists(kept));  // a crash now still loses nothing
        QCOMPARE(a.writeCount(), 1);
        const QByteArray before = readAll(kept);
        doc.setRepulsion(1, 0.75);
        QTest::qWait(60);  // no timer: nothing is written (a 1 ms timer would have written it)
        QCOMPARE(a.writeCount(), 1);
        QCOMPARE(readAll(kept), before);
        QCOMPARE(doc.saveAs(m_scenario), QString());
        QVERIFY(!QFileInfo::exists(kept));
    }

    void askRecovery_namesTheScenarioAndTime_andMapsTheButtons() {
        RecoveryEntry e;
        e.id = QStringLiteral("session-1-2");
        e.name = QStringLiteral("arm.json");
        e.originalPath = QStringLiteral("/data/arm.json");
        e.pid = 4242;
        e.savedAt = QDateTime(QDate(2026, 12, 14), QTime(2, 45, 7), Qt::LocalTime).toUTC();
        const struct {
            const char* button;
            RecoveryChoice expect;
        } cases[] = {{"Restore", RecoveryChoice::Restore},
                     {"Discard", RecoveryChoice::Discard},
                     {"Later", RecoveryChoice::Later},
                     {nullptr, RecoveryChoice::Later}};  // Esc
        for (const auto& c : cases) {
            QString text, info;
            QTimer::singleShot(0, [&] {
                auto* box = qobject_cast<QMessageBox*>(QApplication::activeModalWidget());
                if (box == nullptr) return;
                text = box->text();
                info = box->informativeText();
                if (c.button == nullptr) {
                    QTest::keyClick(box, Qt::Key_Escape);
                    return;
                }
                for (QAbstractButton* b : box->buttons()) {
                    if (b->text() == QLatin1String(c.button)) b->click();
                }
            });
            QCOMPARE(askRecovery(nullptr, e), c.expect);
            QCOMPARE(text, QStringLiteral("Recover unsaved changes to arm.json from 2026-12-14 02:45:07?"));
            QVERIFY2(info.contains(QStringLiteral("/data/arm.json")) && info.contains(QStringLiteral("4242")),
                     qPrintable(info));
        }
    }

    void window_recoversIntoTheTitle_andClosingAsksAndEndsTheSession() {
        {
            ScenarioDocument doc;
            QCOMPARE(doc.load(m_scenario), QString());
            Autosave a(&doc, m_dir, kNoTimer);
            modify(doc);
            a.tick();
        }  // a crashed studio's autosave
        MainWindow w(nullptr, false);
        Autosave* a = attachAutosave(w, m_dir, kNoTimer);
        QCOMPARE(a->error(), QString());
        w.show();
        QVERIFY(QTest::qWaitForWindowExposed(&w));
        const RecoveryOutcome out =
            recoverInto(w, *a, [](const RecoveryEntry&) { return RecoveryChoice::Restore; });
        QVERIFY(out.restored);
        QVERIFY(w.windowTitle().contains(QStringLiteral("arm-")) &&
                w.windowTitle().contains(QStringLiteral("(recovered)")));
        QVERIFY(w.isWindowModified());
        QVERIFY(w.statusBar()->currentMessage().contains(QStringLiteral("Recovered")));
        const QString file = a->recoveryFile();
        QVERIFY(QFileInfo::exists(file));

        // Closing with unsaved changes asks; Cancel keeps the window and the autosave.
        QString question;
        auto answer = [&](QMessageBox::StandardButton button) {
            QTimer::singleShot(0, [&question, button] {
                auto* box = qobject_cast<QMessageBox*>(QApplication::activeModalWidget());
                if (box == nullptr) return;
                question = box->text();
                box->button(button)->click();
            });
        };
        answer(QMessageBox::Cancel);
        QVERIFY(!w.close());
        QVERIFY2(question.contains(QStringLiteral("unsaved changes")), qPrintable(question));
        QVERIFY(w.isVisible());
        QVERIFY(QFileInfo::exists(file));
        // Discard closes, and a close after Discard removes the autosave: nothing to recover next time.
        question.clear();
        answer(QMessageBox::Discard);
        QSignalSpy closed(&w, &MainWindow::closeAccepted);
        QVERIFY(w.close());
        QVERIFY(!question.isEmpty());
        QCOMPARE(closed.count(), 1);
        QVERIFY(!QFileInfo::exists(file));
        QVERIFY(sessionFiles(m_dir).filter(QStringLiteral(".json")).isEmpty());
    }

    void window_unreadableRecoveryFile_isReportedAndStartupGoesOn() {
        const QString file = leaveModifiedSession();
        QVERIFY(!file.isEmpty());
        QFile::resize(file, 10);  // cut short, as a full disk could
        MainWindow w(nullptr, false);
        Autosave* a = attachAutosave(w, m_dir, kNoTimer);
        const RecoveryOutcome out = recoverInto(w, *a, {});
        QCOMPARE(out.problems.size(), 1);
        QVERIFY(w.statusBar()->currentMessage().contains(QStringLiteral("cannot be read")));
        QVERIFY(QFileInfo::exists(out.setAsidePaths.value(0)));
        QVERIFY(!w.document()->isModified());  // the window's own scenario (case1) as opened
        QCOMPARE(w.document()->displayName(), QStringLiteral("case1"));
    }
};

int main(int argc, char** argv) {
    if (argc == 4 && qstrcmp(argv[1], "--crash-child") == 0) {
        QApplication app(argc, argv);
        return crashChild(QString::fromLocal8Bit(argv[2]), QString::fromLocal8Bit(argv[3]));
    }
    QApplication app(argc, argv);
    TestAutosave t;
    return QTest::qExec(&t, argc, argv);
}

#include "tst_autosave.moc"
