#pragma once
// The one routine that writes every file the project produces: scenarios, tuned files, paths, reports,
// C-space grids and pictures, RAPL-3 programs, robot profiles, autosaves and recovery files.
//
// Steps: write an unnamed (O_TMPFILE) or hidden temporary in the target's folder, checking every write;
// fdatasync it; read it back and compare it byte for byte (and run the caller's check, e.g. a JSON parse);
// give it a name; keep the previous version by a hard link (never by rewriting it); rename it over the
// target; sync the folder. Nothing the user had is touched before the new bytes are known to be on disk,
// so a failure at any step leaves the target and its backup byte-identical, and the message names the
// file, the OS reason and the step ("prev.json: not saved: the disk is full (No space left on device)
// while writing; the previous version is unchanged").
//
// Plain POSIX and the standard library (no Qt): every layer can use it.

#include <functional>
#include <optional>
#include <string>
#include <string_view>

namespace hppm::io {

/// What went wrong, in the words a user needs to act on it.
enum class WriteFault {
    None,
    DiskFull,       // ENOSPC, EDQUOT
    ReadOnly,       // EROFS
    MissingFolder,  // the target's folder does not exist
    Permission,     // EACCES, EPERM
    IoError,        // EIO, and a read-back that differs from what was written
    NotAFile,       // the target is a folder or a device
    CheckFailed,    // the caller's check rejected the bytes read back
    Other,
};

struct WriteOutcome {
    WriteFault fault = WriteFault::None;
    int osError = 0;      // errno of the failing call (0 for CheckFailed and a read-back mismatch)
    std::string message;  // empty on success; else "<path>: not saved: <cause> while <step>; ..."
    std::string warning;  // success with a caveat (the backup could not be kept)
    bool ok() const { return fault == WriteFault::None; }
};

struct SafeWriteOptions {
    /// Keep the previous version of an existing target whose bytes differ as backupPathOf(path): a hard
    /// link to the old file (on a file system without hard links, the old file is renamed there), made only
    /// once the new bytes are on disk. An older backup is replaced atomically.
    bool keepBackup = false;
    /// Runs on the bytes read back from the synced temporary: "" = fine, else what is wrong with them.
    std::function<std::string(std::string_view)> check;
};

/// Writes `bytes` to `path` as described above. A symbolic link is followed (its target is replaced).
WriteOutcome writeFileSafely(const std::string& path, std::string_view bytes,
                             const SafeWriteOptions& options = {});

/// Where writeFileSafely keeps the previous version of `path`: "<path>.bak".
std::string backupPathOf(const std::string& path);

/// The user-facing words for an errno: "the disk is full (No space left on device)".
std::string describeOsError(int err);

/// The test seam: make one step of the next writes fail with an errno, as a full disk, a failing device or
/// a revoked permission would. Process-wide; for tests only (tests/core/tst_safe_write.cpp).
namespace fault {
enum class Step { Open, Write, Sync, ReadBack, Close, Link, Backup, Rename, DirSync };
struct Injection {
    Step step = Step::Write;
    int error = 0;             // the errno the step fails with
    long long afterBytes = 0;  // Write: bytes that succeed before the failure (a short write)
};
/// Installs (or, with nullopt, removes) the injection; it stays until removed.
void inject(std::optional<Injection> injection);
const char* stepName(Step step);
}  // namespace fault

}  // namespace hppm::io
