#include "hppm/io/Report.h"

#include <QJsonArray>
#include <numbers>

#include "hppm/geometry/TipGoal.h"

namespace hppm::io {

namespace {
QJsonObject place(const Scenario& s, const ClearanceAt& c) {
    QJsonObject o;
    o["clearance"] = c.clearance;
    o["error_bound"] = std::isfinite(c.errorBound) ? QJsonValue(c.errorBound) : QJsonValue();
    o["row"] = c.row;
    o["tau"] = c.tau;
    o["link"] = c.link >= 0 ? QString::fromStdString(s.arm.link(c.link).name) : QString();
    o["obstacle"] = c.obstacle >= 0
                        ? QString::fromStdString(s.obstacles[static_cast<size_t>(c.obstacle)].name)
                        : QString();
    return o;
}
// The tip targets and the poses the IK chose for them (hppm/geometry/TipGoal.h).
QJsonArray tipTargets(const Scenario& s) {
    QJsonArray out;
    const std::vector<Vec> wp = s.waypoints();
    for (size_t k = 0; k <= s.via.size(); ++k) {
        const TipTarget* t = s.tipTarget(k);
        if (t == nullptr) continue;
        QJsonObject j;
        j["waypoint"] = k < s.via.size() ? QStringLiteral("via[%1]").arg(k) : QStringLiteral("goal");
        j["link"] = QString::fromStdString(s.arm.link(targetLink(s.arm, *t)).name);
        j["tip"] = QJsonArray{t->tip.x(), t->tip.y()};
        if (t->heading) j["heading"] = *t->heading;
        QJsonArray pose, degrees;
        for (Eigen::Index i = 0; i < wp[k + 1].size(); ++i) {
            pose.append(wp[k + 1][i]);
            degrees.append(wp[k + 1][i] * 180 / std::numbers::pi);
        }
        j["pose"] = pose;
        j["pose_deg"] = degrees;
        j["distance"] = (wp[k + 1] - wp[k]).norm();  // radians, from the pose before it
        j["from"] = k == 0 ? QStringLiteral("start") : QStringLiteral("via[%1]").arg(k - 1);
        j["text"] = QString::fromStdString(describeTipChoice(s, k));
        out.append(j);
    }
    return out;
}
}  // namespace

QJsonObject verifyReport(const Scenario& s, const VerifyResult& v) {
    QJsonObject o;
    o["ok"] = v.ok;
    o["collision_free"] = v.collisionFree;
    o["gap_free"] = v.gapFree;
    o["starts_at_start"] = v.startsAtStart;
    o["ends_at_goal"] = v.endsAtGoal;
    o["max_joint_step"] = v.maxJointStep;
    o["max_joint_step_row"] = v.maxJointStepRow;
    o["distance_checks"] = static_cast<double>(v.distanceChecks);
    // Motions that were not swept-checked (collision_free is then false without a first_collision).
    o["unchecked_motions"] = v.uncheckedMotions;
    if (v.uncheckedMotions > 0) o["first_unchecked_row"] = v.firstUncheckedRow;
    o["budget_exhausted"] = v.budgetExhausted;
    if (v.budgetExhausted) o["budget_row"] = v.budgetRow;
    if (std::isfinite(v.minClearance.clearance)) o["min_clearance"] = place(s, v.minClearance);
    if (v.firstCollision) o["first_collision"] = place(s, *v.firstCollision);
    o["reason"] = QString::fromStdString(v.reason);
    return o;
}

QJsonObject planReport(const Scenario& s, const PlanResult& r) {
    QJsonObject o;
    o["format"] = "hppm-report";
    o["version"] = 1;
    o["scenario"] = QString::fromStdString(s.name);
    o["status"] = statusName(r.status);
    o["reason"] = QString::fromStdString(r.reason);
    o["steps"] = r.totals.steps;
    o["rejected_steps"] = r.totals.rejected;
    o["guard_rejections"] = r.totals.guardRejections;
    o["corrector_iterations"] = static_cast<double>(r.totals.correctorIterations);
    o["h_evaluations"] = static_cast<double>(r.totals.hEvaluations);
    o["jacobian_evaluations"] = static_cast<double>(r.totals.jacobianEvaluations);
    o["lambda_crossings"] = r.crossings;
    // How far below lambda = 0 the curve went (0 = never), and the band it was allowed.
    o["lambda_min"] = r.lambdaMin;
    o["lambda_min_reached"] = r.lambdaMinReached;
    o["seconds"] = r.seconds;
    o["rows"] = static_cast<int>(r.path.size());
    o["path_bytes"] = static_cast<double>(r.pathBytes);
    if (!r.path.empty() && r.path.back().size() == s.goal.size()) {
        o["goal_error"] = (r.path.back() - s.goal).lpNorm<Eigen::Infinity>();
    }
    QJsonArray segs;
    for (const auto& g : r.segments) {
        QJsonObject j;
        j["status"] = statusName(g.status);
        j["reason"] = QString::fromStdString(g.reason);
        j["steps"] = g.stats.steps;
        j["lambda_crossings"] = g.crossings;
        j["lambda_min_reached"] = g.lambdaMinReached;
        j["below_zero_spheres"] = g.belowZeroSteps;
        j["first_row"] = g.firstRow;
        QJsonArray d;
        for (Eigen::Index i = 0; i < g.plane.d.size(); ++i) d.append(g.plane.d[i]);
        j["plane_direction"] = d;
        segs.append(j);
    }
    o["segments"] = segs;
    if (s.hasTipTargets()) o["tip_targets"] = tipTargets(s);
    o["verify"] = verifyReport(s, r.verify);
    return o;
}

}  // namespace hppm::io
