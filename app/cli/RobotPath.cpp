#include "RobotPath.h"

#include <cstdio>

#include "hppm/geometry/TipGoal.h"
#include "hppm/geometry/Validity.h"
#include "hppm/io/PathCsv.h"
#include "hppm/io/ProfileJson.h"
#include "hppm/io/ScenarioJson.h"
#include "hppm/method/Planner.h"
#include "hppm/robot/JointPath.h"

namespace hppm::cli {

std::string applyProfile(const robot::RobotProfile& profile, const QString& name, Scenario& s) {
    const std::string from = "profile '" + profile.name + "'";
    if (const std::string why = robot::applyProfileLimits(profile, s.arm); !why.empty())
        return from + ": " + why;
    // Tip targets: their poses chosen again, inside the robot's limits.
    if (const auto issue = resolveTipTargets(s))
        return name.toStdString() + " within the joint limits of " + from + ": " + issue->text();
    if (const auto issue = validateScenario(s))
        return name.toStdString() + " within the joint limits of " + from + ": " + issue->text();
    return {};
}

std::string applyProfileFile(const QString& profilePath, const QString& name, Scenario& s) {
    const auto prof = robot::loadProfile(profilePath);
    if (!prof.ok()) return prof.error;
    return applyProfile(*prof.profile, name, s);
}

void printTipChoices(const Scenario& s) {
    for (size_t k = 0; k <= s.via.size(); ++k) {
        if (const std::string tip = describeTipChoice(s, k); !tip.empty())
            std::printf("  tip target    %s\n", tip.c_str());
    }
}

bool isPathCsv(const QString& arg) {
    return arg.endsWith(QLatin1String(".csv"), Qt::CaseInsensitive);
}

RobotPathInput loadRobotPath(const QString& arg, const QString& scenario,
                             const robot::RobotProfile* profile) {
    RobotPathInput in;
    if (isPathCsv(arg)) {
        std::optional<Scenario> s;
        if (!scenario.isEmpty()) {
            const auto load = io::loadScenario(scenario);
            if (!load.ok()) {
                in.error = load.error;
                return in;
            }
            s = *load.scenario;
            if (profile) {
                in.error = applyProfile(*profile, scenario, *s);
                if (!in.error.empty()) return in;
            }
        }
        const io::PathLoad l = io::loadPathCsv(arg, s ? &s->arm : nullptr);
        if (!l.ok()) {
            in.error = l.error;
            return in;
        }
        in.rows = l.table.rows;
        in.source = "path file " + arg.toStdString();
        if (s) {
            const VerifyResult v = Validity::forScenario(*s).verify(in.rows, &s->start, &s->goal, {});
            if (!v.ok) {
                in.error = arg.toStdString() + " does not verify against " + scenario.toStdString() + ": " +
                           v.reason;
                in.planFailed = true;
                return in;
            }
            in.source += ", verified against " + s->name;
        } else {
            in.source += ", NOT verified for collisions";
        }
        return in;
    }
    const auto load = io::loadScenario(arg);
    if (!load.ok()) {
        in.error = load.error;
        return in;
    }
    Scenario s = *load.scenario;
    if (profile) {
        in.error = applyProfile(*profile, arg, s);
        if (!in.error.empty()) return in;
    }
    const PlanResult r = plan(s);
    if (!r.ok()) {
        in.error = std::string("planning ") + arg.toStdString() + " failed: " + statusName(r.status) + ": " +
                   r.reason;
        in.planFailed = r.status != Status::InvalidInput;
        return in;
    }
    in.rows = r.path;
    in.source = s.name + " (" + arg.toStdString() + "), planned" +
                (profile ? " within the profile's joint limits" : "") + ": " + std::to_string(r.path.size()) +
                " rows, verified";
    for (size_t k = 0; k <= s.via.size(); ++k) {
        if (const std::string tip = describeTipChoice(s, k); !tip.empty()) in.source += "; " + tip;
    }
    return in;
}

}  // namespace hppm::cli
