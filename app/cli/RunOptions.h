#pragma once
// The command-line options of the planner settings one run may override: one option per Run row of the
// settings table (hppm/model/PlannerSettings.h), named after its file key (sphere_radius -> --sphere-radius),
// with the row's range and help. Numbers take a value (--max-crossings 20); a switch is a pair
// (--step-guard / --no-step-guard); the tracking is --tracker plane|full with --corrector broyden|newton (the
// full tracker's). The names the command line had before the table stay as aliases: --radius,
// --adaptive (--adaptive-radius), --paper (--no-adaptive-radius: the paper's fixed radius), --no-guard
// (--no-step-guard). Used by every subcommand that plans with overrides: hppm plan, hppm soak.

#include <QCommandLineOption>
#include <QCommandLineParser>
#include <vector>

#include "Cli.h"
#include "hppm/model/PlannerSettings.h"

namespace hppm::cli {

/// The option names of a Run setting, by its file key ("sphere_radius"): the value option's names (a number
/// setting), a switch's on and off names (a bool setting). The names the command line had before the settings
/// table come first (messages name an option by its first name), the key's own name last.
QStringList runOptionValueNames(const char* key);
QStringList runOptionOnNames(const char* key);
QStringList runOptionOffNames(const char* key);

/// A setting's range as the command line checks it (and as its help and `hppm settings` print it).
template <typename T>
Range<T> runOptionRange(const setting::Range<T>& r) {
    return {r.lo, r.hi, r.openLo, false};
}

class RunOptions {
public:
    /// Declares the options on `p`. `fallback` holds what the subcommand uses when an option is absent (its
    /// help says so); unset = the scenario's value.
    explicit RunOptions(QCommandLineParser& p, const SettingOverrides& fallback = {});

    /// The run's overrides from the processed parser into `out`: every option given, else the fallback. A
    /// bad value or two options that exclude each other are recorded in `o` (one line, exit 2).
    void read(Options& o, SettingOverrides& out) const;

private:
    struct Switch {  // a bool setting: its on and off options
        QCommandLineOption on, off;
    };
    SettingOverrides m_fallback;
    std::vector<QCommandLineOption> m_values;  // the number settings, in the table's order
    std::vector<Switch> m_switches;            // the bool settings, in the table's order
    QCommandLineOption m_tracker, m_corrector;
};

}  // namespace hppm::cli
