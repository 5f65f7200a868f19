// hppm cspace as a script sees it: files written, exit codes and messages for bad options.

#include <QImage>
#include <QProcess>
#include <QTemporaryDir>
#include <QtTest>

#include "../CliRun.h"

class TestCSpaceCli : public QObject {
    Q_OBJECT
    using Run = CliRun;
    static Run hppm(const QStringList& args) { return runHppm(args); }
    QTemporaryDir m_dir;

private slots:
    void plane_writesPngAndCsv() {
        const QString png = m_dir.filePath("p.png"), csv = m_dir.filePath("p.csv");
        const Run r = hppm({"cspace", "case1", "--plane", "--size", "256", "--png", png, "--csv", csv});
        QVERIFY2(r.code == 0, qPrintable(r.err));
        QVERIFY2(r.out.contains("start-goal connected"), qPrintable(r.out));
        const QImage img(png);
        QCOMPARE(img.size(), QSize(1000, 800));
        QFile f(csv);
        QVERIFY(f.open(QIODevice::ReadOnly));
        const QList<QByteArray> lines = f.readAll().trimmed().split('\n');
        QCOMPARE(lines.size(), 1 + 256 * 256);
        QCOMPARE(lines[0], QByteArray("s,lambda,collision,log10W,g"));
        QCOMPARE(lines[1].split(',').size(), 5);
    }

    void joints_byNameAndNumber() {
        const QString csv = m_dir.filePath("j.csv");
        QCOMPARE(
            hppm({"cspace", "two-link", "--joints", "L1,L2", "--size", "8", "--csv", csv, "--no-plan"}).code,
            0);
        QFile f(csv);
        QVERIFY(f.open(QIODevice::ReadOnly));
        QCOMPARE(f.readLine().trimmed(), QByteArray("wi,wj,collision,log10W"));
        QCOMPARE(hppm({"cspace", "case2", "--joints", "2,4", "--size", "8", "--csv", csv, "--no-plan"}).code,
                 0);
    }

    void bench_printsTimings() {
        const Run r = hppm({"cspace", "case1", "--plane", "--size", "32", "--bench", "2"});
        QCOMPARE(r.code, 0);
        QVERIFY2(r.out.contains("mask + field") && r.out.contains("cpu median"), qPrintable(r.out));
    }

    void badOptions_exitTwo_data() {
        QTest::addColumn<QStringList>("args");
        QTest::addColumn<QString>("message");
        const QString out = QDir::temp().filePath("never.png");
        QTest::newRow("both modes") << QStringList{"cspace", "case1", "--plane", "--joints",
                                                   "1,2",    "--png", out}
                                    << "exactly one of --plane and --joints";
        QTest::newRow("same joint") << QStringList{"cspace", "case1", "--joints", "2,2", "--png", out}
                                    << "must differ";
        QTest::newRow("no such joint")
            << QStringList{"cspace", "case1", "--joints", "1,9", "--png", out} << "'9' is not an angle";
        QTest::newRow("size") << QStringList{"cspace", "case1", "--plane", "--size", "1", "--png", out}
                              << "--size";
        QTest::newRow("range") << QStringList{"cspace",  "case1", "--plane", "--range",
                                              "1,0,0,1", "--png", out}
                               << "range: must be finite x0 < x1";
        QTest::newRow("segment") << QStringList{"cspace", "case1", "--plane", "--segment", "2", "--png", out}
                                 << "segment: must be 1..1";
        QTest::newRow("nothing to do") << QStringList{"cspace", "case1", "--plane"} << "nothing to do";
        QTest::newRow("heat") << QStringList{"cspace", "case1", "--plane", "--heat", "x", "--png", out}
                              << "--heat";
    }
    void badOptions_exitTwo() {
        QFETCH(QStringList, args);
        QFETCH(QString, message);
        const Run r = hppm(args);
        QCOMPARE(r.code, 2);
        QVERIFY2(r.err.contains(message), qPrintable(r.err));
    }
};

QTEST_GUILESS_MAIN(TestCSpaceCli)
#include "tst_cspace_cli.moc"
