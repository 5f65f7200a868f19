// The shapes people draw (a turned superellipse or box, a wall, a convex polygon) against a brute-force
// reference that shares no code with them: dense samples of each boundary (or a wall's skeleton), an inside
// test of its own, and point-to-segment distances. Every verdict of the validity seam, every bound of the
// exact distance, the verifier's certificate and the sign and gradient of the field's implicit function must
// agree with it, with and without a safety margin.

#include <QtTest>
#include <cmath>
#include <functional>
#include <numbers>
#include <optional>
#include <random>

#include "hppm/geometry/Validity.h"
#include "hppm/geometry/Verifier.h"
#include "hppm/io/ScenarioJson.h"
#include "hppm/method/Field.h"
#include "hppm/method/FieldFloor.h"
#include "hppm/model/Obstacle.h"
#include "hppm/model/Shape.h"

using namespace hppm;

Q_DECLARE_METATYPE(hppm::Obstacle)

namespace {

constexpr double kPi = std::numbers::pi;
// Random segments per shape and margin (the seam's verdict and clearance), and random swept motions (the
// verifier's certificate, the reference looking at kMotionPoses poses of each), each against the brute-force
// reference. The sanitizer build (CI's second pass, ~10x slower) runs fewer of the same trials: the full
// count took 97 s per row there, past QtTest's 300 s watchdog for the 12 rows of one function.
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_UNDEFINED__)
constexpr int kSegments = 200;
constexpr int kMotions = 80;
constexpr int kMotionPoses = 100;
#else
constexpr int kSegments = 600;
constexpr int kMotions = 150;
constexpr int kMotionPoses = 300;
#endif

Vec2 turn(const Vec2& v, double a) {
    return Vec2(std::cos(a) * v.x() - std::sin(a) * v.y(), std::sin(a) * v.x() + std::cos(a) * v.y());
}

// Whether segments [a, b] and [c, d] cross properly (strict orientation signs).
bool crosses(const Vec2& a, const Vec2& b, const Vec2& c, const Vec2& d) {
    auto orient = [](const Vec2& p, const Vec2& q, const Vec2& r) {
        return (q.x() - p.x()) * (r.y() - p.y()) - (q.y() - p.y()) * (r.x() - p.x());
    };
    return orient(a, b, c) * orient(a, b, d) < 0 && orient(c, d, a) * orient(c, d, b) < 0;
}

// What the reference knows of a segment's distance d to the shape: lo <= d <= hi (a wall's d may be
// negative: its skeleton's distance minus its half width), and `meets`: a sample of the segment is inside,
// or it crosses a wall's skeleton (then d <= 0).
struct RefDistance {
    double lo, hi;
    bool meets;
    double boundary;  // the distance to the nearest boundary (or skeleton) sample
    // The rule's verdicts at margin m: touching (distance - m <= 0 for sure), clear (> 0 for sure).
    bool touching(double m, double tol) const { return meets || hi - m < -tol; }
    bool clear(double m, double tol) const { return !meets && lo - m > tol; }
};

// The reference: boundary samples (for a wall, its skeleton's), the largest gap between neighbours, an inside
// test, and the amount the samples' distance is shifted by (a wall's half width).
struct Reference {
    std::vector<Vec2> samples;
    double spacing = 0;
    double offset = 0;
    std::function<bool(const Vec2&)> inside;
    std::optional<std::pair<Vec2, Vec2>> skeleton;  // a wall's

    RefDistance distance(const Vec2& a, const Vec2& b) const {
        double best = 1e300;
        for (const Vec2& q : samples) best = std::min(best, pointSegmentDistance(q, a, b));
        bool meets = skeleton && crosses(a, b, skeleton->first, skeleton->second);
        for (int k = 0; k <= 400 && !meets; ++k) meets = inside(a + (k / 400.0) * (b - a));
        return {meets ? -1e300 : best - 0.5 * spacing - offset,
                meets ? std::min(0.0, best - offset) : best - offset, meets, best};
    }
};

void finishSpacing(Reference& r, bool closed) {
    const size_t n = r.samples.size();
    for (size_t i = 0; i + (closed ? 0 : 1) < n; ++i)
        r.spacing = std::max(r.spacing, (r.samples[(i + 1) % n] - r.samples[i]).norm());
}

Reference referenceOf(const Obstacle& o) {
    Reference r;
    const int N = 20000;
    switch (o.shape) {
        case Shape::Circle:
        case Shape::Superellipse: {
            // Rays from the centre, uniform in angle, in the shape's own axes; then turned.
            const double a = o.shape == Shape::Circle ? o.radius : o.semiAxes.x();
            const double b = o.shape == Shape::Circle ? o.radius : o.semiAxes.y();
            const int e = o.shape == Shape::Circle ? 2 : o.exponent;
            for (int i = 0; i < N; ++i) {
                const double t = 2 * kPi * i / N, c = std::cos(t), s = std::sin(t);
                const double rad =
                    std::pow(std::pow(std::abs(c) / a, e) + std::pow(std::abs(s) / b, e), -1.0 / e);
                r.samples.push_back(o.center + turn(rad * Vec2(c, s), o.angle));
            }
            finishSpacing(r, true);
            r.inside = [o, a, b, e](const Vec2& p) {
                const Vec2 l = turn(p - o.center, -o.angle);
                return std::pow(std::abs(l.x()) / a, e) + std::pow(std::abs(l.y()) / b, e) < 1.0;
            };
            break;
        }
        case Shape::Wall: {
            const Vec2 p = o.vertices[0], q = o.vertices[1];
            for (int i = 0; i <= N; ++i) r.samples.push_back(p + (static_cast<double>(i) / N) * (q - p));
            finishSpacing(r, false);
            r.offset = 0.5 * o.thickness;
            r.skeleton = std::make_pair(p, q);
            r.inside = [](const Vec2&) { return false; };  // the skeleton's distance minus the width decides
            break;
        }
        case Shape::Polygon: {
            const size_t n = o.vertices.size();
            for (size_t k = 0; k < n; ++k) {
                const Vec2 p = o.vertices[k], q = o.vertices[(k + 1) % n];
                for (int i = 0; i < N / static_cast<int>(n); ++i)
                    r.samples.push_back(p + (static_cast<double>(i) * static_cast<double>(n) / N) * (q - p));
            }
            finishSpacing(r, true);
            const std::vector<Vec2> v = o.vertices;
            r.inside = [v](const Vec2& p) {  // even-odd ray casting
                bool in = false;
                for (size_t i = 0, j = v.size() - 1; i < v.size(); j = i++) {
                    if ((v[i].y() > p.y()) != (v[j].y() > p.y()) &&
                        p.x() < (v[j].x() - v[i].x()) * (p.y() - v[i].y()) / (v[j].y() - v[i].y()) + v[i].x())
                        in = !in;
                }
                return in;
            };
            break;
        }
    }
    return r;
}

Obstacle superellipse(Vec2 c, Vec2 h, int e, double angle) {
    Obstacle o;
    o.name.push_back('S');  // (assigning a literal trips a GCC 12 -Wrestrict false positive)
    o.shape = Shape::Superellipse;
    o.center = c;
    o.semiAxes = h;
    o.exponent = e;
    o.angle = angle;
    return o;
}
Obstacle wall(Vec2 a, Vec2 b, double thickness) {
    Obstacle o;
    o.name.push_back('W');  // (assigning a literal trips a GCC 12 -Wrestrict false positive)
    o.shape = Shape::Wall;
    o.vertices = {a, b};
    o.thickness = thickness;
    return o;
}
Obstacle polygon(std::vector<Vec2> v) {
    Obstacle o;
    o.name.push_back('P');  // (assigning a literal trips a GCC 12 -Wrestrict false positive)
    o.shape = Shape::Polygon;
    o.vertices = std::move(v);
    return o;
}

// A link from base at absolute angle th: the one-link arm whose segment is [base, base + len (cos, sin)].
Arm oneLink(const Vec2& base, double len) {
    return Arm(base, {Link{"L1", len, -1}});
}

// A random segment near the shape: half of them start next to its boundary.
template <class Rng>
std::pair<Vec2, double> randomLink(const Obstacle& o, const Reference& ref, Rng& rng, double& len) {
    std::uniform_real_distribution<double> u(0, 1);
    const Box2 box = extents(o, 0.3);
    Vec2 base;
    if (u(rng) < 0.5) {
        const Vec2& q =
            ref.samples[static_cast<size_t>(u(rng) * static_cast<double>(ref.samples.size() - 1))];
        base = q + Vec2(u(rng) - 0.5, u(rng) - 0.5) * 0.3;
    } else {
        base = box.lo + Vec2(u(rng) * (box.hi - box.lo).x(), u(rng) * (box.hi - box.lo).y());
    }
    len = 0.05 + 1.2 * u(rng);
    return {base, 2 * kPi * u(rng)};
}

}  // namespace

class TestShapes : public QObject {
    Q_OBJECT

    static void addShapes() {
        QTest::addColumn<Obstacle>("obstacle");
        QTest::addColumn<double>("margin");
        const std::vector<std::pair<const char*, Obstacle>> shapes{
            {"turned box (e=16)", superellipse(Vec2(1.0, 0.5), Vec2(0.6, 0.2), 16, 0.6)},
            {"turned superellipse (e=4)", superellipse(Vec2(-0.4, 0.8), Vec2(0.3, 0.5), 4, -2.2)},
            {"wall of width 0", wall(Vec2(-0.5, -0.2), Vec2(0.7, 0.9), 0.0)},
            {"thick wall", wall(Vec2(0.2, -0.6), Vec2(1.4, -0.1), 0.15)},
            {"pentagon (ccw)",
             polygon({Vec2(0, 0), Vec2(0.8, -0.1), Vec2(1.1, 0.5), Vec2(0.5, 1.0), Vec2(-0.2, 0.6)})},
            {"triangle (cw)", polygon({Vec2(0.3, 0.3), Vec2(0.6, -0.5), Vec2(-0.4, -0.2)})},
        };
        for (const auto& [name, o] : shapes) {
            for (const double m : {0.0, 0.07})
                QTest::newRow(qPrintable(QStringLiteral("%1, margin %2").arg(QLatin1String(name)).arg(m)))
                    << o << m;
        }
    }

private slots:
    void seamAgreesWithBruteForce_data() { addShapes(); }
    // The seam's verdict (isValid), its clearance and the exact distance's bounds (segmentDistance) bracket
    // the reference; a segment the reference says touches is never valid, one it says is clear always is.
    void seamAgreesWithBruteForce() {
        QFETCH(Obstacle, obstacle);
        QFETCH(double, margin);
        QVERIFY(!checkShape(obstacle, "o"));
        const Reference ref = referenceOf(obstacle);
        std::mt19937 rng(7);
        const double tol = 1e-9;
        int touching = 0, clear = 0, undecided = 0;
        for (int trial = 0; trial < kSegments; ++trial) {
            double len;
            const auto [base, th] = randomLink(obstacle, ref, rng, len);
            const Arm arm = oneLink(base, len);
            const Vec w = Vec::Constant(1, th);
            const Vec2 a = base, b = base + len * Vec2(std::cos(th), std::sin(th));
            const RefDistance rd = ref.distance(a, b);
            const double lo = rd.lo, hi = rd.hi;
            const Validity v(arm, {obstacle}, margin);
            const bool valid = v.isValid(w);
            if (rd.touching(margin, tol)) {
                ++touching;
                QVERIFY2(!valid,
                         qPrintable(QStringLiteral("trial %1: the reference touches (%2), the seam says "
                                                   "valid")
                                        .arg(trial)
                                        .arg(hi - margin)));
            } else if (rd.clear(margin, tol)) {
                ++clear;
                QVERIFY2(valid, qPrintable(QStringLiteral("trial %1: the reference is clear by %2, the seam "
                                                          "says blocked")
                                               .arg(trial)
                                               .arg(lo - margin)));
            } else {
                ++undecided;
            }
            const ClearanceAt c = v.clearance(w);
            QVERIFY2(c.clearance <= std::max(hi, 0.0) - margin + tol,
                     qPrintable(QStringLiteral("trial %1: clearance %2 above the reference's %3")
                                    .arg(trial)
                                    .arg(c.clearance)
                                    .arg(hi - margin)));
            QVERIFY2(c.clearance + margin + c.errorBound >= std::max(lo, 0.0) - tol,
                     qPrintable(QStringLiteral("trial %1: upper bound %2 below the reference's %3")
                                    .arg(trial)
                                    .arg(c.clearance + margin + c.errorBound)
                                    .arg(lo)));
            QCOMPARE(valid, c.clearance > 0);
            const SegmentDistance d = segmentDistance(obstacle, a, b);
            QVERIFY(d.lower <= std::max(hi, 0.0) + tol);
            QVERIFY(d.upper >= std::max(lo, 0.0) - tol);
            if (rd.meets || hi < -tol) QVERIFY(d.intersects);
            if (rd.clear(0.0, tol)) QVERIFY(!d.intersects);
        }
        qInfo(
            "%d segments: %d touching, %d clear, %d within the reference's sampling error (%zu boundary "
            "samples, spacing %.2g)",
            kSegments, touching, clear, undecided, ref.samples.size(), ref.spacing);
        // Both verdicts are exercised: at least a sixth of the segments each (100 of 600).
        QVERIFY(touching > kSegments / 6 && clear > kSegments / 6);
    }

    void verifierNeverCertifiesATouch_data() { addShapes(); }
    // A link swinging through a small angle: the reference samples the motion densely. A motion it sees touch
    // is never certified; one clear by more than the sampling error always is.
    void verifierNeverCertifiesATouch() {
        QFETCH(Obstacle, obstacle);
        QFETCH(double, margin);
        const Reference ref = referenceOf(obstacle);
        std::mt19937 rng(11);
        std::uniform_real_distribution<double> u(-0.4, 0.4);
        int touching = 0, clear = 0;
        for (int trial = 0; trial < kMotions; ++trial) {
            double len;
            const auto [base, th] = randomLink(obstacle, ref, rng, len);
            const double sweep = u(rng);
            const int rows = 1 + static_cast<int>(std::ceil(std::abs(sweep) / 0.05));
            std::vector<Vec> path;
            for (int k = 0; k <= rows; ++k) path.push_back(Vec::Constant(1, th + sweep * k / rows));
            VerifyOptions opts;
            opts.margin = margin;
            const VerifyResult r = verifyPath(oneLink(base, len), {obstacle}, path, nullptr, nullptr, opts);
            const int S = kMotionPoses;
            double worstHi = 1e300, worstLo = 1e300;
            bool meets = false;
            for (int k = 0; k <= S; ++k) {
                const double a = th + sweep * k / S;
                const RefDistance rd = ref.distance(base, base + len * Vec2(std::cos(a), std::sin(a)));
                worstHi = std::min(worstHi, rd.hi);
                worstLo = std::min(worstLo, rd.lo);
                meets = meets || rd.meets;
            }
            // Between two motion samples the link's tip moves len * |sweep| / S.
            const double slack = len * std::abs(sweep) / S;
            if (meets || worstHi - margin < -1e-9) {
                ++touching;
                QVERIFY2(!r.collisionFree,
                         qPrintable(QStringLiteral("trial %1: certified, the reference touches "
                                                   "by %2")
                                        .arg(trial)
                                        .arg(worstHi - margin)));
            } else if (!meets && worstLo - slack - margin > 1e-6) {
                ++clear;
                QVERIFY2(r.collisionFree,
                         qPrintable(QStringLiteral("trial %1: not certified (%2), the reference "
                                                   "is clear by %3")
                                        .arg(trial)
                                        .arg(QString::fromStdString(r.reason))
                                        .arg(worstLo - slack - margin)));
            }
        }
        qInfo("%d motions: %d touching, %d clear", kMotions, touching, clear);
        QVERIFY(touching > kMotions * 2 / 15 && clear > kMotions * 2 / 15);  // 20 of 150
    }

    void implicitFunctionHasTheShapesSign_data() { addShapes(); }
    // The field's implicit function C (ImplicitObstacle, inflated by the margin): negative inside, positive
    // outside, and its gradient is C's (central differences) where it is smooth.
    void implicitFunctionHasTheShapesSign() {
        QFETCH(Obstacle, obstacle);
        QFETCH(double, margin);
        // A superellipse's field inflates it by scaling (semi-axes a + m, b + m), not by an offset: its sign
        // is that shape's. The others' zero set is the exact offset by m.
        Obstacle zeroSet = obstacle;
        double offset = margin;
        if (obstacle.shape == Shape::Superellipse) {
            zeroSet.semiAxes += Vec2::Constant(margin);
            offset = 0;
        }
        const Reference ref = referenceOf(zeroSet);
        const ImplicitObstacle f = ImplicitObstacle::from(obstacle, margin);
        std::mt19937 rng(5);
        std::uniform_real_distribution<double> u(0, 1);
        const Box2 box = extents(obstacle, 0.5);
        int inside = 0, outside = 0, gradients = 0;
        for (int trial = 0; trial < 3000; ++trial) {
            const Vec2 p = box.lo + Vec2(u(rng) * (box.hi - box.lo).x(), u(rng) * (box.hi - box.lo).y());
            const RefDistance rd = ref.distance(p, p);
            double gx, gy;
            const double c = f.valueGrad(p.x(), p.y(), gx, gy);
            QCOMPARE(c, f.value(p.x(), p.y()));
            // Strictly inside (clear of the boundary by more than the sampling error) and strictly outside.
            if ((rd.meets && rd.boundary > ref.spacing) || (!rd.meets && rd.hi - offset < -1e-9)) {
                ++inside;
                QVERIFY2(c < 0, qPrintable(QStringLiteral("C = %1 inside (%2)").arg(c).arg(rd.hi - offset)));
            } else if (rd.clear(offset, 1e-9)) {
                ++outside;
                QVERIFY2(c > 0, qPrintable(QStringLiteral("C = %1 outside (%2)").arg(c).arg(rd.lo - offset)));
                if (rd.lo - offset > 1e-3) {
                    ++gradients;
                    const double h = 1e-6;
                    const double nx = (f.value(p.x() + h, p.y()) - f.value(p.x() - h, p.y())) / (2 * h);
                    const double ny = (f.value(p.x(), p.y() + h) - f.value(p.x(), p.y() - h)) / (2 * h);
                    const double scale = 1.0 + std::hypot(gx, gy);
                    QVERIFY2(std::abs(nx - gx) <= 1e-5 * scale && std::abs(ny - gy) <= 1e-5 * scale,
                             qPrintable(QStringLiteral("gradient (%1, %2), differences (%3, %4)")
                                            .arg(gx)
                                            .arg(gy)
                                            .arg(nx)
                                            .arg(ny)));
                }
            }
        }
        qInfo("3000 points: %d inside, %d outside (%d gradients)", inside, outside, gradients);
        QVERIFY(outside > 500 && gradients > 500);
        if (obstacle.shape != Shape::Wall || obstacle.thickness + margin > 0) QVERIFY(inside > 50);
        if (obstacle.shape == Shape::Wall && obstacle.thickness + margin == 0)
            QCOMPARE(inside, 0);  // C = d^2
    }

    void fieldKernelIsTheImplicitFunction_data() { addShapes(); }
    // The field's kernels (FieldModel, two singular points at a time plus an odd last one) compute each
    // shape's implicit function C and its gradient as the obstacle's own scalar valueGrad does: the pair
    // values and dW/dw of a one-link arm with 3 points (k / 3 of the link) against the sum of -P / C^2 grad C
    // . dp/dw over the points, from valueGrad at the points, at 2000 random poses near the shape.
    void fieldKernelIsTheImplicitFunction() {
        QFETCH(Obstacle, obstacle);
        QFETCH(double, margin);
        obstacle.repulsion = 0.3;
        std::mt19937 rng(17);
        std::uniform_real_distribution<double> u(0, 1);
        const Box2 box = extents(obstacle, 0.4);
        const Vec2 size = box.hi - box.lo;
        int compared = 0;
        double worst = 0;
        for (int trial = 0; trial < 2000; ++trial) {
            const Vec2 base = box.lo + Vec2(u(rng) * size.x(), u(rng) * size.y());
            const double len = 0.2 + 0.6 * u(rng), th = 2 * kPi * u(rng);
            const FieldModel f(oneLink(base, len), {obstacle}, {3}, margin);
            const ImplicitObstacle& o = f.obstacles()[0];  // with the field's floor for thin walls
            FieldScratch sc(f);
            double grad = 0, pairs[3];
            FieldOut out;
            out.grad = &grad;
            out.pairs = pairs;
            f.eval(&th, sc, out);
            double want = 0, scale = 0;
            bool nearPole = false;
            for (int k = 1; k <= 3; ++k) {
                const double r = k * len / 3;
                const Vec2 p = base + r * Vec2(std::cos(th), std::sin(th));
                double gx, gy;
                const double c = o.valueGrad(p.x(), p.y(), gx, gy);
                nearPole = nearPole || std::abs(c) < 1e-6;
                QVERIFY2(std::abs(pairs[k - 1] - c) <= 1e-12 * (1 + std::abs(c)),
                         qPrintable(QStringLiteral("C %1, want %2").arg(pairs[k - 1]).arg(c)));
                const double term = -o.P / (c * c) * (gx * -r * std::sin(th) + gy * r * std::cos(th));
                want += term;
                scale += std::abs(term);
            }
            if (nearPole) continue;
            ++compared;
            worst = std::max(worst, std::abs(grad - want) / scale);
        }
        qInfo("%d poses compared, largest relative gradient difference %.3g", compared, worst);
        QVERIFY(compared > 1000);
        QVERIFY2(worst < 1e-9, qPrintable(QString::number(worst)));
    }

    void chainHorn_isOmplsBenchmark_data() {
        QTest::addColumn<int>("n");
        for (const int n : {10, 15, 20})
            QTest::newRow(qPrintable(QStringLiteral("chain-horn-%1").arg(n))) << n;
    }
    // The built-in rebuilt from the facts of OMPL's demos/KinematicChainBenchmark.cpp (createHornEnvironment,
    // main): links, walls, start and goal (OMPL's relative angles summed into ours); start and goal valid.
    void chainHorn_isOmplsBenchmark() {
        QFETCH(int, n);
        const io::ScenarioLoad l = io::loadScenario(QStringLiteral("chain-horn-%1").arg(n));
        QVERIFY2(l.ok(), l.error.c_str());
        const Scenario& s = *l.scenario;
        const double w = 1.0 / n, eps = std::log(n) / n;
        QCOMPARE(s.dof(), n);
        QCOMPARE(s.arm.base(), Vec2::Zero());
        for (int i = 0; i < n; ++i) {
            QCOMPARE(s.arm.link(i).parent, i - 1);
            // OMPL's validity checker adds a 0.001 stub beyond the tip, along the last link.
            QCOMPARE(s.arm.link(i).length, i + 1 < n ? w : w + 0.001);
        }
        std::vector<std::pair<Vec2, Vec2>> walls;
        for (const double sign : {-1.0, 1.0}) {
            const double scale = w * (1.0 - sign * kPi * eps);
            Vec2 p(w, sign * eps);
            double th = 0;
            for (int i = 0; i < n - 1; ++i) {
                th += kPi / n;
                const Vec2 q = p + scale * Vec2(std::cos(th), std::sin(th));
                walls.emplace_back(p, q);
                p = q;
            }
        }
        QCOMPARE(s.obstacles.size(), walls.size());
        for (size_t k = 0; k < walls.size(); ++k) {
            const Obstacle& o = s.obstacles[k];
            QCOMPARE(o.shape, Shape::Wall);
            QCOMPARE(o.thickness, 0.0);
            QVERIFY((o.vertices[0] - walls[k].first).norm() < 1e-12);
            QVERIFY((o.vertices[1] - walls[k].second).norm() < 1e-12);
        }
        double relStart = 0, relGoal = 0;
        for (int i = 0; i < n; ++i) {
            relStart += i == 0 ? 0.0 : kPi / n;
            relGoal += i == 0 ? kPi - 0.001 : 0.0;
            QVERIFY(std::abs(s.start[i] - relStart) < 1e-12);
            QVERIFY(std::abs(s.goal[i] - relGoal) < 1e-12);
        }
        const Validity v = Validity::forScenario(s);
        QVERIFY(v.isValid(s.start));
        QVERIFY(v.isValid(s.goal));
        // The horn is in the way: the straight joint-space motion from start to goal hits a wall.
        QVERIFY(!v.motionValid(s.start, s.goal));
        // OMPL's checker refuses a chain that crosses itself, and so does the built-in: left of the horn (no
        // wall there), link 3 crosses link 0 at (-0.058, 0) (links 1 up, 2 and 3 down, the rest left), valid
        // only without the rule.
        QVERIFY(s.arm.selfCollision());
        Vec folded = Vec::Constant(n, kPi);
        folded[1] = kPi / 2;
        folded[2] = -kPi / 3;
        folded[3] = -2 * kPi / 3;
        QVERIFY(!v.isValid(folded));
        Scenario free = s;
        free.arm = Arm(s.arm.base(), s.arm.links(), false);
        QVERIFY(Validity::forScenario(free).isValid(folded));
    }

    // A zero-width wall with no margin (OMPL's benchmarks) has no inside of its own (C = d^2 >= 0), so the
    // field gives it one of half-width kWallFieldFloor * the arm's length: the step guard's sign test sees a
    // singular point next to the segment. A thicker wall keeps its own width; the seam keeps the exact wall.
    void zeroWidthWallHasAFieldInside() {
        const Arm arm = oneLink(Vec2::Zero(), 1.0);  // one singular point, at the tip (1, 0) at w = 0
        const double floor = kWallFieldFloor * arm.totalLength();
        const Vec w = Vec::Zero(1);
        auto tipValue = [&](const Obstacle& o) {
            const FieldModel f(arm, {o}, {1}, 0.0);
            FieldScratch sc;
            sc.resize(f);
            double c = 0;
            f.pairValues(w.data(), sc, &c);
            return c;
        };
        for (const double gap : {0.2, 0.6, 0.95}) {
            // A vertical wall `gap` floors beside the tip: inside the field's floor, yet valid.
            const Obstacle near = wall(Vec2(1 + gap * floor, -0.5), Vec2(1 + gap * floor, 0.5), 0.0);
            QVERIFY(Validity(arm, {near}, 0.0).isValid(w));
            const double c = tipValue(near);
            QVERIFY2(c < 0, qPrintable(QStringLiteral("gap %1 floor: C = %2").arg(gap).arg(c)));
            QCOMPARE(c, std::pow(gap * floor, 2) - floor * floor);
        }
        QVERIFY(tipValue(wall(Vec2(1 + 2 * floor, -0.5), Vec2(1 + 2 * floor, 0.5), 0.0)) > 0);
        // A wall thicker than the floor: its own half width.
        const double t = 6 * floor;
        const double c = tipValue(wall(Vec2(1 + 2 * floor, -0.5), Vec2(1 + 2 * floor, 0.5), t));
        QCOMPARE(c, std::pow(2 * floor, 2) - std::pow(t / 2, 2));
    }

    // Each new shape writes and reads back identical, and validation names the bad key.
    void fileRoundTrip() {
        Scenario s = io::loadScenario(QStringLiteral("case1")).scenario.value();
        s.obstacles = {superellipse(Vec2(2.5, 1.5), Vec2(0.4, 0.1), 16, 0.3),
                       wall(Vec2(3, -1), Vec2(3.5, 0), 0), wall(Vec2(-1, 2), Vec2(0, 2.5), 0.05),
                       polygon({Vec2(-2, -2), Vec2(-1.5, -2.2), Vec2(-1.2, -1.5), Vec2(-1.9, -1.4)})};
        for (size_t k = 0; k < s.obstacles.size(); ++k) {
            s.obstacles[k].name = QStringLiteral("O%1").arg(k).toStdString();
            s.obstacles[k].repulsion = 0.01 * static_cast<double>(k + 1);
        }
        const QByteArray json = io::toJson(s);
        const io::ScenarioLoad back = io::parseScenario(json, "round trip", false);
        QVERIFY2(back.ok(), back.error.c_str());
        QVERIFY(io::identical(s, *back.scenario));
        QCOMPARE(io::toJson(*back.scenario), json);
        // A superellipse without an angle is written as before the angle existed.
        Scenario plain = s;
        plain.obstacles = {superellipse(Vec2(2.5, 1.5), Vec2(0.4, 0.1), 4, 0.0)};
        QVERIFY(!io::toJson(plain).contains("angle"));
    }
};

QTEST_APPLESS_MAIN(TestShapes)
#include "tst_shapes.moc"
