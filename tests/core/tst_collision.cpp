// One validity seam: on poses within 1e-3 of the collision boundary of every built-in scenario (and of
// superellipse scenarios with a safety margin), scenario validation, the verifier's configuration check, the
// C-space mask, Validity (isValid, blockingObstacle, firstViolation, clearance), configurationClearance and
// the workspace view's predicate all give the same answer. Boundary points come
// from bisecting random joint-space lines between a valid and an invalid pose; the samples are the bracket's
// ends (within 1e-12 of the boundary) and random poses within 1e-3 (inf-norm) of it.

#include <QtTest>
#include <random>
#include <thread>

#include "../TestUtil.h"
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
    static bool agree(const Scenario& s, const Validity& checker, const CSpaceSampler& sampler, const Vec& w,
                      QString& why) {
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
        std::mt19937_64 rng(0xC0111DE ^ std::hash<std::string>{}(s.name));  // each scenario its own lines
        std::vector<Vec> seeds = validSeeds(s, checker, rng);
        if (seeds.empty()) qFatal("%s: no valid pose found", s.name.c_str());
        std::uniform_real_distribution<double> near(-kRadius, kRadius);
        Counts n;
        QString why;
        auto check = [&](const Vec& w) {
            ++n.samples;
            if (!agree(s, checker, sampler, w, why)) {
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
        for (const QString& name : io::builtinScenarioNames())
            QTest::newRow(qPrintable(name)) << test::builtin(qPrintable(name));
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
