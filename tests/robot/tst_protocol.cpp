// The protocol codec, byte by byte: command table, encoding, the host decoder and the exchange.

#include <QtTest>
#include <random>

#include "hppm/robot/Protocol.h"

using namespace hppm::robot;
using K = Event::Kind;

namespace {
std::vector<Event> decode(std::string_view bytes, std::string_view pending = {}, bool oneByOne = false) {
    LineDecoder d;
    d.setPending(pending);
    std::vector<Event> ev;
    if (oneByOne) {
        for (const char c : bytes) d.feed(std::string_view(&c, 1), ev);
    } else {
        d.feed(bytes, ev);
    }
    return ev;
}
}  // namespace

Q_DECLARE_METATYPE(std::string)

class TestProtocol : public QObject {
    Q_OBJECT
private slots:
    void parse_errorsMatchTheReference_data() {
        QTest::addColumn<QString>("line");
        QTest::addColumn<QString>("error");
        QTest::newRow("bad axis") << "joint 7 10"
                                  << "joint: Invalid axis '7'";
        QTest::newRow("axis 0") << "jointto 0 10"
                                << "jointto: Invalid axis '0'";
        QTest::newRow("bad distance") << "joint 2 abc"
                                      << "joint: Invalid distance 'abc'";
        QTest::newRow("few args") << "joint 2"
                                  << "joint: Invalid command line arguments.";
        QTest::newRow("ma four") << "ma 1 2 3 4"
                                 << "ma: Invalid command line arguments.";
        QTest::newRow("ma nan") << "ma 1 2 nan 4 5"
                                << "ma: Invalid distance 'nan'";
        QTest::newRow("unknown") << "foo 1"
                                 << "unknown command: foo";
        QTest::newRow("online") << "online maybe"
                                << "online: Invalid argument 'maybe' (on or off)";
        QTest::newRow("w args") << "w 1"
                                << "w: Invalid command line arguments.";
        QTest::newRow("ok ma") << "ma 0 26.565 -71.565 +90 0"
                               << "";
        QTest::newRow("ok upper, commas") << "MA 1,2,3,4,5"
                                          << "";
        QTest::newRow("ok speed") << "speed 20"
                                  << "";
        QTest::newRow("ok limp") << "limp"
                                 << "";
        QTest::newRow("empty") << "   "
                               << "";
    }
    void parse_errorsMatchTheReference() {
        QFETCH(QString, line);
        QFETCH(QString, error);
        const ParsedCommand pc = parseCommandLine(line.toStdString());
        QCOMPARE(QString::fromStdString(pc.error), error);
    }

    void parse_numbersInOrder() {
        const ParsedCommand pc = parseCommandLine("ma 0 26.565 -71.565 +90 1e1");
        QVERIFY(pc.ok() && pc.spec && pc.spec->motion);
        QCOMPARE(pc.numbers, (std::vector<double>{0, 26.565, -71.565, 90, 10}));
        QCOMPARE(parseCommandLine("joint 3 -2.5").numbers, (std::vector<double>{3, -2.5}));
    }

    void table_hasEveryReferenceCommand() {
        for (const char* n : {"joint", "jointto", "ma", "speed", "ready", "home", "w", "status", "limp",
                              "nolimp", "halt", "abort", "finish", "online", "echo"}) {
            QVERIFY2(findCommand(n), n);
        }
        QVERIFY(!findCommand("MA"));
    }

    void encode_endsWithCr_andRefusesControlBytes() {
        QCOMPARE(encodeCommand("w"), std::string("w\r"));
        QCOMPARE(encodeCommand(formatMa({0, 26.5651, -71.5651, 90, 0})),
                 std::string("ma 0.000 26.565 -71.565 90.000 0.000\r"));
        QVERIFY_THROWS_EXCEPTION(std::invalid_argument, encodeCommand(std::string("ma\x1a")));
        QVERIFY_THROWS_EXCEPTION(std::invalid_argument, encodeCommand("w\r"));
        QVERIFY_THROWS_EXCEPTION(std::invalid_argument, encodeCommand(std::string(300, 'a')));
    }

    void joints_formatAndParse() {
        const Joints j{0, 90, -90, 0.5, -0.0001};
        QCOMPARE(formatJoints(j), std::string("JOINTS +000.000 +090.000 -090.000 +000.500 +000.000"));
        Joints back{};
        QVERIFY(parseJointsLine(formatJoints(j), back));
        QCOMPARE(back[2], -90.0);
        QVERIFY(!parseJointsLine("JOINTS 1 2 3", back));
        QVERIFY(!parseJointsLine("JOINTS a b c d e", back));
    }

    void decoder_bannerAndPrompt_byteByByte() {
        const std::string s =
            "CROS -- CRS Robot Operating System (simulated)\r\nrobotsrv: Metric units in use\r\n$ ";
        const std::vector<Event> want{{K::Reply, "CROS -- CRS Robot Operating System (simulated)"},
                                      {K::Reply, "robotsrv: Metric units in use"},
                                      {K::Prompt, "$ "}};
        QCOMPARE(decode(s), want);
        QCOMPARE(decode(s, {}, true), want);
    }

    void decoder_echoErrorPrompt() {
        const std::string cmd = "ma 0.000 135.000 -90.000 0.000 0.000";
        const std::string s = cmd + "\r\nma: Joint limit exceeded (axis 2: 135.000 > 110.000)\r\n$ ";
        const std::vector<Event> want{{K::Echo, cmd},
                                      {K::Error, "ma: Joint limit exceeded (axis 2: 135.000 > 110.000)"},
                                      {K::Prompt, "$ "}};
        QCOMPARE(decode(s, cmd, true), want);
        QCOMPARE(decode("speed\r\nspeed: 20\r\n$ ", "speed"),
                 (std::vector<Event>{{K::Echo, "speed"}, {K::Reply, "speed: 20"}, {K::Prompt, "$ "}}));
        QCOMPARE(decode("speed 150\r\nspeed: Invalid speed '150'\r\n$ ", "speed 150")[1].kind, K::Error);
        QCOMPARE(
            decode("Process 1: exception raised (code = 'Arm power is OFF')\r\n", "ma 1 2 3 4 5")[0].kind,
            K::Error);
        QCOMPARE(decode("^Z detected - halting robot...\r\n", "ma 1 2 3 4 5")[0].kind, K::Error);
    }

    void decoder_dropsNoise_withoutDesync() {
        const std::string clean = "w\r\nJOINTS +000.000 +090.000 -090.000 +000.000 +000.000\r\n$ ";
        std::mt19937 rng(7);
        std::uniform_int_distribution<int> noise(0x80, 0xFF);
        std::string dirty;
        int inserted = 0;
        for (const char c : clean) {
            if (rng() % 3 == 0) {
                dirty.push_back(static_cast<char>(noise(rng)));
                ++inserted;
            }
            if (rng() % 7 == 0) {
                dirty.push_back('\x06');  // ACK
                ++inserted;
            }
            dirty.push_back(c);
        }
        LineDecoder d;
        d.setPending("w");
        std::vector<Event> ev;
        for (const char c : dirty) d.feed(std::string_view(&c, 1), ev);
        QCOMPARE(ev, decode(clean, "w"));
        QCOMPARE(d.droppedBytes(), long(inserted));
        QCOMPARE(ev.size(), size_t(3));
    }

    void decoder_overlongLine_isNoise_thenRecovers() {
        const std::string s = std::string(1000, 'x') + "\r\nstatus line\r\n$ ";
        const auto ev = decode(s);
        QCOMPARE(ev.size(), size_t(3));
        QCOMPARE(ev[0].kind, K::Noise);
        QCOMPARE(ev[1], (Event{K::Reply, "status line"}));
        QCOMPARE(ev[2].kind, K::Prompt);
    }

    void decoder_randomBytes_neverCrash_andEmitOnlyPrintableText() {
        std::mt19937 rng(42);
        LineDecoder d;
        std::vector<Event> ev;
        std::string buf(100000, '\0');
        for (char& c : buf) c = static_cast<char>(rng() & 0xFF);
        d.feed(buf, ev);
        for (const Event& e : ev) {
            QVERIFY(e.text.size() <= kMaxLine);
            for (const char c : e.text)
                QVERIFY(static_cast<unsigned char>(c) >= 0x20 && static_cast<unsigned char>(c) < 0x7F);
        }
        // And it still decodes a clean exchange afterwards.
        d.feed("\r\n", ev);
        ev.clear();
        d.setPending("w");
        d.feed("w\r\n$ ", ev);
        QCOMPARE(ev, (std::vector<Event>{{K::Echo, "w"}, {K::Prompt, "$ "}}));
    }

    void exchange_ignoresStalePrompt_andCollectsReply() {
        Exchange x;
        x.begin("status");
        QVERIFY(!x.onEvent({K::Prompt, "$ "}));  // stale: before the echo
        QCOMPARE(x.state(), Exchange::State::WaitEcho);
        QVERIFY(!x.onEvent({K::Echo, "status"}));
        QVERIFY(!x.onEvent({K::Reply, "POWER ON"}));
        QVERIFY(!x.onEvent({K::Noise, "x"}));
        QVERIFY(!x.onEvent({K::Reply, "HOMED Y"}));
        QVERIFY(x.onEvent({K::Prompt, "$ "}));
        QCOMPARE(x.state(), Exchange::State::Done);
        QCOMPARE(x.reply(), (std::vector<std::string>{"POWER ON", "HOMED Y"}));
    }

    void exchange_errorFails_atThePrompt() {
        Exchange x;
        x.begin("ma 1 2 3 4 5");
        x.onEvent({K::Echo, "ma 1 2 3 4 5"});
        x.onEvent({K::Error, "ma: Robot is not homed"});
        QVERIFY(x.onEvent({K::Prompt, "$ "}));
        QCOMPARE(x.state(), Exchange::State::Failed);
        QCOMPARE(x.error(), std::string("ma: Robot is not homed"));
        Exchange y;
        y.begin("echo on", false);
        QVERIFY(y.onEvent({K::Prompt, "$ "}));
        QCOMPARE(y.state(), Exchange::State::Done);
    }
};

QTEST_APPLESS_MAIN(TestProtocol)
#include "tst_protocol.moc"
