// Tip targets (issue #20): the IK reaches the target (2, 3 and 5 links, with a heading), never returns a pose
// in collision or outside the limits (checked by plain geometry: link ends from the angles, point-segment
// distances to the circles, orientation tests for crossing links, the limits from the arm — not the seam),
// picks the nearest valid solution (against a brute-force sample of the solutions), says why a target has no
// pose, and the file keeps the target (round trip).

#include <QtTest>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>

#include "hppm/geometry/TipGoal.h"
#include "hppm/io/ScenarioJson.h"

using namespace hppm;

namespace {

constexpr double kPi = std::numbers::pi;

Arm chainArm(const std::vector<double>& lengths, const std::vector<std::optional<JointRange>>& limits = {},
             bool self = false) {
    std::vector<Link> links;
    for (size_t i = 0; i < lengths.size(); ++i) {
        links.emplace_back(QStringLiteral("L%1").arg(i + 1).toStdString(), lengths[i],
                           static_cast<int>(i) - 1, i < limits.size() ? limits[i] : std::nullopt);
    }
    return Arm(Vec2::Zero(), links, self);
}

Obstacle circle(const char* name, Vec2 c, double r) {
    Obstacle o;
    o.name = name;
    o.shape = Shape::Circle;
    o.center = c;
    o.radius = r;
    return o;
}

// Plain forward kinematics of a chain (every link on the previous one's tip).
std::vector<Vec2> joints(const Arm& arm, const Vec& w) {
    std::vector<Vec2> p{arm.base()};
    for (int i = 0; i < arm.size(); ++i)
        p.push_back(p.back() + arm.link(i).length * Vec2(std::cos(w[i]), std::sin(w[i])));
    return p;
}

double pointSegment(const Vec2& c, const Vec2& a, const Vec2& b) {
    const Vec2 d = b - a;
    const double t = std::clamp((c - a).dot(d) / d.squaredNorm(), 0.0, 1.0);
    return (a + t * d - c).norm();
}

double cross(const Vec2& a, const Vec2& b, const Vec2& c) {
    return (b - a).x() * (c - a).y() - (b - a).y() * (c - a).x();
}

// Why pose w of a chain is invalid by plain geometry ("" = valid): circles with the margin, the limits on the
// relative angles, and (when on) non-adjacent links properly crossing.
QString plainProblem(const Arm& arm, const std::vector<Obstacle>& obs, double margin, const Vec& w) {
    const std::vector<Vec2> p = joints(arm, w);
    for (int i = 0; i < arm.size(); ++i) {
        for (const Obstacle& o : obs) {
            if (pointSegment(o.center, p[i], p[i + 1]) <= o.radius + margin)
                return QStringLiteral("link %1 touches %2").arg(i).arg(QString::fromStdString(o.name));
        }
        if (const auto& l = arm.link(i).limits) {
            const double r = i == 0 ? w[0] : w[i] - w[i - 1];
            if (!(r > l->lo && r < l->hi)) return QStringLiteral("joint %1 = %2 outside").arg(i).arg(r);
        }
    }
    for (int i = 0; arm.selfCollision() && i < arm.size(); ++i) {
        for (int j = i + 2; j < arm.size(); ++j) {
            const bool crosses = cross(p[i], p[i + 1], p[j]) * cross(p[i], p[i + 1], p[j + 1]) < 0 &&
                                 cross(p[j], p[j + 1], p[i]) * cross(p[j], p[j + 1], p[i + 1]) < 0;
            if (crosses) return QStringLiteral("links %1 and %2 cross").arg(i).arg(j);
        }
    }
    return {};
}

// A target inside the annulus the chain reaches, away from its rims.
Vec2 reachable(std::mt19937& rng, const Arm& arm) {
    double sum = 0, longest = 0;
    for (const Link& l : arm.links()) {
        sum += l.length;
        longest = std::max(longest, l.length);
    }
    const double lo = std::max(0.0, 2 * longest - sum) + 0.05, hi = sum - 0.05;
    std::uniform_real_distribution<double> u(0, 1);
    const double d = lo + (hi - lo) * u(rng), a = 2 * kPi * u(rng);
    return d * Vec2(std::cos(a), std::sin(a));
}

Vec randomPose(std::mt19937& rng, int v) {
    std::uniform_real_distribution<double> u(-kPi, kPi);
    Vec w(v);
    for (int i = 0; i < v; ++i) w[i] = u(rng);
    return w;
}

double wrap(double a) {
    return a - 2 * kPi * std::round(a / (2 * kPi));
}

Scenario tipScenario() {
    Scenario s;
    s.name = "tip";
    s.arm = chainArm({1.2, 1.0, 0.7}, {std::nullopt, JointRange{-2.5, 2.5}, JointRange{-2.5, 2.5}});
    s.start = Vec::Zero(3);
    s.goal = Vec::Zero(3);
    s.via = {Vec::Zero(3)};
    s.obstacles = {circle("C1", Vec2(0.4, 1.6), 0.3)};
    s.obstacles[0].repulsion = -0.1;
    s.planner.pointsPerLink = {5, 5, 5};
    TipTarget via{Vec2(1.5, 1.2), std::nullopt, std::nullopt};
    TipTarget goal{Vec2(-1.0, 1.4), 2.0, 2};
    s.tips = {via, goal};
    return s;
}

}  // namespace

class TipGoalTest : public QObject {
    Q_OBJECT
private slots:
    void reachesTheTarget_data() {
        QTest::addColumn<int>("links");
        QTest::addColumn<bool>("heading");
        QTest::newRow("2 links") << 2 << false;
        QTest::newRow("3 links") << 3 << false;
        QTest::newRow("5 links") << 5 << false;
        QTest::newRow("3 links, heading") << 3 << true;
        QTest::newRow("5 links, heading") << 5 << true;
    }
    void reachesTheTarget() {
        QFETCH(int, links);
        QFETCH(bool, heading);
        const std::vector<double> all{1.0, 0.9, 0.8, 0.6, 0.5};
        const Arm arm = chainArm(std::vector<double>(all.begin(), all.begin() + links));
        const Validity v(arm, {}, 0);
        std::mt19937 rng(7);
        int reached = 0;
        for (int trial = 0; trial < 40; ++trial) {
            const Vec start = randomPose(rng, links);
            TipTarget t{reachable(rng, arm), std::nullopt, std::nullopt};
            if (heading) {
                // A heading the chain can take there: the last link's angle at some pose that reaches it.
                const Vec w = randomPose(rng, links);
                t.tip = joints(arm, w).back();
                t.heading = wrap(w[links - 1] + 0.5);  // any angle; the wrist point must still be reachable
                const Vec2 wrist =
                    t.tip - arm.link(links - 1).length * Vec2(std::cos(*t.heading), std::sin(*t.heading));
                double sum = 0;
                for (int i = 0; i + 1 < links; ++i) sum += arm.link(i).length;
                if (wrist.norm() > sum - 0.05 || wrist.norm() < 0.05) continue;
            }
            const TipChoice c = solveTipTarget(v, t, start, "goal");
            QVERIFY2(c.pose, c.issue ? c.issue->text().c_str() : "no pose");
            QVERIFY2((joints(arm, *c.pose).back() - t.tip).norm() < 1e-9,
                     qPrintable(QStringLiteral("trial %1: tip error %2")
                                    .arg(trial)
                                    .arg((joints(arm, *c.pose).back() - t.tip).norm())));
            if (heading) QVERIFY(std::abs(wrap((*c.pose)[links - 1] - *t.heading)) < 1e-9);
            QCOMPARE(c.distance, (*c.pose - start).norm());
            ++reached;
        }
        QVERIFY(reached >= 20);
    }

    void neverReturnsAPoseInCollisionOrOutsideTheLimits_data() {
        QTest::addColumn<int>("links");
        QTest::addColumn<bool>("self");
        QTest::newRow("3 links") << 3 << false;
        QTest::newRow("5 links") << 5 << false;
        QTest::newRow("5 links, self-collision") << 5 << true;
    }
    void neverReturnsAPoseInCollisionOrOutsideTheLimits() {
        QFETCH(int, links);
        QFETCH(bool, self);
        const std::vector<double> all{1.0, 0.9, 0.8, 0.6, 0.5};
        std::vector<std::optional<JointRange>> limits{JointRange{-1.0, 2.5}};
        for (int i = 1; i < links; ++i) limits.push_back(JointRange{-2.2, 2.0});
        const Arm arm = chainArm(std::vector<double>(all.begin(), all.begin() + links), limits, self);
        const std::vector<Obstacle> obs{circle("C1", Vec2(1.1, 0.9), 0.35),
                                        circle("C2", Vec2(-0.6, 1.3), 0.3)};
        const double margin = 0.05;
        const Validity v(arm, obs, margin);
        std::mt19937 rng(11);
        int poses = 0, refused = 0;
        for (int trial = 0; trial < 120; ++trial) {
            Vec start = Vec::Zero(links);
            start[0] = -0.5;  // along the arm's reach below the obstacles, inside every limit
            QVERIFY(plainProblem(arm, obs, margin, start).isEmpty());
            TipTarget t{reachable(rng, arm), std::nullopt, std::nullopt};
            if (trial % 20 == 0)
                t.tip = obs[static_cast<size_t>(trial / 20) % 2].center;  // only in collision
            const TipChoice c = solveTipTarget(v, t, start, "goal");
            if (!c.pose) {
                ++refused;
                QVERIFY(c.issue);
                QCOMPARE(c.issue->field, std::string("goal.tip"));
                continue;
            }
            ++poses;
            const QString why = plainProblem(arm, obs, margin, *c.pose);
            QVERIFY2(why.isEmpty(), qPrintable(QStringLiteral("trial %1: %2").arg(trial).arg(why)));
            QVERIFY((joints(arm, *c.pose).back() - t.tip).norm() < 1e-9);
        }
        QVERIFY2(poses >= 40 && refused >= 3,
                 qPrintable(QStringLiteral("%1 poses, %2 refused").arg(poses).arg(refused)));
    }

    // Two links: a target has two solutions (elbow up / down). A brute-force grid over both angles keeps the
    // points whose tip is within one grid step of the target and that are valid by plain geometry; the IK
    // must choose the same solution, as near.
    void picksTheNearestValidSolution_bruteForce() {
        const Arm arm = chainArm({1.0, 0.8}, {JointRange{-2.8, 2.8}, JointRange{-2.6, 2.6}});
        const std::vector<Obstacle> obs{circle("C1", Vec2(0.2, 0.9), 0.25)};
        const Validity v(arm, obs, 0.02);
        std::mt19937 rng(3);
        const int n = 900;
        const double step = 2 * kPi / n, tol = 1.9 * step;
        int compared = 0, farther = 0;
        for (int trial = 0; trial < 24; ++trial) {
            const Vec start = Vec2(std::uniform_real_distribution<double>(-1.0, 1.0)(rng), 0.3);
            if (!plainProblem(arm, obs, 0.02, start).isEmpty()) continue;
            const TipTarget t{reachable(rng, arm), std::nullopt, std::nullopt};
            Vec best;
            double bestD = 1e9, nearestAny = 1e9;
            for (int i = 0; i < n; ++i) {
                for (int j = 0; j < n; ++j) {
                    const Vec2 g(-kPi + i * step, -kPi + j * step);
                    const Vec2 tip = arm.link(0).length * Vec2(std::cos(g[0]), std::sin(g[0])) +
                                     arm.link(1).length * Vec2(std::cos(g[1]), std::sin(g[1]));
                    if ((tip - t.tip).norm() > tol) continue;
                    // Every representative of the two angles within a turn of the start's (limits are on
                    // the relative angle, so the nearest one may be outside while another is inside).
                    for (int k0 = -1; k0 <= 1; ++k0) {
                        for (int k1 = -1; k1 <= 1; ++k1) {
                            const Vec2 a(start[0] + wrap(g[0] - start[0]) + 2 * kPi * k0,
                                         start[1] + wrap(g[1] - start[1]) + 2 * kPi * k1);
                            const double d = std::hypot(a[0] - start[0], a[1] - start[1]);
                            const Vec w = a;
                            nearestAny = std::min(nearestAny, d);
                            if (d < bestD && plainProblem(arm, obs, 0.02, w).isEmpty()) {
                                bestD = d;
                                best = w;
                            }
                        }
                    }
                }
            }
            const TipChoice c = solveTipTarget(v, t, start, "goal");
            if (best.size() == 0) {
                QVERIFY2(!c.pose, "the IK found a pose the brute force did not");
                continue;
            }
            QVERIFY2(c.pose, c.issue ? c.issue->text().c_str() : "");
            QVERIFY2((*c.pose - best).lpNorm<Eigen::Infinity>() < 0.05,
                     qPrintable(QStringLiteral("trial %1: IK %2 %3, brute force %4 %5")
                                    .arg(trial)
                                    .arg((*c.pose)[0])
                                    .arg((*c.pose)[1])
                                    .arg(best[0])
                                    .arg(best[1])));
            ++compared;
            farther += bestD > nearestAny + 0.1;  // the nearest solution was invalid
        }
        QVERIFY2(
            compared >= 15 && farther >= 2,
            qPrintable(
                QStringLiteral("%1 compared, %2 with the nearer one invalid").arg(compared).arg(farther)));
    }

    // Three links: the solutions are a curve. Sampled by the first angle (the other two in closed form, both
    // elbows), the nearest valid sample (with the IK's padding as the margin) bounds the IK's distance; the
    // IK must be as near, to the sampling's resolution.
    void picksTheNearestOnARedundantArm_bruteForce() {
        const Arm arm = chainArm({1.0, 0.8, 0.6});
        const std::vector<Obstacle> obs{circle("C1", Vec2(0.9, 0.9), 0.3)};
        const Validity v(arm, obs, 0);
        std::mt19937 rng(5);
        int compared = 0;
        for (int trial = 0; trial < 16; ++trial) {
            const Vec start = Eigen::Vector3d(-0.4, -0.2, 0.3);
            const TipTarget t{reachable(rng, arm), std::nullopt, std::nullopt};
            double bestD = 1e9;
            const int n = 20000;
            for (int i = 0; i < n; ++i) {
                const double a = -kPi + 2 * kPi * i / n;
                const Vec2 e = Vec2(std::cos(a), std::sin(a)), d = t.tip - e;
                const double L2 = 0.8, L3 = 0.6, r = d.norm();
                if (r > L2 + L3 || r < L2 - L3) continue;
                const double phi = std::atan2(d.y(), d.x()), c = (r * r + L2 * L2 - L3 * L3) / (2 * r * L2);
                for (double sgn : {-1.0, 1.0}) {
                    const double q2 = phi + sgn * std::acos(std::clamp(c, -1.0, 1.0));
                    const Vec2 k = e + L2 * Vec2(std::cos(q2), std::sin(q2));
                    const double q3 = std::atan2(t.tip.y() - k.y(), t.tip.x() - k.x());
                    Vec w(3);
                    w << a, q2, q3;
                    for (int j = 0; j < 3; ++j) w[j] = start[j] + wrap(w[j] - start[j]);
                    // The IK keeps its padding from the obstacle when it can (tipPadding): the same rule
                    // here.
                    if (plainProblem(arm, obs, tipPadding(arm), w).isEmpty())
                        bestD = std::min(bestD, (w - start).norm());
                }
            }
            const TipChoice ch = solveTipTarget(v, t, start, "goal");
            if (bestD > 1e8) continue;
            QVERIFY2(ch.pose, ch.issue ? ch.issue->text().c_str() : "");
            QVERIFY2(ch.distance <= bestD + 2e-3 && ch.distance >= bestD - 2e-3,
                     qPrintable(QStringLiteral("trial %1: IK %2 rad, brute force %3 rad")
                                    .arg(trial)
                                    .arg(ch.distance)
                                    .arg(bestD)));
            ++compared;
        }
        QVERIFY(compared >= 12);
    }

    void badTargets_sayWhy_data() {
        QTest::addColumn<double>("x");
        QTest::addColumn<double>("y");
        QTest::addColumn<double>("heading");  // NaN = none
        QTest::addColumn<QString>("message");
        const double none = std::nan("");
        QTest::newRow("beyond the reach") << 4.0 << 0.0 << none
                                          << "goal.tip: [4, 0] is out of reach: the tip of L3 reaches 0 to "
                                             "2.4 from the arm's base [0, 0], this point is 4 away";
        QTest::newRow("heading") << 0.0 << 2.3 << 0.0
                                 << "goal.tip: [0, 2.3] is out of reach: with heading 0 rad the base of L3 "
                                    "would be at [-0.6, 2.3]";
        QTest::newRow("in an obstacle")
            << 0.4 << 1.6 << none
            << "goal.tip: [0.4, 1.6] is reachable only in collision: the nearest such pose [";
        QTest::newRow("outside the limits")
            << 0.0 << -1.9 << none << "goal.tip: [0, -1.9] is reachable only outside the joint limits";
    }
    void badTargets_sayWhy() {
        QFETCH(double, x);
        QFETCH(double, y);
        QFETCH(double, heading);
        QFETCH(QString, message);
        Scenario s = tipScenario();
        s.arm = chainArm({1.0, 0.8, 0.6}, {JointRange{-0.5, 3.0}});
        s.via.clear();
        s.tips = {TipTarget{Vec2(x, y), std::isnan(heading) ? std::nullopt : std::optional<double>(heading),
                            std::nullopt}};
        const auto issue = resolveTipTargets(s);
        QVERIFY(issue);
        QVERIFY2(QString::fromStdString(issue->text()).startsWith(message), issue->text().c_str());
        QCOMPARE(s.goal.size(), 3);  // a pose to draw all the same
    }

    void scenario_solvesInPathOrder_andTheFileKeepsTheTargets() {
        Scenario s = tipScenario();
        QVERIFY(!resolveTipTargets(s));
        QVERIFY((joints(s.arm, s.via[0]).back() - Vec2(1.5, 1.2)).norm() < 1e-9);
        QVERIFY((joints(s.arm, s.goal).back() - Vec2(-1.0, 1.4)).norm() < 1e-9);
        QVERIFY(std::abs(wrap(s.goal[2] - 2.0)) < 1e-9);
        // The goal's pose is the nearest the via pose, not the start: a fresh solve from the via pose agrees.
        const TipChoice fromVia = solveTipTarget(Validity::forScenario(s), *s.goalTip(), s.via[0], "goal");
        QVERIFY(fromVia.pose && (*fromVia.pose - s.goal).norm() < 1e-12);
        QVERIFY(describeTipChoice(s, 1).find("rad from via[0]") != std::string::npos);
        QVERIFY(describeTipChoice(s, 0).find("from the start") != std::string::npos);

        const QByteArray json = io::toJson(s);
        QVERIFY2(json.contains("\"goal\": {\"tip\": [-1, 1.4], \"heading\": 2, \"link\": \"L3\"}"),
                 json.constData());
        QVERIFY2(json.contains("{\"tip\": [1.5, 1.2]}"), json.constData());
        const io::ScenarioLoad back = io::parseScenario(json, "round-trip");
        QVERIFY2(back.ok(), back.error.c_str());
        QVERIFY(io::identical(*back.scenario, s));
        QCOMPARE(io::toJson(*back.scenario), json);
        // The targets are part of the scenario: the same poses without them, or with one moved, are another
        // (the studio's "modified" and the autosave compare with identical()).
        Scenario noTargets = s;
        noTargets.tips.clear();
        QVERIFY(!io::identical(noTargets, s));
        Scenario moved = s;
        moved.tips.back()->tip.x() += 0.1;
        QVERIFY(!io::identical(moved, s));
        Scenario turned = s;
        turned.tips.back()->heading.reset();
        QVERIFY(!io::identical(turned, s));
    }

    void oldFiles_areWrittenAsBefore() {
        for (const char* name : {"case1", "case2", "crs-two-goals"}) {
            const io::ScenarioLoad l = io::loadScenario(QString::fromLatin1(name));
            QVERIFY(l.ok());
            QVERIFY(l.scenario->tips.empty());
            const QByteArray json = io::toJson(*l.scenario);
            QVERIFY(!json.contains("\"tip\""));
            QCOMPARE(io::toJson(*io::parseScenario(json, name).scenario), json);
        }
    }

    void mainChainTip_isTheLinkBeforeTheFingers() {
        const io::ScenarioLoad l = io::loadScenario(QStringLiteral("case2"));
        QVERIFY(l.ok());
        QCOMPARE(l.scenario->arm.link(mainChainTip(l.scenario->arm)).name, std::string("L6"));
        QCOMPARE(mainChainTip(chainArm({1, 1, 1})), 2);
    }
};

QTEST_GUILESS_MAIN(TipGoalTest)
#include "tst_tip_goal.moc"
