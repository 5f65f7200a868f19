// The simulated controller engine with a manual clock: timing, limits, halt and the fault injections.

#include <QtTest>
#include <random>

#include "hppm/robot/JointPath.h"
#include "hppm/robot/SimRobot.h"

using namespace hppm::robot;

namespace {
// Runs one command line through the engine at time `t` and returns the robot's output text.
std::string run(SimRobot& r, const std::string& line, double t) {
    r.feed(line + "\r", t);
    return r.takeOutput();
}
bool endsWithPrompt(const std::string& s) {
    return s.size() >= 2 && s.compare(s.size() - 2, 2, "$ ") == 0;
}
}  // namespace

class TestSimRobot : public QObject {
    Q_OBJECT
private slots:
    void banner_thenStatus() {
        SimRobot r(defaultProfile(), {});
        QVERIFY(endsWithPrompt(r.banner()));
        QCOMPARE(run(r, "status", 0),
                 std::string("status\r\nPOWER ON\r\nHOMED Y\r\nSPEED 20\r\nMOVING N\r\n$ "));
        QCOMPARE(run(r, "w", 0),
                 std::string("w\r\nJOINTS +000.000 +090.000 -090.000 +000.000 +000.000\r\n$ "));
        QCOMPARE(run(r, "speed", 0), std::string("speed\r\nspeed: 20\r\n$ "));
    }

    void ma_takesThePredictedTime_thenPrompts() {
        const RobotProfile p = defaultProfile();
        SimOptions o;
        o.timeScale = 0.5;
        SimRobot r(p, o);
        const Joints target{0, 60, -30, 10, 0};
        // 60 deg at 42 deg/s, then the profile's settle time: the prompt comes when moveSeconds says.
        const double motion = (moveSeconds(p, p.readyDeg, target, 20) - p.moveOverheadS) * 0.5;
        const double t = moveSeconds(p, p.readyDeg, target, 20) * 0.5;
        QVERIFY(motion > 0.1 && t > motion);
        QCOMPARE(run(r, formatMa(target), 0), formatMa(target) + "\r\n");  // echo only: still moving
        r.tick(motion * 0.5);
        QVERIFY(r.moving());
        QVERIFY(r.takeOutput().empty());
        const Joints mid = r.position(motion * 0.5);
        QVERIFY(std::abs(mid[1] - 75) < 1e-9);  // halfway from 90 to 60
        QCOMPARE(r.position(motion), target);   // there; settling
        r.tick(t * 0.999);
        QVERIFY(r.takeOutput().empty());
        r.tick(t);
        QCOMPARE(r.takeOutput(), std::string("$ "));
        QCOMPARE(r.position(t), target);
        QCOMPARE(r.executed().back(), formatMa(target));
    }

    void aWholePath_takesThePredictedTime() {
        // The transfer the sender makes (one `ma` per waypoint, each sent when the last prompt came) takes
        // the time preparePath predicts: 9.8 s predicted once took 5.9 s on the simulator.
        const RobotProfile p = defaultProfile();
        std::vector<hppm::Vec> rows;
        for (int k = 0; k <= 40; ++k) {
            // Shoulder 29 -> 86 deg, elbow -46 -> -34 deg, wrist 17 -> 0 deg: inside the limits.
            const double a = 0.025 * k;
            hppm::Vec w(3);
            w << 0.5 + a, 0.5 + a - 0.8 + 0.2 * a, 0.5 + a - 0.8 + 0.2 * a + 0.3 - 0.3 * a;
            rows.push_back(w);
        }
        const PrepareResult pr = preparePath(p, rows, 20);
        QVERIFY2(pr.ok(), pr.error.c_str());
        QVERIFY(pr.path->waypoints.size() > 20);
        SimRobot r(p, {});
        r.place(pr.path->waypoints.front());
        double now = 0;
        for (size_t k = 1; k < pr.path->waypoints.size(); ++k) {
            const std::string ma = formatMa(pr.path->waypoints[k]);
            r.feed(ma + "\r", now);
            r.takeOutput();
            // The prompt comes at the end of the motion: find it to a microsecond.
            double lo = now, hi = now + 60;
            while (hi - lo > 1e-6) {
                const double mid = 0.5 * (lo + hi);
                SimRobot probe = r;
                probe.tick(mid);
                (probe.takeOutput().find("$ ") != std::string::npos ? hi : lo) = mid;
            }
            now = hi;
            r.tick(now);
            QVERIFY(r.takeOutput().find("$ ") != std::string::npos);
        }
        QVERIFY2(std::abs(now - pr.path->seconds) < 1e-4 * pr.path->seconds,
                 qPrintable(QString("simulated %1 s, predicted %2 s").arg(now).arg(pr.path->seconds)));
    }

    void typeAhead_waitsForTheMotion() {
        SimRobot r(defaultProfile(), {});
        r.feed("ma 0 60 -30 10 0\rw\r", 0);
        QCOMPARE(r.takeOutput(), std::string("ma 0 60 -30 10 0\r\n"));
        r.tick(100);
        QCOMPARE(r.takeOutput(),
                 std::string("$ w\r\nJOINTS +000.000 +060.000 -030.000 +010.000 +000.000\r\n$ "));
    }

    void limits_refusedWithTheReferenceLine_stateUnchanged() {
        SimRobot r(defaultProfile(), {});
        QCOMPARE(
            run(r, "ma 0 135 -90 0 0", 0),
            std::string("ma 0 135 -90 0 0\r\nma: Joint limit exceeded (axis 2: 135.000 > 110.000)\r\n$ "));
        QCOMPARE(run(r, "jointto 3 5", 0),
                 std::string("jointto 3 5\r\njointto: Joint limit exceeded (axis 3: 5.000 > 0.000)\r\n$ "));
        QCOMPARE(run(r, "joint 7 1", 0), std::string("joint 7 1\r\njoint: Invalid axis '7'\r\n$ "));
        QCOMPARE(r.position(0), defaultProfile().readyDeg);
        QVERIFY(r.executed().empty());
    }

    void halt_stopsAMovingArm_atOnce() {
        SimRobot r(defaultProfile(), {});
        run(r, "ma 0 10 -10 0 0", 0);  // 80 deg at 42 deg/s: about 1.9 s
        r.tick(0.5);
        QVERIFY(r.moving());
        r.feed(std::string(1, kHaltByte), 0.5);
        QVERIFY(!r.moving());  // within the same call: no poll needed
        const std::string out = r.takeOutput();
        QVERIFY2(out.find("^Z detected - halting robot...\r\nhalted\r\n$ ") != std::string::npos,
                 out.c_str());
        const Joints j = r.position(10);
        QVERIFY(j[1] < 90 && j[1] > 10);  // stopped between start and target, and stays there
        r.tick(10);
        QCOMPARE(r.position(10), j);
        QVERIFY(r.takeOutput().empty());
    }

    void failCommand_answersTheKthMotionWithAnError() {
        SimOptions o;
        o.failCommand = 2;
        SimRobot r(defaultProfile(), o);
        run(r, "ma 0 80 -80 0 0", 0);
        r.tick(100);
        r.takeOutput();
        QCOMPARE(run(r, "ma 0 70 -70 0 0", 100),
                 std::string("ma 0 70 -70 0 0\r\nma: Servo error on axis 2 (simulated fault)\r\n$ "));
        QCOMPARE(r.executed().size(), size_t(1));
    }

    void dropAfter_hangsUpOnTheNextCommand_withoutExecutingIt() {
        SimOptions o;
        o.dropAfter = 2;
        SimRobot r(defaultProfile(), o);
        run(r, "speed 30", 0);
        run(r, "w", 0);
        QVERIFY(!r.hangupRequested());
        QVERIFY(run(r, "speed 40", 0).empty());
        QVERIFY(r.hangupRequested());
        QCOMPARE(r.speed(), 30);
        r.clearHangup();
        run(r, "speed 40", 0);  // one hang-up only
        QCOMPARE(r.speed(), 40);
    }

    void powerOff_andNotHomed_refuseMotion() {
        SimOptions o;
        o.powerOffAfter = 0;
        SimRobot r(defaultProfile(), o);
        QVERIFY(run(r, "ready", 0).find("Process 1: exception raised (code = 'Arm power is OFF')") !=
                std::string::npos);
        QVERIFY(run(r, "status", 0).find("POWER OFF") != std::string::npos);
        SimOptions u;
        u.homed = false;
        SimRobot h(defaultProfile(), u);
        QVERIFY(run(h, "ma 0 80 -80 0 0", 0).find("ma: Robot is not homed") != std::string::npos);
        run(h, "home", 0);
        h.tick(100);
        QVERIFY(h.homed());
    }

    void slowCommand_delaysThePrompt_andFaultsReArm() {
        SimOptions o;
        o.timeScale = 0.5;
        o.slowCommand = 2;
        o.slowSeconds = 3;
        SimRobot r(defaultProfile(), o);
        run(r, "ma 0 80 -80 0 0", 0);
        r.tick(100);
        QCOMPARE(r.takeOutput(), std::string("$ "));
        const Joints target{0, 70, -70, 0, 0};
        const double t = 100 + moveSeconds(defaultProfile(), {0, 80, -80, 0, 0}, target, 20) * 0.5;
        QCOMPARE(run(r, formatMa(target), 100), formatMa(target) + "\r\n");
        r.tick(t + 2.9);  // the move itself is over, but the stall is not
        QVERIFY(r.takeOutput().empty());
        r.tick(t + 3.001);
        QCOMPARE(r.takeOutput(), std::string("$ "));
        QCOMPARE(r.position(t + 3.001), target);
        QCOMPARE(r.executed().back(), formatMa(target));  // executed, only late
        QCOMPARE(r.motionCount(), 2);
        QCOMPARE(r.commandCount(), 2);
        // Faults are armed relative to the counts so far: the next motion command fails, the one after
        // that finds the power off.
        SimOptions again = r.options();
        again.failCommand = r.motionCount() + 1;
        again.powerOffAfter = r.motionCount() + 1;
        r.setOptions(again);
        QVERIFY(run(r, "ma 0 75 -75 0 0", 200).find("Servo error") != std::string::npos);
        QVERIFY(run(r, "ma 0 75 -75 0 0", 200).find("Arm power is OFF") != std::string::npos);
        QCOMPARE(r.executed().size(), size_t(2));
        again.powerOffAfter = -1;
        r.setOptions(again);
        r.setPower(true);
        run(r, "ma 0 75 -75 0 0", 200);
        QCOMPARE(r.executed().size(), size_t(3));
    }

    void garbage_doesNotChangeWhatTheHostDecodes() {
        SimOptions o;
        o.garbageRate = 0.3;
        SimRobot noisy(defaultProfile(), o), clean(defaultProfile(), {});
        LineDecoder dn, dc;
        std::vector<Event> en, ec;
        for (const char* line : {"status", "w", "ma 0 80 -80 0 0", "speed 150", "ma 0 135 0 0 0"}) {
            dn.setPending(line);
            dc.setPending(line);
            dn.feed(run(noisy, line, 0), en);
            dc.feed(run(clean, line, 0), ec);
            noisy.tick(100);
            clean.tick(100);
            dn.feed(noisy.takeOutput(), en);
            dc.feed(clean.takeOutput(), ec);
        }
        QCOMPARE(en, ec);
        QVERIFY(dn.droppedBytes() > 20);
    }

    void online_queuesMoves_finishWaits() {
        SimRobot r(defaultProfile(), {});
        run(r, "online on", 0);
        QVERIFY(endsWithPrompt(run(r, "ma 0 80 -80 0 0", 0)));
        QVERIFY(endsWithPrompt(run(r, "ma 0 70 -70 0 0", 0)));
        QCOMPARE(run(r, "finish", 0), std::string("finish\r\n"));
        r.tick(0.1);
        QVERIFY(r.takeOutput().empty());
        r.tick(100);  // first move ends, second starts
        r.tick(200);
        QCOMPARE(r.takeOutput(), std::string("$ "));
        QCOMPARE(r.position(200), (Joints{0, 70, -70, 0, 0}));
    }

    void randomInput_neverCrashes_andLimitsHold() {
        SimRobot r(defaultProfile(), {});
        std::mt19937 rng(3);
        const std::string alphabet = "ma jointo12345678 9.-+e\r\n,\x1a\x7f\x08wstupdhlfinrecoy";
        double t = 0;
        for (int chunk = 0; chunk < 2000; ++chunk) {
            std::string b;
            for (int i = 0; i < 40; ++i) b.push_back(alphabet[rng() % alphabet.size()]);
            r.feed(b, t);
            t += 0.05;
            r.tick(t);
            r.takeOutput();
            const Joints j = r.position(t);
            for (size_t i = 0; i < kAxes; ++i) {
                QVERIFY(j[i] >= r.profile().axes[i].minDeg - 1e-9 &&
                        j[i] <= r.profile().axes[i].maxDeg + 1e-9);
            }
        }
        QVERIFY(!r.executed().empty());
    }

    void echoOff_andNoiseInput_areHandled() {
        SimRobot r(defaultProfile(), {});
        QCOMPARE(run(r, "echo off", 0), std::string("echo off\r\n$ "));
        QCOMPARE(run(r, "speed", 0), std::string("speed: 20\r\n$ "));
        r.feed(
            "\xff\x01sp\x08peed 3\x7f"
            "5\r\n",
            0);  // noise, backspace, DEL, CRLF: "speed 5"
        QCOMPARE(r.speed(), 5);
        QCOMPARE(r.takeOutput(), std::string("$ "));
        QCOMPARE(run(r, "bogus", 0), std::string("unknown command: bogus\r\n$ "));
    }
};

QTEST_APPLESS_MAIN(TestSimRobot)
#include "tst_sim_robot.moc"
