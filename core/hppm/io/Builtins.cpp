#include "hppm/io/Builtins.h"

#include <QDir>
#include <QFile>

namespace hppm::io {

namespace {
const QString kDir = QStringLiteral(":/scenarios");
}

QStringList builtinScenarioNames() {
    QStringList names;
    for (const QString& f : QDir(kDir).entryList({QStringLiteral("*.json")}, QDir::Files, QDir::Name)) {
        names << f.chopped(5);
    }
    return names;
}

std::optional<QByteArray> builtinScenarioJson(const QString& name) {
    if (name.isEmpty() || name.contains(QLatin1Char('/'))) return std::nullopt;
    QFile f(kDir + QLatin1Char('/') + name + QStringLiteral(".json"));
    if (!f.open(QIODevice::ReadOnly)) return std::nullopt;
    return f.readAll();
}

}  // namespace hppm::io
