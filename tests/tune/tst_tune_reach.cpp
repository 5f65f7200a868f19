// Reach: the tuner plans Case 3 from the paper's printed rows for several seeds, a candidate that nearly
// touches an obstacle is repaired there, and a scene that no single plane connects gets via poses from its
// guide path. Every success is a plan the exact verifier accepts.

#include <QtTest>

#include "../TestUtil.h"
#include "hppm/io/ScenarioJson.h"
#include "hppm/sampling/Sampling.h"
#include "hppm/tune/AutoTune.h"
#include "hppm/tune/Guide.h"

using namespace hppm;

namespace {
Scenario fixture(const char* file) {
    const auto r = io::loadScenario(QStringLiteral(HPPM_FIXTURES "/") + QString::fromLatin1(file));
    if (!r.ok()) qFatal("%s", r.error.c_str());
    return *r.scenario;
}
}  // namespace

class TestTuneReach : public QObject {
    Q_OBJECT
private slots:
    void case3_fromThePrintedRows_data() {
        QTest::addColumn<int>("seed");
        for (int sd : {1, 2, 3}) QTest::addRow("seed %d", sd) << sd;
    }
    void case3_fromThePrintedRows() {
#ifdef HPPM_SANITIZED
        QSKIP("Case 3 tuning takes minutes under ASan; the normal build runs this");
#endif
        QFETCH(int, seed);
        const Scenario s = test::builtin("case3");
        QVERIFY(!plan(s).ok());  // the printed rows do not reach the goal
        tune::TuneOptions o;
        o.seed = static_cast<std::uint64_t>(seed);
        o.budgetSeconds = 300;  // a guard against a hang, not a target (speed is measured by hppm tune)
        const auto r = tune::autoTune(s, o);
        QVERIFY2(r.ok, r.reason.c_str());
        const PlanResult p = plan(r.scenario);
        QVERIFY2(p.ok(), p.reason.c_str());
        QVERIFY(p.verify.ok && p.verify.collisionFree);
    }

    void nearTouchingCandidate_isRepairedAtItsNearestObstacle() {
        // A user-like scene (tune-suite --family user, seed 1, entry 20) whose first connected plane gives
        // LP fits that nearly touch obstacle O1: the quick check (20 000 swept checks) cannot certify them.
        // Such a candidate is repaired like a graze, at its nearest obstacle and within the quick check,
        // instead of getting the full check at once (200 000 checks, about a second of CPU each here).
        const Scenario s = fixture("near-touch-candidates.json");
        tune::TuneOptions o;
        o.seed = 1;
        o.budgetSeconds = 300;  // a guard against a hang
        o.lpMaxRows = 3000;
        o.useGuide = false;
        const auto r = tune::autoTune(s, o);
        QVERIFY2(r.ok, r.reason.c_str());
        bool ranOut = false, repaired = false;
        for (const auto& l : r.log) {
            if (l.find("plan ") != std::string::npos && l.find("budget exhausted") != std::string::npos)
                ranOut = true;
            else if (ranOut && l.find(" P = ") != std::string::npos &&
                     l.find(": reached_goal") != std::string::npos)
                repaired = true;
        }
        QVERIFY2(ranOut, "no candidate ran out of the quick check: the fixture no longer shows the case");
        QVERIFY2(repaired, "the near-touching candidate was not repaired at its nearest obstacle");
        const PlanResult p = plan(r.scenario);
        QVERIFY2(p.ok(), p.reason.c_str());
    }

    void noSinglePlaneConnects_viaPosesFromTheGuide() {
#ifdef HPPM_SANITIZED
        QSKIP("the sanitizer build has no OMPL, so no guide path");
#endif
        if (!sampling::baselinesAvailable()) QSKIP("built without OMPL: no guide path");
        const Scenario s = fixture("no-single-plane.json");
        QVERIFY(!plan(s).ok());
        // No plane through start and goal connects them: the guide's best plane and 400 random ones.
        tune::TuneOptions o;
        o.seed = 1;
        o.budgetSeconds = 600;
        std::mt19937_64 rng(7);
        int connected = 0;
        for (int k = 0; k < 400; ++k) {
            const Vec d = test::randomPlaneDirection(s, rng);
            tune::PlaneRaster r;
            connected += tune::screenPlane(s, s.start, s.goal, d, o, r, {});
        }
        QCOMPARE(connected, 0);
        const auto r = tune::autoTune(s, o);
        QVERIFY2(r.ok, r.reason.c_str());
        QVERIFY(r.guideFound);
        QVERIFY(r.viasInserted >= 1);
        QCOMPARE(static_cast<int>(r.scenario.via.size()), r.viasInserted);
        QCOMPARE(r.scenario.segments.size(), r.scenario.via.size() + 1);
        // Each via pose is a vertex of the guide path, and the tuned file plans on its own to a verified
        // path.
        for (const Vec& w : r.scenario.via) {
            bool onGuide = false;
            for (const Vec& gv : r.guide) onGuide = onGuide || (gv - w).norm() == 0;
            QVERIFY(onGuide);
        }
        const auto back = io::parseScenario(io::toJson(r.scenario), "tuned");
        QVERIFY2(back.ok(), back.error.c_str());
        const PlanResult p = plan(*back.scenario);
        QVERIFY2(p.ok(), p.reason.c_str());
        // Without via poses the same search fails: the split is what made it.
        tune::TuneOptions one = o;
        one.insertVias = false;
        one.maxPlanes = 300;
        QVERIFY(!tune::autoTune(s, one).ok);
    }

    void guidePlane_holdsAPlanarPath() {
        // A path that lies in the plane spanned by d is held exactly: d is found again (up to sign), and the
        // path's vertices are at distance 0 from that plane.
        const Vec start = (Vec(4) << 0.3, -0.2, 1.0, 0.5).finished();
        const Vec goal = (Vec(4) << -0.4, 0.6, 0.1, -0.3).finished();
        const Vec e = (start - goal).normalized();
        Vec d = (Vec(4) << 1, 2, -1, 0.5).finished();
        d = (d - e * e.dot(d)).normalized();
        std::vector<Vec> path;
        for (int i = 0; i <= 10; ++i) {
            const double lam = i / 10.0;
            path.push_back(goal + (1 - lam) * (start - goal) + std::sin(3.14159 * lam) * 0.8 * d);
        }
        const auto dg = tune::bestPlaneDirection(start, goal, path);
        QVERIFY(dg.has_value());
        QVERIFY(std::abs(std::abs(dg->dot(d)) - 1) < 1e-9);
        for (const Vec& w : path) QVERIFY(tune::distanceFromPlane(start, goal, *dg, w) < 1e-9);
        // A vertex pushed off the plane is the one farthest from it.
        Vec n = Vec::Unit(4, 3);
        n -= e * e.dot(n) + d * d.dot(n);
        path[4] += 0.3 * n.normalized();
        QCOMPARE(tune::farthestFromPlane(start, goal, d, path), 4);
        QVERIFY(!tune::bestPlaneDirection(start, goal, {start, goal}).has_value());  // straight: none
    }
};

QTEST_APPLESS_MAIN(TestTuneReach)
#include "tst_tune_reach.moc"
