#pragma once
// OMPL's benchmark log format (the text ompl::tools::Benchmark writes and ompl_benchmark_statistics.py
// reads into the database Planner Arena shows): one experiment per file. `hppm bench --ompl-log` writes its
// runs in it, so HPPM's planners and OMPL's can be compared in OMPL's tools without C++. The grammar is in
// OMPL's documentation ("The benchmark logfile format"); docs/bench.md lists what hppm writes.

#include <QByteArray>
#include <string>
#include <utility>
#include <vector>

namespace hppm::io {

struct BenchmarkLog {
    std::string library = "HPPM";  // "<library> version <version>"
    std::string version;
    std::string experiment;                                                 // one word or more, no newline
    std::vector<std::pair<std::string, std::string>> experimentProperties;  // "name TYPE", value
    std::string host, date;
    std::string setup, cpuinfo;  // multi-line; cpuinfo may be empty (then left out)
    unsigned long seed = 0;
    double timeLimit = 0, memoryLimit = 0;
    int runsPerPlanner = 0;
    double totalSeconds = 0;
    /// Enum types: name, then the description of values 0, 1, ...
    std::vector<std::pair<std::string, std::vector<std::string>>> enums;
    struct Planner {
        std::string name;
        std::vector<std::pair<std::string, std::string>> common;  // "name = value" lines
        std::vector<std::string> properties;         // "name TYPE" (TYPE: BOOLEAN, INTEGER, REAL, ENUM)
        std::vector<std::vector<std::string>> runs;  // one value per property ("" = none)
    };
    std::vector<Planner> planners;
};

/// The log's text. Values are written as given ("" for a missing one); names must not contain newlines and
/// values no "; " (checked: such a character is replaced by a space).
QByteArray benchmarkLogText(const BenchmarkLog& log);

/// A number for a log value: shortest round-trip form, "" when not finite (the reader stores NULL).
std::string logNumber(double v);

}  // namespace hppm::io
