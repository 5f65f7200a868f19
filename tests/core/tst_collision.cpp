// One validity seam: on poses within 1e-3 of the collision boundary of every built-in scenario (and of
// superellipse scenarios with a safety margin), scenario validation, the verifier's configuration check, the
// C-space mask, Validity (isValid, blockingObstacle, firstViolation, clearance), configurationClearance and
// the workspace view's predicate all give the same answer. Boundary points come
// from bisecting random joint-space lines between a valid and an invalid pose; the samples are the bracket's
// ends (within 1e-12 of the boundary) and random poses within 1e-3 (inf-norm) of it.
//
// Those predicates are three computations, not seven: validation, clearance and configurationClearance are
// one (ObstacleConstraint::clearance); isValid, blockingObstacle, firstViolation, the C-space mask and the
// workspace view are the seam's scan; the verifier runs its own pair loop. All three share the pair
// arithmetic of PairBounds.h and Shapes.h, so agreeing with each other proves nothing about it: every sample
// is also held against an exact clearance written out in this test (ReferenceClearance: the exact segment
// distance to a circle, and to a superellipse its convex implicit function's minimum along the link and the
// distance to its boundary curve), within the certified bound's own error.

#include <QtTest>
#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <thread>

#include "../TestUtil.h"
#include "../support/PlainField.h"
#include "hppm/geometry/Validity.h"
#include "hppm/geometry/Verifier.h"
#include "hppm/io/Builtins.h"
#include "hppm/tools/CSpace.h"
#ifdef HPPM_TEST_UI
#include "hppm/ui/WorkspaceView.h"
#endif

using namespace hppm;

Q_DECLARE_METATYPE(hppm::Scenario)

namespace {

constexpr int kBoundaries = 200;    // boundary points per scenario
constexpr int kAround = 16;         // random samples within kRadius of each
constexpr double kRadius = 1e-3;    // inf-norm, radians
constexpr int kBisections = 48;     // the bracket shrinks to |p1 - p0| 2^-48
constexpr int kRandomTries = 4000;  // to find valid poses when the scenario's own are not

struct Counts {
    int boundaries = 0, samples = 0, valid = 0, invalid = 0;
};

// The scenario validation's verdict on pose w: the scenario with w as its only pose.
bool validationAccepts(const Scenario& base, const Vec& w) {
    Scenario s = base;
    s.start = w;
    s.goal = w;
    s.via.clear();
    s.segments.clear();
    const auto issue = validateScenario(s);
    if (issue && issue->field != "start") qFatal("unexpected validation issue %s", issue->field.c_str());
    return !issue;
}

bool verifierAccepts(const Scenario& s, const Vec& w) {
    VerifyOptions opt;
    opt.margin = s.planner.safetyMargin;
    return verifyPath(s.arm, s.obstacles, {w}, nullptr, nullptr, opt).collisionFree;
}

// The first colliding (link, obstacle) pair in link order, from the per-link test.
Violation bruteFirst(const Validity& c, const Vec& w) {
    std::vector<Vec2> bases, tips;
    c.arm().linkEnds(w, bases, tips);
    for (int t = 0; t < c.arm().size(); ++t) {
        const int j = c.segmentBlockingObstacle(bases[static_cast<size_t>(t)], tips[static_cast<size_t>(t)]);
        if (j >= 0) return {Constraint::Obstacle, t, j, -1};
    }
    return {};
}

// Distance from p to segment [a, b].
double pointSegment(const Vec2& p, const Vec2& a, const Vec2& b) {
    const Vec2 d = b - a;
    const double len2 = d.squaredNorm();
    const double t = len2 > 0 ? std::clamp((p - a).dot(d) / len2, 0.0, 1.0) : 0.0;
    return (a + t * d - p).norm();
}

// The minimum of a unimodal function on [lo, hi] (golden-section search to the last bits) and its argument.
template <class F>
double unimodalMin(F f, double lo, double hi, double* at = nullptr) {
    const double g = (std::sqrt(5.0) - 1) / 2;
    while (hi - lo > 1e-14 * (1 + std::abs(lo))) {
        const double m1 = hi - g * (hi - lo), m2 = lo + g * (hi - lo);
        if (f(m1) < f(m2)) {
            hi = m2;
        } else {
            lo = m1;
        }
    }
    if (at) *at = 0.5 * (lo + hi);
    return f(0.5 * (lo + hi));
}

// The exact clearance of a pose, written out here: the least distance - margin over every link and obstacle,
// the links placed by the test's own kinematics (tests/support/PlainField.h); -infinity when some link
// reaches into an obstacle deeper than rounding (1e-9). A circle's distance is exact. A superellipse |x -
// xc|^e / A^e + |y - yc|^e / B^e <= 1: its implicit function is convex along a link, so its minimum there
// decides whether they meet; otherwise the distance to its boundary curve (xc + A c^(2/e), yc + B s^(2/e),
// signed powers of cos and sin), sampled once per obstacle and refined around the nearest sample. Pairs
// farther than the best so far by the circumscribed circle are skipped.
class ReferenceClearance {
public:
    explicit ReferenceClearance(const Scenario& s) : m_s(s), m_arm(test::plainArm(s)) {
        for (const Obstacle& o : s.obstacles) {
            std::vector<Vec2> pts;
            if (o.shape == Shape::Superellipse) {
                for (int k = 0; k < kSamples; ++k) pts.push_back(boundary(o, k * step()));
            }
            m_samples.push_back(std::move(pts));
        }
    }

    double operator()(const Vec& w) const {
        // Every pair with a cheap lower bound on its distance (to the circumscribed circle), the nearest
        // first; the exact distance only while a pair could still be the nearest.
        struct Pair {
            double bound;
            Vec2 a, b;
            size_t obstacle;
        };
        std::vector<Pair> pairs;
        for (int t = 0; t < m_s.dof(); ++t) {
            double bx = m_arm.x0, by = m_arm.y0, tx = 0, ty = 0;
            const int parent = m_arm.parent[static_cast<size_t>(t)];
            if (parent >= 0) test::plainTip(m_arm, w, parent, bx, by);
            test::plainTip(m_arm, w, t, tx, ty);
            for (size_t j = 0; j < m_s.obstacles.size(); ++j) {
                const Obstacle& o = m_s.obstacles[j];
                const double outer = o.shape == Shape::Circle ? o.radius : o.semiAxes.norm();
                pairs.push_back({pointSegment(o.center, Vec2(bx, by), Vec2(tx, ty)) - outer, Vec2(bx, by),
                                 Vec2(tx, ty), j});
            }
        }
        std::sort(pairs.begin(), pairs.end(), [](const Pair& x, const Pair& y) { return x.bound < y.bound; });
        double best = std::numeric_limits<double>::infinity();
        for (const Pair& p : pairs) {
            if (p.bound - m_s.planner.safetyMargin > best) break;
            const double d = distance(p.obstacle, p.a, p.b);
            if (d < 0) return -std::numeric_limits<double>::infinity();  // deeper than rounding
            best = std::min(best, d - m_s.planner.safetyMargin);
        }
        return best;
    }

private:
    static constexpr int kSamples = 1024;
    static double step() { return 2 * M_PI / kSamples; }
    static Vec2 boundary(const Obstacle& o, double th) {
        const double c = std::cos(th), sn = std::sin(th), e = o.exponent;
        return o.center + Vec2(o.semiAxes.x() * std::copysign(std::pow(std::abs(c), 2.0 / e), c),
                               o.semiAxes.y() * std::copysign(std::pow(std::abs(sn), 2.0 / e), sn));
    }
    // Distance from segment [a, b] to obstacle j: 0 when they touch or meet within rounding (1e-9), -1 when
    // the segment reaches into the obstacle deeper than that.
    double distance(size_t j, const Vec2& a, const Vec2& b) const {
        const Obstacle& o = m_s.obstacles[j];
        if (o.shape == Shape::Circle) {
            const double d = pointSegment(o.center, a, b) - o.radius;
            return d < -1e-9 ? -1.0 : std::max(d, 0.0);
        }
        auto implicit = [&](double t) {
            const Vec2 p = a + t * (b - a);
            return std::pow(std::abs(p.x() - o.center.x()) / o.semiAxes.x(), o.exponent) +
                   std::pow(std::abs(p.y() - o.center.y()) / o.semiAxes.y(), o.exponent) - 1.0;
        };
        const double inside = std::min({implicit(0.0), implicit(1.0), unimodalMin(implicit, 0.0, 1.0)});
        if (inside < -1e-9) return -1.0;
        if (inside <= 0) return 0.0;
        const std::vector<Vec2>& pts = m_samples[j];
        size_t k = 0;
        for (size_t i = 1; i < pts.size(); ++i)
            if (pointSegment(pts[i], a, b) < pointSegment(pts[k], a, b)) k = i;
        const double th = static_cast<double>(k) * step();
        const double refined = unimodalMin([&](double x) { return pointSegment(boundary(o, x), a, b); },
                                           th - step(), th + step());
        return std::min(refined, pointSegment(pts[k], a, b));
    }

    const Scenario& m_s;
    test::PlainArm m_arm;
    std::vector<std::vector<Vec2>> m_samples;  // per obstacle: its boundary, sampled (superellipses)
};

Scenario withMargin(const char* name, double margin) {
    Scenario s = test::builtin(name);
    s.name += "+margin";
    s.planner.safetyMargin = margin;
    return s;
}

}  // namespace

class TestCollision : public QObject {
    Q_OBJECT

    // Every predicate on pose w; returns the checker's verdict. QVERIFY needs a void function: failures are
    // reported through `ok`.
    static bool agree(const Scenario& s, const Validity& checker, const CSpaceSampler& sampler,
                      const ReferenceClearance& reference, const Vec& w, QString& why) {
        const bool valid = checker.isValid(w);
        auto differs = [&](const char* what, bool accepts) {
            if (accepts == valid) return false;
            why = QStringLiteral("%1 says %2, isValid says %3")
                      .arg(QLatin1String(what), accepts ? "valid" : "invalid", valid ? "valid" : "invalid");
            return true;
        };
        if (differs("validation", validationAccepts(s, w))) return false;
        if (differs("verifier", verifierAccepts(s, w))) return false;
        if (differs("C-space mask", !sampler.collides(w))) return false;
        if (differs("blockingObstacle", checker.blockingObstacle(w) < 0)) return false;
        if (differs("clearance", checker.clearance(w).clearance > 0)) return false;
        if (differs("configurationClearance",
                    configurationClearance(s.arm, s.obstacles, w, s.planner.safetyMargin).clearance > 0))
            return false;
        // The exact clearance: -infinity (a link meets an obstacle) only for an invalid pose; otherwise
        // within the certified bounds of the nearest pair, lower <= exact <= lower + error (exact for
        // circles).
        const double exact = reference(w);
        const ClearanceAt bound = checker.clearance(w);
        const bool meets = std::isinf(exact);
        if (meets
                ? valid
                : !(exact >= bound.clearance - 1e-9 && exact <= bound.clearance + bound.errorBound + 1e-9)) {
            why = QStringLiteral(
                      "the exact clearance is %1 (certified lower bound %2, error %3), isValid says %4")
                      .arg(exact, 0, 'g', 12)
                      .arg(bound.clearance, 0, 'g', 12)
                      .arg(bound.errorBound, 0, 'g', 3)
                      .arg(valid ? "valid" : "invalid");
            return false;
        }
#ifdef HPPM_TEST_UI
        if (differs("workspace view", !ui::poseCollision(s, w).has_value())) return false;
        if (const auto pc = ui::poseCollision(s, w)) {
            const Violation first = checker.firstViolation(w);
            if (pc->link != first.link || pc->obstacle != first.obstacle) {
                why = QStringLiteral("workspace view names another pair");
                return false;
            }
        }
#endif
        const Violation first = checker.firstViolation(w), brute = bruteFirst(checker, w);
        if (first.link != brute.link || first.obstacle != brute.obstacle ||
            checker.blockingObstacle(w) != first.obstacle) {
            why =
                QStringLiteral("blockingObstacle %1 / firstViolation (%2, %3) is not the first pair (%4, %5)")
                    .arg(checker.blockingObstacle(w))
                    .arg(first.link)
                    .arg(first.obstacle)
                    .arg(brute.link)
                    .arg(brute.obstacle);
            return false;
        }
        return true;
    }

    static std::vector<Vec> validSeeds(const Scenario& s, const Validity& checker, std::mt19937_64& rng) {
        std::vector<Vec> seeds;
        for (const Vec& w : s.waypoints())
            if (checker.isValid(w)) seeds.push_back(w);
        std::uniform_real_distribution<double> angle(-M_PI, M_PI);
        for (int k = 0; k < kRandomTries && seeds.size() < 8; ++k) {
            Vec w(s.dof());
            for (int i = 0; i < s.dof(); ++i) w[i] = angle(rng);
            if (checker.isValid(w)) seeds.push_back(w);
        }
        return seeds;
    }

    // A boundary bracket: lo valid, hi invalid, |hi - lo| tiny, on a random line from a valid seed.
    static bool bracket(const Validity& checker, const Vec& seed, std::mt19937_64& rng, Vec& lo, Vec& hi) {
        std::normal_distribution<double> gauss(0, 1);
        Vec dir(seed.size());
        for (int i = 0; i < seed.size(); ++i) dir[i] = gauss(rng);
        dir /= dir.lpNorm<Eigen::Infinity>();
        for (double r = 0.05; r <= 12.8; r *= 2) {
            if (checker.isValid(seed + r * dir)) continue;
            double a = 0, b = r;
            for (int it = 0; it < kBisections; ++it) {
                const double m = 0.5 * (a + b);
                (checker.isValid(seed + m * dir) ? a : b) = m;
            }
            lo = seed + a * dir;
            hi = seed + b * dir;
            return true;
        }
        return false;
    }

    static Counts run(const Scenario& s) {
        const Validity checker = Validity::forScenario(s);
        const CSpaceSampler sampler = CSpaceSampler::forScenario(s);
        const ReferenceClearance reference(s);
        std::mt19937_64 rng(0xC0111DE ^ std::hash<std::string>{}(s.name));  // each scenario its own lines
        std::vector<Vec> seeds = validSeeds(s, checker, rng);
        if (seeds.empty()) qFatal("%s: no valid pose found", s.name.c_str());
        std::uniform_real_distribution<double> near(-kRadius, kRadius);
        Counts n;
        QString why;
        auto check = [&](const Vec& w) {
            ++n.samples;
            if (!agree(s, checker, sampler, reference, w, why)) {
                qWarning().noquote() << QString::fromStdString(s.name) << why;
                return false;
            }
            (checker.isValid(w) ? n.valid : n.invalid)++;
            return true;
        };
        for (int k = 0; k < 20 * kBoundaries && n.boundaries < kBoundaries; ++k) {
            const Vec& seed = seeds[static_cast<size_t>(k) % seeds.size()];
            Vec lo, hi;
            if (!bracket(checker, seed, rng, lo, hi)) continue;
            ++n.boundaries;
            if (!check(lo) || !check(hi)) return {};
            if (checker.motionValid(lo, hi)) qFatal("%s: a motion into a collision is valid", s.name.c_str());
            for (int j = 0; j < kAround; ++j) {
                Vec w = lo;
                for (int i = 0; i < w.size(); ++i) w[i] += near(rng);
                if (!check(w)) return {};
            }
            if (seeds.size() < 64) seeds.push_back(lo);  // spread the lines over more of the free space
        }
        return n;
    }

private slots:
    void everyPredicateAgreesNearTheBoundary_data() {
        QTest::addColumn<Scenario>("scenario");
        for (const QString& name : io::builtinScenarioNames()) {
            const Scenario s = test::builtin(qPrintable(name));
            // The reference's shapes, and obstacles only: the seam's limit and link-pair parts have their own
            // plain references (tst_joint_limits, tst_self_collision).
            if (test::plainShapesOnly(s) && !s.arm.hasLimits() && !s.arm.selfCollision() &&
                !s.obstacles.empty())
                QTest::newRow(qPrintable(name)) << s;
        }
        // Superellipses with a safety margin (no built-in has both).
        QTest::newRow("case2+margin") << withMargin("case2", 0.05);
        QTest::newRow("case3-tuned+margin") << withMargin("case3-tuned", 0.05);
    }
    void everyPredicateAgreesNearTheBoundary() {
        QFETCH(Scenario, scenario);
        const Counts n = run(scenario);
        qInfo("%s: %d boundary points, %d samples (%d valid, %d invalid)", scenario.name.c_str(),
              n.boundaries, n.samples, n.valid, n.invalid);
        QVERIFY(n.samples > 0);               // a disagreement returns no counts
        QCOMPARE(n.boundaries, kBoundaries);  // every scenario has boundaries to sample
        QVERIFY(n.valid > n.samples / 10);    // both sides of the boundary are sampled
        QVERIFY(n.invalid > n.samples / 10);
    }

    // The rule's edge, on a link near a superellipse's corner: with the margin equal to the certified lower
    // bound (distance == margin, to the bound's precision) the pose collides everywhere; one ulp below it
    // the pose is valid everywhere. (The studio's old rule, upper < margin, drew such poses free while
    // loading rejected them.)
    void marginAtTheCertifiedLowerBound() {
        Scenario s;
        s.arm = Arm(Vec2::Zero(), {Link{"L", 1.0, -1}});
        Obstacle o;
        o.name = "S";
        o.shape = Shape::Superellipse;
        o.center = Vec2(1.45, 0.45);
        o.semiAxes = Vec2(0.5, 0.3);
        o.exponent = 4;
        s.obstacles = {o};
        s.start = s.goal = Vec::Constant(1, 0.25);
        s.planner.pointsPerLink = {1};
        const Vec& w = s.start;
        const double lower = Validity::forScenario(s).clearance(w).clearance;  // margin 0
        QVERIFY(lower > 0 && lower < 0.1);
        for (const double margin : {lower, std::nextafter(lower, 0.0), 0.5 * lower}) {
            s.planner.safetyMargin = margin;
            const Validity c = Validity::forScenario(s);
            const bool expected = margin < lower;
            QCOMPARE(c.isValid(w), expected);
            QCOMPARE(c.blockingObstacle(w), expected ? -1 : 0);
            QCOMPARE(c.clearance(w).clearance > 0, expected);
            QCOMPARE(verifierAccepts(s, w), expected);
            QCOMPARE(validationAccepts(s, w), expected);
            QCOMPARE(!CSpaceSampler::forScenario(s).collides(w), expected);
#ifdef HPPM_TEST_UI
            QCOMPARE(!ui::poseCollision(s, w).has_value(), expected);
#endif
        }
    }

    void aPoseOfTheWrongSizeIsAnError() {
        const Validity c = Validity::forScenario(test::builtin("two-link"));
        QVERIFY_THROWS_EXCEPTION(std::invalid_argument, c.isValid(Vec::Zero(3)));
        QVERIFY_THROWS_EXCEPTION(std::invalid_argument, c.blockingObstacle(Vec::Zero(1)));
        QVERIFY_THROWS_EXCEPTION(std::invalid_argument, c.clearance(Vec::Zero(3)));
        QVERIFY(!c.motionValid(Vec::Zero(3), Vec::Zero(3)));  // the verifier rejects the rows
    }

    // The seam names what binds: the obstacle pair of the smallest clearance (and nothing without obstacles),
    // the verifier's minimum names the same kind, and copies made before any support table was built give
    // the same answers from several threads at once (the tables are built once, under a lock, and shared).
    void clearanceNamesWhatBinds() {
        const Scenario s = test::builtin("case2");
        const Validity v = Validity::forScenario(s);
        const ClearanceAt c = v.clearance(s.goal);
        QCOMPARE(c.kind, Constraint::Obstacle);
        QVERIFY(c.link >= 0 && c.obstacle >= 0 && c.otherLink < 0);
        const ClearanceAt brute = configurationClearance(s.arm, s.obstacles, s.goal, s.planner.safetyMargin);
        QCOMPARE(c.link, brute.link);
        QCOMPARE(c.obstacle, brute.obstacle);
        QCOMPARE(c.clearance, brute.clearance);
        const VerifyResult r = v.verify({s.goal}, nullptr, nullptr, {});
        QCOMPARE(r.minClearance.kind, Constraint::Obstacle);
        QCOMPARE(r.minClearance.link, c.link);
        QCOMPARE(r.minClearance.obstacle, c.obstacle);
        QVERIFY(v.describe(c).find(s.obstacles[static_cast<size_t>(c.obstacle)].name) != std::string::npos);

        Scenario bare = s;
        bare.obstacles.clear();
        const ClearanceAt none = Validity::forScenario(bare).clearance(s.goal);
        QCOMPARE(none.kind, Constraint::None);
        QVERIFY(std::isinf(none.clearance) && none.clearance > 0);

        // Near-boundary poses of a superellipse scene, evaluated by 4 threads on copies of one fresh object.
        const Scenario m = withMargin("case3-tuned", 0.05);
        std::vector<Vec> poses;
        std::mt19937_64 rng(7);
        std::normal_distribution<double> gauss(0, 0.3);
        for (int k = 0; k < 64; ++k) {
            Vec w = m.goal;
            for (int i = 0; i < w.size(); ++i) w[i] += gauss(rng);
            poses.push_back(w);
        }
        std::vector<double> expected;
        for (const Vec& w : poses) expected.push_back(Validity::forScenario(m).clearance(w).clearance);
        const Validity shared = Validity::forScenario(m);
        std::vector<std::vector<double>> got(4);
        std::vector<std::thread> threads;
        for (size_t t = 0; t < got.size(); ++t) {
            threads.emplace_back([&, t] {
                const Validity copy = shared;
                for (const Vec& w : poses) got[t].push_back(copy.clearance(w).clearance);
            });
        }
        for (auto& t : threads) t.join();
        for (const auto& g : got) QCOMPARE(g, expected);
    }

    void motionValid_isTheVerifiersSweptCheck() {
        const Scenario s = test::builtin("two-link");
        const Validity c = Validity::forScenario(s);
        QVERIFY(c.motionValid(s.start, s.start));
        // A full turn of the first link sweeps the second one through the obstacle; each end is valid.
        Vec a = s.start, b = s.start;
        b[0] += 2 * M_PI;
        b[1] += 2 * M_PI;
        QVERIFY(c.isValid(a) && c.isValid(b));
        VerifyOptions opt;
        opt.margin = s.planner.safetyMargin;
        opt.maxJointStep = std::numeric_limits<double>::infinity();
        QCOMPARE(c.motionValid(a, b),
                 verifyPath(s.arm, s.obstacles, {a, b}, nullptr, nullptr, opt).collisionFree);
        QVERIFY(!c.motionValid(a, b));
    }
};

QTEST_GUILESS_MAIN(TestCollision)
#include "tst_collision.moc"
