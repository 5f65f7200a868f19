// hppm list, hppm cat: the built-in scenarios.

#include "Cli.h"
#include "hppm/io/Builtins.h"
#include "hppm/io/ScenarioJson.h"

namespace hppm::cli {

int cmdList(const QStringList& args) {
    QCommandLineParser p;
    addHelp(
        p, QStringLiteral("hppm list: the built-in scenarios (usable by name wherever a SCENARIO is asked)"));
    p.process(args);
    for (const QString& n : io::builtinScenarioNames()) {
        const auto j = io::builtinScenarioJson(n);
        const auto s = io::parseScenario(*j, n.toStdString(), false);
        std::printf("%-16s %s\n", qPrintable(n), s.ok() ? s.scenario->name.c_str() : s.error.c_str());
    }
    return kOk;
}

int cmdCat(const QStringList& args) {
    QCommandLineParser p;
    addHelp(p, QStringLiteral("hppm cat NAME: print a built-in scenario's JSON (to copy and edit)"));
    p.addPositionalArgument(QStringLiteral("name"), QStringLiteral("built-in scenario name (see hppm list)"));
    p.process(args);
    if (p.positionalArguments().size() != 1) return usageError(p, QStringLiteral("cat takes one NAME"));
    const auto j = io::builtinScenarioJson(p.positionalArguments()[0]);
    if (!j)
        return inputError("no built-in scenario '" + p.positionalArguments()[0].toStdString() +
                          "' (see hppm list)");
    std::fwrite(j->constData(), 1, static_cast<size_t>(j->size()), stdout);
    return kOk;
}

}  // namespace hppm::cli
