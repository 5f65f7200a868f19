#include "RunOptions.h"

#include <type_traits>

namespace hppm::cli {

namespace {

QString optionName(const char* key) {
    return QString::fromLatin1(key).replace(QLatin1Char('_'), QLatin1Char('-'));
}

}  // namespace

QStringList runOptionValueNames(const char* key) {
    const QString n = optionName(key);
    if (n == QLatin1String("sphere-radius")) return {QStringLiteral("radius"), n};
    return {n};
}
QStringList runOptionOnNames(const char* key) {
    const QString n = optionName(key);
    if (n == QLatin1String("adaptive-radius")) return {QStringLiteral("adaptive"), n};
    return {n};
}
QStringList runOptionOffNames(const char* key) {
    const QString n = QStringLiteral("no-") + optionName(key);
    if (n == QLatin1String("no-adaptive-radius")) return {QStringLiteral("paper"), n};
    if (n == QLatin1String("no-step-guard")) return {QStringLiteral("no-guard"), n};
    return {n};
}

namespace {

QString offHelp(const char* key, const QString& on) {
    if (QLatin1String(key) == QLatin1String("adaptive_radius")) {
        return QStringLiteral(
            "the paper's fixed-radius mode: spheres of planner.sphere_radius (Case 1: 146 "
            "spheres, Case 2: 325)");
    }
    return QStringLiteral("the opposite of --") + on;
}

template <typename T>
QString defaultText(const std::optional<T>& fallback) {
    if (!fallback) return QStringLiteral("the scenario's");
    if constexpr (std::is_same_v<T, bool>) {
        return *fallback ? QStringLiteral("on") : QStringLiteral("off");
    } else if constexpr (std::is_same_v<T, Tracking>) {
        return QString::fromLatin1(trackingName(*fallback));
    } else {
        return QString::number(*fallback);
    }
}

}  // namespace

RunOptions::RunOptions(QCommandLineParser& p, const SettingOverrides& fallback)
    : m_fallback(fallback),
      m_tracker(QStringLiteral("tracker"),
                QStringLiteral("plane: g(s, lambda) = 0 in the homotopy plane, 2 unknowns; full: the paper's "
                               "[H; S] with Broyden's corrector, or --corrector newton (default: ") +
                    defaultText(fallback.tracking) + QStringLiteral(")"),
                QStringLiteral("NAME")),
      m_corrector(QStringLiteral("corrector"),
                  QStringLiteral("the full tracker's corrector: broyden (the paper's) or newton; implies "
                                 "--tracker full"),
                  QStringLiteral("NAME")) {
    forEachRunSetting([&](const auto& row) {
        using T = typename std::decay_t<decltype(row)>::Type;
        const QString help = QString::fromUtf8(row.help);
        const auto& given = fallback.*row.override;
        if constexpr (std::is_same_v<T, bool>) {
            const QStringList on = runOptionOnNames(row.key);
            m_switches.push_back(
                {QCommandLineOption(
                     on, help + QStringLiteral(" (default: ") + defaultText(given) + QStringLiteral(")")),
                 QCommandLineOption(runOptionOffNames(row.key), offHelp(row.key, on.constLast()))});
        } else if constexpr (!std::is_same_v<T, Tracking>) {
            const std::string range = runOptionRange(row.rule).text();
            m_values.emplace_back(runOptionValueNames(row.key),
                                  help + QStringLiteral(" (") + QString::fromStdString(range) +
                                      QStringLiteral("; default: ") + defaultText(given) +
                                      QStringLiteral(")"),
                                  std::is_integral_v<T> ? QStringLiteral("N") : QStringLiteral("X"));
        }
    });
    for (const QCommandLineOption& o : m_values) p.addOption(o);
    p.addOption(m_tracker);
    p.addOption(m_corrector);
    for (const Switch& s : m_switches) {
        p.addOption(s.on);
        p.addOption(s.off);
    }
}

void RunOptions::read(Options& o, SettingOverrides& out) const {
    out = m_fallback;
    std::size_t value = 0, sw = 0;
    forEachRunSetting([&](const auto& row) {
        using T = typename std::decay_t<decltype(row)>::Type;
        auto& target = out.*row.override;
        if constexpr (std::is_same_v<T, bool>) {
            const Switch& s = m_switches[sw++];
            if (o.flag(s.on) && o.flag(s.off)) {
                o.reject(s.off, "excludes " + OptionKey(s.on).flag());
            } else if (o.flag(s.on) || o.flag(s.off)) {
                target = o.flag(s.on);
            }
        } else if constexpr (std::is_same_v<T, Tracking>) {
            const auto newton = o.maybeChoice<bool>(m_corrector, {{"broyden", false}, {"newton", true}});
            const auto full = o.maybeChoice<bool>(m_tracker, {{"plane", false}, {"full", true}});
            if (full && !*full && o.isSet(m_corrector)) o.reject(m_corrector, "only with --tracker full");
            if (newton) {
                target = *newton ? Tracking::FullNewton : Tracking::FullBroyden;
            } else if (full) {
                target = *full ? Tracking::FullBroyden : Tracking::Plane;
            }
        } else {
            if (auto x = o.maybe<T>(m_values[value++], runOptionRange(row.rule))) target = *x;
        }
    });
}

}  // namespace hppm::cli
