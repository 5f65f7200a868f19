#pragma once
// Generated scenarios for the bench's scaling family.

#include <QString>
#include <string>
#include <vector>

#include "hppm/model/Scenario.h"

namespace hppm::cli {

/// A corridor: a chain of `links` equal links (total length 1) sweeping from +0.5 rad to -0.5 rad between two
/// rows of `obstacles` small circles (alternately above and below the swept sector), default aux rows, two
/// singular points per link. Always valid; the straight sweep is collision-free, so the planner can succeed.
Scenario corridorScenario(int links, int obstacles);

/// One curve of the scaling plot: microseconds per sphere against links (byLinks) or obstacles.
struct ScalingSeries {
    std::string label;
    bool byLinks = true;
    std::vector<double> x, y;
};
/// Writes a log-log PNG of the series (QCustomPlot, offscreen); returns an error message or "".
std::string plotScaling(const std::vector<ScalingSeries>& series, const QString& file);

/// Runs the scaling family with the given hppm planners and prints the table; optional JSON and PNG plot.
int runScaling(const std::vector<std::string>& planners, int repeat, const QString& plotFile,
               const QString& jsonFile);

}  // namespace hppm::cli
