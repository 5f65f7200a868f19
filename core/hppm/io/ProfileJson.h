#pragma once
// Robot profile JSON ("format": "hppm-robot-profile", version 1). Keys left out keep the built-in default.

#include <QByteArray>
#include <QString>
#include <optional>
#include <string>

#include "hppm/robot/RobotProfile.h"

namespace hppm::robot {

struct ProfileLoad {
    std::optional<RobotProfile> profile;
    std::string error;  // "<source>: <json path>: <problem>" when profile is empty
    bool ok() const { return profile.has_value(); }
};

/// Parses and validates a profile; unknown keys and wrong types are errors that name the field.
ProfileLoad parseProfile(const QByteArray& json, const std::string& source);

/// Reads a profile file; an empty path gives the built-in default.
ProfileLoad loadProfile(const QString& path);

/// Serialises every field (parseProfile(profileJson(p)) reproduces p).
QByteArray profileJson(const RobotProfile& p);

}  // namespace hppm::robot
