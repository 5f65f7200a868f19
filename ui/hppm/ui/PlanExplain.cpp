#include "hppm/ui/PlanExplain.h"

#include <QCoreApplication>
#include <cmath>
#include <limits>

#include "hppm/geometry/ObstacleConstraint.h"

namespace hppm::ui {

namespace {

QString tr(const char* text) {
    return QCoreApplication::translate("hppm::ui::PlanExplain", text);
}

QString obstacleName(const Scenario& s, int i) {
    return i >= 0 && i < static_cast<int>(s.obstacles.size())
               ? QString::fromStdString(s.obstacles[static_cast<size_t>(i)].name)
               : QString();
}

// "Try Auto-tune, or change P of C1 (the obstacle nearest the failure)."
QString tuneOrChange(const Scenario& s, int obstacle) {
    if (obstacle < 0) return tr("Try Auto-tune, or change the repulsion values P of the obstacles.");
    return tr("Try Auto-tune, or change P of %1 (the obstacle nearest the failure).")
        .arg(obstacleName(s, obstacle));
}

PlanExplanation explainUnsafe(const Scenario& s, const PlanResult& r) {
    PlanExplanation e;
    e.offerAutoTune = true;
    const VerifyResult& v = r.verify;
    if (v.firstCollision && v.firstCollision->obstacle >= 0) {
        const ClearanceAt& c = *v.firstCollision;
        e.obstacle = c.obstacle;
        const QString link =
            c.link >= 0 && c.link < s.dof() ? QString::fromStdString(s.arm.link(c.link).name) : tr("a link");
        e.what =
            tr("The curve reaches the goal, but on the way link %1 hits %2 (at path row %3): the path is "
               "not safe.")
                .arg(link, obstacleName(s, c.obstacle))
                .arg(c.row);
        e.next = tr("Try Auto-tune, or raise P of %1 to push the arm away from it.")
                     .arg(obstacleName(s, c.obstacle));
    } else if (!v.gapFree) {
        e.what =
            tr("The curve reaches the goal, but the path jumps %1 rad between two rows (row %2), too far "
               "to check that the motion is clear.")
                .arg(v.maxJointStep, 0, 'g', 3)
                .arg(v.maxJointStepRow);
        e.next = s.planner.adaptiveRadius
                     ? tr("Lower the sphere radius (Planner; the adaptive radius starts from it), or try "
                          "Auto-tune.")
                     : tr("Lower the sphere radius or turn on Adaptive radius (Planner), or try Auto-tune.");
    } else {
        e.what = tr("The curve reaches the goal, but the exact check could not certify the whole motion.");
        e.next = tr("Try Auto-tune, or add a small safety margin (Planner).");
    }
    return e;
}

PlanExplanation explainCurveFailure(const Scenario& s, const PlanResult& r) {
    PlanExplanation e;
    e.offerAutoTune = true;
    const int row = failureRow(r);
    e.obstacle = row >= 0 ? nearestObstacle(s, r.path[static_cast<size_t>(row)]) : -1;
    switch (r.status) {
        case Status::ReturnedBelowZero:
            e.what =
                tr("The curve came back below λ = 0 before reaching the goal — the obstacles' repulsion "
                   "values do not fit this scene.");
            break;
        case Status::OtherRoot:
            e.what =
                tr("The curve reached λ = 1 only at other arm poses, never at the goal — the repulsion "
                   "values lead it to the wrong solutions.");
            break;
        case Status::Diverged:
            e.what =
                tr("The curve ran off to infinity before reaching the goal — the repulsion values push "
                   "it away from every solution.");
            break;
        case Status::CorrectorFailed:
            e.what =
                tr("The tracker got stuck: the curve turns too sharply here for even the smallest step.");
            e.next = s.planner.adaptiveRadius
                         ? tr("Lower the sphere radius (Planner; the adaptive radius starts from it). ")
                         : tr("Turn on Adaptive radius or lower the sphere radius (Planner). ");
            break;
        default:  // MaxSteps
            e.what =
                tr("The step limit (Max spheres = %1) ran out before the curve reached the goal; a curve "
                   "that needs this many steps is usually lost.")
                    .arg(s.planner.maxSteps);
            e.next = tr("Raise Max spheres (Planner) only if the curve was nearly there. ");
            break;
    }
    e.next += tuneOrChange(s, e.obstacle);
    return e;
}

}  // namespace

int nearestObstacle(const Scenario& s, const Vec& w) {
    if (w.size() != s.dof() || !w.allFinite() || s.obstacles.empty()) return -1;
    // The validity seam's obstacle part: the pair with the least certified distance - safety margin (only
    // obstacles: a joint limit that binds first does not hide the nearest obstacle).
    std::vector<Vec2> bases, tips;
    s.arm.linkEnds(w, bases, tips);
    const ObstacleConstraint part(s.obstacles, s.planner.safetyMargin);
    return part.clearance(bases.data(), tips.data(), s.dof()).obstacle;
}

int failureRow(const PlanResult& r) {
    const int n = static_cast<int>(r.path.size());
    if (n == 0) return -1;
    const bool turnedBack = r.status == Status::ReturnedBelowZero || r.status == Status::OtherRoot;
    if (turnedBack && r.lambda.size() == r.path.size()) {
        int best = -1;
        for (int i = 0; i < n; ++i) {
            const double l = r.lambda[static_cast<size_t>(i)];
            if (std::isfinite(l) && r.path[static_cast<size_t>(i)].allFinite() &&
                (best < 0 || l > r.lambda[static_cast<size_t>(best)]))
                best = i;
        }
        if (best >= 0) return best;
    }
    for (int i = n - 1; i >= 0; --i) {
        if (r.path[static_cast<size_t>(i)].allFinite()) return i;
    }
    return -1;
}

PlanExplanation explainPlan(const Scenario& s, const PlanResult& r) {
    PlanExplanation e;
    switch (r.status) {
        case Status::ReachedGoal:
            e.what = tr("The path reaches the goal and the exact check found every motion clear.");
            return e;
        case Status::Cancelled:
            e.what = tr("The plan was stopped before it finished (a newer change replaced it).");
            return e;
        case Status::InvalidInput:
            e.what = tr("The scene cannot be planned: %1").arg(QString::fromStdString(r.reason));
            e.next = tr("Fix the value named above (Properties or Parameters).");
            return e;
        case Status::Unsafe:
            return explainUnsafe(s, r);
        default:
            return explainCurveFailure(s, r);
    }
}

}  // namespace hppm::ui
