// libFuzzer target: path CSV text -> table or a clear error (never a crash). Accepted tables satisfy their
// invariants, and writing a table back as CSV and parsing it again gives the same numbers bit for bit.

#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "hppm/io/PathCsv.h"

namespace {

[[noreturn]] void fail(const char* what) {
    std::fprintf(stderr, "fuzz_pathcsv: %s\n", what);
    std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const QByteArray text =
        QByteArray::fromRawData(reinterpret_cast<const char*>(data), static_cast<qsizetype>(size));
    const auto r = hppm::io::parsePathCsv(text, "fuzz.csv");
    if (!r.ok()) {
        if (r.error.rfind("fuzz.csv: ", 0) != 0) fail("error message does not name the source");
        return 0;
    }
    const auto& t = r.table;
    if (t.lambda.size() != t.rows.size()) fail("lambda and row counts differ");
    for (size_t i = 0; i < t.rows.size(); ++i) {
        if (t.rows[i].size() != static_cast<Eigen::Index>(t.names.size()))
            fail("row size differs from the header");
        if (!t.rows[i].allFinite() || !std::isfinite(t.lambda[i])) fail("non-finite value accepted");
    }
    // Write back through an arm with the header's names (when they make a valid arm) and parse again.
    if (t.names.empty() || t.names.size() > 256) return 0;
    std::vector<hppm::Link> links;
    for (const auto& n : t.names) {
        if (n.empty() || n.find_first_of(",\n\r#") != std::string::npos ||
            n != QByteArray::fromStdString(n).trimmed().toStdString()) {
            return 0;  // a name the CSV cannot carry verbatim
        }
        links.push_back(hppm::Link{n, 1.0, static_cast<int>(links.size()) - 1});
    }
    const hppm::Arm arm(hppm::Vec2::Zero(), links);
    const QByteArray again = hppm::io::pathCsv(arm, t.rows, t.lambda);
    const auto r2 = hppm::io::parsePathCsv(again, "fuzz.csv", &arm);
    if (!r2.ok()) fail("pathCsv output does not parse back");
    if (r2.table.rows.size() != t.rows.size()) fail("row count changed in the round trip");
    for (size_t i = 0; i < t.rows.size(); ++i) {
        if (!(r2.table.rows[i].array() == t.rows[i].array()).all() || r2.table.lambda[i] != t.lambda[i]) {
            fail("values changed in the round trip");
        }
    }
    return 0;
}
