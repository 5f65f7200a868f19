#pragma once
// Path files: CSV with a header "lambda,<link names>" and one row per tracked point (radians).

#include <QByteArray>
#include <QString>
#include <string>
#include <vector>

#include "hppm/method/Planner.h"

namespace hppm::io {

struct PathTable {
    std::vector<std::string> names;  // link names from the header
    std::vector<double> lambda;
    std::vector<Vec> rows;  // dim = names.size()
};

struct PathLoad {
    PathTable table;
    std::string error;  // "<source>: line N: <problem>" when not ok
    bool ok() const { return error.empty(); }
};

/// The path as CSV. A non-empty `comment` is written first as a '#' line (readers skip those), e.g. what the
/// columns mean; without one the bytes are those `hppm plan --out` has always written.
QByteArray pathCsv(const Arm& arm, const std::vector<Vec>& rows, const std::vector<double>& lambda,
                   const std::string& comment = {});

/// Parses a path CSV; when `arm` is given the header must name its links in order.
PathLoad parsePathCsv(const QByteArray& text, const std::string& source, const Arm* arm = nullptr);
PathLoad loadPathCsv(const QString& path, const Arm* arm = nullptr);

}  // namespace hppm::io
