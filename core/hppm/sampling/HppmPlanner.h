#pragma once
// HPPM as an OMPL planner (only built with OMPL; target hppm::ompl): plans the problem of a SpaceInformation
// built by chainSetup / chainStateSpace (OmplChain.h) from an HPPM scenario by homotopy continuation, so
// ompl::tools::Benchmark can run it beside OMPL's planners on the same collision checker.
//
//     auto ss = hppm::sampling::chainSetup(scenario);
//     ompl::tools::Benchmark b(*ss, "case2");
//     b.addPlanner(std::make_shared<hppm::sampling::HppmPlanner>(ss->getSpaceInformation(), scenario));
//     b.addPlanner(std::make_shared<ompl::geometric::RRTConnect>(ss->getSpaceInformation()));
//
// solve() takes the start and goal from the problem definition (the scenario's arm, obstacles and planner
// settings, with its via poses dropped), plans, and adds the verified path (rows sphere_radius apart) as an
// exact ompl::geometric::PathGeometric. The PlannerTerminationCondition is HPPM's stop predicate: the
// tracker, the verifier and the tuner poll it. Parameters: "paper" (the paper's fixed radius), "tune" (when
// the plan fails, auto-tune in the time left), "seed" (the tuner's). Progress properties: "spheres INTEGER",
// "lambda REAL", "crossings INTEGER", "segment INTEGER". getPlannerData's properties (which the benchmark
// logs with each run): "hppm status INTEGER" (hppm::Status), "hppm spheres INTEGER", "hppm tuned BOOLEAN".

#include <ompl/base/Planner.h>

#include <atomic>
#include <string>

#include "hppm/method/Planner.h"

namespace hppm::sampling {

class HppmPlanner : public ompl::base::Planner {
public:
    /// `scenario` gives the arm, obstacles and planner settings; its dimension must match the space.
    HppmPlanner(const ompl::base::SpaceInformationPtr& si, Scenario scenario,
                const std::string& name = "HPPM");

    ~HppmPlanner() override;
    HppmPlanner(const HppmPlanner&) = delete;
    HppmPlanner& operator=(const HppmPlanner&) = delete;

    ompl::base::PlannerStatus solve(const ompl::base::PlannerTerminationCondition& ptc) override;
    void clear() override;
    void setup() override;
    /// The last path's states as a chain of vertices; properties: the last run's status, spheres, crossings.
    void getPlannerData(ompl::base::PlannerData& data) const override;

    void setPaperMode(bool on) { m_paper = on; }
    bool paperMode() const { return m_paper; }
    void setTuneOnFailure(bool on) { m_tune = on; }
    bool tuneOnFailure() const { return m_tune; }
    void setSeed(unsigned long long seed) { m_seed = seed; }
    unsigned long long seed() const { return m_seed; }

    /// The last run's plan (empty before the first).
    const PlanResult& lastPlan() const { return m_last; }
    /// True when the last run's path came from the tuner.
    bool lastTuned() const { return m_lastTuned; }

private:
    Scenario m_scenario;
    bool m_paper = false, m_tune = false;
    unsigned long long m_seed = 1;
    PlanResult m_last;
    bool m_lastTuned = false;
    std::vector<ompl::base::State*> m_states;  // the last path's states (getPlannerData's vertices)
    void freeStates();
    // Progress (read by the benchmark's progress thread while solve() runs).
    std::atomic<int> m_spheres{0}, m_crossings{0}, m_segment{0};
    std::atomic<double> m_lambda{0};
};

}  // namespace hppm::sampling
