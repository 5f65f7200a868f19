// The CLI's progress reporter (app/cli/Progress.h) with a fake clock: what it writes on a terminal
// (done/total, elapsed, the estimate of the rest, rewritten in place) and that it writes nothing else to a
// non-terminal.

#include <QtTest>
#include <cstdio>
#include <string>

#include "Progress.h"

using hppm::cli::Progress;

namespace {
// A FILE* into memory; text() flushes and returns what was written so far.
class MemFile {
public:
    MemFile() : m_f(open_memstream(&m_buf, &m_size)) {}
    ~MemFile() {
        std::fclose(m_f);
        std::free(m_buf);
    }
    MemFile(const MemFile&) = delete;
    MemFile& operator=(const MemFile&) = delete;
    std::FILE* file() { return m_f; }
    std::string text() {
        std::fflush(m_f);
        return std::string(m_buf, m_size);
    }

private:
    char* m_buf = nullptr;
    size_t m_size = 0;
    std::FILE* m_f;
};
}  // namespace

class TestProgress : public QObject {
    Q_OBJECT
private slots:
    void duration_minutesAndHours() {
        QCOMPARE(Progress::duration(0), std::string("0:00"));
        QCOMPARE(Progress::duration(42.4), std::string("0:42"));
        QCOMPARE(Progress::duration(308), std::string("5:08"));
        QCOMPARE(Progress::duration(3725), std::string("1:02:05"));
        QCOMPARE(Progress::duration(-3), std::string("0:00"));
    }

    void format_doneTotalElapsedAndEstimate() {
        // 120 of 1000 in 42 s: 0.35 s each, 880 left -> 308 s.
        QCOMPARE(Progress::format("soak", 120, 1000, 42, "seed 121"),
                 std::string("soak 120/1000 (12%)  0:42 elapsed, ~5:08 left  seed 121"));
        QCOMPARE(Progress::format("bench", 0, 8, 3, ""),
                 std::string("bench 0/8 (0%)  0:03 elapsed, ~? left"));
        QCOMPARE(Progress::format("x", 8, 8, 61, ""), std::string("x 8/8 (100%)  1:01 elapsed, ~0:00 left"));
    }

    void terminal_rewritesOneLineInPlace_andClearsItAtTheEnd() {
        MemFile m;
        double now = 100;  // the fake clock
        {
            Progress p("soak", 4, m.file(), true, [&] { return now; });
            p.setMinInterval(0);
            now = 110;
            p.update(1, "a");
            now = 120;
            p.update(2);
            const std::string s = m.text();
            QCOMPARE(s, std::string("\r\033[Ksoak 1/4 (25%)  0:10 elapsed, ~0:30 left  a"
                                    "\r\033[Ksoak 2/4 (50%)  0:20 elapsed, ~0:20 left"));
            QVERIFY(s.find('\n') == std::string::npos);  // never a new line
        }
        // The destructor cleared the line.
        const std::string s = m.text();
        QVERIFY(s.size() >= 4);
        QCOMPARE(s.substr(s.size() - 4), std::string("\r\033[K"));
    }

    void terminal_drawsAtMostOncePerInterval_butAlwaysTheLastItem() {
        MemFile m;
        double now = 0;
        Progress p("bench", 3, m.file(), true, [&] { return now; });
        p.setMinInterval(1.0);
        now = 0.5;
        p.update(1);  // first draw
        now = 0.9;
        p.update(2);  // too soon: skipped
        now = 1.0;
        p.update(3);  // the last item: drawn
        const std::string s = m.text();
        QVERIFY(s.find("1/3") != std::string::npos);
        QVERIFY(s.find("2/3") == std::string::npos);
        QVERIFY(s.find("3/3") != std::string::npos);
    }

    void nonTerminal_writesNothing() {
        MemFile m;
        double now = 0;
        {
            Progress p("soak", 1000, m.file(), false, [&] { return now; });
            for (int i = 1; i <= 1000; ++i) {
                now += 1;
                p.update(i, "note");
            }
            p.clear();
        }
        QCOMPARE(m.text(), std::string());
    }

    void nonTerminal_logEvery_writesPlainLinesOnlyAtThoseCounts() {
        MemFile m;
        double now = 0;
        {
            Progress p("soak", 2500, m.file(), false, [&] { return now; });
            p.setLogEvery(1000);
            for (int i = 1; i <= 2500; ++i) {
                now += 0.01;
                p.update(i);
            }
        }
        QCOMPARE(m.text(), std::string("soak 1000/2500 (40%)  0:10 elapsed, ~0:15 left\n"
                                       "soak 2000/2500 (80%)  0:20 elapsed, ~0:05 left\n"));
    }
};

QTEST_GUILESS_MAIN(TestProgress)
#include "tst_progress.moc"
