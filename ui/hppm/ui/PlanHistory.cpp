#include "hppm/ui/PlanHistory.h"

namespace hppm::ui {

namespace {
// The same rows (and lambdas): a re-plan that gives the path on show again changes nothing a view draws.
bool samePath(const PlanResult& a, const PlanResult& b) {
    if (a.path.size() != b.path.size() || a.lambda != b.lambda || a.segment != b.segment) return false;
    for (size_t i = 0; i < a.path.size(); ++i)
        if (a.path[i].size() != b.path[i].size() || a.path[i] != b.path[i]) return false;
    return true;
}
}  // namespace

void PlanHistory::add(const PlanResult& r, quint64 requestId, int dof) {
    ++m_revision;
    m_latest = r;
    m_requestId = requestId;
    m_hasResult = true;
    // A kept path of another arm (a link added or removed since) cannot be drawn or exported.
    if (m_verified && !m_verified->path.empty() && m_verified->path.front().size() != dof) {
        m_verified.reset();
        m_verifiedRevision = 0;
    }
    // The path revisions move only when the path does (compared once, here: views compare revisions).
    if (r.ok()) {
        if (!m_verified || !samePath(*m_verified, r)) m_verifiedRevision = m_revision;
        m_verified = r;
        m_failedRevision = 0;
        m_failed.reset();
    } else {
        if (!m_failed || !samePath(*m_failed, r)) m_failedRevision = m_revision;
        m_failed = r;
    }
    emit changed(m_revision);
}

void PlanHistory::reset() {
    ++m_revision;
    m_latest = PlanResult{};
    m_requestId = 0;
    m_hasResult = false;
    m_verified.reset();
    m_failed.reset();
    m_verifiedRevision = 0;
    m_failedRevision = 0;
    emit changed(m_revision);
}

const PlanResult* PlanHistory::exported() const {
    if (m_verified) return &*m_verified;
    return m_hasResult && !m_latest.path.empty() ? &m_latest : nullptr;
}

}  // namespace hppm::ui
