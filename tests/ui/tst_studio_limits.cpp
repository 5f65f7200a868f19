// Joint limits in the studio (issue #20): File > New starts inside the CataLyst-5's limits; Plan > Apply the
// robot's joint limits (and the robot dock's button) puts the profile's limits on the scenario as one undo
// step and the plan runs again within them; the workspace draws each joint's range as an arc at the joint;
// the C-space views draw the bounds as exact lines with the outside hatched. Each is checked against plain
// arithmetic on the limits, not against the code that draws them.

#include <qcustomplot.h>

#include <QAction>
#include <QImage>
#include <QMenu>
#include <QPainter>
#include <QPushButton>
#include <QRandomGenerator>
#include <QSignalSpy>
#include <QtTest>
#include <cmath>

#include "hppm/io/ScenarioJson.h"
#include "hppm/robot/JointPath.h"
#include "hppm/robot/RobotProfile.h"
#include "hppm/scene/CSpaceScene.h"
#include "hppm/ui/MainWindow.h"
#include "hppm/ui/PlanController.h"
#include "hppm/ui/PlanHistory.h"
#include "hppm/ui/ScenarioDocument.h"
#include "hppm/ui/WorkspaceView.h"
#include "hppm/ui/cspace/CSpacePlot.h"
#include "hppm/ui/cspace/CSpaceView.h"
#include "hppm/ui/robot/SerialPanel.h"
#include "hppm/ui/studio/StudioPanels.h"

using namespace hppm;

namespace {

constexpr double kDeg = M_PI / 180;

QAction* actionNamed(QWidget& w, const QString& name) {
    return w.findChild<QAction*>(name);
}

QAction* newAction(QWidget& w) {
    for (QAction* a : w.findChildren<QAction*>())
        if (a->shortcut() == QKeySequence(QKeySequence::New)) return a;
    return nullptr;
}

void waitPlanned(ui::MainWindow& w) {
    QTRY_VERIFY_WITH_TIMEOUT(w.history()->hasResult() &&
                                 w.shownRequest() == w.planController()->latestRequest() &&
                                 !w.planController()->busy(),
                             30000);
}

// The CataLyst-5's ranges on links 0..2 (relative angles, degrees), written out here, not read from the code.
struct Range {
    double lo, hi;
};
const Range kCatalyst[3] = {{0, 110}, {-130, 0}, {-110, 110}};

// Is every row's relative angle of links 0..2 strictly inside the CataLyst-5's range (plain arithmetic)?
QString firstOutside(const std::vector<Vec>& rows) {
    for (size_t r = 0; r < rows.size(); ++r) {
        for (int k = 0; k < 3; ++k) {
            const double rel = (rows[r][k] - (k > 0 ? rows[r][k - 1] : 0.0)) / kDeg;
            if (!(rel > kCatalyst[k].lo && rel < kCatalyst[k].hi))
                return QStringLiteral("row %1 link %2 at %3 deg").arg(r).arg(k + 1).arg(rel);
        }
    }
    return {};
}

Scenario withCatalystLimits(Scenario s) {
    const std::string why = robot::applyProfileLimits(robot::defaultProfile(), s.arm);
    if (!why.empty()) qFatal("applyProfileLimits: %s", why.c_str());
    return s;
}

}  // namespace

class TestStudioLimits : public QObject {
    Q_OBJECT
private slots:
    void fileNew_startsInsideTheCataLyst5Limits() {
        ui::MainWindow w(nullptr, false);
        w.setConfirmDiscard(false);
        ui::attachStudioPanels(w);
        QAction* aNew = newAction(w);
        QVERIFY(aNew);
        aNew->trigger();
        const Scenario& s = w.document()->scenario();
        QCOMPARE(QString::fromStdString(s.name), QStringLiteral("untitled"));
        QCOMPARE(s.dof(), 3);
        // Start and goal strictly inside, with room to move (at least 5 degrees from every bound).
        for (const Vec* pose : {&s.start, &s.goal}) {
            for (int k = 0; k < 3; ++k) {
                const double rel = ((*pose)[k] - (k > 0 ? (*pose)[k - 1] : 0.0)) / kDeg;
                QVERIFY2(rel >= kCatalyst[k].lo + 5 && rel <= kCatalyst[k].hi - 5,
                         qPrintable(QStringLiteral("%1 link %2 at %3 deg")
                                        .arg(pose == &s.start ? "start" : "goal")
                                        .arg(k + 1)
                                        .arg(rel)));
            }
        }
        // And the robot accepts both poses as they are.
        const robot::RobotProfile p = robot::defaultProfile();
        QVERIFY(!robot::checkLimits(p, {robot::mapToJoints(p, s.start), robot::mapToJoints(p, s.goal)}));
    }

    void applyRobotLimits_oneUndoStep_thePlanRunsWithinThem() {
        ui::MainWindow w(nullptr, false);
        w.setConfirmDiscard(false);
        const ui::StudioPanels panels = ui::attachStudioPanels(w);
        w.show();
        newAction(w)->trigger();
        waitPlanned(w);
        ui::ScenarioDocument* doc = w.document();
        QVERIFY(!doc->scenario().arm.hasLimits());
        QAction* apply = actionNamed(w, QStringLiteral("applyRobotLimits"));
        QAction* remove = actionNamed(w, QStringLiteral("removeJointLimits"));
        QVERIFY(apply && remove);
        QVERIFY(!remove->isEnabled());
        auto* plan = w.findChild<QMenu*>(QStringLiteral("planMenu"));
        QVERIFY(plan && plan->actions().contains(apply) && plan->actions().contains(remove));
        const int undo = doc->undoStack()->count();
        const quint64 before = w.planController()->latestRequest();

        apply->trigger();
        const Scenario& s = doc->scenario();
        QVERIFY(s.arm.hasLimits());
        for (int k = 0; k < 3; ++k) {
            QVERIFY(s.arm.link(k).limits);
            QVERIFY2(std::abs(s.arm.link(k).limits->lo / kDeg - kCatalyst[k].lo) < 1e-6 &&
                         std::abs(s.arm.link(k).limits->hi / kDeg - kCatalyst[k].hi) < 1e-6,
                     qPrintable(QStringLiteral("link %1: [%2, %3] deg")
                                    .arg(k + 1)
                                    .arg(s.arm.link(k).limits->lo / kDeg)
                                    .arg(s.arm.link(k).limits->hi / kDeg)));
        }
        QCOMPARE(doc->undoStack()->count(), undo + 1);
        QVERIFY(remove->isEnabled());
        // The plan runs again, on the scenario with the limits, and its path stays inside them.
        QVERIFY(w.planController()->latestRequest() != before);
        waitPlanned(w);
        QVERIFY2(w.lastResult().ok(), w.lastResult().reason.c_str());
        const QString outside = firstOutside(w.lastResult().path);
        QVERIFY2(outside.isEmpty(), qPrintable(outside));
        // The robot panel accepts it: no limit refusal.
        QTRY_VERIFY2(panels.robot->preparedPath().has_value(),
                     qPrintable(panels.robot->workflow() ? panels.robot->pathSummary() : QString()));
        // Applying again changes nothing (no second undo step).
        apply->trigger();
        QCOMPARE(doc->undoStack()->count(), undo + 1);

        // Undo takes them off; the robot dock's button puts them on again.
        doc->undoStack()->undo();
        QVERIFY(!doc->scenario().arm.hasLimits());
        auto* button = panels.robot->findChild<QPushButton*>(QStringLiteral("applyLimits"));
        QVERIFY(button);
        button->click();
        QVERIFY(doc->scenario().arm.hasLimits());
        QCOMPARE(doc->undoStack()->count(), undo + 1);
        // Remove the joint limits: one more step, every joint free.
        remove->trigger();
        QVERIFY(!doc->scenario().arm.hasLimits());
        QCOMPARE(doc->undoStack()->count(), undo + 2);
        QVERIFY(!remove->isEnabled());
    }

    void applyRobotLimits_saysWhatLiesOutside() {
        // Case 1's start is outside the CataLyst-5's elbow range: the limits are applied, and the message
        // names the pose and the joint (the plan then fails naming it too).
        ui::ScenarioDocument doc;
        QVERIFY(doc.load(QStringLiteral("case1")).isEmpty());
        Scenario out = doc.scenario();
        out.start[1] = out.start[0] + 20 * kDeg;  // L2 20 deg above L1: above the elbow's maximum 0
        QVERIFY(doc.edit(out, QStringLiteral("test")));
        const QString text = ui::applyRobotLimits(doc, robot::defaultProfile());
        QVERIFY(doc.scenario().arm.hasLimits());
        QVERIFY2(text.contains(QStringLiteral("start")) && text.contains(QStringLiteral("L2")),
                 qPrintable(text));
        // A profile that drives a link whose parent is not the previous link does not fit: nothing changes.
        Scenario tree = doc.scenario();
        std::vector<Link> links = tree.arm.links();
        for (Link& l : links) l.limits.reset();
        links[2].parent = 0;  // L3 hangs off L1's tip: the wrist reads it relative to L2
        tree.arm = Arm(tree.arm.base(), links);
        QVERIFY(doc.edit(tree, QStringLiteral("tree")));
        const int undo = doc.undoStack()->count();
        const QString refused = ui::applyRobotLimits(doc, robot::defaultProfile());
        QVERIFY2(refused.contains(QStringLiteral("do not fit")), qPrintable(refused));
        QVERIFY(!doc.scenario().arm.hasLimits());
        QCOMPARE(doc.undoStack()->count(), undo);
    }

    void jointLimitArcs_spanTheRangeFromTheParentsAngle() {
        Scenario s = withCatalystLimits(*io::loadScenario(QStringLiteral("case1"), false).scenario);
        Vec w(3);
        w << 40 * kDeg, 10 * kDeg, -30 * kDeg;  // relative 40, -30, -40
        const std::vector<ui::JointArc> arcs = ui::jointLimitArcs(s, w);
        QCOMPARE(arcs.size(), size_t(3));
        const double parent[3] = {0, 40, 10};
        for (int k = 0; k < 3; ++k) {
            QCOMPARE(arcs[static_cast<size_t>(k)].link, k);
            QVERIFY(std::abs(arcs[static_cast<size_t>(k)].from / kDeg - (parent[k] + kCatalyst[k].lo)) <
                    1e-6);
            QVERIFY(std::abs(arcs[static_cast<size_t>(k)].to / kDeg - (parent[k] + kCatalyst[k].hi)) < 1e-6);
            QVERIFY(arcs[static_cast<size_t>(k)].inside);
        }
        // The joint of L2 is at L1's tip.
        const double l1 = s.arm.link(0).length;
        QVERIFY((arcs[1].centre - l1 * Vec2(std::cos(40 * kDeg), std::sin(40 * kDeg))).norm() < 1e-12);
        w[1] = w[0] + 5 * kDeg;  // the elbow above 0
        QVERIFY(!ui::jointLimitArcs(s, w)[1].inside);
        s.arm = Arm(s.arm.base(), {Link{"L1", 1, -1}, Link{"L2", 1, 0}, Link{"L3", 1, 1}});
        QVERIFY(ui::jointLimitArcs(s, w).empty());
    }

    void workspace_drawsTheArcsAtTheJoints() {
        // The same scene drawn with and without the limits: pixels inside each joint's range (away from
        // the links) change to the limits' orange tint; just beyond the range they do not.
        Scenario plain = *io::loadScenario(QStringLiteral("case1"), false).scenario;
        plain.obstacles.clear();
        plain.start << 40 * kDeg, 10 * kDeg, -30 * kDeg;
        plain.goal = plain.start;  // one arm on screen
        plain.via.clear();
        const Scenario limited = withCatalystLimits(plain);
        ui::ScenarioDocument docA, docB;
        docA.reset(limited, QString());
        docB.reset(plain, QString());
        ui::WorkspaceView va(&docA), vb(&docB);
        auto render = [](ui::WorkspaceView& v) {
            v.setShowLegend(false);
            v.resize(700, 700);
            v.fitToView();
            QImage img(700, 700, QImage::Format_RGB32);
            QPainter p(&img);
            v.paintScene(p, img.size());
            p.end();
            return img;
        };
        const QImage withArcs = render(va), without = render(vb);
        QCOMPARE(va.viewScale(), vb.viewScale());
        const double scale = va.viewScale();
        auto pixelAt = [&](const QImage& img, const Vec2& world) {
            return img.pixelColor(va.toScreen(world).toPoint());
        };
        // Each joint's wedge from plain forward kinematics and the CataLyst-5's ranges.
        struct Wedge {
            int link;
            Vec2 centre;
            double from, to, angle;
        };
        std::vector<Wedge> wedges;
        Vec2 joint = limited.arm.base();
        for (int k = 0; k < 3; ++k) {
            const double parentAngle = k > 0 ? limited.start[k - 1] : 0.0;
            wedges.push_back({k, joint, parentAngle + kCatalyst[k].lo * kDeg,
                              parentAngle + kCatalyst[k].hi * kDeg, limited.start[k]});
            joint +=
                limited.arm.link(k).length * Vec2(std::cos(limited.start[k]), std::sin(limited.start[k]));
        }
        int tinted = 0;
        for (const Wedge& a : wedges) {
            const double r = std::clamp(0.33 * limited.arm.link(a.link).length * scale, 16.0, 40.0) / scale;
            // Inside the wedge: the angle of the range farthest from the link (and from the parent link).
            double best = a.from, bestGap = -1;
            for (int i = 1; i < 40; ++i) {
                const double t = a.from + (a.to - a.from) * i / 40;
                const double gap = std::min(
                    std::abs(std::remainder(t - a.angle, 2 * M_PI)),
                    std::abs(std::remainder(t - (a.from - kCatalyst[a.link].lo * kDeg + M_PI), 2 * M_PI)));
                if (gap > bestGap) {
                    bestGap = gap;
                    best = t;
                }
            }
            const Vec2 in = a.centre + 0.6 * r * Vec2(std::cos(best), std::sin(best));
            const QColor c = pixelAt(withArcs, in), c0 = pixelAt(without, in);
            QVERIFY2(c != c0 && c.red() > c.blue() + 20,
                     qPrintable(QStringLiteral("link %1: inside the range %2 (without %3)")
                                    .arg(a.link + 1)
                                    .arg(c.name(), c0.name())));
            ++tinted;
            // Just beyond the range's ends (when that is not inside it again): as without limits.
            if (a.to - a.from < 2 * M_PI - 0.6) {
                for (const double t : {a.from - 0.3, a.to + 0.3}) {
                    const Vec2 out = a.centre + 0.6 * r * Vec2(std::cos(t), std::sin(t));
                    QVERIFY2(pixelAt(withArcs, out) == pixelAt(without, out),
                             qPrintable(QStringLiteral("link %1: drawn beyond its range").arg(a.link + 1)));
                }
            }
        }
        QCOMPARE(tinted, 3);
    }

    void cspaceScene_limitLinesBoundExactlyTheLimits() {
        // For the joint pair and the homotopy plane: a slice point is on the inner side of every limit
        // line iff every joint is inside its range there (the limits checked with plain arithmetic).
        Scenario s = withCatalystLimits(*io::loadScenario(QStringLiteral("case1"), false).scenario);
        s.start << 40 * kDeg, 10 * kDeg, -30 * kDeg;
        s.goal << 100 * kDeg, 30 * kDeg, 0 * kDeg;
        QVERIFY(!validateStructure(s));
        QRandomGenerator rng(7);
        for (const bool plane : {false, true}) {
            CSpaceRequest r;
            r.plane = plane;
            r.size = 8;
            r.layers = kLayerMask;
            const CSpaceScene sc = computeScene(s, nullptr, r, 1);
            QVERIFY2(plane ? sc.limitLines.size() >= 4 : sc.limitLines.size() == 6,
                     qPrintable(QStringLiteral("%1 lines").arg(sc.limitLines.size())));
            const GridSpec& g = sc.grid.spec;
            int in = 0, out = 0;
            for (int i = 0; i < 4000; ++i) {
                const double x = g.x0 + (g.x1 - g.x0) * rng.generateDouble();
                const double y = g.y0 + (g.y1 - g.y0) * rng.generateDouble();
                bool lines = true;
                for (const SceneLine& l : sc.limitLines) lines = lines && l.a * x + l.b * y + l.c > 0;
                const Vec w = sc.slice.point(x, y);
                bool inside = true;
                for (int k = 0; k < 3; ++k) {
                    const double rel = (w[k] - (k > 0 ? w[k - 1] : 0.0)) / kDeg;
                    inside = inside && rel > kCatalyst[k].lo && rel < kCatalyst[k].hi;
                }
                QVERIFY2(
                    lines == inside,
                    qPrintable(
                        QStringLiteral("%1 at (%2, %3)").arg(plane ? "plane" : "joint pair").arg(x).arg(y)));
                (inside ? in : out)++;
            }
            QVERIFY2(in > 100 && out > 100, qPrintable(QStringLiteral("%1 in, %2 out").arg(in).arg(out)));
            for (const SceneLine& l : sc.limitLines)
                QVERIFY2(
                    l.label.contains(QStringLiteral(" min ")) || l.label.contains(QStringLiteral(" max ")),
                    qPrintable(l.label));
        }
        // Without limits: no lines.
        CSpaceRequest r;
        r.size = 8;
        r.layers = kLayerMask;
        QVERIFY(computeScene(*io::loadScenario(QStringLiteral("case1"), false).scenario, nullptr, r, 1)
                    .limitLines.empty());
    }

    void cspacePlot_namesAndHatchesTheLimits() {
        // Drawn: the legend names the limits, the region outside them is hatched.
        Scenario s = withCatalystLimits(*io::loadScenario(QStringLiteral("case1"), false).scenario);
        s.obstacles.clear();
        s.start << 40 * kDeg, 10 * kDeg, -30 * kDeg;
        s.goal << 100 * kDeg, 30 * kDeg, 0 * kDeg;
        CSpaceRequest r;
        r.plane = false;
        r.size = 64;
        r.layers = kLayerMask;
        const CSpaceScene sc = computeScene(s, nullptr, r, 1);
        QCustomPlot plot;
        plot.resize(500, 560);
        ui::CSpacePlot drawer(&plot);
        ui::CSpaceLayers layers;
        layers.heat = ui::Heat::None;
        drawer.show(sc, layers);
        bool named = false;
        for (int i = 0; i < plot.graphCount(); ++i)
            named = named || plot.graph(i)->name() == QStringLiteral("outside the joint limits");
        QVERIFY(named);
        plot.replot();
        const QImage img = plot.toPixmap(500, 560).toImage();
        // Hatched: teal pixels around a point outside a range, none around one inside every range.
        auto teal = [&](double x, double y) {
            const QPoint c(static_cast<int>(plot.xAxis->coordToPixel(x)),
                           static_cast<int>(plot.yAxis->coordToPixel(y)));
            int n = 0;
            for (int dy = -6; dy <= 6; ++dy)
                for (int dx = -6; dx <= 6; ++dx) {
                    const QColor q = img.pixelColor(c + QPoint(dx, dy));
                    n += q.green() > q.red() + 40 && q.blue() > q.red() + 40 ? 1 : 0;
                }
            return n;
        };
        // (w1, w2) = (-0.73, 1.31) rad: L1 at -42 deg is below the shoulder's 0 (nothing collides: no
        // obstacles).
        QVERIFY2(teal(-0.73, 1.31) >= 8, qPrintable(QString::number(teal(-0.73, 1.31))));
        // (w1, w2) = (1.23, 0.37) rad: relative 70, -49, -51 deg, inside every range: not hatched.
        QCOMPARE(teal(1.23, 0.37), 0);
    }
};

QTEST_MAIN(TestStudioLimits)
#include "tst_studio_limits.moc"
