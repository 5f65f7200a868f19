#pragma once
// Shared by hppm send and hppm export: the path rows of a scenario (planned) or of a path CSV.

#include <QString>
#include <string>
#include <vector>

#include "hppm/model/Scenario.h"

namespace hppm::cli {

struct RobotPathInput {
    std::vector<Vec> rows;  // absolute link angles, radians
    std::string source;     // "Case study 1 (case1)" or the CSV's path
    std::string error;      // set when loading or planning failed
    bool planFailed = false;
};

/// PATH.csv is read and, when `scenario` is given, certified against it with the exact verifier (a path that
/// fails is refused); anything else is a scenario (file or built-in), planned with hppm::plan.
RobotPathInput loadRobotPath(const QString& arg, const QString& scenario = {});

/// True when `arg` names a path CSV rather than a scenario.
bool isPathCsv(const QString& arg);

}  // namespace hppm::cli
