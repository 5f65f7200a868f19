#include "RobotPath.h"

#include "hppm/geometry/Validity.h"
#include "hppm/io/PathCsv.h"
#include "hppm/io/ScenarioJson.h"
#include "hppm/method/Planner.h"

namespace hppm::cli {

bool isPathCsv(const QString& arg) {
    return arg.endsWith(QLatin1String(".csv"), Qt::CaseInsensitive);
}

RobotPathInput loadRobotPath(const QString& arg, const QString& scenario) {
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
    const PlanResult r = plan(*load.scenario);
    if (!r.ok()) {
        in.error = std::string("planning ") + arg.toStdString() + " failed: " + statusName(r.status) + ": " +
                   r.reason;
        in.planFailed = r.status != Status::InvalidInput;
        return in;
    }
    in.rows = r.path;
    in.source = load.scenario->name + " (" + arg.toStdString() +
                "), planned: " + std::to_string(r.path.size()) + " rows, verified";
    return in;
}

}  // namespace hppm::cli
