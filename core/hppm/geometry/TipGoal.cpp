#include "hppm/geometry/TipGoal.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <sstream>

#include "hppm/model/Ik.h"

namespace hppm {

namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kTwoPi = 2 * kPi;
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kInside = 1e-7;  // radians kept from a joint bound (the ranges are open)
constexpr int kNewtonIterations = 80;
constexpr int kWalkIterations = 400;
constexpr double kWalkStep =
    0.03;  // radians per walk step in any joint (the resolution of the validity scan)
constexpr int kLowDiscrepancySeeds = 30;

double wrapPi(double a) {
    return a - kTwoPi * std::round(a / kTwoPi);
}

// The chain from the base to the target link in relative angles r (r_0 of the root link from +x), its box
// (the joint limits, kInside inside; +-inf when free), and how the other links follow (rigidly, keeping
// their relative angles). The metric is the 2-norm of the full pose's change: chain link i weighs 1 + the
// number of links that turn with it.
class Chain {
public:
    Chain(const Arm& arm, int link, const TipTarget& t, const Vec& previous, bool withLimits)
        : m_arm(arm), m_target(t.tip), m_heading(t.heading), m_prev(previous) {
        const std::vector<int>& up = arm.ancestors(link);
        m_links.assign(up.rbegin(), up.rend());
        m_links.push_back(link);
        const int n = size();
        m_len.resize(n);
        m_lo.assign(static_cast<size_t>(n), -kInf);
        m_hi.assign(static_cast<size_t>(n), kInf);
        m_qPrev.resize(n);
        m_weight.assign(static_cast<size_t>(n), 1.0);
        for (int i = 0; i < n; ++i) {
            const Link& l = arm.link(m_links[static_cast<size_t>(i)]);
            m_len[i] = l.length;
            m_qPrev[i] = previous[m_links[static_cast<size_t>(i)]];
            if (withLimits && l.limits) {
                m_lo[static_cast<size_t>(i)] = l.limits->lo + kInside;
                m_hi[static_cast<size_t>(i)] = l.limits->hi - kInside;
            }
        }
        followers();
        double reach = 0;
        for (int i = 0; i < n; ++i) reach += m_len[i];
        m_tol = 1e-11 * std::max({1.0, reach, (t.tip - arm.base()).norm()});
    }

    int size() const { return static_cast<int>(m_links.size()); }
    int rows() const { return m_heading ? 3 : 2; }

    /// r of a full pose (the chain's relative angles), projected into the box.
    Vec relative(const Vec& w) const {
        Vec r(size());
        for (int i = 0; i < size(); ++i) {
            const double q = w[m_links[static_cast<size_t>(i)]];
            r[i] = i == 0 ? q : q - w[m_links[static_cast<size_t>(i) - 1]];
        }
        clamp(r);
        return r;
    }
    void clamp(Vec& r) const {
        for (int i = 0; i < size(); ++i)
            r[i] = std::clamp(r[i], m_lo[static_cast<size_t>(i)], m_hi[static_cast<size_t>(i)]);
    }
    double lo(int i) const { return m_lo[static_cast<size_t>(i)]; }
    double hi(int i) const { return m_hi[static_cast<size_t>(i)]; }

    /// Residual (target - tip, heading - angle) and, when J != nullptr, its Jacobian in r (rows() x size()).
    Eigen::Vector3d residual(const Vec& r, Mat* J) const {
        const int n = size();
        Vec q(n);
        double acc = 0;
        Vec2 tip = m_arm.base();
        for (int i = 0; i < n; ++i) {
            acc += r[i];
            q[i] = acc;
            tip += m_len[i] * Vec2(std::cos(acc), std::sin(acc));
        }
        Eigen::Vector3d e(m_target.x() - tip.x(), m_target.y() - tip.y(), 0);
        if (m_heading) e[2] = wrapPi(*m_heading - q[n - 1]);
        if (J) {
            J->setZero(rows(), n);
            Vec2 suffix = Vec2::Zero();  // d tip / d r_j = sum over i >= j of L_i (-sin q_i, cos q_i)
            for (int j = n - 1; j >= 0; --j) {
                suffix += m_len[j] * Vec2(-std::sin(q[j]), std::cos(q[j]));
                (*J)(0, j) = suffix.x();
                (*J)(1, j) = suffix.y();
                if (m_heading) (*J)(2, j) = 1;
            }
        }
        return e;
    }
    bool onTarget(const Eigen::Vector3d& e) const {
        return e.head<2>().norm() <= m_tol && std::abs(e[2]) <= 1e-11;
    }

    /// The full pose of r: each chain angle the representative (mod 2 pi) nearest the previous pose's within
    /// its limits, the other links turned with their chain link.
    Vec pose(const Vec& r) const;
    double distance(const Vec& r) const { return (pose(r) - m_prev).norm(); }
    /// The step from r towards the previous pose that keeps the residual's linearisation (the metric's
    /// projection onto J's null space).
    Vec towardPrevious(const Vec& r) const;

private:
    void followers();
    // M^-1 x for M = T' W T (T: relative to absolute, lower triangular ones).
    Vec metricSolve(const Vec& x) const;

    const Arm& m_arm;
    Vec2 m_target;
    std::optional<double> m_heading;
    Vec m_prev;
    std::vector<int> m_links;  // base first
    Vec m_len, m_qPrev;
    std::vector<double> m_lo, m_hi, m_weight;
    std::vector<int> m_follow;  // per arm link: the chain index it turns with, -1 = none
    double m_tol = 1e-11;
};

void Chain::followers() {
    m_follow.assign(static_cast<size_t>(m_arm.size()), -1);
    for (int i = 0; i < size(); ++i) m_follow[static_cast<size_t>(m_links[static_cast<size_t>(i)])] = i;
    for (int k = 0; k < m_arm.size(); ++k) {
        if (m_follow[static_cast<size_t>(k)] >= 0 &&
            m_links[static_cast<size_t>(m_follow[static_cast<size_t>(k)])] == k)
            continue;
        for (int a : m_arm.ancestors(k)) {  // nearest first
            const auto it = std::find(m_links.begin(), m_links.end(), a);
            if (it == m_links.end()) continue;
            const auto i = static_cast<size_t>(it - m_links.begin());
            m_follow[static_cast<size_t>(k)] = static_cast<int>(i);
            m_weight[i] += 1;
            break;
        }
    }
}

Vec Chain::pose(const Vec& r) const {
    const int n = size();
    Vec w = m_prev;
    std::vector<double> dq(static_cast<size_t>(n));
    double raw = 0, parent = 0;
    for (int i = 0; i < n; ++i) {
        raw += r[i];
        // r_i is inside the box, so parent + r_i is a representative inside the limits; another one (2 pi k
        // away) is taken when it is nearer the previous pose and inside too (ranges may be wider than 2 pi).
        const double nearest = raw + kTwoPi * std::round((m_qPrev[i] - raw) / kTwoPi);
        double best = parent + r[i];
        for (int k = -5; k <= 5; ++k) {
            const double cand = nearest + kTwoPi * k, rel = i == 0 ? cand : cand - parent;
            if (rel >= lo(i) && rel <= hi(i) && std::abs(cand - m_qPrev[i]) < std::abs(best - m_qPrev[i]))
                best = cand;
        }
        w[m_links[static_cast<size_t>(i)]] = best;
        dq[static_cast<size_t>(i)] = best - m_qPrev[i];
        parent = best;
    }
    for (int k = 0; k < m_arm.size(); ++k) {
        const int f = m_follow[static_cast<size_t>(k)];
        if (f >= 0 && m_links[static_cast<size_t>(f)] != k) w[k] = m_prev[k] + dq[static_cast<size_t>(f)];
    }
    return w;
}

Vec Chain::metricSolve(const Vec& x) const {
    const int n = size();
    Vec y(n);
    for (int j = 0; j < n; ++j)
        y[j] = (x[j] - (j + 1 < n ? x[j + 1] : 0.0)) / m_weight[static_cast<size_t>(j)];
    Vec z(n);
    for (int i = 0; i < n; ++i) z[i] = y[i] - (i > 0 ? y[i - 1] : 0.0);
    return z;
}

Vec Chain::towardPrevious(const Vec& r) const {
    const int n = size();
    Vec q(n);
    double acc = 0;
    for (int i = 0; i < n; ++i) q[i] = acc += r[i];
    Vec dr(n);
    double before = 0;
    for (int i = 0; i < n; ++i) {
        const double dq = wrapPi(m_qPrev[i] - q[i]);
        dr[i] = dq - before;
        before = dq;
    }
    Mat J;
    residual(r, &J);
    Mat A(n, rows());  // M^-1 J'
    for (int k = 0; k < rows(); ++k) A.col(k) = metricSolve(J.row(k).transpose());
    Mat S = J * A;
    S.diagonal().array() += 1e-14 * (1 + S.trace());
    return dr - A * S.ldlt().solve(J * dr);
}

// Damped Gauss-Newton (Levenberg-Marquardt with the damping |e|^2) onto the target inside the box: a joint at
// a bound that the step pushes outwards is held there. Returns true on the target.
bool correct(const Chain& c, Vec& r) {
    const int n = c.size();
    Mat J;
    for (int it = 0; it < kNewtonIterations; ++it) {
        const Eigen::Vector3d e3 = c.residual(r, &J);
        if (c.onTarget(e3)) return true;
        const Vec e = e3.head(c.rows());
        std::vector<char> held(static_cast<size_t>(n), 0);
        Vec d;
        for (int pass = 0; pass < 3; ++pass) {
            Mat Jh = J;
            for (int i = 0; i < n; ++i) {
                if (held[static_cast<size_t>(i)]) Jh.col(i).setZero();
            }
            Mat S = Jh * Jh.transpose();
            S.diagonal().array() += e.squaredNorm() + 1e-18;
            d = Jh.transpose() * S.ldlt().solve(e);
            bool again = false;
            for (int i = 0; i < n; ++i) {
                const bool out = (r[i] >= c.hi(i) && d[i] > 0) || (r[i] <= c.lo(i) && d[i] < 0);
                if (out && !held[static_cast<size_t>(i)]) held[static_cast<size_t>(i)] = again = true;
            }
            if (!again) break;
        }
        const double big = d.lpNorm<Eigen::Infinity>();
        if (big > 0.5) d *= 0.5 / big;
        if (!(big > 0)) return false;
        r += d;
        c.clamp(r);
    }
    return c.onTarget(c.residual(r, nullptr));
}

// From a point on the target, towards the previous pose along the solutions: every accepted point is
// visited (the first one too).
template <class Visit>
void walk(const Chain& c, Vec r, Visit&& visit) {
    double f = c.distance(r);
    visit(r);
    for (int it = 0; it < kWalkIterations; ++it) {
        Vec d = c.towardPrevious(r);
        const double big = d.lpNorm<Eigen::Infinity>();
        if (big < 1e-10) return;
        if (big > kWalkStep) d *= kWalkStep / big;  // small steps: a narrow valid stretch is not jumped over
        bool moved = false;
        for (double alpha = 1; alpha > 1.0 / 256 && !moved; alpha *= 0.5) {
            Vec t = r + alpha * d;
            c.clamp(t);
            if (!correct(c, t)) continue;
            const double ft = c.distance(t);
            if (ft < f - 1e-12) {
                r = t;
                f = ft;
                moved = true;
                visit(r);
            }
        }
        if (!moved) return;
    }
}

// The seeds: the previous pose, the CCD approach from it, then a Kronecker sequence in three families, one
// seed of each in turn: across the joint ranges, and within 0.3 pi of the previous pose and of the CCD
// approach in every joint (a long chain's seeds across the ranges are crumpled; near the poses it works from
// they are not).
std::vector<Vec> seeds(const Chain& c, const Arm& arm, int link, const TipTarget& t, const Vec& previous) {
    const Vec near[2] = {c.relative(previous), c.relative(dragTipIk(arm, previous, link, t.tip, 60))};
    std::vector<Vec> out{near[0], near[1]};
    static const double primes[] = {2, 3, 5, 7, 11, 13, 17, 19, 23, 29, 31, 37, 41, 43, 47, 53};
    for (int s = 1; s <= kLowDiscrepancySeeds; ++s) {
        Vec r(c.size());
        for (int i = 0; i < c.size(); ++i) {
            const double a = std::sqrt(primes[i % 16]) + 0.1 * (i / 16);
            const double u = std::fmod(0.5 + s * a, 1.0);
            const double lo = std::isfinite(c.lo(i)) ? c.lo(i) : -kPi;
            const double hi = std::isfinite(c.hi(i)) ? c.hi(i) : kPi;
            r[i] = s % 3 == 0 ? lo + (hi - lo) * u : near[s % 3 - 1][i] + 0.3 * kPi * (2 * u - 1);
        }
        c.clamp(r);
        out.push_back(r);
    }
    return out;
}

std::string fmt(double x) {
    char b[32];
    std::snprintf(b, sizeof b, "%.4g", x);
    return b;
}
std::string fmtPoint(const Vec2& p) {
    char b[80];
    std::snprintf(b, sizeof b, "[%.4g, %.4g]", p.x(), p.y());
    return b;
}
std::string fmtDegrees(const Vec& w) {
    std::ostringstream m;
    m << '[';
    for (Eigen::Index i = 0; i < w.size(); ++i) m << (i ? ", " : "") << fmt(w[i] * 180 / kPi);
    m << "] deg";
    return m.str();
}

// "goal.tip: [5, 1] is out of reach: ..." when the chain (joint limits aside) cannot place the tip there:
// a planar chain reaches the annulus max(0, 2 L_max - sum L) <= d <= sum L around its base.
std::optional<ScenarioIssue> reachIssue(const Arm& arm, int link, const TipTarget& t,
                                        const std::string& field) {
    std::vector<int> chain(arm.ancestors(link).rbegin(), arm.ancestors(link).rend());
    Vec2 point = t.tip;  // where the reduced chain's tip must be
    if (t.heading)
        point -= arm.link(link).length * Vec2(std::cos(*t.heading), std::sin(*t.heading));
    else
        chain.push_back(link);
    double sum = 0, longest = 0;
    for (int k : chain) {
        sum += arm.link(k).length;
        longest = std::max(longest, arm.link(k).length);
    }
    const double lo = std::max(0.0, 2 * longest - sum), d = (point - arm.base()).norm();
    const double tol = 1e-9 * std::max(1.0, sum);
    if (d >= lo - tol && d <= sum + tol) return std::nullopt;
    const std::string& name = arm.link(link).name;
    std::ostringstream m;
    m << fmtPoint(t.tip) << " is out of reach: ";
    if (t.heading) {
        m << "with heading " << fmt(*t.heading) << " rad the base of " << name << " would be at "
          << fmtPoint(point) << ", " << fmt(d) << " from the arm's base " << fmtPoint(arm.base())
          << ", and the links before it reach " << fmt(lo) << " to " << fmt(sum);
    } else {
        m << "the tip of " << name << " reaches " << fmt(lo) << " to " << fmt(sum) << " from the arm's base "
          << fmtPoint(arm.base()) << ", this point is " << fmt(d) << " away";
    }
    return ScenarioIssue{field + ".tip", m.str()};
}

// What is wrong with pose w under v, in validateScenario's words ("link L2 collides with obstacle C1 ...").
std::string poseProblem(const Validity& v, const Vec& w) {
    Scenario s;
    s.arm = v.arm();
    s.obstacles = v.obstacles();
    s.start = s.goal = w;
    const auto issue = validatePoses(s, v);
    return issue ? issue->message : std::string("it is invalid");
}

struct Nearest {
    Vec w;
    double distance = kInf;
    void offer(const Vec& x, double d) {
        if (d < distance) {
            distance = d;
            w = x;
        }
    }
    bool found() const { return std::isfinite(distance); }
};

struct Search {
    Nearest padded, valid, invalid;  // padded: valid with at least the padding's clearance
    std::vector<Vec> minima;         // the valid ends of the walks, distinct
};

// Every seed: onto the target, then the walk towards the previous pose; each point met checked by the seam.
// Where the walk crosses into or out of an invalid stretch, the crossing is found by bisection along the
// solutions, so that a valid pose next to a collision is found up to ~1e-9 of the step, not a whole step off.
Search search(const Validity& v, const Chain& c, const std::vector<Vec>& starts, const Vec& previous) {
    Search out;
    const double pad = tipPadding(v.arm());
    auto check = [&](const Vec& r) {
        const Vec w = c.pose(r);
        const double d = (w - previous).norm();
        if (!v.isValid(w)) {
            out.invalid.offer(w, d);
            return false;
        }
        out.valid.offer(w, d);
        if (!(v.clearance(w).clearance >= pad)) return false;
        out.padded.offer(w, d);
        return true;
    };
    for (Vec r : starts) {
        if (!correct(c, r)) continue;
        Vec last;
        bool lastValid = false;
        walk(c, r, [&](const Vec& x) {
            const bool ok = check(x);
            if (last.size() == x.size() && ok != lastValid) {
                Vec a = last, b = x;  // a has lastValid, b has ok
                for (int i = 0; i < 40 && (a - b).lpNorm<Eigen::Infinity>() > 1e-10; ++i) {
                    Vec m = 0.5 * (a + b);
                    if (!correct(c, m)) break;
                    (check(m) == lastValid ? a : b) = m;
                }
            }
            last = x;
            lastValid = ok;
        });
        const Vec end = c.pose(last);
        const bool known = std::any_of(out.minima.begin(), out.minima.end(), [&](const Vec& m) {
            return (m - end).lpNorm<Eigen::Infinity>() < 1e-6;
        });
        if (lastValid && !known) out.minima.push_back(end);
    }
    return out;
}

// No valid pose: say why (only in collision, only outside the limits) and keep a pose to draw.
void explain(const Validity& v, const TipTarget& t, const Vec& previous, const std::string& field,
             const Search& found, TipChoice& out) {
    const Arm& arm = v.arm();
    const int link = targetLink(arm, t);
    std::ostringstream m;
    m << fmtPoint(t.tip);
    if (found.invalid.found()) {
        out.drawn = found.invalid.w;
        const Violation why = v.firstViolation(out.drawn);
        const bool limits = why.kind == Constraint::JointMin || why.kind == Constraint::JointMax;
        m << " is reachable only " << (limits ? "outside the joint limits" : "in collision")
          << ": the nearest such pose " << fmtDegrees(out.drawn) << " has " << poseProblem(v, out.drawn);
    } else {
        const Chain free(arm, link, t, previous, false);
        const Search loose = search(v, free, seeds(free, arm, link, t, previous), previous);
        const Nearest& any = loose.valid.found() ? loose.valid : loose.invalid;
        if (any.found()) {
            out.drawn = any.w;
            m << " is reachable only outside the joint limits: the nearest such pose "
              << fmtDegrees(out.drawn) << " has " << poseProblem(v, out.drawn);
        } else {
            m << " was not reached by the inverse kinematics from any of its seeds";
        }
    }
    out.issue = ScenarioIssue{field + ".tip", m.str()};
}

}  // namespace

TipChoice solveTipTarget(const Validity& v, const TipTarget& t, const Vec& previous,
                         const std::string& field) {
    const Arm& arm = v.arm();
    const int link = targetLink(arm, t);
    TipChoice out;
    out.drawn = dragTipIk(arm, previous, link, t.tip, 60);
    if (auto issue = reachIssue(arm, link, t, field)) {
        out.issue = issue;
    } else {
        const Chain c(arm, link, t, previous, true);
        const Search found = search(v, c, seeds(c, arm, link, t, previous), previous);
        if (found.valid.found()) {
            out.pose = out.drawn = (found.padded.found() ? found.padded : found.valid).w;
            out.solutions = std::max<int>(1, static_cast<int>(found.minima.size()));
        } else {
            explain(v, t, previous, field, found, out);
        }
    }
    out.distance = (out.drawn - previous).norm();
    return out;
}

std::optional<ScenarioIssue> resolveTipTargets(Scenario& s, std::vector<TipChoice>* choices) {
    if (choices) choices->clear();
    if (!s.hasTipTargets()) return std::nullopt;
    if (auto e = validateStructure(s)) return e;
    const Validity v = Validity::forScenario(s);
    std::optional<ScenarioIssue> first;
    for (size_t k = 0; k < s.tips.size(); ++k) {
        TipChoice c;
        if (s.tips[k]) {
            const Vec& previous = k == 0 ? s.start : s.via[k - 1];
            const std::string field = k < s.via.size() ? "via[" + std::to_string(k) + "]" : "goal";
            c = solveTipTarget(v, *s.tips[k], previous, field);
            (k < s.via.size() ? s.via[k] : s.goal) = c.drawn;
            if (c.issue && !first) first = c.issue;
        }
        if (choices) choices->push_back(std::move(c));
    }
    return first;
}

std::optional<ScenarioIssue> checkTipTargets(const Scenario& s, const Validity& v) {
    if (!s.hasTipTargets()) return std::nullopt;
    const std::vector<Vec> wp = s.waypoints();
    for (size_t k = 0; k <= s.via.size(); ++k) {
        const TipTarget* t = s.tipTarget(k);
        if (t == nullptr || wp[k + 1].size() != s.dof()) continue;
        const int link = targetLink(s.arm, *t);
        const double miss = (linkTips(s.arm, wp[k + 1])[static_cast<size_t>(link)] - t->tip).norm();
        const bool heading = !t->heading || std::abs(wrapPi(wp[k + 1][link] - *t->heading)) < 1e-7;
        if (miss < 1e-7 * std::max(1.0, s.arm.totalLength()) && heading && v.isValid(wp[k + 1])) continue;
        Scenario again = s;
        if (auto issue = resolveTipTargets(again)) return issue;
        const std::string field = k < s.via.size() ? "via[" + std::to_string(k) + "]" : "goal";
        return ScenarioIssue{field, "is not the pose chosen for its tip target " + fmtPoint(t->tip) +
                                        " (solve the tip targets again: hppm::resolveTipTargets)"};
    }
    return std::nullopt;
}

std::string describeTipChoice(const Scenario& s, size_t k) {
    const TipTarget* t = s.tipTarget(k);
    if (t == nullptr) return {};
    const std::vector<Vec> wp = s.waypoints();
    const Vec& pose = wp[k + 1];
    std::ostringstream m;
    m << (k < s.via.size() ? "via[" + std::to_string(k) + "]" : std::string("goal")) << ": tip of "
      << s.arm.link(targetLink(s.arm, *t)).name << " at " << fmtPoint(t->tip);
    if (t->heading) m << " heading " << fmt(*t->heading * 180 / kPi) << " deg";
    m << " -> pose " << fmtDegrees(pose) << ", " << fmt((pose - wp[k]).norm()) << " rad from "
      << (k == 0 ? std::string("the start") : "via[" + std::to_string(k - 1) + "]");
    return m.str();
}

double tipPadding(const Arm& arm) {
    return 1e-3 * arm.totalLength();
}

int mainChainTip(const Arm& arm) {
    int at = -1;
    for (int i = 0; i < arm.size() && at < 0; ++i) {
        if (arm.link(i).parent < 0) at = i;
    }
    if (at < 0) return arm.size() - 1;
    for (;;) {
        int child = -1, count = 0;
        for (int k = 0; k < arm.size(); ++k) {
            if (arm.link(k).parent == at) {
                child = k;
                ++count;
            }
        }
        if (count != 1) return at;
        at = child;
    }
}

}  // namespace hppm
