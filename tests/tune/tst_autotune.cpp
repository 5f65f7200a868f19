// The auto-tuner: aux rows with the chosen null space, an exact plane raster, deterministic, cancellable,
// and it recovers working settings from scrambled ones.

#include <QtTest>
#include <random>

#include "../TestUtil.h"
#include "hppm/geometry/Validity.h"
#include "hppm/tune/AutoTune.h"

using namespace hppm;

using test::scrambled;

class TestAutoTune : public QObject {
    Q_OBJECT
private slots:
    void auxForDirection_hasExactlyThatNullSpace() {
        std::mt19937 rng(3);
        std::normal_distribution<double> g;
        for (int v : {2, 3, 8, 20}) {
            Vec d(v);
            for (int i = 0; i < v; ++i) d[i] = g(rng);
            d.normalize();
            const Mat A = tune::auxForDirection(d, 0.7);
            QVERIFY((A.topRows(v - 1) * d).norm() < 1e-12);
            QVERIFY(std::abs(A.row(v - 1).dot(d) - 0.7) < 1e-12);
            // Well conditioned: the first v - 1 rows are orthonormal.
            const Mat G = A.topRows(v - 1) * A.topRows(v - 1).transpose();
            QVERIFY((G - Mat::Identity(v - 1, v - 1)).norm() < 1e-12);
        }
    }

    void planeRaster_agreesWithTheExactClearance() {
        const Scenario s = test::builtin("case2");
        tune::TuneOptions o;
        o.gridS = 41;
        o.gridLambda = 31;
        Vec d = Vec::Ones(s.dof());
        const Vec e = (s.start - s.goal).normalized();
        d = (d - e * e.dot(d)).normalized();
        const auto r = tune::rasterizePlane(s, s.start, s.goal, d, o, {});
        int blocked = 0;
        for (int k = 0; k < r.nl; ++k) {
            for (int i = 0; i < r.ns; ++i) {
                const Vec w = s.goal + (1.0 - r.lambda(k)) * (s.start - s.goal) + r.s(i) * d;
                const ClearanceAt c = configurationClearance(s.arm, s.obstacles, w, s.planner.safetyMargin);
                const bool b = r.blocked[static_cast<size_t>(k * r.ns + i)];
                blocked += b;
                QCOMPARE(b, c.clearance <= 0);
                if (b) QCOMPARE(r.owner[static_cast<size_t>(k * r.ns + i)] >= 0, true);
            }
        }
        QVERIFY(blocked > 0 && blocked < r.ns * r.nl);
        QVERIFY(!r.blocked[static_cast<size_t>(r.startCell)]);
        QVERIFY(!r.blocked[static_cast<size_t>(r.goalCell)]);
        // The flood fill reaches only free cells, and every free neighbour of a reached cell.
        const auto reach = tune::floodFill(r);
        for (size_t c = 0; c < reach.size(); ++c) {
            if (!reach[c]) continue;
            QVERIFY(!r.blocked[c]);
            const int i = static_cast<int>(c) % r.ns, k = static_cast<int>(c) / r.ns;
            if (i + 1 < r.ns && !r.blocked[c + 1]) QVERIFY(reach[c + 1]);
            if (k + 1 < r.nl && !r.blocked[c + static_cast<size_t>(r.ns)])
                QVERIFY(reach[c + static_cast<size_t>(r.ns)]);
        }
    }

    void tunerAndCSpace_shareOneRaster() {
        // The tuner's plane raster is CSpace's mask of the same plane (one raster, one collision rule), and
        // the lazy two-ended screening evaluates each cell it reaches exactly as the full raster does.
        for (const char* name : {"case2", "case3"}) {
            const Scenario s = test::builtin(name);
            tune::TuneOptions o;
            o.gridS = 121;
            o.gridLambda = 91;
            std::mt19937 rng(5);
            for (int k = 0; k < 3; ++k) {
                const Vec d = test::randomPlaneDirection(s, rng);
                const tune::PlaneRaster full = tune::rasterizePlane(s, s.start, s.goal, d, o, {});
                CSpaceGrid grid;
                const CSpaceSampler sampler = CSpaceSampler::forScenario(s);
                const GridSpec spec = tune::planeSpec(full);
                QCOMPARE(
                    computeGrid(sampler, tune::planeSlice(s.start, s.goal, d), spec, kLayerMask, grid, 1),
                    spec.ny);
                int blocked = 0, known = 0;
                for (int c = 0; c < full.ns * full.nl; ++c) {
                    const auto cu = static_cast<size_t>(c);
                    QCOMPARE(full.blocked[cu] != 0, grid.mask[grid.index(c % full.ns, c / full.ns)] != 0);
                    blocked += full.blocked[cu];
                }
                tune::PlaneRaster lazy;
                tune::screenPlane(s, s.start, s.goal, d, o, lazy, {});
                QCOMPARE(lazy.blocked.size(), full.blocked.size());
                for (size_t c = 0; c < lazy.known.size(); ++c) {
                    if (!lazy.known[c]) continue;
                    ++known;
                    QCOMPARE(lazy.blocked[c], full.blocked[c]);
                    QCOMPARE(lazy.owner[c], full.owner[c]);
                }
                QVERIFY(blocked > 0 && known > 0);
            }
        }
    }

    void recoversCase1_fromScrambledSettings_deterministically() {
        const Scenario s = scrambled("case1");
        QVERIFY(!plan(s).ok());  // the scrambled settings do not work
        tune::TuneOptions o;
        o.seed = 11;
        o.budgetSeconds = 600;  // deterministic per seed: the budget only guards against a hang
        const auto a = tune::autoTune(s, o);
        QVERIFY2(a.ok, a.reason.c_str());
        QVERIFY(a.plan.ok());
        // The tuned scenario plans on its own to a verified path.
        const PlanResult p = plan(a.scenario);
        QVERIFY2(p.ok(), p.reason.c_str());
        const auto b = tune::autoTune(s, o);
        QVERIFY(b.ok);
        QVERIFY((*a.scenario.planner.aux - *b.scenario.planner.aux).norm() == 0);
        for (size_t j = 0; j < s.obstacles.size(); ++j) {
            QCOMPARE(a.scenario.obstacles[j].repulsion, b.scenario.obstacles[j].repulsion);
        }
    }

    void recoversCase2_fromScrambledSettings() {
#ifdef HPPM_SANITIZED
        QSKIP("several planes of case 2 take minutes under ASan; the normal build runs this");
#endif
        tune::TuneOptions o;
        o.seed = 5;
        o.budgetSeconds = 600;  // deterministic per seed: the budget only guards against a hang
        const auto a = tune::autoTune(scrambled("case2"), o);
        QVERIFY2(a.ok, a.reason.c_str());
        QVERIFY(plan(a.scenario).ok());
    }

    void reportPlanes_describesEachScreenedPlane() {
        const Scenario s = scrambled("case1");
        tune::TuneOptions o;
        o.seed = 11;
        o.budgetSeconds = 600;
        o.reportPlanes = true;
        std::vector<tune::TuneProgress> reports;
        const auto res = tune::autoTune(s, o, {}, [&](const tune::TuneProgress& p) { reports.push_back(p); });
        QVERIFY2(res.ok, res.reason.c_str());
        const Vec e = (s.start - s.goal).normalized();
        bool sawTarget = false;
        for (const auto& p : reports) {
            if (p.plane < 0) continue;
            QVERIFY(p.raster);
            const tune::PlaneRaster& r = *p.raster;
            QCOMPARE(r.blocked.size(), static_cast<size_t>(r.ns) * static_cast<size_t>(r.nl));
            QCOMPARE(static_cast<int>(p.direction.size()), s.dof());
            QVERIFY(std::abs(p.direction.norm() - 1) < 1e-12);
            QVERIFY(std::abs(p.direction.dot(e)) < 1e-12);  // orthogonal to start - goal
            if (p.channel) {
                QVERIFY(p.connected);
                QCOMPARE(p.channel->size(), r.blocked.size());
                QVERIFY((*p.channel)[static_cast<size_t>(r.startCell)]);
                QVERIFY((*p.channel)[static_cast<size_t>(r.goalCell)]);
                for (size_t c = 0; c < r.blocked.size(); ++c) QVERIFY(!((*p.channel)[c] && r.blocked[c]));
            }
            if (!p.targetPath.empty()) {
                sawTarget = true;
                QVERIFY(p.channel);
                // From below the start (s = 0) through the channel to above the goal (s = 0).
                QVERIFY(std::abs(p.targetPath.front().first) < 1e-9);
                QVERIFY(std::abs(p.targetPath.back().first) < 1e-9);
                QVERIFY(p.targetPath.front().second < 0 && p.targetPath.back().second > 1);
            }
        }
        QVERIFY(sawTarget);
        QCOMPARE(reports.back().stage, std::string("done"));
        QVERIFY(reports.back().connected);
        // The chosen plane is the tuned scenario's: its aux rows have that direction as null space.
        const Mat& A = *res.scenario.planner.aux;
        QVERIFY((A.topRows(s.dof() - 1) * reports.back().direction).norm() < 1e-12);
    }

    void tunesViaScenarios_segmentBySegment_deterministically() {
        // crs-two-goals from scrambled settings: each segment gets its own aux rows, P and points (format
        // version 2), the joined plan verifies, and the tuned file round-trips and plans on its own.
        Scenario s = scrambled("crs-two-goals");
        s.planner.lambdaMin = 0.0;  // with the band below lambda = 0 these settings plan as they are
        QVERIFY(!plan(s).ok());
        tune::TuneOptions o;
        o.seed = 1;
        o.budgetSeconds = 600;  // deterministic per seed: the budget only guards against a hang
        const auto a = tune::autoTune(s, o);
        QVERIFY2(a.ok, a.reason.c_str());
        QCOMPARE(a.scenario.segments.size(), size_t(2));
        for (const auto& g : a.scenario.segments) {
            QVERIFY(g.aux.has_value());
            QCOMPARE(g.repulsion.size(), s.obstacles.size());
            QCOMPARE(g.pointsPerLink.size(), size_t(s.dof()));
        }
        QVERIFY(a.plan.ok());
        QCOMPARE(a.plan.segments.size(), size_t(2));
        const auto back = io::parseScenario(io::toJson(a.scenario), "tuned");
        QVERIFY2(back.ok(), back.error.c_str());
        QVERIFY(io::identical(*back.scenario, a.scenario));
        const PlanResult p = plan(*back.scenario);
        QVERIFY2(p.ok(), p.reason.c_str());
        const auto b = tune::autoTune(s, o);
        QVERIFY(b.ok);
        QVERIFY(io::identical(a.scenario, b.scenario));
    }

    void viaTuning_isCancellable_andNeverCrashesOnBadInput() {
        int calls = 0;
        tune::TuneOptions o;
        o.budgetSeconds = 600;
        Scenario s = scrambled("crs-two-goals");
        // The paper's fixed radius: with the (default) adaptive one the tuner finishes this scene within 20
        // polls of the stop predicate, so nothing would be left to cancel.
        s.planner.adaptiveRadius = false;
        const auto r = tune::autoTune(s, o, [&] { return ++calls > 20; });
        QVERIFY(!r.ok);
        QVERIFY2(QString::fromStdString(r.reason).contains("cancelled"), r.reason.c_str());
        s.segments.resize(3);  // wrong count: a named failure, not a crash
        const auto bad = tune::autoTune(s, o);
        QVERIFY(!bad.ok);
        QVERIFY2(QString::fromStdString(bad.reason).contains("segments: must have 2 entries"),
                 bad.reason.c_str());
    }

    void splitPose_isFreeAndSplitTuningStaysCancellable() {
        // case 3 has no free straight line; a pose half way along some plane's free channel is collision-free
        // by the exact check, deterministic, and a valid via pose.
        const Scenario s = test::builtin("case3");
        tune::TuneOptions o;
        o.seed = 4;
        const auto w = tune::splitPose(s, s.start, s.goal, o);
        QVERIFY(w.has_value());
        QVERIFY(configurationClearance(s.arm, s.obstacles, *w, s.planner.safetyMargin).clearance > 0);
        Scenario two = s;
        two.via = {*w};
        QVERIFY(!validateScenario(two));
        const auto again = tune::splitPose(s, s.start, s.goal, o);
        QVERIFY(again && (*again - *w).norm() == 0);
        int calls = 0;
        o.budgetSeconds = 600;
        const auto r = tune::autoTuneSplit(s, o, [&] { return ++calls > 50; });
        QVERIFY(!r.ok);
        QVERIFY2(QString::fromStdString(r.reason).contains("cancelled"), r.reason.c_str());
    }

    void guideRace_aVerifyingRandomPlaneDoesNotWaitForTheGuide() {
#ifdef HPPM_SANITIZED
        QSKIP("no OMPL guide paths in the sanitizer build");
#endif
        // Case 3, seed 4: random plane 6 verifies (tried beside the guide) while OMPL's guide, which needs
        // far longer, is still at work. The guide's polls, not the clock, decide that plane 6 comes before
        // the guide's planes: the run ends without waiting out the guide's 30 s, the same way every time and
        // with either lane count.
        tune::TuneOptions o;
        o.seed = 4;
        o.budgetSeconds = 600;
        o.guideSeconds = 30;
        const Scenario s = test::builtin("case3");
        const auto a = tune::autoTune(s, o);
        QVERIFY2(a.ok, a.reason.c_str());
        QVERIFY(!a.guideFound);
        bool raced = false;
        for (const auto& l : a.log)
            raced = raced || l.find("comes before the guide's planes") != std::string::npos;
        QVERIFY2(raced, "the run waited for the guide");
        o.threads = 1;
        const auto b = tune::autoTune(s, o);
        QVERIFY2(b.ok, b.reason.c_str());
        QVERIFY(io::identical(a.scenario, b.scenario));
    }

    void isCancellable() {
        int calls = 0;
        tune::TuneOptions o;
        o.budgetSeconds = 600;
        const auto r = tune::autoTune(test::builtin("case3"), o, [&] { return ++calls > 50; });
        QVERIFY(!r.ok);
        QVERIFY(QString::fromStdString(r.reason).startsWith("cancelled"));
    }
};

QTEST_APPLESS_MAIN(TestAutoTune)
#include "tst_autotune.moc"
