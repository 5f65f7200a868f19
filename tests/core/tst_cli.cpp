// The hppm command line: exit codes and messages, as a script sees them.

#include <QProcess>
#include <QTemporaryDir>
#include <QtTest>

#include "../CliRun.h"
#include "BadInputs.h"
#include "hppm/model/PlannerSettings.h"

class TestCli : public QObject {
    Q_OBJECT
    using Run = CliRun;
    static Run hppm(const QStringList& args) { return runHppm(args); }
    QTemporaryDir m_dir;

private slots:
    void plan_builtin_exitsZero_andWritesCsvAndReport() {
        const QString csv = m_dir.filePath("c1.csv"), rep = m_dir.filePath("c1.json");
        const Run r = hppm({"plan", "case1", "--paper", "--out", csv, "--report", rep});
        QCOMPARE(r.code, 0);
        QVERIFY(r.out.startsWith("reached_goal"));
        QFile f(rep);
        QVERIFY(f.open(QIODevice::ReadOnly));
        const auto j = QJsonDocument::fromJson(f.readAll()).object();
        QCOMPARE(j["status"].toString(), QStringLiteral("reached_goal"));
        QCOMPARE(j["steps"].toInt(), 146);
        QVERIFY(j["verify"].toObject()["ok"].toBool());
        // The CSV verifies.
        QCOMPARE(hppm({"verify", "case1", csv}).code, 0);
    }

    // Without --paper: the default planner (adaptive radius), fewer spheres; its CSV verifies with the
    // default gap limit too. --paper and --adaptive together are a usage error.
    void plan_defaultIsAdaptive_paperIsOneSwitchAway() {
        const QString csv = m_dir.filePath("c1d.csv"), rep = m_dir.filePath("c1d.json");
        const Run r = hppm({"plan", "case1", "--out", csv, "--report", rep, "--quiet"});
        QCOMPARE(r.code, 0);
        QFile f(rep);
        QVERIFY(f.open(QIODevice::ReadOnly));
        const auto j = QJsonDocument::fromJson(f.readAll()).object();
        QVERIFY2(j["steps"].toInt() > 0 && j["steps"].toInt() < 146,
                 qPrintable(QString::number(j["steps"].toInt())));
        QCOMPARE(hppm({"verify", "case1", csv}).code, 0);
        const Run both = hppm({"plan", "case1", "--paper", "--adaptive"});
        QCOMPARE(both.code, 2);
        QVERIFY2(both.err.contains("--paper"), qPrintable(both.err));
    }

    // A goal given as a tip target: hppm plan says which pose the IK chose (degrees, distance to the start)
    // in one line, and the report holds it.
    void plan_tipTarget_saysWhichPoseItChose() {
        QJsonObject o = QJsonDocument::fromJson(*hppm::io::builtinScenarioJson("case1")).object();
        o["goal"] = QJsonObject{{"tip", QJsonArray{2.5, 3.5}}};
        const QString path = m_dir.filePath("tip.json"), rep = m_dir.filePath("tip-report.json");
        QFile f(path);
        QVERIFY(f.open(QIODevice::WriteOnly | QIODevice::Truncate));
        f.write(QJsonDocument(o).toJson());
        f.close();
        const Run r = hppm({"plan", path, "--report", rep});
        QVERIFY2(r.code == 0 || r.code == 1, qPrintable(r.err));
        const QStringList lines = r.out.split('\n').filter(QStringLiteral("tip target"));
        QCOMPARE(lines.size(), 1);
        QVERIFY2(lines[0].contains("goal: tip of L3 at [2.5, 3.5] -> pose [") &&
                     lines[0].contains("] deg, ") && lines[0].endsWith(" rad from the start"),
                 qPrintable(lines[0]));
        QFile g(rep);
        QVERIFY(g.open(QIODevice::ReadOnly));
        const QJsonArray tips = QJsonDocument::fromJson(g.readAll()).object()["tip_targets"].toArray();
        QCOMPARE(tips.size(), 1);
        const QJsonObject t = tips[0].toObject();
        QCOMPARE(t["waypoint"].toString(), QStringLiteral("goal"));
        QCOMPARE(t["link"].toString(), QStringLiteral("L3"));
        QCOMPARE(t["pose"].toArray().size(), 3);
        QVERIFY(qFuzzyCompare(t["pose_deg"].toArray()[0].toDouble(),
                              t["pose"].toArray()[0].toDouble() * 180 / std::numbers::pi));
        QVERIFY(t["distance"].toDouble() > 0);
    }

    void verify_rejectsAPathWithAGap() {
        const QString csv = m_dir.filePath("c1.csv");
        QCOMPARE(hppm({"plan", "case1", "--out", csv, "--quiet"}).code, 0);
        QFile f(csv);
        QVERIFY(f.open(QIODevice::ReadOnly));
        QList<QByteArray> lines = f.readAll().split('\n');
        f.close();
        lines.erase(lines.begin() + 30, lines.begin() + 60);
        const QString cut = m_dir.filePath("cut.csv");
        QFile g(cut);
        QVERIFY(g.open(QIODevice::WriteOnly));
        g.write(lines.join('\n'));
        g.close();
        const Run r = hppm({"verify", "case1", cut});
        QCOMPARE(r.code, 1);
        QVERIFY2(r.out.contains("gap"), qPrintable(r.out));
    }

    void verify_rejectsAnAbsurdAnglePromptly() {
        // A 1e300 rad angle: the swept check of its motions would never end; they are gaps, not checked.
        const QString csv = m_dir.filePath("c1.csv");
        QCOMPARE(hppm({"plan", "case1", "--out", csv, "--quiet"}).code, 0);
        QFile f(csv);
        QVERIFY(f.open(QIODevice::ReadOnly));
        QList<QByteArray> lines = f.readAll().split('\n');
        f.close();
        QList<QByteArray> cells = lines[51].split(',');  // header + row 50
        cells[1] = "1e300";
        lines[51] = cells.join(',');
        const QString huge = m_dir.filePath("huge.csv");
        QFile g(huge);
        QVERIFY(g.open(QIODevice::WriteOnly));
        g.write(lines.join('\n'));
        g.close();
        const Run r = hppm({"verify", "case1", huge});
        QCOMPARE(r.code, 1);
        QVERIFY2(r.out.contains("rejected: gap after row 49") && r.out.contains("not checked for collisions"),
                 qPrintable(r.out));
    }

    void plan_failure_exitsOne_withStatus() {
        const Run r = hppm({"plan", "case3", "--quiet"});
        QCOMPARE(r.code, 1);
        QVERIFY2(r.out.startsWith("returned_below_zero") || r.out.startsWith("corrector_failed") ||
                     r.out.startsWith("other_root") || r.out.startsWith("max_steps"),
                 qPrintable(r.out));
    }

    void firstCrossing_option_reproducesThePapersStopRule() {
        const Run r = hppm({"plan", "case2", "--first-crossing", "--quiet"});
        QCOMPARE(r.code, 1);
        QVERIFY(r.out.startsWith("other_root"));
    }

    void badInput_exitsTwo_withItsMessage_data() {
        QTest::addColumn<QByteArray>("json");
        QTest::addColumn<QString>("message");
        for (const auto& b : hppm::test::badInputs())
            QTest::newRow(b.name) << b.make() << QString::fromLatin1(b.message);
    }
    void badInput_exitsTwo_withItsMessage() {
        QFETCH(QByteArray, json);
        QFETCH(QString, message);
        const QString path = m_dir.filePath("bad.json");
        QFile f(path);
        QVERIFY(f.open(QIODevice::WriteOnly | QIODevice::Truncate));
        f.write(json);
        f.close();
        const Run r = hppm({"plan", path});
        QCOMPARE(r.code, 2);
        QVERIFY2(r.err.contains(message), qPrintable(r.err));
        QVERIFY2(r.err.contains(path), qPrintable(r.err));
        QCOMPARE(r.err.count('\n'), 1);  // one line
    }

    void usageErrors_exitTwo() {
        QCOMPARE(hppm({}).code, 2);
        QCOMPARE(hppm({"frobnicate"}).code, 2);
        QCOMPARE(hppm({"plan"}).code, 2);
        QCOMPARE(hppm({"plan", "case1", "--corrector", "euler"}).code, 2);
        QCOMPARE(hppm({"plan", "no-such-file.json"}).code, 2);
    }

    // serial-soak and send: a bad option exits 2 before any work, with one line naming the option, the
    // problem and the value given.
    void robotCommands_badOption_exitsTwo_namingIt_data() {
        QTest::addColumn<QStringList>("args");
        QTest::addColumn<QString>("message");
        const auto row = [](const char* name, QStringList args, const char* message) {
            QTest::newRow(name) << args << QString::fromLatin1(message);
        };
        row("soak count 0", {"serial-soak", "--count", "0"}, "--count: expected an integer >= 1, got '0'");
        row("soak seed", {"serial-soak", "--seed", "-3"}, "--seed: expected an integer >= 0, got '-3'");
        row("soak time scale", {"serial-soak", "--time-scale", "2"}, "--time-scale: expected a number in");
        row("soak margin", {"serial-soak", "--timeout-margin-ms", "ten"},
            "--timeout-margin-ms: expected a number in [50, 60000], got 'ten'");
        row("soak send timeout", {"serial-soak", "--send-timeout-s", "0"},
            "--send-timeout-s: expected a number in [1, 3600], got '0'");
        row("send no port", {"send", "case1"}, "--port: required (or --dry-run)");
        row("send speed", {"send", "case1", "--dry-run", "--speed", "fast"},
            "--speed: expected an integer, got 'fast'");
        row("send baud", {"send", "case1", "--dry-run", "--baud", "1234"},
            "--baud: expected 9600, 19200, 38400, 57600 or 115200, got '1234'");
        row("send from negative", {"send", "case1", "--dry-run", "--from", "-1"},
            "--from: expected an integer >= 0, got '-1'");
        row("send from past the end", {"send", "case1", "--dry-run", "--from", "100000"},
            "--from: expected a waypoint index in [0, ");
        row("send csv unverified", {"send", "path.csv", "--dry-run"}, "--scenario: a path CSV needs");
    }
    void robotCommands_badOption_exitsTwo_namingIt() {
        QFETCH(QStringList, args);
        QFETCH(QString, message);
        const Run r = hppm(args);
        QCOMPARE(r.code, 2);
        QVERIFY2(r.err.startsWith("hppm: " + message), qPrintable(r.err));
        QCOMPARE(r.err.count('\n'), 1);                // one line, no help text
        QVERIFY2(r.out.isEmpty(), qPrintable(r.out));  // nothing checked, nothing sent
    }
    void send_goodOptions_dryRunExitsZero() {
        const Run r =
            hppm({"send", "case1", "--dry-run", "--baud", "115200", "--speed", "20", "--from", "3"});
        QCOMPARE(r.code, 0);
        QVERIFY2(r.out.contains("speed 20 %"), qPrintable(r.out));
    }

    // --profile F plans (and tunes) within the profile's joint limits: case1 fits the built-in CataLyst-5
    // profile ({} in a file), its path verifies within them, and `hppm send` on it is not refused; case2's
    // start has its elbow straight (0 deg, the built-in maximum is 0): exit 2 naming the pose and the joint,
    // as does a profile that does not load.
    void plan_withinAProfile_exitsZero_orNamesTheJoint() {
        const QString prof = m_dir.filePath("p.json"), bad = m_dir.filePath("bad-profile.json");
        for (const auto& [path, text] :
             {std::pair{prof, QByteArray("{}")}, std::pair{bad, QByteArray(R"({"speed_cap_pct": 0})")}}) {
            QFile f(path);
            QVERIFY(f.open(QIODevice::WriteOnly | QIODevice::Truncate));
            f.write(text);
        }
        const QString csv = m_dir.filePath("c1-limits.csv");
        const Run r = hppm({"plan", "case1", "--profile", prof, "--out", csv, "--quiet"});
        QVERIFY2(r.code == 0, qPrintable(r.err));
        const Run s = hppm({"send", csv, "--scenario", "case1", "--profile", prof, "--dry-run"});
        QVERIFY2(s.code == 0 && s.out.contains("joint limits OK"), qPrintable(s.out + s.err));
        const Run c2 = hppm({"plan", "case2", "--profile", prof});
        QCOMPARE(c2.code, 2);
        QVERIFY2(c2.err.startsWith("hppm: case2 within the joint limits of profile 'CRS CataLyst-5") &&
                     c2.err.contains("start: joint L2 = 0 rad") && c2.err.contains("above its maximum"),
                 qPrintable(c2.err));
        QCOMPARE(c2.err.count('\n'), 1);
        const Run t = hppm({"tune", "case2", "--profile", prof, "--out", m_dir.filePath("t.json")});
        QCOMPARE(t.code, 2);
        QVERIFY2(t.err.contains("start: joint L2"), qPrintable(t.err));
        const Run b = hppm({"plan", "case1", "--profile", bad});
        QCOMPARE(b.code, 2);
        QVERIFY2(b.err.contains("speed_cap_pct"), qPrintable(b.err));
    }

    void list_and_cat_showTheBuiltins() {
        const Run l = hppm({"list"});
        QCOMPARE(l.code, 0);
        QVERIFY(l.out.contains("case1") && l.out.contains("case2") && l.out.contains("case3"));
        const Run c = hppm({"cat", "case1"});
        QCOMPARE(c.code, 0);
        QVERIFY(QJsonDocument::fromJson(c.out.toUtf8()).object()["format"].toString() == "hppm-scenario");
    }

    // docs/scenario-format.md holds `hppm settings` verbatim between its markers, and that output has one row
    // per setting of the table, each named by its file key or member: the format's documentation cannot
    // drift from the reader (regenerate the block with build/app/hppm settings).
    void settings_isTheTable_andTheDocsHoldIt() {
        const Run r = hppm({"settings"});
        QCOMPARE(r.code, 0);
        int rows = 0;
        hppm::forEachSetting([&](const auto& row) {
            const QString name = *row.key ? QStringLiteral("`planner.") + QString::fromLatin1(row.key)
                                          : QStringLiteral("`") + QString::fromLatin1(row.name);
            QVERIFY2(r.out.contains(QStringLiteral("| ") + name + QStringLiteral("` |")), qPrintable(name));
            ++rows;
        });
        QCOMPARE(r.out.count(QStringLiteral("\n| `")), rows);

        QFile doc(QStringLiteral(HPPM_SOURCE_DIR "/docs/scenario-format.md"));
        QVERIFY(doc.open(QIODevice::ReadOnly));
        const QString text = QString::fromUtf8(doc.readAll());
        const QString begin = QStringLiteral("<!-- hppm settings: begin -->\n");
        const qsizetype from = text.indexOf(begin),
                        to = text.indexOf(QStringLiteral("<!-- hppm settings: end -->"));
        QVERIFY2(from >= 0 && to > from, "docs/scenario-format.md has no hppm settings block");
        const QString block = text.mid(from + begin.size(), to - from - begin.size());
        QVERIFY2(block == r.out,
                 "docs/scenario-format.md's settings block is not `hppm settings`'s output: "
                 "regenerate it");
    }
};

QTEST_GUILESS_MAIN(TestCli)
#include "tst_cli.moc"
