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

    // hppm-tune: a new scene's first verified path. A scene whose own settings fail is tuned (its LP stage
    // ran); one whose own settings verify keeps them (plain planning first: no LP at all). Each run has its
    // own tuner seed, and the summary over the scenarios is written.
    void bench_tune_firstPath_plainFirst_thenTuned() {
        const Run cat = hppm({"cat", "case1"});
        QVERIFY2(cat.code == 0, qPrintable(cat.err));
        QJsonObject scene = QJsonDocument::fromJson(cat.out.toUtf8()).object();
        QJsonArray obstacles = scene["obstacles"].toArray();
        for (qsizetype j = 0; j < obstacles.size(); ++j) {
            QJsonObject ob = obstacles[j].toObject();
            ob["repulsion"] = 0.01;
            obstacles[j] = ob;
        }
        scene["obstacles"] = obstacles;
        QJsonObject planner = scene["planner"].toObject();
        planner.remove("aux");
        scene["planner"] = planner;
        scene["name"] = "case1-untuned";
        const QString untuned = m_dir.filePath("case1-untuned.json"), json = m_dir.filePath("tune.json");
        {
            QFile f(untuned);
            QVERIFY(f.open(QIODevice::WriteOnly));
            f.write(QJsonDocument(scene).toJson());
        }
        const Run plain = hppm({"plan", untuned});
        QVERIFY2(plain.code != 0,
                 "the untuned case 1 must fail plain planning for this test to mean anything");
        const Run r = hppm({"bench", untuned, "case2", "--planner", "hppm-tune", "--ompl-repeat", "2",
                            "--tune-budget-s", "120", "--seed", "7", "--json", json});
        QVERIFY2(r.code == 0, qPrintable(r.err));
        QVERIFY(r.out.contains("over the scenarios"));
        QVERIFY(r.out.contains("where the time went"));
        const QJsonObject doc = readJson(json);
        const QJsonArray rows = doc["results"].toArray();
        QCOMPARE(rows.size(), 2);
        for (const auto& v : rows) {
            const QJsonObject o = v.toObject();
            const QString what = o["scenario"].toString();
            QCOMPARE(o["planner"].toString(), QStringLiteral("hppm-tune"));
            QCOMPARE(o["runs"].toInt(), 2);
            QVERIFY2(o["verified"].toInt() == 2, qPrintable(what + ": " + o["reason"].toString()));
            QVERIFY2(o["min_clearance"].toDouble() > 0, qPrintable(what));
            QVERIFY2(o["max_joint_step_rad"].toDouble() <= 0.02 + 1e-12, qPrintable(what));
            QCOMPARE(o["seeds"].toArray(), (QJsonArray{7, 8}));
            const QJsonObject st = o["tune_stages_s"].toObject();
            QVERIFY2(st["check"].toDouble() > 0, qPrintable(what));
            if (what == "case2") {
                QCOMPARE(st["lp_solve"].toDouble(), 0.0);  // its own settings verify: kept, nothing tuned
                QCOMPARE(st["screen"].toDouble(), 0.0);
            } else {
                QVERIFY2(st["lp_solve"].toDouble() > 0, qPrintable(what));  // tuned
            }
        }
        const QJsonArray summary = doc["summary"].toArray();
        QCOMPARE(summary.size(), 1);
        const QJsonObject s = summary[0].toObject();
        QCOMPARE(s["scenarios_verified"].toInt(), 2);
        QCOMPARE(s["runs_verified"].toInt(), 4);
        QVERIFY(s["median_ms"].toDouble() > 0);
        QVERIFY(s["tune_stages_s"].toObject()["lp_solve"].toDouble() > 0);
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
        const Run budget = hppm({"bench", "case1", "--planner", "hppm-tune", "--tune-budget-s", "0"});
        QCOMPARE(budget.code, 2);
        QVERIFY2(budget.err.contains("--tune-budget-s"), qPrintable(budget.err));
    }
};

QTEST_GUILESS_MAIN(TestBench)
#include "tst_bench.moc"
