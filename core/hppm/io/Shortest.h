#pragma once
// A number in its shortest round-trip form (std::to_chars), as the scenario writer and the path CSV write it:
// read back, it is the same double.

#include <QByteArray>
#include <charconv>

namespace hppm::io {

inline void appendShortest(QByteArray& out, double d) {
    char buf[64];
    const auto r = std::to_chars(buf, buf + sizeof buf, d);
    out.append(buf, static_cast<qsizetype>(r.ptr - buf));
}

}  // namespace hppm::io
