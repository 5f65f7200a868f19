#pragma once
// Shared helpers of the hppm subcommands. Each subcommand lives in its own file and is listed in main.cpp.

#include <QCommandLineParser>
#include <QCoreApplication>
#include <QStringList>
#include <cmath>
#include <concepts>
#include <cstdio>
#include <initializer_list>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

namespace hppm::cli {

constexpr int kOk = 0, kFailed = 1, kBadInput = 2;

inline int usageError(QCommandLineParser& p, const QString& msg) {
    std::fprintf(stderr, "hppm: %s\n\n%s", qPrintable(msg), qPrintable(p.helpText()));
    return kBadInput;
}

inline void addHelp(QCommandLineParser& p, const QString& description) {
    p.setApplicationDescription(description);
    p.addHelpOption();
}

/// Prints "hppm: <message>" to stderr and returns kBadInput.
inline int inputError(const std::string& message) {
    std::fprintf(stderr, "hppm: %s\n", message.c_str());
    return kBadInput;
}

/// The allowed values of a numeric option: [lo, hi] with either end optionally open. An end at the type's
/// limit (or infinity) is left out of the message ("an integer >= 1").
template <typename T>
struct Range {
    T lo = std::numeric_limits<T>::lowest();
    T hi = std::numeric_limits<T>::max();
    bool openLo = false, openHi = false;

    bool contains(T v) const { return (openLo ? v > lo : v >= lo) && (openHi ? v < hi : v <= hi); }
    /// "in [1, 100]", "in (0, 3600]", ">= 0", "> 0" or "" (any value of the type).
    std::string text() const {
        const bool anyLo = std::is_signed_v<T> && lo == std::numeric_limits<T>::lowest();
        const bool anyHi = hi == std::numeric_limits<T>::max();
        auto num = [](T v) { return QString::number(v).toStdString(); };
        if (anyLo && anyHi) return {};
        if (anyHi) return (openLo ? "> " : ">= ") + num(lo);
        if (anyLo) return (openHi ? "< " : "<= ") + num(hi);
        return std::string("in ") + (openLo ? "(" : "[") + num(lo) + ", " + num(hi) + (openHi ? ")" : "]");
    }
};
/// [lo, hi].
template <typename T>
Range<T> closed(T lo, T hi) {
    return {lo, hi, false, false};
}
/// (lo, hi]: a duration or a step that must be positive and capped.
inline Range<double> leftOpen(double lo, double hi) {
    return {lo, hi, true, false};
}
/// [lo, the type's maximum].
template <typename T>
Range<T> atLeast(T lo) {
    return {lo, std::numeric_limits<T>::max(), false, false};
}
/// (0, the type's maximum].
inline Range<double> positive() {
    return {0.0, std::numeric_limits<double>::max(), true, false};
}

/// An option by its name ("count" or "--count") or by the QCommandLineOption that declared it.
struct OptionKey {
    QString name;
    OptionKey(const QCommandLineOption& o) : name(o.names().constFirst()) {}  // NOLINT: implicit on purpose
    OptionKey(const char* n) : OptionKey(QString::fromUtf8(n)) {}             // NOLINT
    OptionKey(const QString& n) : name(n.startsWith(QLatin1String("--")) ? n.mid(2) : n) {}  // NOLINT
    std::string flag() const { return "--" + name.toStdString(); }
};

/// Typed, range-checked access to the options of a processed parser. Every accessor returns a value; the
/// first bad one is recorded ("--count: expected an integer in [1, 1000000], got 'x'") and later ones are
/// still parsed, so a command reads all its options and checks once:
///
///     Options o(p);
///     const int n = o.number<int>("count", 1, 1'000'000);         // set or the option's default value
///     const double b = o.number("budget-s", leftOpen(0, 86400));  // doubles take a Range
///     const auto frame = o.maybe<int>("frame", atLeast(0));        // nullopt when not given
///     const Heat h = o.choice("heat", {{"field", Heat::Field}, {"none", Heat::None}}, Heat::Field);
///     const auto t = o.maybeChoice<bool>("tracker", {{"plane", false}, {"full", true}});
///     if (!o.ok()) return o.fail();                                 // one line on stderr, exit 2
class Options {
public:
    explicit Options(const QCommandLineParser& p) : m_p(p) {}

    bool ok() const { return m_error.empty(); }
    const std::string& error() const { return m_error; }
    /// Prints the first error ("hppm: --count: ...") and returns kBadInput.
    int fail() const { return inputError(m_error); }
    /// Records an error of the caller's own (a check across options); the first error wins.
    void reject(const OptionKey& key, const std::string& problem) {
        if (m_error.empty()) m_error = key.flag() + ": " + problem;
    }

    bool isSet(const OptionKey& key) const { return m_p.isSet(key.name); }
    bool flag(const OptionKey& key) const { return m_p.isSet(key.name); }
    QString text(const OptionKey& key) const { return m_p.value(key.name); }
    /// The option's text, or nullopt when it was not given.
    std::optional<QString> maybeText(const OptionKey& key) const {
        return isSet(key) ? std::optional<QString>(text(key)) : std::nullopt;
    }

    /// The value given, or the option's declared default; an error when it is neither or out of range.
    template <typename T>
    T number(const OptionKey& key, const Range<T>& range) {
        if (m_p.value(key.name).isEmpty() && !isSet(key)) {
            reject(key, "a value is required");
            return clampInto(T{}, range);
        }
        return parse<T>(key, range).value_or(clampInto(T{}, range));
    }
    template <typename T>
    T number(const OptionKey& key, T lo, T hi) {
        return number<T>(key, closed(lo, hi));
    }
    /// The value given, or `fallback` when the option is absent.
    template <typename T>
    T number(const OptionKey& key, const Range<T>& range, T fallback) {
        return isSet(key) ? parse<T>(key, range).value_or(fallback) : fallback;
    }
    /// The value given, or nullopt when the option is absent (or bad: then an error is recorded).
    template <typename T>
    std::optional<T> maybe(const OptionKey& key, const Range<T>& range) {
        return isSet(key) ? parse<T>(key, range) : std::nullopt;
    }

    /// One of a list of names; `fallback` when absent. "--heat: expected field, gsign or none, got 'x'".
    template <typename E>
    using Names = std::initializer_list<std::pair<const char*, std::type_identity_t<E>>>;
    template <typename E>
    E choice(const OptionKey& key, Names<E> names, E fallback) {
        return maybeChoice<E>(key, names).value_or(fallback);
    }
    /// The same without a fallback (name the type: maybeChoice<bool>(...)); nullopt when absent.
    template <typename E>
    std::optional<E> maybeChoice(const OptionKey& key, Names<E> names) {
        if (!isSet(key)) return std::nullopt;
        const QString v = text(key);
        std::string list;
        size_t k = 0;
        for (const auto& [n, e] : names) {
            if (v == QLatin1String(n)) return e;
            list += (k == 0 ? "" : (k + 1 == names.size() ? " or " : ", ")) + std::string(n);
            ++k;
        }
        reject(key, "expected " + list + ", got '" + v.toStdString() + "'");
        return std::nullopt;
    }

    /// `count` finite numbers separated by commas ("x0,x1,y0,y1"); nullopt when absent or bad.
    std::optional<std::vector<double>> numbers(const OptionKey& key, int count, const char* shape) {
        if (!isSet(key)) return std::nullopt;
        const QStringList parts = text(key).split(QLatin1Char(','));
        std::vector<double> out;
        for (const QString& s : parts) {
            bool good = false;
            const double v = s.trimmed().toDouble(&good);
            if (!good || !std::isfinite(v)) break;
            out.push_back(v);
        }
        if (parts.size() == count && static_cast<int>(out.size()) == count) return out;
        reject(key, "expected " + std::to_string(count) + " numbers " + shape + ", got '" +
                        text(key).toStdString() + "'");
        return std::nullopt;
    }

private:
    template <typename T>
    static T clampInto(T v, const Range<T>& r) {
        return v < r.lo ? r.lo : (v > r.hi ? r.hi : v);
    }
    template <typename T>
    std::optional<T> parse(const OptionKey& key, const Range<T>& range) {
        const QString v = m_p.value(key.name).trimmed();
        bool good = false;
        T x{};
        if constexpr (std::floating_point<T>) {
            x = static_cast<T>(v.toDouble(&good));
            good = good && std::isfinite(x);
        } else if constexpr (std::unsigned_integral<T>) {
            const qulonglong u = v.toULongLong(&good);
            good = good && !v.startsWith(QLatin1Char('-')) && u <= std::numeric_limits<T>::max();
            x = static_cast<T>(u);
        } else {
            const qlonglong s = v.toLongLong(&good);
            good = good && s >= std::numeric_limits<T>::lowest() && s <= std::numeric_limits<T>::max();
            x = static_cast<T>(s);
        }
        if (good && range.contains(x)) return x;
        const std::string kind = std::floating_point<T> ? "a number" : "an integer";
        const std::string r = range.text();
        reject(key, "expected " + kind + (r.empty() ? "" : " " + r) + ", got '" + v.toStdString() + "'");
        return std::nullopt;
    }

    const QCommandLineParser& m_p;
    std::string m_error;
};

// One function per subcommand: args[0] is "hppm <command>", the rest its arguments.
int cmdPlan(const QStringList& args);
int cmdVerify(const QStringList& args);
int cmdList(const QStringList& args);
int cmdSettings(const QStringList& args);  // the planner settings table (docs/scenario-format.md)
int cmdCat(const QStringList& args);
int cmdSim(const QStringList& args);
int cmdSend(const QStringList& args);
int cmdExport(const QStringList& args);
int cmdCSpace(const QStringList& args);

/// Runs the executable `name` next to this one with args[1..] (stdin, stdout and stderr passed through) and
/// returns its exit code; `what` names the command in the error when it is missing or crashes.
int execSibling(const char* name, const QStringList& args, const char* what);
int cmdBenchExec(const QStringList& args);  // hppm bench: execs hppm-bench
int cmdBench(const QStringList& args);      // the benchmark itself (in hppm-bench only)
int cmdTune(const QStringList& args);
int cmdSoak(const QStringList& args);
int cmdSerialSoak(const QStringList& args);
int cmdTuneSuite(const QStringList& args);  // needs hppm::sampling (OMPL or the stub)

}  // namespace hppm::cli
