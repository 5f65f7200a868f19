// The tuner's pipeline stages (core/hppm/tune/Pipeline.h): the repulsion LP solved through its dual has the
// primal's optimum; the lane pool runs every candidate once on threads made once; the candidates tracked on
// two lanes give what one lane gives, and a cancel stops a candidate on its lane; random planes tried ahead
// of their turn do not change the result; a warm start re-tunes a broken plan; the stage table counts what
// the run did.

#include <QtTest>
#include <atomic>
#include <chrono>
#include <cmath>
#include <mutex>
#include <set>
#include <stdexcept>
#include <thread>

#include "../TestUtil.h"
#include "hppm/geometry/Validity.h"
#include "hppm/tune/AutoTune.h"
#include "hppm/tune/Pipeline.h"

using namespace hppm;
using namespace hppm::tune;
namespace td = hppm::tune::detail;

namespace {

using test::scrambled;

// The primal objective of (c, P) computed from the rows themselves: the slacks it needs and the L1 term.
double primalObjective(const td::LpRows& rows, const std::vector<bool>& locked, double c,
                       const std::vector<double>& P) {
    double obj = 0;
    for (int i = 0; i < rows.size(); ++i) {
        const auto iu = static_cast<size_t>(i);
        double g = rows.cs[iu] * c;
        for (int j = 0; j < rows.m; ++j) {
            if (!locked[static_cast<size_t>(j)])
                g += rows.psi[iu * static_cast<size_t>(rows.m) + static_cast<size_t>(j)] *
                     P[static_cast<size_t>(j)];
        }
        obj += rows.weight[iu] * std::max(0.0, rows.lo[iu] - g);
    }
    for (int j = 0; j < rows.m; ++j) {
        if (!locked[static_cast<size_t>(j)]) obj += 1e-3 * std::abs(P[static_cast<size_t>(j)]);
    }
    return obj;
}

// The sample rows of the first connected plane of case 1 (scrambled), for point count n, with its vote.
struct PlaneRows {
    td::LpRows rows;
    std::vector<int> vote;
    std::vector<bool> locked;
};

PlaneRows case1Rows(int n, std::vector<bool> locked) {
    const Scenario s = scrambled("case1");
    TuneOptions o;
    o.lockRepulsion = locked;
    const StopFn none;
    const TuneProgressFn quiet;
    td::Run run(o, none, quiet, static_cast<int>(s.obstacles.size()));
    td::RandomPlanes randoms(s, 3);
    for (int k = 0; k < 200; ++k) {
        const Vec& d = randoms.direction(k);
        PlaneRaster r;
        if (!screenPlane(s, s.start, s.goal, d, o, r, {})) continue;
        if (!td::completeForFit(s, s.start, s.goal, d, o, r, {})) continue;
        td::Fit f;
        if (!td::channelAndTarget(r, td::planeWalls(r, 0), f)) continue;
        td::sides(r, static_cast<int>(s.obstacles.size()), f);
        PlaneRows out{td::sampleRows(s, r, d, f, n, 1.0, run), f.vote, run.locked};
        return out;
    }
    qFatal("no connected plane of case 1 in 200 random ones");
}

}  // namespace

class TestTunePipeline : public QObject {
    Q_OBJECT
private slots:
    void dualLp_hasThePrimalsOptimum_data() {
        QTest::addColumn<int>("n");
        QTest::addColumn<bool>("lockFirst");
        for (int n : {2, 4}) {
            QTest::addRow("n = %d", n) << n << false;
            QTest::addRow("n = %d, first P locked", n) << n << true;
        }
    }
    void dualLp_hasThePrimalsOptimum() {
        QFETCH(int, n);
        QFETCH(bool, lockFirst);
        const Scenario s = test::builtin("case1");
        std::vector<bool> locked(s.obstacles.size(), false);
        locked[0] = lockFirst;
        const PlaneRows pr = case1Rows(n, locked);
        QVERIFY(pr.rows.size() > 100);
        auto solver = makeClpSolver();
        const td::RepulsionFit primal =
            td::solveRepulsion(pr.rows, pr.vote, pr.locked, *solver, 0, td::LpForm::Primal);
        const td::RepulsionFit dual =
            td::solveRepulsion(pr.rows, pr.vote, pr.locked, *solver, 0, td::LpForm::Dual);
        QVERIFY2(primal.ok, primal.message.c_str());
        QVERIFY2(dual.ok, dual.message.c_str());
        // Strong duality: the same optimum; and the (c, P) read from the dual's row duals attain it in the
        // primal (computed here from the rows, not by either solver).
        const double scale = std::max(1.0, std::abs(primal.objective));
        QVERIFY2(std::abs(primal.objective - dual.objective) < 1e-6 * scale,
                 qPrintable(QStringLiteral("%1 vs %2").arg(primal.objective).arg(dual.objective)));
        const double attained = primalObjective(pr.rows, pr.locked, dual.c, dual.P);
        QVERIFY2(std::abs(attained - primal.objective) < 1e-5 * scale,
                 qPrintable(QStringLiteral("%1 vs %2").arg(attained).arg(primal.objective)));
        QVERIFY(dual.c >= 1e-6);
        for (size_t j = 0; j < dual.P.size(); ++j) {
            if (pr.locked[j]) QCOMPARE(dual.P[j], 0.0);
            if (pr.vote[j] > 0) QVERIFY(dual.P[j] >= 0);
            if (pr.vote[j] < 0) QVERIFY(dual.P[j] <= 0);
        }
    }

    void lanePool_runsEveryJobOnce_onItsOwnThreads() {
        std::atomic<int> running{0}, most{0};
        std::mutex m;
        std::set<std::thread::id> ids;
        std::vector<std::future<int>> done;
        {
            td::LanePool pool(2);
            QCOMPARE(pool.threads(), 2);
            for (int i = 0; i < 64; ++i) {
                done.push_back(pool.submit([&, i] {
                    const int now = ++running;
                    int seen = most.load();
                    while (now > seen && !most.compare_exchange_weak(seen, now)) {
                    }
                    {
                        const std::lock_guard<std::mutex> lock(m);
                        ids.insert(std::this_thread::get_id());
                    }
                    std::this_thread::yield();
                    --running;
                    return i * i;
                }));
            }
            auto thrown = pool.submit([]() -> int { throw std::runtime_error("lane job failed"); });
            bool caught = false;
            try {
                thrown.get();
            } catch (const std::runtime_error& e) {
                caught = QString::fromLatin1(e.what()) == QStringLiteral("lane job failed");
            }
            QVERIFY2(caught, "a job's exception must come back through its future");
        }  // the pool's end runs what is still queued
        for (int i = 0; i < 64; ++i) QCOMPARE(done[static_cast<size_t>(i)].get(), i * i);
        QVERIFY2(most.load() <= 2, qPrintable(QStringLiteral("%1 jobs at once on 2 lanes").arg(most.load())));
        QVERIFY2(ids.size() <= 2, qPrintable(QStringLiteral("%1 threads for 2 lanes").arg(ids.size())));
        QVERIFY(ids.count(std::this_thread::get_id()) == 0);
        // Jobs still queued when the pool ends are run, not dropped: the first blocks its only lane until
        // the pool is being destroyed.
        std::vector<std::future<int>> queued;
        std::atomic<bool> release{false};
        std::thread releaser;
        {
            td::LanePool one(1);
            queued.push_back(one.submit([&] {
                while (!release) std::this_thread::yield();
                return 0;
            }));
            for (int i = 1; i < 8; ++i) queued.push_back(one.submit([i] { return i; }));
            releaser = std::thread([&] {
                std::this_thread::sleep_for(std::chrono::milliseconds(50));
                release = true;
            });
        }
        releaser.join();
        for (int i = 0; i < 8; ++i) {
            bool ran = false;
            try {
                ran = queued[static_cast<size_t>(i)].get() == i;
            } catch (const std::future_error&) {
            }
            QVERIFY2(ran, qPrintable(QStringLiteral("queued job %1 was dropped").arg(i)));
        }
    }

    void cancel_stopsTheCandidateOnItsLane() {
        // The cancel comes as the first candidate is about to start: its plan on the pool's lane must see it
        // (the candidate ends "cancelled", not tracked and verified to its end), and so must the run.
        for (int threads : {1, 2}) {
            std::atomic<bool> cancel{false};
            TuneOptions o;
            o.seed = 11;
            o.budgetSeconds = 600;
            o.useGuide = false;
            o.threads = threads;
            const TuneResult r = autoTune(
                scrambled("case1"), o, [&] { return cancel.load(); },
                [&](const TuneProgress& p) {
                    if (p.stage == "tracking a candidate") cancel = true;
                });
            QVERIFY(!r.ok);
            QVERIFY2(QString::fromStdString(r.reason).startsWith("cancelled"), r.reason.c_str());
            int cancelled = 0;
            for (const auto& l : r.log)
                cancelled +=
                    l.find(", plan ") != std::string::npos && l.find(": cancelled (") != std::string::npos;
            QVERIFY2(cancelled >= 1, "no candidate's plan was cancelled on its lane");
        }
    }

    void twoLanes_giveWhatOneLaneGives() {
        // Case 1 (scrambled), seeds whose first connected planes need several candidates.
        for (std::uint64_t seed : {11u, 4u}) {
            TuneOptions o;
            o.seed = seed;
            o.budgetSeconds = 600;  // the budget only guards against a hang
            o.useGuide = false;     // no guide thread: the search alone
            o.threads = 1;
            const TuneResult one = autoTune(scrambled("case1"), o);
            o.threads = 2;
            const TuneResult two = autoTune(scrambled("case1"), o);
            QVERIFY2(one.ok && two.ok, (one.reason + " / " + two.reason).c_str());
            QVERIFY((*one.scenario.planner.aux - *two.scenario.planner.aux).norm() == 0);
            for (size_t j = 0; j < one.scenario.obstacles.size(); ++j)
                QCOMPARE(one.scenario.obstacles[j].repulsion, two.scenario.obstacles[j].repulsion);
            QCOMPARE(one.scenario.planner.pointsPerLink, two.scenario.planner.pointsPerLink);
            QCOMPARE(one.plan.totals.steps, two.plan.totals.steps);
        }
    }

    void randomPlanesTriedAhead_doNotChangeTheOrder() {
        const Scenario s = scrambled("case1");
        TuneOptions o;
        o.budgetSeconds = 600;
        const StopFn none;
        const TuneProgressFn quiet;
        td::Run a(o, none, quiet, static_cast<int>(s.obstacles.size()));
        td::Run b(o, none, quiet, static_cast<int>(s.obstacles.size()));
        td::RandomPlanes fresh(s, 7), ahead(s, 7);
        // Plane 0 in order, then planes 1..3 tried ahead of their turn: the sequence tryNext gives must be
        // the fresh one's, plane by plane (the ahead outcomes are kept, not re-drawn or skipped).
        for (int k = 0; k < 3; ++k) ahead.tryAhead(s, b);
        for (int k = 0; k < 5; ++k) {
            QVERIFY((fresh.direction(k) - ahead.direction(k)).norm() == 0);
            const td::Hit x = fresh.tryNext(s, a);
            const td::Hit y = ahead.tryNext(s, b);
            QCOMPARE(x.has_value(), y.has_value());
            if (x) QCOMPARE(x->second.totals.steps, y->second.totals.steps);
        }
        QCOMPARE(fresh.next, ahead.next);
    }

    void warmStart_reTunesAnEditThatBrokeThePlan() {
        // Case 2 plans with its settings; moving obstacle 0 onto the path breaks that plan. A warm start from
        // the settings that planned it must give a verified plan of the edited scene, and say it used them.
        const Scenario good = test::builtin("case2");
        QVERIFY(plan(good).ok());
        Scenario edited = good;
        bool broke = false;
        for (int k = 0; k < 16 && !broke; ++k) {
            edited = good;
            const double a = k * 3.14159265358979 / 8;
            edited.obstacles[0].center += 0.02 * (1 + k / 8) * Vec2(std::cos(a), std::sin(a));
            broke = !validateScenario(edited) && !plan(edited).ok();
        }
        QVERIFY2(broke, "no small move of obstacle 0 breaks case 2's plan");
        TuneOptions o;
        o.budgetSeconds = 600;
        TuneHint h;
        h.aux = *good.planner.aux;
        for (const auto& ob : good.obstacles) h.repulsion.push_back(ob.repulsion);
        h.pointsPerLink = good.planner.pointsPerLink;
        o.hint = h;
        const TuneResult r = autoTune(edited, o);
        QVERIFY2(r.ok, r.reason.c_str());
        QVERIFY(plan(r.scenario).ok());
        bool usedWarm = false;
        for (const auto& l : r.log) usedWarm = usedWarm || l.rfind("warm start", 0) == 0;
        QVERIFY2(usedWarm, "the warm start was not tried");
        QCOMPARE(r.counts.planesTried, r.stages.planes);
    }

    void stages_countWhatTheRunDid() {
        TuneOptions o;
        o.seed = 11;
        o.budgetSeconds = 600;
        const TuneResult r = autoTune(scrambled("case1"), o);
        QVERIFY2(r.ok, r.reason.c_str());
        const TuneStages& st = r.stages;
        QCOMPARE(st.planes, r.counts.planesTried);
        QCOMPARE(st.connected, r.counts.planesConnected);
        QCOMPARE(st.candidates, r.counts.candidatesTracked);
        QVERIFY(st.lps >= 1 && st.lpRows > 0);
        QVERIFY(st.candidates >= 1);
        double sum = 0;
        for (const auto& row : st.rows()) {
            QVERIFY(row.seconds >= 0);
            if (row.searchThread) sum += row.seconds;
        }
        // The calling thread's stages are disjoint parts of the run (the candidates' tracking and
        // verification run on lanes beside it, the guide on its own thread).
        QVERIFY2(sum <= st.total * 1.0001 + 1e-6,
                 qPrintable(QStringLiteral("%1 > %2").arg(sum).arg(st.total)));
        QVERIFY(st.table().find("LP solver") != std::string::npos);
    }
};

QTEST_GUILESS_MAIN(TestTunePipeline)
#include "tst_tune_pipeline.moc"
