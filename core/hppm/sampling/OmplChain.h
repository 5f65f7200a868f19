#pragma once
// An HPPM scenario's planar chain as an OMPL problem (only built with OMPL): a RealVectorStateSpace over the
// absolute link angles bounded by the validity seam's search box, the seam (hppm/geometry/Validity.h) as the
// StateValidityChecker, with its certified clearance, and the seam's exact motion check as the
// MotionValidator. The OMPL baselines
// (SamplingOmpl.cpp) and the HPPM planner for OMPL (HppmPlanner.h) plan on the same SpaceInformation, so a
// benchmark compares the planners on one collision checker.

#include <ompl/base/MotionValidator.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/base/StateValidityChecker.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/geometric/SimpleSetup.h>

#include <atomic>
#include <memory>

#include "hppm/geometry/Validity.h"
#include "hppm/model/Scenario.h"

namespace hppm::sampling {

/// The angles of an OMPL state of a chain space (dim v).
Vec toVec(const ompl::base::State* s, int v);
/// Writes w into a state of a chain space.
void fromVec(const Vec& w, ompl::base::State* s);

/// Counters of the checks a run makes (atomic: PRM checks from a roadmap thread too).
struct CheckCounts {
    std::atomic<long long> validity{0}, motions{0};
};

/// The seam as OMPL's validity checker; clearance() is its certified clearance (a lower bound of what binds),
/// which OMPL's benchmark records as "solution clearance".
class ChainValidityChecker : public ompl::base::StateValidityChecker {
public:
    ChainValidityChecker(const ompl::base::SpaceInformationPtr& si, std::shared_ptr<const Validity> validity,
                         std::shared_ptr<CheckCounts> counts = {});
    bool isValid(const ompl::base::State* state) const override;
    double clearance(const ompl::base::State* state) const override;
    const Validity& validity() const { return *m_validity; }

private:
    std::shared_ptr<const Validity> m_validity;
    std::shared_ptr<CheckCounts> m_counts;
};

/// Every motion is the joint-space-linear interpolation, certified by the seam's exact motion check.
class ExactMotionValidator : public ompl::base::MotionValidator {
public:
    ExactMotionValidator(const ompl::base::SpaceInformationPtr& si, std::shared_ptr<const Validity> validity,
                         std::shared_ptr<CheckCounts> counts = {});
    bool checkMotion(const ompl::base::State* s1, const ompl::base::State* s2) const override;
    /// The verifier's bisection does not find the earliest collision, so the last valid state reported is
    /// the motion's (valid) start: conservative and exact.
    bool checkMotion(const ompl::base::State* s1, const ompl::base::State* s2,
                     std::pair<ompl::base::State*, double>& lastValid) const override;

private:
    std::shared_ptr<const Validity> m_validity;
    std::shared_ptr<CheckCounts> m_counts;
};

/// The chain's state space: one real per link angle, bounded by the seam's search box for `waypoints`.
std::shared_ptr<ompl::base::RealVectorStateSpace> chainStateSpace(const Validity& validity,
                                                                  const std::vector<Vec>& waypoints);

/// Installs the seam as the validity checker and motion validator of `si` (of chainStateSpace).
void setChainChecks(const ompl::base::SpaceInformationPtr& si, std::shared_ptr<const Validity> validity,
                    std::shared_ptr<CheckCounts> counts = {});

/// A SimpleSetup for the scenario's first segment (start -> first via, or goal): chainStateSpace, the
/// chain's checks, start and goal states. What ompl::tools::Benchmark takes; add planners to it.
std::shared_ptr<ompl::geometric::SimpleSetup> chainSetup(const Scenario& s,
                                                         std::shared_ptr<CheckCounts> counts = {});

}  // namespace hppm::sampling
