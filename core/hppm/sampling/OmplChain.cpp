#include "hppm/sampling/OmplChain.h"

namespace ob = ompl::base;

namespace hppm::sampling {

Vec toVec(const ob::State* s, int v) {
    const auto* rv = s->as<ob::RealVectorStateSpace::StateType>();
    Vec w(v);
    for (int i = 0; i < v; ++i) w[i] = rv->values[i];
    return w;
}

void fromVec(const Vec& w, ob::State* s) {
    auto* rv = s->as<ob::RealVectorStateSpace::StateType>();
    for (Eigen::Index i = 0; i < w.size(); ++i) rv->values[i] = w[i];
}

ChainValidityChecker::ChainValidityChecker(const ob::SpaceInformationPtr& si,
                                           std::shared_ptr<const Validity> validity,
                                           std::shared_ptr<CheckCounts> counts)
    : ob::StateValidityChecker(si), m_validity(std::move(validity)), m_counts(std::move(counts)) {
    specs_.clearanceComputationType = ob::StateValidityCheckerSpecs::EXACT;
}

bool ChainValidityChecker::isValid(const ob::State* state) const {
    if (m_counts) ++m_counts->validity;
    return m_validity->isValid(toVec(state, m_validity->dim()));
}

double ChainValidityChecker::clearance(const ob::State* state) const {
    return m_validity->clearance(toVec(state, m_validity->dim())).clearance;
}

ExactMotionValidator::ExactMotionValidator(const ob::SpaceInformationPtr& si,
                                           std::shared_ptr<const Validity> validity,
                                           std::shared_ptr<CheckCounts> counts)
    : ob::MotionValidator(si), m_validity(std::move(validity)), m_counts(std::move(counts)) {}

bool ExactMotionValidator::checkMotion(const ob::State* s1, const ob::State* s2) const {
    if (m_counts) ++m_counts->motions;
    const int v = m_validity->dim();
    const bool ok = m_validity->motionValid(toVec(s1, v), toVec(s2, v));
    if (ok) {
        ++valid_;
    } else {
        ++invalid_;
    }
    return ok;
}

bool ExactMotionValidator::checkMotion(const ob::State* s1, const ob::State* s2,
                                       std::pair<ob::State*, double>& lastValid) const {
    const bool ok = checkMotion(s1, s2);
    if (!ok) {
        if (lastValid.first) si_->copyState(lastValid.first, s1);
        lastValid.second = 0.0;
    }
    return ok;
}

std::shared_ptr<ob::RealVectorStateSpace> chainStateSpace(const Validity& validity,
                                                          const std::vector<Vec>& waypoints) {
    const int v = validity.dim();
    const AngleBox box = validity.searchBox(waypoints);
    ob::RealVectorBounds bounds(static_cast<unsigned>(v));
    for (int i = 0; i < v; ++i) {
        bounds.setLow(static_cast<unsigned>(i), box.lo[i]);
        bounds.setHigh(static_cast<unsigned>(i), box.hi[i]);
    }
    auto space = std::make_shared<ob::RealVectorStateSpace>(static_cast<unsigned>(v));
    space->setBounds(bounds);
    return space;
}

void setChainChecks(const ob::SpaceInformationPtr& si, std::shared_ptr<const Validity> validity,
                    std::shared_ptr<CheckCounts> counts) {
    si->setStateValidityChecker(std::make_shared<ChainValidityChecker>(si, validity, counts));
    si->setMotionValidator(
        std::make_shared<ExactMotionValidator>(si, std::move(validity), std::move(counts)));
}

std::shared_ptr<ompl::geometric::SimpleSetup> chainSetup(const Scenario& s,
                                                         std::shared_ptr<CheckCounts> counts) {
    const auto validity = std::make_shared<const Validity>(Validity::forScenario(s));
    const auto wp = s.waypoints();
    auto ss = std::make_shared<ompl::geometric::SimpleSetup>(chainStateSpace(*validity, wp));
    setChainChecks(ss->getSpaceInformation(), validity, std::move(counts));
    ob::ScopedState<> a(ss->getStateSpace()), b(ss->getStateSpace());
    fromVec(wp[0], a.get());
    fromVec(wp[1], b.get());
    ss->setStartAndGoalStates(a, b);
    return ss;
}

}  // namespace hppm::sampling
