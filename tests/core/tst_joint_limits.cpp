// Joint limits (issue #20, slice 2): the validity seam's joint part against plain arithmetic on the limits
// as the file gives them (relative angle = w[k] - w[parent], inside iff lo < r < hi), the verifier and the
// scenario validation refusing a pose outside, the field's limit terms and their gradient, the planner
// keeping its path inside and the tuner finding one.

#include <QtTest>
#include <cmath>
#include <random>

#include "../TestUtil.h"
#include "hppm/geometry/Validity.h"
#include "hppm/method/Field.h"
#include "hppm/method/Planner.h"
#include "hppm/robot/JointPath.h"
#include "hppm/sampling/Sampling.h"
#include "hppm/tools/CSpace.h"
#include "hppm/tune/AutoTune.h"
#include "hppm/tune/Suite.h"

using namespace hppm;

namespace {

// The plain rule, from the links alone (no seam): the first link outside its limits, -1 when inside;
// `above` says which bound.
int plainFirstOutside(const Arm& arm, const Vec& w, bool* above = nullptr) {
    for (int k = 0; k < arm.size(); ++k) {
        const Link& l = arm.link(k);
        if (!l.limits) continue;
        const double r = w[k] - (l.parent < 0 ? 0.0 : w[l.parent]);
        if (r > l.limits->lo && r < l.limits->hi) continue;
        if (above) *above = r >= l.limits->hi;
        return k;
    }
    return -1;
}

// The smallest slack (to the nearer bound, times the link's length) over the limited links.
double plainSlack(const Arm& arm, const Vec& w, int* link = nullptr) {
    double best = std::numeric_limits<double>::infinity();
    for (int k = 0; k < arm.size(); ++k) {
        const Link& l = arm.link(k);
        if (!l.limits) continue;
        const double r = w[k] - (l.parent < 0 ? 0.0 : w[l.parent]);
        const double c = std::min(r - l.limits->lo, l.limits->hi - r) * l.length;
        if (c < best) {
            best = c;
            if (link) *link = k;
        }
    }
    return best;
}

Arm withLimits(const Arm& arm, const std::vector<std::optional<JointRange>>& limits) {
    std::vector<Link> links = arm.links();
    for (size_t k = 0; k < links.size() && k < limits.size(); ++k) links[k].limits = limits[k];
    return Arm(arm.base(), std::move(links));
}

// case1 (three links, L3's parent named explicitly) with a range around every start/goal angle, tight
// enough that random poses near the start leave it often.
Scenario limitedCase1() {
    Scenario s = test::builtin("case1");
    std::vector<std::optional<JointRange>> lim;
    for (int k = 0; k < s.dof(); ++k) {
        const double a = s.arm.relativeAngle(s.start, k), b = s.arm.relativeAngle(s.goal, k);
        lim.push_back(JointRange{std::min(a, b) - 0.3, std::max(a, b) + 0.3});
    }
    lim[1].reset();  // one free joint between two limited ones
    s.arm = withLimits(s.arm, lim);
    return s;
}

}  // namespace

class TestJointLimits : public QObject {
    Q_OBJECT
private slots:
    // Every query of the seam agrees with the plain rule on random poses: isValid is "inside the limits and
    // clear of the obstacles", firstViolation names the first joint outside (and which bound) before any
    // obstacle, clearance is the smaller of the joints' slack and the obstacles' clearance and names the
    // joint when it binds, violatingLinks marks the link, the C-space mask and the scenario validation say
    // the same.
    void seamAgreesWithThePlainRule() {
        const Scenario s = limitedCase1();
        const Validity v = Validity::forScenario(s);
        Scenario free = s;
        free.arm = withLimits(s.arm, std::vector<std::optional<JointRange>>(3));
        const Validity obstaclesOnly = Validity::forScenario(free);
        QVERIFY(!v.limits().empty());
        QVERIFY(obstaclesOnly.limits().empty());
        const CSpaceSampler sampler = CSpaceSampler::forScenario(s);
        std::mt19937_64 rng(20);
        std::normal_distribution<double> g(0, 0.4);
        int outside = 0, inside = 0, jointBinds = 0;
        for (int n = 0; n < 3000; ++n) {
            Vec w = s.start;
            for (int i = 0; i < w.size(); ++i) w[i] += g(rng);
            bool above = false;
            const int k = plainFirstOutside(s.arm, w, &above);
            const bool valid = k < 0 && obstaclesOnly.isValid(w);
            QCOMPARE(v.isValid(w), valid);
            QCOMPARE(sampler.validity().isValid(w), valid);
            const Violation f = v.firstViolation(w);
            if (k >= 0) {
                ++outside;
                QCOMPARE(f.kind, above ? Constraint::JointMax : Constraint::JointMin);
                QCOMPARE(f.link, k);
                QCOMPARE(f.obstacle, -1);
                QCOMPARE(v.violatingLinks(w)[static_cast<size_t>(k)], char(1));
            } else {
                ++inside;
                QCOMPARE(f.kind, obstaclesOnly.firstViolation(w).kind);
            }
            int slackLink = -1;
            const double slack = plainSlack(s.arm, w, &slackLink);
            const ClearanceAt c = v.clearance(w), co = obstaclesOnly.clearance(w);
            QCOMPARE(c.clearance, std::min(slack, co.clearance));
            if (slack < co.clearance) {
                ++jointBinds;
                QVERIFY(c.kind == Constraint::JointMin || c.kind == Constraint::JointMax);
                QCOMPARE(c.link, slackLink);
                QVERIFY(v.describe(c).find("joint " + s.arm.link(slackLink).name) != std::string::npos);
            }
            QCOMPARE(c.clearance > 0, valid);
            Scenario one = s;
            one.start = w;
            one.goal = w;
            const auto issue = validateScenario(one);
            QCOMPARE(!issue, valid);
            if (issue && c.kind != Constraint::Obstacle) {  // the joint the clearance names, and its bound
                QCOMPARE(issue->field, std::string("start"));
                const std::string say = "joint " + s.arm.link(c.link).name + " = ";
                const char* bound =
                    c.kind == Constraint::JointMax ? "above its maximum" : "below its minimum";
                QVERIFY2(issue->message.find(say) == 0 && issue->message.find(bound) != std::string::npos,
                         issue->message.c_str());
            }
        }
        qInfo("%d poses outside the limits, %d inside, the joint binds at %d", outside, inside, jointBinds);
        QVERIFY(outside > 300 && inside > 300 && jointBinds > 300);  // every branch was taken often
    }

    // The limits are linear in the absolute angles: a joint-space-linear motion between two poses inside is
    // inside all along, so the certified motion check needs its ends only; a motion with an end outside is
    // refused, and the search box of a sampling planner stays within the bounds the limits imply.
    void motionsAndTheSearchBox() {
        Scenario s = limitedCase1();
        s.obstacles.clear();
        const Validity v = Validity::forScenario(s);
        std::mt19937_64 rng(3);
        std::normal_distribution<double> g(0, 0.3);
        int pairs = 0;
        for (int n = 0; n < 2000 && pairs < 200; ++n) {
            Vec a = s.start, b = s.goal;
            for (int i = 0; i < a.size(); ++i) {
                a[i] += g(rng);
                b[i] += g(rng);
            }
            const bool ends = plainFirstOutside(s.arm, a) < 0 && plainFirstOutside(s.arm, b) < 0;
            QCOMPARE(v.motionValid(a, b), ends);
            if (!ends) continue;
            ++pairs;
            for (double t = 0; t <= 1; t += 1.0 / 64) QVERIFY(plainFirstOutside(s.arm, a + t * (b - a)) < 0);
        }
        QVERIFY(pairs >= 100);

        const AngleBox box = v.searchBox({s.start, s.goal});
        // Link 0 is limited from +x; link 1 is free, so link 1 and link 2 (its child) have no bound.
        const JointRange r0 = *s.arm.link(0).limits;
        QVERIFY(box.lo[0] >= r0.lo && box.hi[0] <= r0.hi);
        QVERIFY(box.lo[0] <= std::min(s.start[0], s.goal[0]) && box.hi[0] >= std::max(s.start[0], s.goal[0]));
        for (int i : {1, 2}) {
            QCOMPARE(box.lo[i], std::min(s.start[i], s.goal[i]) - M_PI);
            QCOMPARE(box.hi[i], std::max(s.start[i], s.goal[i]) + M_PI);
        }
        // A chain of limited joints: the absolute angle is bounded by the sums of the ranges.
        Scenario chain = s;
        chain.arm = withLimits(s.arm, {JointRange{0.0, 0.5}, JointRange{-1.0, -0.5}});
        chain.start = Vec(3);
        chain.start << 0.25, -0.5, 0.0;
        const AngleBox cb = Validity::forScenario(chain).searchBox({chain.start});
        QCOMPARE(cb.lo[1], -1.0);
        QCOMPARE(cb.hi[1], 0.0);
    }

    // The verifier refuses a path with a row outside the limits (every other row and motion clear of the
    // obstacles), names the row, the joint and the bound, and reports the joint's slack as the minimum
    // when it binds. An obstacle collision earlier on the path is reported first.
    void verifierRefusesARowOutside() {
        Scenario s = limitedCase1();
        s.obstacles.clear();
        const Validity v = Validity::forScenario(s);
        std::vector<Vec> rows;
        const int n = 40;
        for (int i = 0; i <= n; ++i) rows.push_back(s.start + (s.goal - s.start) * (double(i) / n));
        VerifyOptions opt;
        opt.maxJointStep = 1.0;
        const VerifyResult ok = v.verify(rows, &s.start, &s.goal, opt);
        QVERIFY2(ok.ok, ok.reason.c_str());
        // The ends have the least slack (0.3 rad to a bound, by construction).
        QVERIFY(std::abs(ok.minClearance.clearance - plainSlack(s.arm, s.start)) < 1e-12);
        QVERIFY(ok.minClearance.kind == Constraint::JointMin || ok.minClearance.kind == Constraint::JointMax);

        const JointRange r0 = *s.arm.link(0).limits;
        rows[17][0] = r0.hi + 0.01;  // link 0 above its maximum (link 2 follows, link 1's joint moves)
        rows[17][1] = rows[17][0] + s.arm.relativeAngle(rows[16], 1);
        rows[17][2] = rows[17][1] + s.arm.relativeAngle(rows[16], 2);
        QCOMPARE(plainFirstOutside(s.arm, rows[17]), 0);
        for (size_t i = 0; i < rows.size(); ++i)
            if (i != 17) QCOMPARE(plainFirstOutside(s.arm, rows[i]), -1);
        const VerifyResult bad = v.verify(rows, &s.start, &s.goal, opt);
        QVERIFY(!bad.ok && !bad.collisionFree);
        QVERIFY(bad.firstCollision);
        QCOMPARE(bad.firstCollision->kind, Constraint::JointMax);
        QCOMPARE(bad.firstCollision->row, 17);
        QCOMPARE(bad.firstCollision->link, 0);
        QVERIFY2(bad.reason.find("joint limit") != std::string::npos &&
                     bad.reason.find("row 17") != std::string::npos &&
                     bad.reason.find("joint L1 at its maximum") != std::string::npos,
                 bad.reason.c_str());
        QVERIFY(bad.minClearance.clearance < 0);

        // With an obstacle hit before row 17, the obstacle is the first violation.
        Scenario o = s;
        Obstacle c;
        c.name = "C9";
        c.shape = Shape::Circle;
        c.radius = 0.05;
        std::vector<Vec2> bases, tips;
        s.arm.linkEnds(rows[5], bases, tips);
        c.center = tips[2];
        c.repulsion = 0.1;
        o.obstacles.push_back(c);
        const VerifyResult both = Validity::forScenario(o).verify(rows, &s.start, &s.goal, opt);
        QVERIFY(both.firstCollision);
        QCOMPARE(both.firstCollision->kind, Constraint::Obstacle);
        QVERIFY(both.firstCollision->row < 17);
    }

    // The field's limit terms: W = P sum (1 / (r - lo) + 1 / (hi - r)) over the limited links (no
    // obstacles), their sum without P in FieldOut::limits, and the gradient the chain rule gives (checked
    // against central differences). Without limits nothing is added.
    void fieldLimitTerms_andTheirGradient() {
        const Scenario s = limitedCase1();
        const double P = 0.37;
        const FieldModel m(s.arm, {}, {2, 2, 2}, 0.0, {}, P);
        QCOMPARE(m.limitTerms().size(), size_t(2));
        FieldScratch sc(m);
        const Vec w = 0.7 * s.start + 0.3 * s.goal;  // not the ranges' middle (where the gradient is 0)
        double expected = 0;
        for (int k = 0; k < s.dof(); ++k) {
            const Link& l = s.arm.link(k);
            if (!l.limits) continue;
            const double r = w[k] - (l.parent < 0 ? 0.0 : w[l.parent]);
            expected += 1 / (r - l.limits->lo) + 1 / (l.limits->hi - r);
        }
        Vec grad = Vec::Zero(3);
        double sum = 0;
        FieldOut out;
        out.grad = grad.data();
        out.limits = &sum;
        const double W = m.eval(w.data(), sc, out);
        QVERIFY(std::abs(sum - expected) < 1e-12 * expected);
        QVERIFY(std::abs(W - P * expected) < 1e-12 * W);
        for (int i = 0; i < 3; ++i) {
            const double h = 1e-6;
            Vec a = w, b = w;
            a[i] -= h;
            b[i] += h;
            const double fd = (m.eval(b.data(), sc) - m.eval(a.data(), sc)) / (2 * h);
            QVERIFY2(std::abs(fd - grad[i]) < 1e-6 * std::max(1.0, std::abs(fd)),
                     qPrintable(QString("d/dw%1: %2 vs %3").arg(i).arg(grad[i]).arg(fd)));
        }
        const Arm bare = test::builtin("case1").arm;
        const FieldModel none(bare, {}, {2, 2, 2}, 0.0, {}, P);
        QVERIFY(none.limitTerms().empty());
        FieldScratch noneScratch(none);
        QCOMPARE(none.eval(w.data(), noneScratch), 0.0);
    }

    // The method never leaves the limits: on scenes whose plan without limits leaves them (two-link and case1
    // with a range that holds the start and the goal but not the free plan's excursion), a plan with the
    // limits is either verified with every row inside by the plain rule or a named failure (the limit terms
    // turn the curve, the step guard refuses a step across a limit); the tuner (whose raster blocks the cells
    // outside and whose LP carries the limit terms) finds a verified path inside on two-link.
    void planWithinLimits_staysInside_andTheTunerFindsOne_data() {
        QTest::addColumn<QString>("name");
        QTest::addColumn<int>("link");
        QTest::addColumn<bool>("tune");
        QTest::newRow("two-link") << "two-link" << 1 << true;
        QTest::newRow("case1") << "case1" << 1 << false;  // tunes too (hppm tune, ~10 s), too slow here
    }
    void planWithinLimits_staysInside_andTheTunerFindsOne() {
        QFETCH(QString, name);
        QFETCH(int, link);
        QFETCH(bool, tune);
        Scenario s = test::builtin(qPrintable(name));
        const PlanResult free = plan(s);
        QVERIFY2(free.ok(), free.reason.c_str());
        double lo = 1e9, hi = -1e9;
        for (const Vec& w : free.path) {
            lo = std::min(lo, s.arm.relativeAngle(w, link));
            hi = std::max(hi, s.arm.relativeAngle(w, link));
        }
        const double a = s.arm.relativeAngle(s.start, link), b = s.arm.relativeAngle(s.goal, link);
        // Cut the free plan's excursion beyond the ends' range on the side where it is larger.
        const double below = std::min(a, b) - lo, above = hi - std::max(a, b);
        QVERIFY2(std::max(below, above) > 0.05, "the free plan must leave the ends' range");
        JointRange r{lo - 1.0, hi + 1.0};
        if (above >= below)
            r.hi = std::max(a, b) + 0.4 * above;
        else
            r.lo = std::min(a, b) - 0.4 * below;
        std::vector<std::optional<JointRange>> lim(static_cast<size_t>(s.dof()));
        lim[static_cast<size_t>(link)] = r;
        s.arm = withLimits(s.arm, lim);
        int outside = 0;
        for (const Vec& w : free.path) outside += plainFirstOutside(s.arm, w) >= 0;
        QVERIFY(outside > 0);
        QVERIFY(!Validity::forScenario(s).verify(free.path, &s.start, &s.goal, {}).ok);
        for (const double P : {0.01, -0.01, 0.1}) {
            s.planner.limitRepulsion = P;
            const PlanResult within = plan(s);
            if (within.ok()) {
                for (const Vec& w : within.path) QCOMPARE(plainFirstOutside(s.arm, w), -1);
            } else {
                QVERIFY(within.status != Status::InvalidInput && !within.reason.empty());
                for (const Vec& w : within.path)
                    QCOMPARE(plainFirstOutside(s.arm, w), -1);  // the partial path
            }
            qInfo("%s, P %g: the free plan has %d of %zu rows outside [%.3f, %.3f]; within: %s",
                  qPrintable(name), P, outside, free.path.size(), r.lo, r.hi, within.reason.c_str());
        }
        if (!tune) return;
        s.planner.limitRepulsion = PlannerSettings{}.limitRepulsion;
        tune::TuneOptions o;
        o.seed = 1;
        o.budgetSeconds = 300;  // deterministic per seed: the budget only guards against a hang
        const tune::TuneResult t = tune::autoTune(s, o);
        QVERIFY2(t.ok, t.reason.c_str());
        QCOMPARE(t.scenario.arm.link(link).limits, s.arm.link(link).limits);  // the tuned file keeps them
        const PlanResult p = plan(t.scenario);
        QVERIFY2(p.ok(), p.reason.c_str());
        for (const Vec& w : p.path) QCOMPARE(plainFirstOutside(s.arm, w), -1);
    }

    // Limits and limit_repulsion survive a save and a load byte for byte; limit_repulsion is written only
    // when it is not the default; a different range is a different scenario.
    void limits_roundTripThroughTheFile() {
        Scenario s = limitedCase1();
        s.planner.limitRepulsion = -0.25;
        const QByteArray j = io::toJson(s);
        QVERIFY(j.contains("\"limits\": [") && j.contains("\"limit_repulsion\": -0.25"));
        const auto b = io::parseScenario(j, "rt");
        QVERIFY2(b.ok(), b.error.c_str());
        QVERIFY(io::identical(s, *b.scenario));
        QCOMPARE(io::toJson(*b.scenario), j);
        for (int k = 0; k < s.dof(); ++k) QCOMPARE(b.scenario->arm.link(k).limits, s.arm.link(k).limits);
        Scenario c = s;
        c.planner.limitRepulsion = PlannerSettings{}.limitRepulsion;
        QVERIFY(!io::toJson(c).contains("limit_repulsion"));
        Scenario d = s;
        d.arm = withLimits(s.arm, {JointRange{-1, 1}});
        QVERIFY(!io::identical(s, d));
    }

    // The limits family of hppm tune-suite: every scene carries the CataLyst-5 profile's limits (as
    // applyProfileLimits puts them), its start and goal are inside by the plain rule, its straight motion is
    // blocked, and the OMPL path that keeps it in the suite stays inside: by the plain rule and by the
    // sender's own refusal (robot::checkLimits on the joint degrees, the second line of defence).
    void limitsFamily_scenesAreWithinTheRobotsLimits() {
        if (!sampling::baselinesAvailable()) QSKIP("OMPL is not built in");
        tune::FamilyOptions fo;
        fo.omplSeconds = 5;
        for (int i = 0; i < 3; ++i) {
            const auto e = tune::familyScenario(tune::SuiteFamily::Limits, 1, i, fo);
            QVERIFY(e);
            const Scenario& s = e->scenario;
            QCOMPARE(s.dof(), 3);
            Arm again = s.arm;
            QCOMPARE(robot::applyProfileLimits(robot::defaultProfile(), again), std::string());
            for (int k = 0; k < 3; ++k) {
                QVERIFY(s.arm.link(k).limits);
                QCOMPARE(s.arm.link(k).limits, again.link(k).limits);
            }
            QCOMPARE(plainFirstOutside(s.arm, s.start), -1);
            QCOMPARE(plainFirstOutside(s.arm, s.goal), -1);
            QVERIFY(!Validity::forScenario(s).motionValid(s.start, s.goal));
            QVERIFY(e->certificate.size() >= 2);
            for (const Vec& w : e->certificate) QCOMPARE(plainFirstOutside(s.arm, w), -1);
            const auto refused = robot::checkLimits(robot::defaultProfile(),
                                                    robot::mapPath(robot::defaultProfile(), e->certificate));
            QVERIFY2(!refused, refused ? refused->text(robot::defaultProfile()).c_str() : "");
        }
    }
};

QTEST_GUILESS_MAIN(TestJointLimits)
#include "tst_joint_limits.moc"
