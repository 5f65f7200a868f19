#include "RobotPath.h"

#include "hppm/Planner.h"
#include "hppm/io/PathCsv.h"
#include "hppm/io/ScenarioJson.h"

namespace hppm::cli {

RobotPathInput loadRobotPath(const QString& arg) {
    RobotPathInput in;
    if (arg.endsWith(QLatin1String(".csv"), Qt::CaseInsensitive)) {
        const io::PathLoad l = io::loadPathCsv(arg);
        if (!l.ok()) {
            in.error = l.error;
            return in;
        }
        in.rows = l.table.rows;
        in.source = "path file " + arg.toStdString();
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
