#include "hppm/io/PathCsv.h"

#include <QFile>
#include <charconv>
#include <cmath>

#include "hppm/io/Shortest.h"

namespace hppm::io {

QByteArray pathCsv(const Arm& arm, const std::vector<Vec>& rows, const std::vector<double>& lambda,
                   const std::string& comment) {
    QByteArray out;
    if (!comment.empty()) {
        QByteArray line = QByteArray::fromStdString(comment);
        line.replace('\n', ' ').replace('\r', ' ');  // one comment line, whatever the scenario's name holds
        out += "# " + line + '\n';
    }
    out += "lambda";
    for (const auto& l : arm.links()) out.append(',').append(QByteArray::fromStdString(l.name));
    out.append('\n');
    for (size_t i = 0; i < rows.size(); ++i) {
        appendShortest(out, i < lambda.size() ? lambda[i] : 0.0);
        for (Eigen::Index j = 0; j < rows[i].size(); ++j) {
            out.append(',');
            appendShortest(out, rows[i][j]);
        }
        out.append('\n');
    }
    return out;
}

PathLoad parsePathCsv(const QByteArray& text, const std::string& source, const Arm* arm) {
    PathLoad r;
    const std::string pre = source + ": ";
    const QList<QByteArray> lines = text.split('\n');
    int lineNo = 0;
    bool header = false;
    for (QByteArray line : lines) {
        ++lineNo;
        line = line.trimmed();
        if (line.isEmpty() || line.startsWith('#')) continue;
        const QList<QByteArray> cells = line.split(',');
        if (!header) {
            if (cells.size() < 2 || cells[0].trimmed() != "lambda") {
                r.error = pre + "line " + std::to_string(lineNo) + ": the header must be lambda,<link names>";
                return r;
            }
            for (qsizetype i = 1; i < cells.size(); ++i)
                r.table.names.push_back(cells[i].trimmed().toStdString());
            if (arm) {
                if (static_cast<int>(r.table.names.size()) != arm->size()) {
                    r.error = pre + "line " + std::to_string(lineNo) + ": the header names " +
                              std::to_string(r.table.names.size()) + " links, the arm has " +
                              std::to_string(arm->size());
                    return r;
                }
                for (int i = 0; i < arm->size(); ++i) {
                    if (r.table.names[static_cast<size_t>(i)] != arm->link(i).name) {
                        r.error = pre + "line " + std::to_string(lineNo) + ": column " +
                                  std::to_string(i + 2) + " is '" + r.table.names[static_cast<size_t>(i)] +
                                  "', the arm's link " + std::to_string(i + 1) + " is '" + arm->link(i).name +
                                  "'";
                        return r;
                    }
                }
            }
            header = true;
            continue;
        }
        if (cells.size() != static_cast<qsizetype>(r.table.names.size()) + 1) {
            r.error = pre + "line " + std::to_string(lineNo) + ": expected " +
                      std::to_string(r.table.names.size() + 1) + " values, found " +
                      std::to_string(cells.size());
            return r;
        }
        if (r.table.rows.size() >= 10'000'000) {
            r.error = pre + "more than 10 million rows";
            return r;
        }
        Vec row(static_cast<Eigen::Index>(r.table.names.size()));
        double lam = 0;
        for (qsizetype i = 0; i < cells.size(); ++i) {
            const QByteArray c = cells[i].trimmed();
            double d = 0;
            const auto res = std::from_chars(c.constData(), c.constData() + c.size(), d);
            if (res.ec != std::errc() || res.ptr != c.constData() + c.size() || !std::isfinite(d)) {
                r.error = pre + "line " + std::to_string(lineNo) + ", column " + std::to_string(i + 1) +
                          ": not a finite number: '" + c.toStdString() + "'";
                return r;
            }
            if (i == 0) {
                lam = d;
            } else {
                row[i - 1] = d;
            }
        }
        r.table.lambda.push_back(lam);
        r.table.rows.push_back(row);
    }
    if (!header) r.error = pre + "empty file (no header)";
    return r;
}

PathLoad loadPathCsv(const QString& path, const Arm* arm) {
    QFile f(path);
    if (!f.open(QIODevice::ReadOnly)) {
        PathLoad r;
        r.error = path.toStdString() + ": cannot open: " + f.errorString().toStdString();
        return r;
    }
    if (f.size() > 1024LL * 1024 * 1024) {
        PathLoad r;
        r.error = path.toStdString() + ": larger than 1 GiB";
        return r;
    }
    return parsePathCsv(f.readAll(), path.toStdString(), arm);
}

}  // namespace hppm::io
