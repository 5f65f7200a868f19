#pragma once
// Built-in scenarios, compiled into every binary that links hppm::io (resources/scenarios/*.json).

#include <QByteArray>
#include <QString>
#include <QStringList>
#include <optional>

namespace hppm::io {

/// Names of the built-in scenarios ("case1", "case2", ...), sorted.
QStringList builtinScenarioNames();

/// The JSON text of a built-in scenario, or nothing when there is none of that name.
std::optional<QByteArray> builtinScenarioJson(const QString& name);

}  // namespace hppm::io
