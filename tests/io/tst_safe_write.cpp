// The one safe-write routine under faults: for every writer of the project and every injected fault
// (write, flush, sync, read-back, close, naming, backup, rename failing with ENOSPC, EIO, EACCES, EROFS), no
// false success is reported, the previous file and its backup stay byte-identical, nothing is left behind,
// and the message names the file and the cause. As root, the same on a real full tmpfs (the reproduction of
// issue #26: `hppm tune case1 --out prev.json` on a full disk), on a read-only mount, and under kill -9.

#include <signal.h>
#include <sys/mount.h>
#include <sys/wait.h>
#include <unistd.h>

#include <QDir>
#include <QFile>
#include <QJsonDocument>
#include <QProcess>
#include <QTemporaryDir>
#include <QtTest>
#include <cerrno>
#include <functional>
#include <random>

#include "../TestUtil.h"
#include "../support/TinyDisk.h"
#include "hppm/io/AppendFile.h"
#include "hppm/io/PathCsv.h"
#include "hppm/io/Report.h"
#include "hppm/io/SafeWrite.h"
#include "hppm/io/Save.h"
#include "hppm/io/ScenarioJson.h"
#include "hppm/method/Planner.h"
#include "hppm/robot/JointPath.h"
#include "hppm/robot/Rapl3.h"
#include "hppm/robot/RobotProfile.h"
#include "hppm/scene/CSpaceScene.h"
#ifdef HPPM_TEST_PICTURES
#include <QGuiApplication>
#include <QPainter>

#include "hppm/ui/PictureSave.h"
#endif

using namespace hppm;
using test::canMount;
using test::TinyDisk;
namespace fault = hppm::io::fault;

namespace {

QByteArray readAll(const QString& path) {
    QFile f(path);
    return f.open(QIODevice::ReadOnly) ? f.readAll() : QByteArray("<missing>");
}

void writeRaw(const QString& path, const QByteArray& bytes) {
    QFile f(path);
    QVERIFY(f.open(QIODevice::WriteOnly));
    QCOMPARE(f.write(bytes), bytes.size());
}

/// A writer of the project: writes its file at `path`, returns "" or the error message.
struct Writer {
    const char* name;
    bool keepsBackup;
    std::function<std::string(const QString& path)> write;
    bool appends = false;  // an append-only log (io::AppendFile): only the open and write steps apply
};

const Scenario& case1() {
    static const Scenario s = test::builtin("case1");
    return s;
}

const PlanResult& case1Plan() {
    static const PlanResult r = plan(case1());
    return r;
}

std::vector<Writer> writers() {
    std::vector<Writer> w;
    w.push_back({"scenario", true, [](const QString& p) { return io::saveScenario(case1(), p); }});
    w.push_back({"path CSV", false, [](const QString& p) {
                     return io::saveBytes(io::pathCsv(case1().arm, case1Plan().path, case1Plan().lambda), p);
                 }});
    w.push_back({"plan report", false, [](const QString& p) {
                     return io::saveJson(QJsonDocument(io::planReport(case1(), case1Plan())).toJson(), p);
                 }});
    w.push_back({"C-space grid CSV", false, [](const QString& p) {
                     CSpaceRequest r;
                     r.plane = true;
                     r.size = 16;
                     return writeSceneCsv(computeScene(case1(), &case1Plan(), r, 1), p);
                 }});
    w.push_back({"RAPL-3 program", false, [](const QString& p) {
                     const robot::RobotProfile prof = robot::defaultProfile();
                     Vec a(3), b(3);
                     a << 0.5, 0.2, 0.1;
                     b << 0.9, 0.4, 0.3;
                     const robot::PreparedPath pp = *robot::preparePath(prof, {a, b}, 20).path;
                     return io::saveBytes(
                         QByteArray::fromStdString(robot::rapl3Program(prof, pp, {"case1", "built-in"})), p);
                 }});
    // `hppm sim --log`: the executed-command log grows a line at a time.
    w.push_back({"append log (hppm sim --log)", false,
                 [](const QString& p) {
                     io::AppendFile log;
                     if (io::WriteOutcome r = log.open(QFile::encodeName(p).toStdString()); !r.ok())
                         return r.message;
                     // Over a page (a full disk may still take what fits in the file's last page) and over
                     // the 100 bytes of the matrix's short write.
                     std::string lines;
                     for (int i = 0; i < 200; ++i) lines += "ma 0.000 90.000 -90.000 0.000 0.000\n";
                     return log.append(lines).message;
                 },
                 true});
#ifdef HPPM_TEST_PICTURES
    auto image = [] {
        QImage img(64, 48, QImage::Format_ARGB32);
        img.fill(Qt::darkCyan);
        return img;
    };
    auto paint = [](QPaintDevice& d) {
        QPainter p;
        if (!p.begin(&d)) return false;
        p.drawEllipse(4, 4, 40, 30);
        return true;
    };
    w.push_back({"PNG picture", false, [image](const QString& p) { return ui::savePng(image(), p); }});
    w.push_back(
        {"PDF picture", false, [paint](const QString& p) { return ui::savePdf(p, QSize(64, 48), paint); }});
    w.push_back({"SVG picture", false, [paint](const QString& p) {
                     return ui::saveSvg(p, QSize(64, 48), QStringLiteral("t"), paint);
                 }});
#endif
    return w;
}

struct FaultCase {
    fault::Injection injection;
    const char* label;
};

std::vector<FaultCase> faults() {
    using S = fault::Step;
    return {
        {{S::Open, ENOSPC, 0}, "open ENOSPC"},
        {{S::Open, EACCES, 0}, "open EACCES"},
        {{S::Open, EROFS, 0}, "open EROFS"},
        {{S::Write, ENOSPC, 0}, "write ENOSPC"},
        {{S::Write, ENOSPC, 100}, "short write, then ENOSPC"},
        {{S::Write, EIO, 0}, "write EIO"},
        {{S::Sync, EIO, 0}, "fdatasync EIO"},
        {{S::Sync, ENOSPC, 0}, "fdatasync ENOSPC"},
        {{S::ReadBack, EIO, 0}, "read-back EIO"},
        {{S::Close, EIO, 0}, "close EIO"},
        {{S::Link, ENOSPC, 0}, "naming ENOSPC"},
        {{S::Backup, EACCES, 0}, "backup link EACCES"},
        {{S::Rename, EACCES, 0}, "rename EACCES"},
        {{S::Rename, EIO, 0}, "rename EIO"},
    };
}

/// The files in `dir` (hidden ones too), sorted.
QStringList listing(const QString& dir) {
    QStringList l = QDir(dir).entryList(QDir::Files | QDir::Hidden | QDir::NoDotAndDotDot, QDir::Name);
    return l;
}

struct Injected {
    explicit Injected(fault::Injection i) { fault::inject(i); }
    ~Injected() { fault::inject(std::nullopt); }
};

}  // namespace

class TestSafeWrite : public QObject {
    Q_OBJECT

private slots:
    void cleanup() { fault::inject(std::nullopt); }

    void success_writesBytesAndKeepsPreviousAsBackup() {
        QTemporaryDir d;
        const std::string p = d.filePath("f.txt").toStdString();
        QVERIFY(io::writeFileSafely(p, "one", {.keepBackup = true, .check = {}}).ok());
        QCOMPARE(readAll(d.filePath("f.txt")), QByteArray("one"));
        QVERIFY(!QFile::exists(d.filePath("f.txt.bak")));  // nothing to keep the first time
        QVERIFY(io::writeFileSafely(p, "two", {.keepBackup = true, .check = {}}).ok());
        QCOMPARE(readAll(d.filePath("f.txt")), QByteArray("two"));
        QCOMPARE(readAll(d.filePath("f.txt.bak")), QByteArray("one"));
        // The same bytes again: the file and the backup stay as they are (saving twice keeps "one").
        QVERIFY(io::writeFileSafely(p, "two", {.keepBackup = true, .check = {}}).ok());
        QCOMPARE(readAll(d.filePath("f.txt.bak")), QByteArray("one"));
        QCOMPARE(listing(d.path()), QStringList({"f.txt", "f.txt.bak"}));
    }

    void success_keepsTheFileModeAndFollowsSymlinks() {
        QTemporaryDir d;
        const QString real = d.filePath("real.json"), link = d.filePath("link.json");
        writeRaw(real, "old");
        QVERIFY(QFile::setPermissions(real, QFile::ReadOwner | QFile::WriteOwner));
        QVERIFY(QFile::link(real, link));
        QVERIFY(io::writeFileSafely(link.toStdString(), "new").ok());
        QVERIFY(QFileInfo(link).isSymLink());
        QCOMPARE(readAll(real), QByteArray("new"));
        QCOMPARE(QFileInfo(real).permissions() & (QFile::ReadGroup | QFile::ReadOther), QFile::Permissions());
    }

    void check_rejectedBytesNeverReplaceTheFile() {
        QTemporaryDir d;
        const QString f = d.filePath("s.json");
        writeRaw(f, "previous");
        io::SafeWriteOptions o;
        o.check = [](std::string_view) { return std::string("line 1: not JSON"); };
        const io::WriteOutcome r = io::writeFileSafely(f.toStdString(), "garbage", o);
        QCOMPARE(r.fault, io::WriteFault::CheckFailed);
        QVERIFY2(r.message.find("not JSON") != std::string::npos, r.message.c_str());
        QCOMPARE(readAll(f), QByteArray("previous"));
        QCOMPARE(listing(d.path()), QStringList({"s.json"}));
    }

    void saveScenario_refusesAFileThatWouldNotLoad() {
        // A value the reader refuses must not be written (a saved file that does not open loses the work).
        Scenario s = case1();
        s.planner.maxSteps = -5;
        QTemporaryDir d;
        const QString f = d.filePath("s.json");
        writeRaw(f, io::toJson(case1()));
        const std::string err = io::saveScenario(s, f);
        QVERIFY2(err.find("would not load") != std::string::npos, err.c_str());
        QCOMPARE(readAll(f), io::toJson(case1()));
    }

    void everyWriter_everyFault_noFalseSuccessNothingLost() {
        int cells = 0;
        QStringList matrix;
        for (const Writer& w : writers()) {
            for (const FaultCase& fc : faults()) {
                QTemporaryDir d;
                const QString target = d.filePath("out.file"), bak = target + QStringLiteral(".bak");
                // A previous version and an older backup that must both survive.
                const QByteArray previous =
                    w.keepsBackup ? io::toJson(test::builtin("two-link")) : "previous";
                writeRaw(target, previous);
                writeRaw(bak, "older");
                const fault::Step step = fc.injection.step;
                const bool stepUsed = w.appends ? step == fault::Step::Open || step == fault::Step::Write
                                                : step != fault::Step::Backup || w.keepsBackup;
                std::string err;
                {
                    const Injected inj(fc.injection);
                    err = w.write(target);
                }
                ++cells;
                const QString cell =
                    QStringLiteral("%1 | %2 | %3")
                        .arg(QLatin1String(w.name), QLatin1String(fc.label),
                             err.empty() ? (stepUsed ? QStringLiteral("SAVED")
                                                     : QStringLiteral("saved (step not used)"))
                                         : QString::fromStdString(err));
                matrix << cell;
                if (!stepUsed) {
                    QVERIFY2(err.empty(), qPrintable(cell));
                    continue;
                }
                QVERIFY2(!err.empty(), qPrintable("false success: " + cell));
                QVERIFY2(err.find(target.toStdString()) != std::string::npos,
                         qPrintable("no file name: " + cell));
                const std::string cause = io::describeOsError(fc.injection.error);
                QVERIFY2(err.find(cause) != std::string::npos, qPrintable("cause not named: " + cell));
                QVERIFY2(err.find("the previous version is unchanged") != std::string::npos,
                         qPrintable(cell));
                QCOMPARE(readAll(target), previous);
                QCOMPARE(readAll(bak), QByteArray("older"));
                QCOMPARE(listing(d.path()), QStringList({"out.file", "out.file.bak"}));
            }
        }
        qInfo("fault matrix (writer | fault | result), %d cells:\n%s", cells, qPrintable(matrix.join('\n')));
        QVERIFY(cells >= 6 * 14);
    }

    void dirSyncFailure_isReportedAndTheBackupHoldsThePrevious() {
        QTemporaryDir d;
        const QString f = d.filePath("s.json");
        writeRaw(f, io::toJson(test::builtin("two-link")));
        std::string err;
        {
            const Injected inj({fault::Step::DirSync, EIO, 0});
            err = io::saveScenario(case1(), f);
        }
        QVERIFY2(err.find("may not survive a power loss") != std::string::npos, err.c_str());
        QCOMPARE(readAll(f + ".bak"), io::toJson(test::builtin("two-link")));
        QCOMPARE(readAll(f), io::toJson(case1()));
    }

    void causes_areToldApartInWords() {
        QCOMPARE(io::describeOsError(ENOSPC), std::string("the disk is full (No space left on device)"));
        QVERIFY(io::describeOsError(EROFS).find("read-only") != std::string::npos);
        QVERIFY(io::describeOsError(EACCES).find("permission denied") != std::string::npos);
        QTemporaryDir d;
        const io::WriteOutcome missing =
            io::writeFileSafely(d.filePath("no/such/dir/f.json").toStdString(), "x");
        QCOMPARE(missing.fault, io::WriteFault::MissingFolder);
        QVERIFY2(missing.message.find("does not exist") != std::string::npos, missing.message.c_str());
        const io::WriteOutcome folder = io::writeFileSafely(d.path().toStdString(), "x");
        QCOMPARE(folder.fault, io::WriteFault::NotAFile);
    }

    void fullDisk_realTmpfs_everyWriterFailsAndKeepsThePrevious() {
        if (!canMount()) QSKIP("needs root to mount a 16 KiB tmpfs (CI runs as root)");
        TinyDisk disk(16);
        if (!disk.mounted) QSKIP(qPrintable(QString::fromStdString("mount tmpfs: " + disk.error)));
        const QString target = disk.path("prev.json"), bak = target + QStringLiteral(".bak");
        const QByteArray previous = io::toJson(test::builtin("two-link"));
        writeRaw(target, previous);
        writeRaw(bak, "older");
        disk.fill();
        for (const Writer& w : writers()) {
            const std::string err = w.write(target);
            QVERIFY2(!err.empty(), w.name);
            QVERIFY2(err.find("the disk is full (No space left on device)") != std::string::npos,
                     err.c_str());
            QCOMPARE(readAll(target), previous);
            QCOMPARE(readAll(bak), QByteArray("older"));
        }
        QCOMPARE(listing(disk.dir.path()), QStringList({"fill", "prev.json", "prev.json.bak"}));
    }

    void fullDisk_cli_tuneOutReportsTheDiskAndKeepsTheFile() {
        // The reproduction of issue #26: a 16 KiB tmpfs holding prev.json and filled to 100 %.
        if (!canMount()) QSKIP("needs root to mount a 16 KiB tmpfs (CI runs as root)");
        TinyDisk disk(16);
        if (!disk.mounted) QSKIP(qPrintable(QString::fromStdString("mount tmpfs: " + disk.error)));
        const QString target = disk.path("prev.json");
        const QByteArray previous = io::toJson(case1());
        writeRaw(target, previous);
        disk.fill();
        for (const QStringList& args : {QStringList{"tune", "case1", "--out", target, "--budget-s", "300"},
                                        QStringList{"plan", "case1", "--out", target},
                                        QStringList{"plan", "case1", "--report", target}}) {
            QProcess p;
            p.start(QStringLiteral(HPPM_CLI), args);
            QVERIFY(p.waitForFinished(400000));  // the tune may be slow on a loaded machine: a big budget
            const QString err = QString::fromUtf8(p.readAllStandardError());
            const QString out = QString::fromUtf8(p.readAllStandardOutput());
            // The tune itself must succeed (else the save was never tried and the test proves nothing).
            if (args[0] == QLatin1String("tune"))
                QVERIFY2(out.contains(QStringLiteral("tuned:")),
                         qPrintable(args.join(' ') + ": " + out + err));
            QVERIFY2(p.exitCode() != 0, qPrintable(args.join(' ') + ": exit 0 on a full disk"));
            QVERIFY2(err.contains(QStringLiteral("the disk is full (No space left on device)")),
                     qPrintable(err));
            QVERIFY2(!out.contains(QStringLiteral("wrote")), qPrintable(args.join(' ')));
            QCOMPARE(readAll(target), previous);
        }
        QCOMPARE(readAll(target + ".bak"), QByteArray("<missing>"));
    }

    // The CLI tells a missing folder, a full disk, a read-only file system and a permission error apart in
    // words (exit 2, the file named, nothing reported as written), on real file systems (root: CI).
    void cli_fourFaults_areToldApartInWords() {
        if (!canMount()) QSKIP("needs root to mount a tmpfs and to run as another user (CI runs as root)");
        struct Case {
            QString target;
            const char* words;
            QStringList prefix;  // the command that runs hppm (setpriv for the permission case)
        };
        QTemporaryDir base;
        std::vector<Case> cases;
        cases.push_back({base.filePath("no/such/folder/p.csv"), "does not exist", {}});
        TinyDisk full(16);
        if (!full.mounted) QSKIP(qPrintable(QString::fromStdString("mount tmpfs: " + full.error)));
        full.fill();
        cases.push_back({full.path("p.csv"), "the disk is full (No space left on device)", {}});
        TinyDisk ro(64);
        QVERIFY(ro.mounted && ro.makeReadOnly());
        cases.push_back({ro.path("p.csv"), "the file system is read-only (Read-only file system)", {}});
        // A folder root owns and others may only enter: `nobody` may not write there.
        QVERIFY(QFile::setPermissions(base.path(), QFile::ReadOwner | QFile::WriteOwner | QFile::ExeOwner |
                                                       QFile::ReadOther | QFile::ExeOther));
        QVERIFY(QDir(base.path()).mkdir(QStringLiteral("locked")));
        cases.push_back({base.filePath("locked/p.csv"),
                         "permission denied (Permission denied)",
                         {"setpriv", "--reuid=65534", "--regid=65534", "--clear-groups"}});
        for (const Case& c : cases) {
            QProcess p;
            QStringList args = c.prefix;
            args << QStringLiteral(HPPM_CLI) << "plan"
                 << "case1"
                 << "--quiet"
                 << "--out" << c.target;
            p.start(args.takeFirst(), args);
            QVERIFY(p.waitForFinished(60000));
            const QString err = QString::fromUtf8(p.readAllStandardError());
            QVERIFY2(p.exitCode() == 2,
                     qPrintable(c.target + ": exit " + QString::number(p.exitCode()) + err));
            QVERIFY2(err.startsWith(QStringLiteral("hppm: ") + c.target + QStringLiteral(": not saved: ")) &&
                         err.contains(QLatin1String(c.words)),
                     qPrintable(err));
            QVERIFY(!QFileInfo::exists(c.target));
            qInfo("%s -> %s", qPrintable(c.target), qPrintable(err.trimmed()));
        }
    }

    void readOnlyMount_saysReadOnly() {
        if (!canMount()) QSKIP("needs root to mount a tmpfs read-only");
        TinyDisk disk(64);
        if (!disk.mounted) QSKIP(qPrintable(QString::fromStdString("mount tmpfs: " + disk.error)));
        const QString target = disk.path("s.json");
        writeRaw(target, "previous");
        QVERIFY(disk.makeReadOnly());
        const std::string err = io::saveScenario(case1(), target);
        QVERIFY2(err.find("the file system is read-only") != std::string::npos, err.c_str());
        QCOMPARE(readAll(target), QByteArray("previous"));
    }

    void killDuringWrite_leavesAWholeVersion() {
        // 30 saves of a 12 MB file killed with SIGKILL at a random moment: the file is always one whole
        // version (old, A or B), the backup too, and a later save removes what the dead writer left.
        QTemporaryDir d;
        const QString target = d.filePath("big.json");
        const std::string a(12 << 20, 'a'), b(12 << 20, 'b');
        const QByteArray original("original");
        writeRaw(target, original);
        std::mt19937 rng(26);
        std::uniform_int_distribution<int> delayUs(1000, 60000);
        int killedMidway = 0;
        for (int run = 0; run < 30; ++run) {
            const pid_t child = ::fork();
            QVERIFY(child >= 0);
            if (child == 0) {
                for (int i = 0;; ++i)
                    io::writeFileSafely(target.toStdString(), i % 2 ? a : b,
                                        {.keepBackup = true, .check = {}});
            }
            ::usleep(static_cast<useconds_t>(delayUs(rng)));
            ::kill(child, SIGKILL);
            int status = 0;
            ::waitpid(child, &status, 0);
            QVERIFY(WIFSIGNALED(status));
            for (const QString& f : {target, target + QStringLiteral(".bak")}) {
                if (!QFile::exists(f)) continue;  // no backup before the first completed save
                const QByteArray got = readAll(f);
                const bool whole =
                    got == original ||
                    (got.size() == qsizetype(a.size()) &&
                     (got == QByteArray::fromStdString(a) || got == QByteArray::fromStdString(b)));
                QVERIFY2(
                    whole,
                    qPrintable(
                        QStringLiteral("run %1: %2 is torn (%3 bytes)").arg(run).arg(f).arg(got.size())));
            }
            if (listing(d.path()).size() > 2) ++killedMidway;
            QVERIFY(io::writeFileSafely(target.toStdString(), "tidy").ok());
            QCOMPARE(listing(d.path()).filter(QStringLiteral(".tmp-")), QStringList());
            writeRaw(target, original);
        }
        qInfo(
            "kill -9 during a 12 MB save: 30 runs, every file whole; %d runs left a temporary that the next "
            "save removed",
            killedMidway);
    }
};

#ifdef HPPM_TEST_PICTURES
int main(int argc, char** argv) {
    QGuiApplication app(argc, argv);
    TestSafeWrite t;
    return QTest::qExec(&t, argc, argv);
}
#else
QTEST_GUILESS_MAIN(TestSafeWrite)
#endif
#include "tst_safe_write.moc"
