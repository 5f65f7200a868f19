// The studio's start (app/studio/main.cpp): a file named on the command line that cannot be opened is never
// silently replaced by Case 1 (headless: one line on stderr, exit 2, no screenshot; a GUI session: the
// error on stderr, a dialog and the status bar), and the sessions earlier studios left are looked at even
// with --autosave 0 (issue #26).

#include <QApplication>
#include <QMessageBox>
#include <QProcess>
#include <QStatusBar>
#include <QTemporaryDir>
#include <QtTest>

#include "../support/DeadPid.h"
#include "hppm/ui/MainWindow.h"
#include "hppm/ui/ScenarioDocument.h"
#include "hppm/ui/StartupOpen.h"

using namespace hppm::ui;

namespace {

struct Run {
    int code = -1;
    QString err;
};

// The studio's environment: offscreen, and its data and settings in `home` (never the user's).
QProcessEnvironment studioEnv(const QString& home) {
    QProcessEnvironment env = QProcessEnvironment::systemEnvironment();
    env.insert(QStringLiteral("QT_QPA_PLATFORM"), QStringLiteral("offscreen"));
    env.insert(QStringLiteral("XDG_DATA_HOME"), home + QStringLiteral("/data"));
    env.insert(QStringLiteral("XDG_CONFIG_HOME"), home + QStringLiteral("/config"));
    env.insert(QStringLiteral("XDG_RUNTIME_DIR"), home);
    return env;
}

// stderr without Qt's own notes about the environment.
QStringList errLines(const QString& err) {
    QStringList out;
    for (const QString& l : err.split(QLatin1Char('\n'), Qt::SkipEmptyParts)) {
        if (!l.startsWith(QLatin1String("QStandardPaths:"))) out << l;
    }
    return out;
}

}  // namespace

using hppm::test::deadPid;

class TestStudioStartup : public QObject {
    Q_OBJECT
    QTemporaryDir m_tmp;
    QString m_bad, m_missing;

    Run studio(const QStringList& args) {
        QProcess p;
        p.setProcessEnvironment(studioEnv(m_tmp.path()));
        p.start(QStringLiteral(HPPM_STUDIO), args);
        if (!p.waitForFinished(120000)) qFatal("hppm-studio did not finish");
        return {p.exitCode(), QString::fromUtf8(p.readAllStandardError())};
    }

    // Starts a GUI-session studio and waits until stderr contains `text`; returns all of stderr then.
    QString studioUntil(const QStringList& args, const QString& text, bool* stillRunning) {
        QProcess p;
        p.setProcessEnvironment(studioEnv(m_tmp.path()));
        p.start(QStringLiteral(HPPM_STUDIO), args);
        if (!p.waitForStarted(30000)) qFatal("hppm-studio did not start");
        QString err;
        QElapsedTimer t;
        t.start();
        while (!err.contains(text) && p.state() == QProcess::Running && t.elapsed() < 90000) {
            p.waitForReadyRead(200);
            err += QString::fromUtf8(p.readAllStandardError());
        }
        QTest::qWait(300);  // a studio that would exit on its own does so by now
        *stillRunning = p.state() == QProcess::Running;
        p.kill();
        p.waitForFinished(10000);
        return err + QString::fromUtf8(p.readAllStandardError());
    }

private slots:
    void initTestCase() {
        QVERIFY(m_tmp.isValid());
        m_bad = m_tmp.filePath(QStringLiteral("bad.json"));
        QFile f(m_bad);
        QVERIFY(f.open(QIODevice::WriteOnly));
        f.write("{\"format\": \"hppm-scenario\", \"version\": 1, \"arm\": [tr");
        f.close();
        m_missing = m_tmp.filePath(QStringLiteral("missing.json"));
    }

    void headless_badOrMissingFile_exits2_withOneLine_andNoScreenshot() {
        for (const QString& file : {m_missing, m_bad}) {
            const QString shot = m_tmp.filePath(QStringLiteral("shot.png"));
            const Run r = studio({QStringLiteral("--screenshot"), shot, file});
            QCOMPARE(r.code, 2);
            const QStringList lines = errLines(r.err);
            QCOMPARE(lines.size(), 1);
            QVERIFY2(lines.first().startsWith(QStringLiteral("hppm-studio: ") + file + QStringLiteral(": ")),
                     qPrintable(r.err));
            QVERIFY(!QFileInfo::exists(shot));
        }
    }

    // A GUI session keeps running (the user may open another file) but says what went wrong on stderr too.
    void guiSession_badFile_saysSoOnStderr_andKeepsRunning() {
        bool running = false;
        const QString err = studioUntil(
            {QStringLiteral("--autosave"), QStringLiteral("0"), m_bad},
            QStringLiteral("hppm-studio: ") + m_bad + QStringLiteral(": malformed JSON"), &running);
        QVERIFY2(err.contains(QStringLiteral("hppm-studio: ") + m_bad + QStringLiteral(": malformed JSON")),
                 qPrintable(err));
        QVERIFY(running);
    }

    // The window keeps its Case 1 and says, in a dialog and in the status bar, that the file was not opened.
    void window_badFile_dialogAndStatusBar_sayTheFileIsNotTheOneShown() {
        for (const QString& file : {m_missing, m_bad}) {
            MainWindow w(nullptr, false);
            w.setConfirmDiscard(false);
            const QString err = w.openFile(file);  // as main() does, before the window shows
            QVERIFY(!err.isEmpty());
            w.show();
            QVERIFY(QTest::qWaitForWindowExposed(&w));
            QMessageBox* box = reportStartupOpenFailure(w, file, err);
            QVERIFY(box != nullptr);
            QVERIFY(box->isVisible());
            QCOMPARE(box->windowModality(), Qt::WindowModal);
            QVERIFY2(box->windowTitle().contains(file), qPrintable(box->windowTitle()));
            QVERIFY2(box->text().contains(err), qPrintable(box->text()));
            QVERIFY2(box->informativeText().contains(QStringLiteral("you are not editing ") + file) &&
                         box->informativeText().contains(QStringLiteral("case1")),
                     qPrintable(box->informativeText()));
            const QString status = w.statusBar()->currentMessage();
            QVERIFY2(status.contains(file) && status.contains(QStringLiteral("was not changed")),
                     qPrintable(status));
            QVERIFY2(!w.windowTitle().contains(QFileInfo(file).fileName()), qPrintable(w.windowTitle()));
            QCOMPARE(w.document()->filePath(), QString());  // Save cannot write over the file
            box->accept();
        }
        QVERIFY(!QFileInfo::exists(m_missing));
    }

    // Issue #26: `--autosave 0` skipped the recovery pass, so earlier sessions were never looked at.
    void autosaveOff_stillLooksAtWhatEarlierStudiosLeft() {
        const QString dir = m_tmp.filePath(QStringLiteral("data/HPPM/hppm-studio/recovery"));
        QVERIFY(QDir().mkpath(dir));
        const QString orphan = dir + QStringLiteral("/session-%1-5.json").arg(deadPid());
        QFile f(orphan);
        QVERIFY(f.open(QIODevice::WriteOnly));
        f.write("not json");
        f.close();
        bool running = false;
        const QString err =
            studioUntil({QStringLiteral("--autosave"), QStringLiteral("0"), QStringLiteral("case1")},
                        QStringLiteral("cannot be read"), &running);
        QVERIFY2(err.contains(QStringLiteral("An autosaved scenario cannot be read: ") + orphan),
                 qPrintable(err));
        QVERIFY(running);
        QVERIFY(!QFileInfo::exists(orphan));
        QCOMPARE(
            QDir(dir + QStringLiteral("/corrupt")).entryList({QStringLiteral("*.json")}, QDir::Files).size(),
            1);
    }
};

QTEST_MAIN(TestStudioStartup)
#include "tst_studio_startup.moc"
