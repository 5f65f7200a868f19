#include "hppm/sampling/HppmPlanner.h"

#include <ompl/base/PlannerData.h>
#include <ompl/base/goals/GoalSampleableRegion.h>
#include <ompl/geometric/PathGeometric.h>

#include <limits>

#include "hppm/sampling/OmplChain.h"
#include "hppm/tune/AutoTune.h"

namespace ob = ompl::base;
namespace og = ompl::geometric;

namespace hppm::sampling {

HppmPlanner::HppmPlanner(const ob::SpaceInformationPtr& si, Scenario scenario, const std::string& name)
    : ob::Planner(si, name), m_scenario(std::move(scenario)) {
    m_scenario.via.clear();
    m_scenario.segments.clear();
    specs_.approximateSolutions = false;
    specs_.multithreaded = false;
    specs_.directed = true;
    declareParam<bool>("paper", this, &HppmPlanner::setPaperMode, &HppmPlanner::paperMode, "0,1");
    declareParam<bool>("tune", this, &HppmPlanner::setTuneOnFailure, &HppmPlanner::tuneOnFailure, "0,1");
    declareParam<unsigned long long>("seed", this, &HppmPlanner::setSeed, &HppmPlanner::seed);
    addPlannerProgressProperty("spheres INTEGER", [this] { return std::to_string(m_spheres.load()); });
    addPlannerProgressProperty("lambda REAL", [this] { return std::to_string(m_lambda.load()); });
    addPlannerProgressProperty("crossings INTEGER", [this] { return std::to_string(m_crossings.load()); });
    addPlannerProgressProperty("segment INTEGER", [this] { return std::to_string(m_segment.load()); });
}

void HppmPlanner::setup() {
    ob::Planner::setup();
    if (si_->getStateDimension() != static_cast<unsigned>(m_scenario.dof())) {
        OMPL_ERROR("%s: the state space has %u dimensions, the scenario's arm %d links", getName().c_str(),
                   si_->getStateDimension(), m_scenario.dof());
        setup_ = false;
    }
}

HppmPlanner::~HppmPlanner() {
    freeStates();
}

void HppmPlanner::freeStates() {
    for (ob::State* st : m_states) si_->freeState(st);
    m_states.clear();
}

void HppmPlanner::clear() {
    ob::Planner::clear();
    freeStates();
    m_last = PlanResult{};
    m_lastTuned = false;
    m_spheres = 0;
    m_crossings = 0;
    m_segment = 0;
    m_lambda = 0;
}

ob::PlannerStatus HppmPlanner::solve(const ob::PlannerTerminationCondition& ptc) {
    checkValidity();
    if (!setup_) return ob::PlannerStatus::ABORT;
    const int v = m_scenario.dof();
    const ob::State* start = pis_.nextStart();
    if (!start) return ob::PlannerStatus::INVALID_START;
    if (!dynamic_cast<ob::GoalSampleableRegion*>(pdef_->getGoal().get()))
        return ob::PlannerStatus::UNRECOGNIZED_GOAL_TYPE;
    const ob::State* goal = pis_.nextGoal(ptc);
    if (!goal) return ptc() ? ob::PlannerStatus::TIMEOUT : ob::PlannerStatus::INVALID_GOAL;

    Scenario s = m_scenario;
    s.start = toVec(start, v);
    s.goal = toVec(goal, v);
    PlanOverrides o;
    if (m_paper) hppm::setPaperMode(o);
    const StopFn stop = [&ptc] { return ptc(); };
    const ProgressFn progress = [this](const TrackProgress& p) {
        m_spheres = p.steps;
        m_lambda = p.lambda;
        m_crossings = p.crossings;
        m_segment = p.segment;
    };
    m_lastTuned = false;
    m_last = plan(s, o, stop, progress);
    if (!m_last.ok() && m_tune && !ptc()) {
        // The time left is the tuner's budget: the termination condition ends it.
        tune::TuneOptions to;
        to.seed = m_seed;
        to.budgetSeconds = std::numeric_limits<double>::max();
        const tune::TuneResult t = tune::autoTune(s, to, stop);
        if (t.ok) {
            m_last = t.plan;
            m_lastTuned = true;
        }
    }
    m_spheres = m_last.totals.steps;
    m_crossings = m_last.crossings;
    if (!m_last.ok()) {
        OMPL_INFORM("%s: %s: %s", getName().c_str(), statusName(m_last.status), m_last.reason.c_str());
        if (m_last.status == Status::Cancelled || ptc()) return ob::PlannerStatus::TIMEOUT;
        return ob::PlannerStatus::ABORT;
    }
    freeStates();
    auto path = std::make_shared<og::PathGeometric>(si_);
    for (const Vec& w : m_last.path) {
        ob::State* st = si_->allocState();
        fromVec(w, st);
        m_states.push_back(st);
        path->append(st);  // copies the state
    }
    pdef_->addSolutionPath(path, false, 0.0, getName());
    return ob::PlannerStatus::EXACT_SOLUTION;
}

void HppmPlanner::getPlannerData(ob::PlannerData& data) const {
    ob::Planner::getPlannerData(data);
    // The last path as a chain of vertices (the states are the planner's own until clear()).
    for (size_t k = 0; k < m_states.size(); ++k) {
        const ob::PlannerDataVertex vx(m_states[k]);
        if (k == 0) data.addStartVertex(vx);
        if (k + 1 == m_states.size()) data.addGoalVertex(vx);
        if (k > 0) data.addEdge(ob::PlannerDataVertex(m_states[k - 1]), vx);
    }
    data.properties["hppm status INTEGER"] = std::to_string(static_cast<int>(m_last.status));
    data.properties["hppm spheres INTEGER"] = std::to_string(m_last.totals.steps);
    data.properties["hppm tuned BOOLEAN"].assign(1, m_lastTuned ? '1' : '0');
}

}  // namespace hppm::sampling
