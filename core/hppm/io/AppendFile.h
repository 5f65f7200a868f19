#pragma once
// The one routine's sibling for logs that grow while a program runs (the simulator's executed commands):
// appended a line at a time, so a save of the whole file per line (writeFileSafely) does not fit. Every
// write is checked (a short write is continued), the same fault seam applies (hppm/io/SafeWrite.h: Open,
// Write), and a failure names the file and the cause in the same words ("sim.log: not saved: the disk is full
// (No space left on device) while appending; the previous version is unchanged"): the bytes already in the
// file are never touched, and nothing after the failure is written (the log ends before that entry).
//
// Plain POSIX and the standard library (no Qt).

#include <string>
#include <string_view>

#include "hppm/io/SafeWrite.h"

namespace hppm::io {

class AppendFile {
public:
    AppendFile() = default;
    ~AppendFile();
    AppendFile(const AppendFile&) = delete;
    AppendFile& operator=(const AppendFile&) = delete;

    /// Opens (creating it if needed) `path` for appending.
    WriteOutcome open(const std::string& path);
    /// Appends `bytes` with one checked write loop; after a failure every later append fails too (with the
    /// first failure's outcome), so the log never has a hole in the middle.
    WriteOutcome append(std::string_view bytes);
    bool isOpen() const { return m_fd >= 0; }

private:
    std::string m_path;
    int m_fd = -1;
    WriteOutcome m_failed;  // the first failure, kept
};

}  // namespace hppm::io
