// hppm bench runs end to end (through the hppm CLI, which execs hppm-bench) and the hppm planners succeed on
// Cases 1 and 2. No timing assertions: speed is measured by the bench itself, never asserted in tests.

#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <QProcess>
#include <QTemporaryDir>
#include <QtTest>

#include "../CliRun.h"

class TestBench : public QObject {
    Q_OBJECT
    using Run = CliRun;
    static Run hppm(const QStringList& args) { return runHppm(args, 300000); }
    static QJsonObject readJson(const QString& path) {
        QFile f(path);
        if (!f.open(QIODevice::ReadOnly)) qFatal("no %s", qPrintable(path));
        return QJsonDocument::fromJson(f.readAll()).object();
    }
    QTemporaryDir m_dir;

private slots:
    void bench_builtins_hppmPlannersSucceedOnCases1And2() {
        const QString json = m_dir.filePath("bench.json"), csv = m_dir.filePath("bench.csv");
        const QStringList planners{"hppm", "hppm-newton", "hppm-fast", "hppm-plane"};
        QStringList args{"bench", "--repeat", "3", "--json", json, "--csv", csv};
        for (const QString& p : planners) args << "--planner" << p;
        const Run r = hppm(args);
        QVERIFY2(r.code == 0, qPrintable(r.err));
        for (const char* col :
             {"scenario", "planner", "total ms", "plan ms", "verify ms", "allocs", "clearance"}) {
            QVERIFY2(r.out.contains(QLatin1String(col)), col);
        }
        const QJsonObject doc = readJson(json);
        QCOMPARE(doc["format"].toString(), QStringLiteral("hppm-bench"));
        const QJsonArray rows = doc["results"].toArray();
        const Run list = hppm({"list"});
        const auto builtins = list.out.trimmed().split('\n').size();
        QCOMPARE(rows.size(), builtins * planners.size());  // every built-in x every planner
        int checked = 0;
        for (const auto& v : rows) {
            const QJsonObject o = v.toObject();
            QCOMPARE(o["runs"].toInt(), 3);
            const QString sc = o["scenario"].toString();
            if (sc != "case1" && sc != "case2") continue;
            const QString what = sc + " " + o["planner"].toString();
            QVERIFY2(o["verified"].toInt() == 3, qPrintable(what));
            QCOMPARE(o["status"].toString(), QStringLiteral("verified"));
            QVERIFY2(o["min_clearance"].toDouble() > 0, qPrintable(what));
            QVERIFY2(o["max_joint_step_rad"].toDouble() <= 0.02 + 1e-12, qPrintable(what));
            // A real tracked curve (the adaptive hppm-fast takes ~36 spheres on case 1, the fixed radius
            // 146), resampled to the same max joint step as the others.
            QVERIFY2(o["steps"].toInt() > 20, qPrintable(what));
            QVERIFY2(o["rows"].toInt() > 100, qPrintable(what));
#ifndef HPPM_SANITIZED  // under ASan the allocation hook stands down
            QVERIFY2(o["heap_allocations"].toDouble() > 0, qPrintable(what));  // the hook is live
#endif
            QVERIFY(o["plan_ms"].toObject()["median"].toDouble() > 0);
            QVERIFY(o["verify_ms"].toObject()["median"].toDouble() > 0);
            ++checked;
        }
        QCOMPARE(checked, 2 * planners.size());
        QFile f(csv);
        QVERIFY(f.open(QIODevice::ReadOnly));
        QCOMPARE(f.readAll().count('\n'), 1 + rows.size());
    }

    void bench_ompl_runsWhenBuiltWithIt() {
        const Run probe =
            hppm({"bench", "case1", "--repeat", "1", "--planner", "ompl:RRTConnect", "--time-limit", "5"});
        if (probe.code == 2 && probe.err.contains("no OMPL")) QSKIP("built without OMPL");
        QVERIFY2(probe.code == 0, qPrintable(probe.err));
        QVERIFY(probe.out.contains("ompl:RRTConnect"));
    }

    void bench_scaling_writesTheTable() {
        const QString json = m_dir.filePath("scaling.json");
        const Run r =
            hppm({"bench", "--scaling", "--repeat", "1", "--planner", "hppm-plane", "--json", json});
        QVERIFY2(r.code == 0, qPrintable(r.err));
        QVERIFY(r.out.contains("us/step"));
        const QJsonArray rows = readJson(json)["results"].toArray();
        QCOMPARE(rows.size(), 12);  // 6 link counts + 6 obstacle counts
        for (const auto& v : rows) QVERIFY(v.toObject()["verified"].toBool());
    }

    void bench_scaling_plotsAPng() {
        const QString png = m_dir.filePath("scaling.png");
        const Run r = hppm({"bench", "--scaling", "--repeat", "1", "--planner", "hppm-plane", "--plot", png});
        if (r.code == 2 && r.err.contains("no QCustomPlot")) QSKIP("built without the GUI libraries");
        QVERIFY2(r.code == 0, qPrintable(r.err));
        QVERIFY(QFileInfo(png).size() > 1000);
        QFile f(png);
        QVERIFY(f.open(QIODevice::ReadOnly));
        QVERIFY(f.read(8) == QByteArray("\x89PNG\r\n\x1a\n", 8));
    }

    void bench_badOptions_exitTwo() {
        QCOMPARE(hppm({"bench", "--repeat", "0"}).code, 2);
        QCOMPARE(hppm({"bench", "--planner", "nope"}).code, 2);
        QCOMPARE(hppm({"bench", "no-such-scenario.json", "--repeat", "1"}).code, 2);
        QCOMPARE(hppm({"bench", "--plot", "x.png"}).code, 2);
    }
};

QTEST_GUILESS_MAIN(TestBench)
#include "tst_bench.moc"
