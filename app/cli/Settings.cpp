// hppm settings: the planner settings of the scenario file, printed from the settings table
// (hppm/model/PlannerSettings.h) as a Markdown table: the file key, the values the reader accepts, the
// default, the option of `hppm plan` / `hppm soak` that overrides it for one run, and what it means.
// docs/scenario-format.md holds this output verbatim (tst_cli compares them), so the file format's
// documentation, the reader, the command line and the studio's Planner panel have one source.

#include <type_traits>

#include "Cli.h"
#include "RunOptions.h"
#include "hppm/model/PlannerSettings.h"

namespace hppm::cli {

namespace {

// A table cell: the text with Markdown's column separator escaped.
QString cell(QString text) {
    return text.replace(QLatin1Char('|'), QStringLiteral("\\|"));
}

QString code(const QString& text) {
    return QLatin1Char('`') + text + QLatin1Char('`');
}

// "--max-crossings N", "--sphere-radius X (or --radius)".
QString optionsText(const QStringList& names, const QString& value = {}) {
    const QString given = value.isEmpty() ? QString() : QLatin1Char(' ') + value;
    const QString first = code(QStringLiteral("--") + names.constLast() + given);
    if (names.size() == 1) return first;
    return first + QStringLiteral(" (or ") + code(QStringLiteral("--") + names.constFirst()) +
           QLatin1Char(')');
}

template <typename Row>
QString valuesText(const Row& row) {
    using T = typename Row::Type;
    if constexpr (std::is_same_v<T, bool>) {
        return QStringLiteral("`true` / `false`");
    } else if constexpr (std::is_same_v<T, Tracking>) {
        return QStringLiteral(R"(`"plane"` / `"full"`; with `"full"`, `corrector` `"broyden"` / `"newton"`)");
    } else {
        const std::string range = runOptionRange(row.rule).text();
        return (std::is_integral_v<T> ? QStringLiteral("integer ") : QStringLiteral("number ")) +
               QString::fromStdString(range);
    }
}

template <typename Row>
QString defaultText(const Row& row) {
    using T = typename Row::Type;
    if constexpr (std::is_same_v<T, bool>) {
        return code(row.def ? QStringLiteral("true") : QStringLiteral("false"));
    } else if constexpr (std::is_same_v<T, Tracking>) {
        return row.def == Tracking::Plane         ? QStringLiteral(R"(`"plane"`)")
               : row.def == Tracking::FullBroyden ? QStringLiteral(R"(`"full"`, `"broyden"`)")
                                                  : QStringLiteral(R"(`"full"`, `"newton"`)");
    } else {
        return code(QString::number(row.def));
    }
}

template <typename Row>
QString optionText(const Row& row) {
    using T = typename Row::Type;
    if constexpr (Row::scope != setting::Scope::Run) {
        return QStringLiteral("— (the same for every run)");
    } else if constexpr (std::is_same_v<T, bool>) {
        return optionsText(runOptionOnNames(row.key)) + QStringLiteral(" / ") +
               optionsText(runOptionOffNames(row.key));
    } else if constexpr (std::is_same_v<T, Tracking>) {
        return QStringLiteral("`--tracker plane|full`, `--corrector broyden|newton`");
    } else {
        return optionsText(runOptionValueNames(row.key),
                           std::is_integral_v<T> ? QStringLiteral("N") : QStringLiteral("X"));
    }
}

QString tableRow(const QStringList& cells) {
    QString out = QStringLiteral("|");
    for (const QString& c : cells) out += QLatin1Char(' ') + cell(c) + QStringLiteral(" |");
    return out + QLatin1Char('\n');
}

// The file's settings, then the tracker's tunables (not in the file).
QString plannerSettingsMarkdown() {
    QString out = QStringLiteral(
        "| key | values | default | one run's option (`hppm plan`, `hppm soak`) | what |\n"
        "|---|---|---|---|---|\n");
    forEachFileSetting([&](const auto& row) {
        out += tableRow({code(QStringLiteral("planner.") + QString::fromLatin1(row.key)), valuesText(row),
                         defaultText(row), optionText(row), QString::fromUtf8(row.help)});
    });
    out += QStringLiteral(
        "\nThe tracker's tunables, not in the file (`PlannerSettings` members; code and tests set them):\n\n"
        "| member | values | default | what |\n"
        "|---|---|---|---|\n");
    forEachSetting([&](const auto& row) {
        if constexpr (std::decay_t<decltype(row)>::scope == setting::Scope::Code) {
            out += tableRow({code(QString::fromLatin1(row.name)), valuesText(row), defaultText(row),
                             QString::fromUtf8(row.help)});
        }
    });
    return out;
}

}  // namespace

int cmdSettings(const QStringList& args) {
    QCommandLineParser p;
    addHelp(p, QStringLiteral("hppm settings: the planner settings of the scenario file (its \"planner\" "
                              "object) as a Markdown table: key, allowed values, default, the option that "
                              "overrides it for one run, meaning (docs/scenario-format.md)"));
    p.process(args);
    if (!p.positionalArguments().isEmpty())
        return usageError(p, QStringLiteral("settings takes no arguments"));
    const QByteArray text = plannerSettingsMarkdown().toUtf8();
    std::fwrite(text.constData(), 1, static_cast<size_t>(text.size()), stdout);
    return kOk;
}

}  // namespace hppm::cli
