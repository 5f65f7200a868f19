#pragma once
// hppm bench's report: a row's JSON, the table and the summary on stdout, the CSV. Part of hppm-bench
// (Bench.cpp); not an API.

#include <QByteArray>
#include <QJsonArray>
#include <QJsonObject>
#include <string>
#include <vector>

#include "BenchRun.h"

namespace hppm::cli::benchcmd {

/// One row's JSON (its runs' medians and ranges, the tuner's stages).
QJsonObject rowJson(const Row& row);
/// The table of rows on stdout.
void printTable(const QJsonArray& rows);
/// Per planner over the scenarios: verified counts and median times (bench runs with several scenarios).
QJsonArray summaryJson(const std::vector<std::string>& planners, const QJsonArray& rows);
void printSummary(const QJsonArray& summary);
/// The rows as CSV.
QByteArray csvOf(const QJsonArray& rows);

}  // namespace hppm::cli::benchcmd
