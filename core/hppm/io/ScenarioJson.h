#pragma once
// The hppm-scenario JSON format, versions 1 and 2 (docs/scenario-format.md). Files are written as
// version 1 unless some segment has its own settings (Scenario::segments).

#include <QByteArray>
#include <QString>
#include <optional>
#include <string>

#include "hppm/model/Scenario.h"

namespace hppm::io {

struct ScenarioLoad {
    std::optional<Scenario> scenario;
    std::string error;  // "<source>: <json path>: <problem>" when scenario is empty
    bool ok() const { return scenario.has_value(); }
};

/// Parses and validates (validateScenario) a scenario. `source` names the file in error messages.
/// `checkCollisions` = false skips the start/goal collision test (an editor may open such a file).
ScenarioLoad parseScenario(const QByteArray& json, const std::string& source, bool checkCollisions = true);

/// Reads a file, or a built-in scenario when `pathOrName` is not a file but a built-in's name ("case1").
ScenarioLoad loadScenario(const QString& pathOrName, bool checkCollisions = true);

/// Serialises a scenario: keys in a fixed, readable order; numbers in shortest round-trip form, so that
/// parseScenario(toJson(s)) == s exactly.
QByteArray toJson(const Scenario& s);

/// Saves through writeFileSafely (hppm/io/SafeWrite.h): nothing is replaced until the new bytes are synced,
/// read back and parsed again as a scenario; an existing file with different content is kept as
/// backupPath(path) by a hard link. The old file and its backup stay byte-identical when anything fails.
/// Returns "" or the message naming the file, the cause ("the disk is full ...") and the step.
std::string saveScenario(const Scenario& s, const QString& path);

/// Where saveScenario keeps the previous version of `path`: "<path>.bak".
QString backupPath(const QString& path);

/// Exact equality of two scenarios (every value, bit for bit).
bool identical(const Scenario& a, const Scenario& b);

}  // namespace hppm::io
