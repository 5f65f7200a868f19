#pragma once
// Shared by hppm send and hppm export: the path rows of a scenario (planned) or of a path CSV.

#include <QString>
#include <string>
#include <vector>

#include "hppm/model/Scenario.h"
#include "hppm/robot/RobotProfile.h"

namespace hppm::cli {

struct RobotPathInput {
    std::vector<Vec> rows;  // absolute link angles, radians
    std::string source;     // "Case study 1 (case1)" or the CSV's path
    std::string error;      // set when loading or planning failed
    bool planFailed = false;
};

/// PATH.csv is read and, when `scenario` is given, certified against it with the exact verifier (a path that
/// fails is refused); anything else is a scenario (file or built-in), planned with hppm::plan. `profile`
/// (may be null): the robot's joint limits are put on the scenario's links first (applyProfileLimits), so the
/// path is planned, or certified, within them.
RobotPathInput loadRobotPath(const QString& arg, const QString& scenario = {},
                             const robot::RobotProfile* profile = nullptr);

/// `s` (loaded from `name`) with the joint limits of `profile` on its links, validated again with them: "" or
/// the error line ("case1 within the joint limits of profile P: start: joint L2 = ... is above its maximum").
std::string applyProfile(const robot::RobotProfile& profile, const QString& name, Scenario& s);

/// applyProfile with the profile read from `profilePath` (its own load error names the file and field).
std::string applyProfileFile(const QString& profilePath, const QString& name, Scenario& s);

/// One line per tip target of `s` (hppm plan's summary, hppm tune): which pose the IK chose and how far it is
/// from the pose before it, "  tip target    goal: tip of L3 at [2.5, 1] -> pose [...] deg, 0.83 rad from
/// ...".
void printTipChoices(const Scenario& s);

/// True when `arg` names a path CSV rather than a scenario.
bool isPathCsv(const QString& arg);

}  // namespace hppm::cli
