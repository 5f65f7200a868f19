// HPPM as an OMPL planner: it solves a chain problem built from a scenario, returns the verified path as an
// ompl::geometric::PathGeometric that OMPL's own checks accept, honours the termination condition, and runs
// in ompl::tools::Benchmark beside RRTConnect and KPIECE1 (the logs go to HPPM_OMPL_LOG_DIR, where the
// Python test py_ompl_log reads them with the format's grammar and with OMPL's own log reader).

#include <ompl/geometric/planners/kpiece/KPIECE1.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/tools/benchmark/Benchmark.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include <QDir>
#include <QFile>
#include <QtTest>
#include <chrono>

#include "../TestUtil.h"
#include "HornChain.h"
#include "hppm/geometry/Validity.h"
#include "hppm/sampling/HppmPlanner.h"
#include "hppm/sampling/OmplChain.h"

using namespace hppm;
namespace ob = ompl::base;
namespace og = ompl::geometric;

namespace {

std::shared_ptr<sampling::HppmPlanner> hppmPlanner(const og::SimpleSetup& ss, const Scenario& s,
                                                   const std::string& name = "HPPM") {
    return std::make_shared<sampling::HppmPlanner>(ss.getSpaceInformation(), s, name);
}

double seconds(std::chrono::steady_clock::time_point t0) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// Runs the benchmark and writes its log; returns the recorded data.
// The experiment is named `name` (one word: OMPL's reader keeps only the last word of the name).
ompl::tools::Benchmark::CompleteExperiment runBenchmark(const Scenario& s, const std::string& name,
                                                        double maxTime, unsigned runs, bool withTune) {
    auto ss = sampling::chainSetup(s);
    ompl::tools::Benchmark b(*ss, name);
    b.addExperimentParameter("links", "INTEGER", std::to_string(s.dof()));
    b.addExperimentParameter("obstacles", "INTEGER", std::to_string(s.obstacles.size()));
    b.addPlanner(hppmPlanner(*ss, s));
    if (withTune) {
        auto t = hppmPlanner(*ss, s, "HPPM-tune");
        t->setTuneOnFailure(true);
        b.addPlanner(t);
    }
    b.addPlanner(std::make_shared<og::RRTConnect>(ss->getSpaceInformation()));
    b.addPlanner(std::make_shared<og::KPIECE1>(ss->getSpaceInformation()));
    ompl::tools::Benchmark::Request req(maxTime, 4096.0, runs, 0.05, false, false, false);
    b.benchmark(req);
    QDir().mkpath(QStringLiteral(HPPM_OMPL_LOG_DIR));
    const std::string path = std::string(HPPM_OMPL_LOG_DIR) + "/" + name + ".log";
    if (!b.saveResultsToFile(path.c_str())) qFatal("cannot write %s", path.c_str());
    return b.getRecordedExperimentData();
}

const ompl::tools::Benchmark::PlannerExperiment* plannerRow(
    const ompl::tools::Benchmark::CompleteExperiment& e, const std::string& name) {
    for (const auto& p : e.planners) {
        if (p.name == name) return &p;
    }
    return nullptr;
}

}  // namespace

class TestOmplPlanner : public QObject {
    Q_OBJECT
private slots:
    void initTestCase() {
        ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
        ompl::RNG::setSeed(1);
    }

    void solvesCase2_pathIsThePlansAndOmplAcceptsIt() {
        const Scenario s = test::builtin("case2");
        auto ss = sampling::chainSetup(s);
        auto p = hppmPlanner(*ss, s);
        p->setPaperMode(true);
        ss->setPlanner(p);
        QCOMPARE(ss->solve(10.0), ob::PlannerStatus::EXACT_SOLUTION);
        QVERIFY(ss->haveExactSolutionPath());
        const og::PathGeometric& path = ss->getSolutionPath();
        PlanOverrides paper;
        setPaperMode(paper);
        const PlanResult r = plan(s, paper);
        QCOMPARE(r.totals.steps, 325);
        QCOMPARE(p->lastPlan().totals.steps, 325);
        QCOMPARE(path.getStateCount(), r.path.size());
        for (size_t k = 0; k < r.path.size(); ++k)
            QVERIFY(sampling::toVec(path.getState(k), s.dof()) == r.path[k]);
        // OMPL's own check: every state valid and every motion valid (the exact swept check), in bounds.
        QVERIFY(path.check());
        // The planner data is the path as a chain; the progress properties are registered.
        ob::PlannerData pd(ss->getSpaceInformation());
        p->getPlannerData(pd);
        QCOMPARE(pd.numVertices(), static_cast<unsigned>(r.path.size()));
        QCOMPARE(pd.numEdges(), static_cast<unsigned>(r.path.size() - 1));
        QCOMPARE(pd.properties.at("hppm spheres INTEGER"), std::string("325"));
        const auto& props = p->getPlannerProgressProperties();
        for (const char* k : {"spheres INTEGER", "lambda REAL", "crossings INTEGER", "segment INTEGER"})
            QVERIFY2(props.count(k) == 1, k);
        QCOMPARE(props.at("spheres INTEGER")(), std::string("325"));
    }

    void aFailedPlanIsNoSolution() {
        const Scenario s = test::hornChain(6);
        QVERIFY(!validateScenario(s));
        auto ss = sampling::chainSetup(s);
        auto p = hppmPlanner(*ss, s);
        ss->setPlanner(p);
        const ob::PlannerStatus st = ss->solve(10.0);
        QCOMPARE(st, ob::PlannerStatus::ABORT);  // the plain method does not reach the goal of the horn
        QVERIFY(!ss->haveSolutionPath());
        QVERIFY(!p->lastPlan().ok());
    }

    void honoursTheTerminationCondition() {
        // Already true: nothing is planned.
        const Scenario s = test::builtin("case2");
        auto ss = sampling::chainSetup(s);
        ss->setPlanner(hppmPlanner(*ss, s));
        ss->setup();
        QCOMPARE(ss->solve(ob::plannerAlwaysTerminatingCondition()), ob::PlannerStatus::TIMEOUT);
        QVERIFY(!ss->haveSolutionPath());
        // The tuner on the horn runs until the condition says stop (its own budget is unlimited).
        const Scenario h = test::hornChain(8);
        auto hs = sampling::chainSetup(h);
        auto p = hppmPlanner(*hs, h);
        p->setTuneOnFailure(true);
        hs->setPlanner(p);
        hs->setup();
        const auto t0 = std::chrono::steady_clock::now();
        const ob::PlannerStatus st = hs->solve(ob::timedPlannerTerminationCondition(0.5));
        const double took = seconds(t0);
        QVERIFY2(took < 20, qPrintable(QString::number(took)));
        QVERIFY2(st == ob::PlannerStatus::TIMEOUT || st == ob::PlannerStatus::EXACT_SOLUTION,
                 st.asString().c_str());
    }

    void invalidStartIsReported() {
        Scenario s = test::builtin("case1");
        auto ss = sampling::chainSetup(s);
        ob::ScopedState<> a(ss->getStateSpace()), b(ss->getStateSpace());
        Vec bad(3);
        bad << 1.1, 0.9, 0.9;  // L3 through C2
        sampling::fromVec(bad, a.get());
        sampling::fromVec(s.goal, b.get());
        ss->setStartAndGoalStates(a, b);
        ss->setPlanner(hppmPlanner(*ss, s));
        QCOMPARE(ss->solve(1.0), ob::PlannerStatus::INVALID_START);
    }

    void benchmarkCase2BesideRrtConnectAndKpiece() {
        const Scenario s = test::builtin("case2");
        const auto e = runBenchmark(s, "case2", 5.0, 5, false);
        const auto* h = plannerRow(e, "geometric_HPPM");
        QVERIFY(h);
        QCOMPARE(h->runs.size(), size_t{5});
        for (const auto& run : h->runs) {
            QCOMPARE(run.at("solved BOOLEAN"), std::string("1"));  // deterministic: every run
            QCOMPARE(run.at("correct solution BOOLEAN"), std::string("1"));
            QVERIFY(std::stod(run.at("time REAL")) > 0);
            QVERIFY(std::stod(run.at("time REAL")) < 5.0);
        }
        QVERIFY(plannerRow(e, "geometric_RRTConnect"));
        QVERIFY(plannerRow(e, "geometric_KPIECE1"));
        QFile f(QStringLiteral(HPPM_OMPL_LOG_DIR "/case2.log"));
        QVERIFY(f.open(QIODevice::ReadOnly));
        QVERIFY(f.readLine().startsWith("OMPL version"));
    }

    void benchmarkHornChainBesideRrtConnectAndKpiece() {
        const Scenario s = test::hornChain(6);
        const auto e = runBenchmark(s, "horn6", 4.0, 3, true);
        for (const char* name :
             {"geometric_HPPM", "geometric_HPPM-tune", "geometric_RRTConnect", "geometric_KPIECE1"}) {
            const auto* p = plannerRow(e, name);
            QVERIFY2(p && p->runs.size() == 3, name);
            for (const auto& run : p->runs) QVERIFY(run.count("time REAL") && run.count("solved BOOLEAN"));
        }
        for (const auto& run : plannerRow(e, "geometric_HPPM")->runs)
            QCOMPARE(run.at("solved BOOLEAN"), std::string("0"));
    }
};

QTEST_GUILESS_MAIN(TestOmplPlanner)
#include "tst_ompl_planner.moc"
