#include "hppm/io/BenchmarkLog.h"

#include <charconv>
#include <cmath>

namespace hppm::io {

namespace {
std::string oneLine(std::string s) {
    for (char& c : s) {
        if (c == '\n' || c == '\r') c = ' ';
    }
    return s;
}
std::string value(std::string s) {
    s = oneLine(std::move(s));
    for (size_t k = s.find("; "); k != std::string::npos; k = s.find("; ", k)) s[k] = ' ';
    if (!s.empty() && s.back() == ';') s.back() = ' ';
    return s;
}
void line(QByteArray& out, const std::string& s) {
    out.append(s.data(), static_cast<qsizetype>(s.size()));
    out.append('\n');
}
void multiLine(QByteArray& out, const std::string& s) {
    line(out, "<<<|");
    std::string body = s;
    while (!body.empty() && body.back() == '\n') body.pop_back();
    // A body line that starts with the closing marker would end the value early.
    for (size_t k = body.find("|>>>"); k != std::string::npos; k = body.find("|>>>", k + 1)) body[k] = '!';
    if (!body.empty()) line(out, body);
    line(out, "|>>>");
}
}  // namespace

std::string logNumber(double v) {
    if (!std::isfinite(v)) return {};
    char b[32];
    const auto r = std::to_chars(b, b + sizeof b, v);
    return std::string(b, r.ptr);
}

QByteArray benchmarkLogText(const BenchmarkLog& log) {
    QByteArray out;
    line(out, oneLine(log.library) + " version " + oneLine(log.version.empty() ? "0.0.0" : log.version));
    line(out, "Experiment " + oneLine(log.experiment));
    if (!log.experimentProperties.empty()) {
        line(out, std::to_string(log.experimentProperties.size()) + " experiment properties");
        for (const auto& [k, v] : log.experimentProperties) line(out, oneLine(k) + " = " + oneLine(v));
    }
    line(out, "Running on " + oneLine(log.host));
    line(out, "Starting at " + oneLine(log.date));
    multiLine(out, log.setup);
    if (!log.cpuinfo.empty()) multiLine(out, log.cpuinfo);
    line(out, std::to_string(log.seed) + " is the random seed");
    line(out, logNumber(log.timeLimit) + " seconds per run");
    line(out, logNumber(log.memoryLimit) + " MB per run");
    line(out, std::to_string(log.runsPerPlanner) + " runs per planner");
    line(out, logNumber(log.totalSeconds) + " seconds spent to collect the data");
    if (!log.enums.empty()) {
        line(out, std::to_string(log.enums.size()) + " enum types");
        for (const auto& [name, values] : log.enums) {
            std::string l = oneLine(name);
            for (const auto& v : values) {
                l += '|';
                l += oneLine(v);
            }
            line(out, l);
        }
    }
    line(out, std::to_string(log.planners.size()) + " planners");
    for (const auto& p : log.planners) {
        line(out, oneLine(p.name));
        line(out, std::to_string(p.common.size()) + " common properties");
        for (const auto& [k, v] : p.common) line(out, oneLine(k) + " = " + oneLine(v));
        line(out, std::to_string(p.properties.size()) + " properties for each run");
        for (const auto& k : p.properties) line(out, oneLine(k));
        line(out, std::to_string(p.runs.size()) + " runs");
        for (const auto& run : p.runs) {
            std::string l;
            for (size_t k = 0; k < p.properties.size(); ++k)
                l += (k < run.size() ? value(run[k]) : "") + "; ";
            line(out, l);
        }
        line(out, ".");
    }
    return out;
}

}  // namespace hppm::io
