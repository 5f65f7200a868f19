// Self-collision (issue #20): the seam's link-pair part against plain geometry (link ends from the angles,
// the closest points of two segments by clamped projection, not the seam's crossing test), which pairs are
// tested, the bound on how fast a pair's distance changes that the motion check relies on, and every user of
// the seam getting it: validation, the verifier, the C-space mask, the tuner's raster, the OMPL baseline and
// the planner's step guard. The file key round-trips.

#include <QtTest>
#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include "../TestUtil.h"
#include "hppm/geometry/Validity.h"
#include "hppm/method/Planner.h"
#include "hppm/sampling/Sampling.h"
#include "hppm/tools/CSpace.h"
#include "hppm/tune/Raster.h"
#include "hppm/tune/Suite.h"

using namespace hppm;

namespace {

// The closest points of segments p1-q1 and p2-q2 by clamped projection (Ericson, Real-Time Collision
// Detection, 5.1.9): another algorithm than the seam's.
double plainDistance(const Vec2& p1, const Vec2& q1, const Vec2& p2, const Vec2& q2) {
    const Vec2 d1 = q1 - p1, d2 = q2 - p2, r = p1 - p2;
    const double a = d1.dot(d1), e = d2.dot(d2), f = d2.dot(r);
    double s = 0, t = 0;
    const double b = d1.dot(d2), c = d1.dot(r), denom = a * e - b * b;
    s = denom > 0 ? std::clamp((b * f - c * e) / denom, 0.0, 1.0) : 0.0;
    t = (b * s + f) / e;
    if (t < 0) {
        t = 0;
        s = std::clamp(-c / a, 0.0, 1.0);
    } else if (t > 1) {
        t = 1;
        s = std::clamp((b - c) / a, 0.0, 1.0);
    }
    return ((p1 + s * d1) - (p2 + t * d2)).norm();
}

// Link ends from the angles: each link starts at its parent's tip (the base for a root).
void plainEnds(const Arm& arm, const Vec& w, std::vector<Vec2>& base, std::vector<Vec2>& tip) {
    const auto n = static_cast<size_t>(arm.size());
    base.assign(n, arm.base());
    tip.assign(n, arm.base());
    std::vector<char> done(n, 0);
    for (size_t pass = 0; pass < n; ++pass) {
        for (size_t k = 0; k < n; ++k) {
            const int p = arm.link(static_cast<int>(k)).parent;
            if (done[k] || (p >= 0 && !done[static_cast<size_t>(p)])) continue;
            base[k] = p < 0 ? arm.base() : tip[static_cast<size_t>(p)];
            const double a = w[static_cast<int>(k)];
            tip[k] = base[k] + arm.link(static_cast<int>(k)).length * Vec2(std::cos(a), std::sin(a));
            done[k] = 1;
        }
    }
}

bool sharesAJoint(const Arm& arm, int i, int j) {
    const int pi = arm.link(i).parent, pj = arm.link(j).parent;
    return pi == j || pj == i || pi == pj;
}

// The smallest distance - margin over the pairs that share no joint, and the pair.
double plainClearance(const Arm& arm, const Vec& w, double margin, int* pi = nullptr, int* pj = nullptr) {
    std::vector<Vec2> b, t;
    plainEnds(arm, w, b, t);
    double best = std::numeric_limits<double>::infinity();
    for (int i = 0; i < arm.size(); ++i) {
        for (int j = i + 1; j < arm.size(); ++j) {
            if (sharesAJoint(arm, i, j)) continue;
            const auto ui = static_cast<size_t>(i), uj = static_cast<size_t>(j);
            const double d = plainDistance(b[ui], t[ui], b[uj], t[uj]) - margin;
            if (d < best) {
                best = d;
                if (pi) *pi = i;
                if (pj) *pj = j;
            }
        }
    }
    return best;
}

// The smallest plain clearance over a dense sampling of the motions between rows.
double plainPathClearance(const Arm& arm, const std::vector<Vec>& rows, double margin) {
    double worst = std::numeric_limits<double>::infinity();
    for (size_t i = 0; i + 1 < rows.size(); ++i) {
        for (int k = 0; k < 200; ++k)
            worst =
                std::min(worst, plainClearance(arm, rows[i] + (rows[i + 1] - rows[i]) * (k / 200.0), margin));
    }
    return std::min(worst, plainClearance(arm, rows.back(), margin));
}

Scenario noObstacles(const Arm& arm, const Vec& start, const Vec& goal, double margin) {
    Scenario s = test::builtin("case1");
    s.arm = arm;
    s.obstacles.clear();
    s.start = start;
    s.goal = goal;
    s.via.clear();
    s.segments.clear();
    s.planner.aux.reset();
    s.planner.pointsPerLink = std::vector<int>(static_cast<size_t>(arm.size()), 2);
    s.planner.safetyMargin = margin;
    return s;
}

// A 5-link chain, self-collision on, margin 0.05, no obstacles, starting in a spiral.
Scenario chain5() {
    std::vector<Link> links;
    for (int k = 0; k < 5; ++k)
        links.emplace_back(std::string("L").append(std::to_string(k + 1)), 1.0 - 0.1 * k, k - 1);
    Vec start(5), goal(5);
    start << 0.0, 2.2, 4.0, 6.0, 8.0;
    goal << 0.5, 1.0, 1.5, 2.0, 2.5;
    return noObstacles(Arm(Vec2::Zero(), links, true), start, goal, 0.05);
}

// Three unit links. From `a` to `b` link C swings about B's tip through link A (both ends clear).
const std::vector<Link> kThree = {Link("A", 1, -1), Link("B", 1, 0), Link("C", 1, 1)};
Vec threeA() {
    Vec a(3);
    a << 0.0, 2.5, 4.017;  // C hangs from B's tip past A's base (it crosses y = 0 at x = -0.3)
    return a;
}
Vec threeB() {
    Vec b(3);
    b << 0.0, 2.5, 5.78;  // C points right, above A's far end: between the two it sweeps through A
    return b;
}

}  // namespace

class TestSelfCollision : public QObject {
    Q_OBJECT
private slots:
    void distanceAgreesWithThePlainFormula() {
        std::mt19937_64 rng(22);
        std::uniform_real_distribution<double> u(-1, 1);
        auto pt = [&] { return Vec2(u(rng), u(rng)); };
        int touching = 0;
        for (int n = 0; n < 20000; ++n) {
            Vec2 a0 = pt(), a1 = pt(), b0 = pt(), b1 = pt();
            if (n % 5 == 1) b0 = a0 + 0.37 * (a1 - a0);  // touching at an inner point
            if (n % 5 == 2) b1 = a0 + 1.7 * (a1 - a0), b0 = a0 + 0.5 * (a1 - a0);  // collinear, overlapping
            if (n % 5 == 3) b1 = b0 + (a1 - a0);                                   // parallel
            const double mine = segmentSegmentDistance(a0, a1, b0, b1);
            const double plain = plainDistance(a0, a1, b0, b1);
            touching += plain < 1e-12;
            QVERIFY2(std::abs(mine - plain) < 1e-12, qPrintable(QString("%1 vs %2").arg(mine).arg(plain)));
            QCOMPARE(segmentSegmentDistance(b1, b0, a0, a1), mine);  // symmetric, orientation-free
        }
        QVERIFY(touching > 8000);  // the crossing and touching cases are well represented
    }

    // Links that meet at a joint are not a pair: a link and its parent, two links on one parent (fingers),
    // two links on the base. Fingers are tested against the other links. Without arm.self_collision there
    // are no pairs.
    void pairsAreTheLinksThatShareNoJoint() {
        const std::vector<Link> links = {Link("A", 1, -1),   Link("B", 1, 0),    Link("C", 1, 1),
                                         Link("F1", 0.3, 2), Link("F2", 0.3, 2), Link("R", 0.5, -1)};
        const Arm arm(Vec2::Zero(), links, true);
        const SelfCollisionConstraint c(arm, 0.0);
        std::vector<std::pair<int, int>> got, want;
        for (const auto& p : c.pairs()) got.emplace_back(p.i, p.j);
        for (int i = 0; i < arm.size(); ++i)
            for (int j = i + 1; j < arm.size(); ++j)
                if (!sharesAJoint(arm, i, j)) want.emplace_back(i, j);
        QCOMPARE(got, want);
        auto has = [&](int i, int j) {
            return std::find(got.begin(), got.end(), std::pair{i, j}) != got.end();
        };
        QVERIFY(!has(3, 4) && !has(2, 3) && !has(2, 4));  // the fingers with each other and their parent
        QVERIFY(!has(0, 5) && !has(0, 1));                // both on the base; a link and its child
        QVERIFY(has(1, 3) && has(0, 4) && has(3, 5) && has(0, 2));
        // The links whose angles move one segment relative to the other: F1 against B is C and F1 (and B:
        // the shared ancestor A carries both), A against R is A and R.
        for (const auto& p : c.pairs()) {
            if (p.i == 1 && p.j == 3) QCOMPARE(p.moving, (std::vector<int>{1, 2, 3}));
            if (p.i == 0 && p.j == 5) QFAIL("A and R share the base");
            if (p.i == 3 && p.j == 5) QCOMPARE(p.moving, (std::vector<int>{0, 1, 2, 3, 5}));
        }
        QVERIFY(SelfCollisionConstraint(Arm(Vec2::Zero(), links), 0.0).empty());
    }

    // Every pose query of the seam agrees with plain geometry on random poses of a folded chain: isValid,
    // clearance (value and pair), firstViolation, violatingLinks, and validation's message.
    void seamAgreesWithPlainGeometry() {
        const Scenario s = chain5();
        const Validity v = Validity::forScenario(s);
        const double m = s.planner.safetyMargin;
        std::mt19937_64 rng(5);
        std::normal_distribution<double> g(0, 1.2);
        int bad = 0, good = 0;
        for (int n = 0; n < 4000; ++n) {
            Vec w = s.start;
            for (int i = 0; i < w.size(); ++i) w[i] += g(rng);
            int pi = -1, pj = -1;
            const double plain = plainClearance(s.arm, w, m, &pi, &pj);
            const bool valid = plain > 0;
            (valid ? good : bad)++;
            QCOMPARE(v.isValid(w), valid);
            const ClearanceAt c = v.clearance(w);
            QVERIFY(std::abs(c.clearance - plain) < 1e-12);
            QCOMPARE(c.kind, Constraint::Links);
            // The pair it names is a closest one (pairs often tie: two links that meet at a joint are closest
            // to a third at that joint).
            QVERIFY(c.link < c.otherLink && !sharesAJoint(s.arm, c.link, c.otherLink));
            {
                std::vector<Vec2> b, t;
                plainEnds(s.arm, w, b, t);
                const auto ui = static_cast<size_t>(c.link), uj = static_cast<size_t>(c.otherLink);
                QVERIFY(std::abs(plainDistance(b[ui], t[ui], b[uj], t[uj]) - m - plain) < 1e-12);
            }
            const Violation f = v.firstViolation(w);
            QCOMPARE(f.valid(), valid);
            const std::vector<char> marks = v.violatingLinks(w);
            QCOMPARE(std::count(marks.begin(), marks.end(), 1) > 0, !valid);
            if (valid) continue;
            QCOMPARE(f.kind, Constraint::Links);
            QVERIFY(f.link < f.otherLink && !sharesAJoint(s.arm, f.link, f.otherLink));
            QVERIFY(marks[static_cast<size_t>(f.link)] && marks[static_cast<size_t>(f.otherLink)]);
            Scenario one = s;
            one.start = w;
            one.goal = w;
            const auto issue = validateScenario(one);
            QVERIFY(issue && issue->field == "start");
            std::string names = "links ";  // (not "a" + b + ...: GCC 12's -Wrestrict false positive)
            names.append(s.arm.link(c.link).name).append(" and ").append(s.arm.link(c.otherLink).name);
            QVERIFY2(issue->message.find(names) == 0, issue->message.c_str());
        }
        qInfo("%d poses in self-collision, %d clear", bad, good);
        QVERIFY(bad > 400 && good > 400);
        // Without the rule the same arm is valid everywhere (no obstacles, no limits).
        Scenario off = s;
        off.arm = Arm(Vec2::Zero(), s.arm.links(), false);
        QVERIFY(Validity::forScenario(off).isValid(s.start));
        QVERIFY(!v.isValid(s.start) || plainClearance(s.arm, s.start, m) > 0);
    }

    // The motion check's premise: along a joint-space-linear motion a pair's distance changes at most
    // pairRate per unit of tau (sampled densely on random motions of a chain with fingers).
    void pairRateBoundsTheDistancesChange() {
        const std::vector<Link> links = {Link("A", 1, -1), Link("B", 0.8, 0), Link("C", 0.6, 1),
                                         Link("F1", 0.4, 2), Link("F2", 0.4, 2)};
        const Arm arm(Vec2::Zero(), links, true);
        const SelfCollisionConstraint c(arm, 0.0);
        std::mt19937_64 rng(9);
        std::normal_distribution<double> g(0, 1.5);
        double tightest = 0;
        std::vector<Vec2> bs, ts;
        for (int n = 0; n < 300; ++n) {
            Vec a(5), b(5);
            for (int i = 0; i < 5; ++i) a[i] = g(rng), b[i] = g(rng);
            for (int p = 0; p < static_cast<int>(c.pairs().size()); ++p) {
                const auto& q = c.pairs()[static_cast<size_t>(p)];
                const auto ui = static_cast<size_t>(q.i), uj = static_cast<size_t>(q.j);
                const double rate = c.pairRate(p, a, b);
                double prev = 0;
                const int steps = 400;
                for (int k = 0; k <= steps; ++k) {
                    plainEnds(arm, a + (b - a) * (static_cast<double>(k) / steps), bs, ts);
                    const double d = plainDistance(bs[ui], ts[ui], bs[uj], ts[uj]);
                    if (k > 0) {
                        const double change = std::abs(d - prev) * steps;
                        QVERIFY2(change <= rate * (1 + 1e-9) + 1e-9,
                                 qPrintable(QString("pair %1: %2 > %3").arg(p).arg(change).arg(rate)));
                        if (rate > 0) tightest = std::max(tightest, change / rate);
                    }
                    prev = d;
                }
            }
        }
        qInfo("the largest sampled change is %.2f of the bound", tightest);
        QVERIFY(tightest > 0.5);  // the bound is not vacuous
    }

    // Two clear rows whose motion swings a link through another (plain sampling sees the crossing): refused,
    // the pair and the place named; without the rule the motion is fine; a motion that stays clear is
    // certified; a motion with a gap is not certified even without obstacles.
    void verifierRefusesAMotionThroughALink() {
        const Scenario s = noObstacles(Arm(Vec2::Zero(), kThree, true), threeA(), threeB(), 0.0);
        const Vec a = threeA(), b = threeB();
        const Validity v = Validity::forScenario(s);
        QVERIFY(plainClearance(s.arm, a, 0) > 0 && plainClearance(s.arm, b, 0) > 0);
        QVERIFY(v.isValid(a) && v.isValid(b));
        QVERIFY(plainPathClearance(s.arm, {a, b}, 0) <= 0);  // the motion crosses
        QVERIFY(!v.motionValid(a, b));
        VerifyOptions opt;
        opt.maxJointStep = 2.0;
        const VerifyResult r = v.verify({a, b}, nullptr, nullptr, opt);
        QVERIFY(!r.ok && !r.collisionFree && r.firstCollision);
        QCOMPARE(r.firstCollision->kind, Constraint::Links);
        QCOMPARE(r.firstCollision->link, 0);
        QCOMPARE(r.firstCollision->otherLink, 2);
        QCOMPARE(r.firstCollision->row, 0);
        QVERIFY(r.firstCollision->tau > 0 && r.firstCollision->tau < 1);
        QVERIFY2(r.reason.find("links A and C") != std::string::npos, r.reason.c_str());
        // The place it names is in collision by plain geometry.
        QVERIFY(plainClearance(s.arm, a + r.firstCollision->tau * (b - a), 0) <= 1e-9);
        // Without the rule the same motion is fine.
        const Scenario off = noObstacles(Arm(Vec2::Zero(), kThree, false), a, b, 0.0);
        QVERIFY(Validity::forScenario(off).motionValid(a, b));
        // A motion that stays clear is certified, with the plain minimum as its minimum clearance.
        Vec c = a;
        c[2] = 3.0;  // C swings up to the left, away from A
        QVERIFY(plainPathClearance(s.arm, {a, c}, 0) > 0.1);
        QVERIFY(v.motionValid(a, c));
        const VerifyResult rc = v.verify({a, c}, &a, &c, opt);
        QVERIFY2(rc.ok, rc.reason.c_str());
        QCOMPARE(rc.minClearance.kind, Constraint::Links);
        QVERIFY(std::abs(rc.minClearance.clearance - plainPathClearance(s.arm, {a, c}, 0)) < 1e-3);
        // A gap is not swept: not certified although nothing else is checked.
        opt.maxJointStep = 0.5;
        const VerifyResult gap = v.verify({a, c}, &a, &c, opt);
        QVERIFY(!gap.ok && !gap.collisionFree && gap.uncheckedMotions == 1);
        // The planner's rows are one motion each: a path of small steps through A is refused at its pair.
        std::vector<Vec> rows;
        for (int k = 0; k <= 40; ++k) rows.push_back(a + (b - a) * (k / 40.0));
        opt.maxJointStep = 0.1;
        const VerifyResult rr = v.verify(rows, &a, &b, opt);
        QVERIFY(!rr.ok && rr.firstCollision && rr.firstCollision->kind == Constraint::Links);
        QVERIFY(plainClearance(
                    s.arm,
                    rows[static_cast<size_t>(rr.firstCollision->row)] +
                        rr.firstCollision->tau * (rows[static_cast<size_t>(rr.firstCollision->row) + 1] -
                                                  rows[static_cast<size_t>(rr.firstCollision->row)]),
                    0) <= 1e-9);
        // The first violation in path order: no row before the reported one collides.
        for (int k = 0; k <= rr.firstCollision->row; ++k)
            QVERIFY(plainClearance(s.arm, rows[static_cast<size_t>(k)], 0) > 0);
    }

    // The C-space mask (a joint-pair slice) and the tuner's raster (a plane through start and goal) block
    // exactly the poses that plain geometry finds in self-collision; the raster's owner is no obstacle.
    void maskAndRasterAgreeWithPlainGeometry() {
        const Scenario s = noObstacles(Arm(Vec2::Zero(), kThree, true), threeA(), threeB(), 0.02);
        GridSpec spec;
        spec.nx = spec.ny = 64;
        CSpaceGrid grid;
        const CSpaceSampler sampler = CSpaceSampler::forScenario(s);
        const CSpaceSlice slice = CSpaceSlice::jointPair(s.start, 1, 2);
        QCOMPARE(computeGrid(sampler, slice, spec, kLayerMask, grid, 1), spec.ny);
        int blocked = 0;
        for (int iy = 0; iy < spec.ny; ++iy) {
            for (int ix = 0; ix < spec.nx; ++ix) {
                const Vec w = slice.point(spec.x(ix), spec.y(iy));
                const bool plain = !(plainClearance(s.arm, w, 0.02) > 0);
                QCOMPARE(grid.mask[grid.index(ix, iy)] != 0, plain);
                blocked += plain;
            }
        }
        QVERIFY(blocked > 100 && blocked < spec.nx * spec.ny - 100);
        tune::TuneOptions o;
        o.gridS = 41;
        o.gridLambda = 31;
        o.threads = 1;
        Vec d = Vec::Zero(3);
        d[1] = 1;
        const tune::PlaneRaster r = tune::rasterizePlane(s, s.start, s.goal, d, o, {});
        int rb = 0;
        for (int k = 0; k < r.nl; ++k) {
            for (int i = 0; i < r.ns; ++i) {
                const auto c = static_cast<size_t>(k * r.ns + i);
                const Vec w = s.start + r.s(i) * d + r.lambda(k) * (s.goal - s.start);
                const bool plain = !(plainClearance(s.arm, w, 0.02) > 0);
                QCOMPARE(r.blocked[c] != 0, plain);
                if (r.blocked[c]) QCOMPARE(r.owner[c], -1);
                rb += plain;
            }
        }
        QVERIFY(rb > 0);
    }

    // OMPL's baseline plans through the seam: its path keeps the links apart by plain geometry (the straight
    // motion, which it would take without the rule, crosses). (From threeA() to threeB() there is no path at
    // all: C's angle relative to B would have to pass pi, where C, as long as B, touches A's tip.)
    void omplPathKeepsTheLinksApart() {
        if (!sampling::baselinesAvailable()) QSKIP("OMPL is not built in");
        const std::vector<Link> links = {Link("A", 1, -1), Link("B", 1, 0), Link("C", 0.6, 1)};
        Vec a(3), b(3), via(3);
        a << 0.0, -2.45, -5.411;
        b << 0.0, -2.811, -0.591;
        via << 0.199, 0.395, 2.724;
        const Arm arm(Vec2::Zero(), links, true);
        QVERIFY(plainPathClearance(arm, {a, b}, 0.02) <= 0);         // the straight motion crosses
        QVERIFY(plainPathClearance(arm, {a, via, b}, 0.02) > 0.05);  // a path exists
        const Scenario s = noObstacles(arm, a, b, 0.02);
        sampling::BaselineOptions bo;
        bo.timeLimit = 5;
        bo.seed = 7;
        const sampling::BaselineResult br = sampling::planBaseline(s, "RRTConnect", bo);
        QVERIFY2(br.solved, br.reason.c_str());
        QVERIFY(plainPathClearance(s.arm, br.path, 0.02) > 0);
        QVERIFY(br.vertices.size() > 2);  // not the straight motion
    }

    // The method: the field has no terms for link pairs, so the step guard refuses every step into
    // self-collision. The plain curve from A to B crosses (with the rule off it reaches the goal through
    // A); with the rule on the tracker stops before the crossing (corrector_failed), the verifier is never
    // handed a crossing path, and no row of what was tracked crosses.
    void stepGuardKeepsTheCurveOutOfSelfCollision() {
        Scenario s = noObstacles(Arm(Vec2::Zero(), kThree, false), threeA(), threeB(), 0.0);
        const PlanResult off = plan(s);
        QVERIFY2(off.ok(), off.reason.c_str());
        QVERIFY(plainPathClearance(Arm(Vec2::Zero(), kThree, true), off.path, 0) <= 0);
        s.arm = Arm(Vec2::Zero(), kThree, true);
        const PlanResult on = plan(s);
        QVERIFY(!on.ok());
        QCOMPARE(statusName(on.status), statusName(Status::CorrectorFailed));
        for (const Vec& w : on.path) QVERIFY(plainClearance(s.arm, w, 0) > 0);
    }

    // arm.self_collision: written only when true, read back, part of a scenario's identity; a non-bool is
    // named.
    void fileKeyRoundTrips() {
        Scenario s = chain5();
        s.start = s.goal;  // clear
        QVERIFY(!validateScenario(s));
        const QByteArray j = io::toJson(s);
        QVERIFY(j.contains("\"self_collision\": true"));
        const auto b = io::parseScenario(j, "rt");
        QVERIFY2(b.ok(), b.error.c_str());
        QVERIFY(b.scenario->arm.selfCollision());
        QVERIFY(io::identical(s, *b.scenario));
        QCOMPARE(io::toJson(*b.scenario), j);
        Scenario off = s;
        off.arm = Arm(s.arm.base(), s.arm.links(), false);
        QVERIFY(!io::identical(s, off));
        QVERIFY(!io::toJson(off).contains("self_collision"));
        const auto c = io::parseScenario(io::toJson(off), "rt");
        QVERIFY(c.ok() && !c.scenario->arm.selfCollision());
        QByteArray bad = j;
        bad.replace("\"self_collision\": true", "\"self_collision\": 1");
        const auto e = io::parseScenario(bad, "bad");
        QVERIFY(!e.ok());
        QVERIFY2(e.error.find("arm.self_collision") != std::string::npos, e.error.c_str());
    }

    // The self-collision family of hppm tune-suite: every scene has the rule on, its start and goal are free
    // of self-collision by plain geometry, its straight motion is blocked, and the OMPL path that keeps it
    // in the suite keeps the links apart (plain geometry over a dense sampling). In some scenes the links
    // themselves block the straight motion: the rule binds (not only the obstacles).
    void selfFamily_scenesAreFoldedAndOmplKeepsTheLinksApart() {
        if (!sampling::baselinesAvailable()) QSKIP("OMPL is not built in");
        tune::FamilyOptions fo;
        fo.omplSeconds = 5;
        int bindingScenes = 0;
        for (int i = 0; i < 4; ++i) {
            const auto e = tune::familyScenario(tune::SuiteFamily::SelfCollision, 1, i, fo);
            QVERIFY(e);
            const Scenario& s = e->scenario;
            const double margin = s.planner.safetyMargin;
            QVERIFY(s.arm.selfCollision());
            QVERIFY(s.dof() >= 4 && s.dof() <= 8);
            QVERIFY(plainClearance(s.arm, s.start, margin) > 0);
            QVERIFY(plainClearance(s.arm, s.goal, margin) > 0);
            QVERIFY(!Validity::forScenario(s).motionValid(s.start, s.goal));
            bindingScenes += plainPathClearance(s.arm, {s.start, s.goal}, margin) < 1e-9;  // touching counts
            QVERIFY(e->certificate.size() >= 2);
            QVERIFY(plainPathClearance(s.arm, e->certificate, margin) > 0);
        }
        QVERIFY(bindingScenes > 0);
    }
};

QTEST_GUILESS_MAIN(TestSelfCollision)
#include "tst_self_collision.moc"
