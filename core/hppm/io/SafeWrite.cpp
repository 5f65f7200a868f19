#include "hppm/io/SafeWrite.h"

#include <dirent.h>
#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <climits>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <mutex>

#include "hppm/io/AppendFile.h"

namespace hppm::io {

namespace {

std::mutex g_faultMutex;
std::optional<fault::Injection> g_fault;

std::optional<fault::Injection> currentFault() {
    std::lock_guard<std::mutex> lock(g_faultMutex);
    return g_fault;
}

/// The errno injected for `step`, or 0.
int injected(fault::Step step) {
    const auto f = currentFault();
    return f && f->step == step ? f->error : 0;
}

WriteFault classify(int err) {
    switch (err) {
        case ENOSPC:
        case EDQUOT:
            return WriteFault::DiskFull;
        case EROFS:
            return WriteFault::ReadOnly;
        case EACCES:
        case EPERM:
            return WriteFault::Permission;
        case EIO:
            return WriteFault::IoError;
        case EISDIR:
            return WriteFault::NotAFile;
        default:
            return WriteFault::Other;
    }
}

const char* stepWords(fault::Step step) {
    switch (step) {
        case fault::Step::Open:
            return "creating the temporary file";
        case fault::Step::Write:
            return "writing";
        case fault::Step::Sync:
            return "flushing to disk";
        case fault::Step::ReadBack:
            return "reading back what was written";
        case fault::Step::Close:
            return "closing the file";
        case fault::Step::Link:
            return "naming the new file";
        case fault::Step::Backup:
            return "keeping the previous version";
        case fault::Step::Rename:
            return "replacing the file";
        case fault::Step::DirSync:
            return "syncing the folder";
    }
    return "writing";
}

std::string folderOf(const std::string& path) {
    const auto slash = path.find_last_of('/');
    if (slash == std::string::npos) return ".";
    if (slash == 0) return "/";
    return path.substr(0, slash);
}

std::string baseOf(const std::string& path) {
    const auto slash = path.find_last_of('/');
    return slash == std::string::npos ? path : path.substr(slash + 1);
}

/// Follows a symbolic link to the file it names (so the link survives the save); the path itself when it
/// is not a link or the link dangles.
std::string resolveTarget(const std::string& path) {
    struct stat st {};
    if (::lstat(path.c_str(), &st) != 0 || !S_ISLNK(st.st_mode)) return path;
    char buf[PATH_MAX];
    if (::realpath(path.c_str(), buf) != nullptr) return buf;
    return path;
}

/// The process umask, without changing it (umask(2) can only be read by setting it, which races with
/// other threads creating files): /proc/self/status, else the usual 022.
mode_t currentUmask() {
    if (FILE* f = std::fopen("/proc/self/status", "r")) {
        char line[256];
        unsigned mask = 022;
        while (std::fgets(line, sizeof line, f)) {
            if (std::sscanf(line, "Umask: %o", &mask) == 1) break;
        }
        std::fclose(f);
        return static_cast<mode_t>(mask);
    }
    return 022;
}

bool readAll(int fd, std::string& out) {
    char buf[1 << 16];
    for (;;) {
        const ssize_t n = ::read(fd, buf, sizeof buf);
        if (n < 0) {
            if (errno == EINTR) continue;
            return false;
        }
        if (n == 0) return true;
        out.append(buf, static_cast<size_t>(n));
    }
}

/// Reads the current target, if any (for the backup decision). nullopt when it cannot be read.
std::optional<std::string> readFile(const std::string& path) {
    const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd < 0) return std::nullopt;
    std::string s;
    const bool ok = readAll(fd, s);
    ::close(fd);
    if (!ok) return std::nullopt;
    return s;
}

std::atomic<unsigned> g_tempCounter{0};

/// "." + base + ".tmp-<pid>-": every temporary of a save to `base` starts so, whichever way it was made.
std::string tempPrefix(const std::string& base) {
    return "." + base + ".tmp-";
}

/// Removes the temporaries that a killed save left in `dir` (their process is gone). Best effort.
void removeStaleTemporaries(const std::string& dir, const std::string& base) {
    DIR* d = ::opendir(dir.c_str());
    if (!d) return;
    const std::string prefix = tempPrefix(base);
    while (const dirent* e = ::readdir(d)) {
        const std::string name = e->d_name;
        if (name.compare(0, prefix.size(), prefix) != 0) continue;
        const long pid = std::strtol(name.c_str() + prefix.size(), nullptr, 10);
        if (pid <= 0 || pid == ::getpid()) continue;
        if (::kill(static_cast<pid_t>(pid), 0) == -1 && errno == ESRCH)
            ::unlinkat(::dirfd(d), name.c_str(), 0);
    }
    ::closedir(d);
}

/// One attempt's state; the destructor removes what a failed attempt left behind.
struct Attempt {
    int fd = -1;
    std::string named;  // the temporary's name once it has one
    ~Attempt() {
        if (fd >= 0) ::close(fd);
        if (!named.empty()) ::unlink(named.c_str());
    }
};

struct Failed {
    fault::Step step;
    int err;                                // 0: not an OS error (a read-back mismatch, the caller's check)
    std::string detail;                     // the cause when err == 0
    WriteFault kind = WriteFault::IoError;  // when err == 0
};

class Writer {
public:
    Writer(std::string path, std::string_view bytes, const SafeWriteOptions& options)
        : m_shown(std::move(path)), m_bytes(bytes), m_options(options) {
        m_target = resolveTarget(m_shown);
        m_dir = folderOf(m_target);
        m_base = baseOf(m_target);
    }

    WriteOutcome run();

private:
    WriteOutcome failure(const Failed& f) const;
    WriteOutcome fromErrno(fault::Step step, int err) const { return failure({step, err, {}}); }
    std::optional<Failed> writeTemporary(Attempt& a, bool allowUnnamed);
    std::optional<Failed> nameTemporary(Attempt& a, bool& retryNamed);
    WriteOutcome plainWrite();  // targets that are not regular files (a FIFO, /dev/stdout)
    std::optional<WriteOutcome> inspectTarget();
    int syncFolder() const;

    std::string m_shown, m_target, m_dir, m_base;
    std::string_view m_bytes;
    const SafeWriteOptions& m_options;
    bool m_exists = false;
    mode_t m_mode = 0;
};

WriteOutcome Writer::failure(const Failed& f) const {
    WriteOutcome r;
    r.osError = f.err;
    r.fault = f.err != 0 ? classify(f.err) : f.kind;
    const std::string cause = f.err != 0 ? describeOsError(f.err) : f.detail;
    std::string tail;
    if (f.step == fault::Step::DirSync) {
        tail = "; the new version is in place but may not survive a power loss" +
               std::string(m_exists && m_options.keepBackup
                               ? " (the previous one is in " + backupPathOf(m_shown) + ")"
                               : "");
    } else {
        tail = m_exists ? "; the previous version is unchanged" : "; nothing was written";
    }
    r.message = m_shown + ": not saved: " + cause + " while " + stepWords(f.step) + tail;
    return r;
}

std::optional<Failed> Writer::writeTemporary(Attempt& a, bool allowUnnamed) {
    if (const int e = injected(fault::Step::Open)) return Failed{fault::Step::Open, e, {}};
#ifdef O_TMPFILE
    if (allowUnnamed) {
        a.fd = ::open(m_dir.c_str(), O_TMPFILE | O_RDWR | O_CLOEXEC, 0666);
        if (a.fd < 0 && errno != EOPNOTSUPP && errno != EISDIR && errno != EINVAL && errno != ENOTSUP)
            return Failed{fault::Step::Open, errno, {}};
    }
#else
    (void)allowUnnamed;
#endif
    if (a.fd < 0) {
        std::string templ = m_dir + "/" + tempPrefix(m_base) + std::to_string(::getpid()) + "-XXXXXX";
        a.fd = ::mkostemp(templ.data(), O_CLOEXEC);
        if (a.fd < 0) return Failed{fault::Step::Open, errno, {}};
        a.named = templ;
        if (!m_exists) ::fchmod(a.fd, 0666 & ~currentUmask());
    }
    if (m_exists) ::fchmod(a.fd, m_mode & 07777);

    const auto f = currentFault();
    size_t done = 0;
    while (done < m_bytes.size()) {
        size_t chunk = std::min<size_t>(m_bytes.size() - done, size_t{1} << 20);
        if (f && f->step == fault::Step::Write) {
            const auto allowed = static_cast<size_t>(std::max<long long>(0, f->afterBytes));
            if (done >= allowed) return Failed{fault::Step::Write, f->error, {}};
            chunk = std::min(chunk, allowed - done);
        }
        const ssize_t n = ::write(a.fd, m_bytes.data() + done, chunk);
        if (n < 0) {
            if (errno == EINTR) continue;
            return Failed{fault::Step::Write, errno, {}};
        }
        if (n == 0) return Failed{fault::Step::Write, EIO, {}};
        done += static_cast<size_t>(n);
    }
    if (const int e = injected(fault::Step::Sync)) return Failed{fault::Step::Sync, e, {}};
    if (::fdatasync(a.fd) != 0) return Failed{fault::Step::Sync, errno, {}};

    // Read back what the disk holds now and compare it with what was meant.
    if (const int e = injected(fault::Step::ReadBack)) return Failed{fault::Step::ReadBack, e, {}};
    struct stat st {};
    if (::fstat(a.fd, &st) != 0) return Failed{fault::Step::ReadBack, errno, {}};
    if (static_cast<size_t>(st.st_size) != m_bytes.size()) {
        return Failed{
            fault::Step::ReadBack, 0,
            "read back " + std::to_string(st.st_size) + " of " + std::to_string(m_bytes.size()) + " bytes"};
    }
    if (::lseek(a.fd, 0, SEEK_SET) != 0) return Failed{fault::Step::ReadBack, errno, {}};
    std::string back;
    back.reserve(m_bytes.size());
    if (!readAll(a.fd, back)) return Failed{fault::Step::ReadBack, errno, {}};
    if (back != m_bytes)
        return Failed{fault::Step::ReadBack, 0, "read back bytes that differ from those written"};
    if (m_options.check) {
        if (std::string problem = m_options.check(back); !problem.empty())
            return Failed{fault::Step::ReadBack, 0, "the written file would not load: " + problem,
                          WriteFault::CheckFailed};
    }
    return std::nullopt;
}

std::optional<Failed> Writer::nameTemporary(Attempt& a, bool& retryNamed) {
    retryNamed = false;
    if (const int e = injected(fault::Step::Link)) return Failed{fault::Step::Link, e, {}};
    if (!a.named.empty()) return std::nullopt;
    const std::string name = m_dir + "/" + tempPrefix(m_base) + std::to_string(::getpid()) + "-" +
                             std::to_string(g_tempCounter.fetch_add(1));
    const std::string proc = "/proc/self/fd/" + std::to_string(a.fd);
    if (::linkat(AT_FDCWD, proc.c_str(), AT_FDCWD, name.c_str(), AT_SYMLINK_FOLLOW) == 0) {
        a.named = name;
        return std::nullopt;
    }
    const int procErr = errno;
#ifdef AT_EMPTY_PATH
    if (::linkat(a.fd, "", AT_FDCWD, name.c_str(), AT_EMPTY_PATH) == 0) {
        a.named = name;
        return std::nullopt;
    }
#endif
    // No /proc and no right to link by descriptor (a chroot, say): write a named temporary instead.
    if (procErr == ENOENT || procErr == EPERM || procErr == EACCES || procErr == EXDEV) {
        retryNamed = true;
        return std::nullopt;
    }
    return Failed{fault::Step::Link, procErr, {}};
}

WriteOutcome Writer::plainWrite() {
    if (const int e = injected(fault::Step::Open)) return fromErrno(fault::Step::Open, e);
    const int fd = ::open(m_target.c_str(), O_WRONLY | O_CLOEXEC);
    if (fd < 0) return fromErrno(fault::Step::Open, errno);
    size_t done = 0;
    while (done < m_bytes.size()) {
        const ssize_t n = ::write(fd, m_bytes.data() + done, m_bytes.size() - done);
        if (n < 0 && errno == EINTR) continue;
        if (n <= 0) {
            const int e = n < 0 ? errno : EIO;
            ::close(fd);
            return fromErrno(fault::Step::Write, e);
        }
        done += static_cast<size_t>(n);
    }
    if (::close(fd) != 0) return fromErrno(fault::Step::Close, errno);
    return {};
}

/// The target's folder is missing or not a folder (or cannot be looked at): the outcome, else nullopt.
std::optional<WriteOutcome> folderProblem(const std::string& shown, const std::string& dir) {
    struct stat dirSt {};
    if (::stat(dir.c_str(), &dirSt) != 0) {
        WriteOutcome r;
        r.osError = errno;
        r.fault = errno == ENOENT ? WriteFault::MissingFolder : classify(errno);
        r.message = shown + ": not saved: " +
                    (errno == ENOENT ? "the folder " + dir + " does not exist" : describeOsError(errno)) +
                    "; nothing was written";
        return r;
    }
    if (!S_ISDIR(dirSt.st_mode)) {
        WriteOutcome r;
        r.osError = ENOTDIR;
        r.fault = WriteFault::MissingFolder;
        r.message = shown + ": not saved: " + dir + " is not a folder; nothing was written";
        return r;
    }
    return std::nullopt;
}

// The folder and what is at the path now: an outcome when the save ends here (a missing folder, a folder at
// the path, or a target that is no regular file, written plainly); m_exists and m_mode otherwise.
std::optional<WriteOutcome> Writer::inspectTarget() {
    if (auto problem = folderProblem(m_shown, m_dir)) return *problem;
    struct stat st {};
    if (::stat(m_target.c_str(), &st) == 0) {
        if (S_ISDIR(st.st_mode)) {
            WriteOutcome r;
            r.osError = EISDIR;
            r.fault = WriteFault::NotAFile;
            r.message = m_shown + ": not saved: it is a folder";
            return r;
        }
        if (!S_ISREG(st.st_mode)) return plainWrite();
        m_exists = true;
        m_mode = st.st_mode;
    }
    return std::nullopt;
}

// The folder synced, so that the rename survives a power loss: its error number, or 0.
int Writer::syncFolder() const {
    int dirErr = injected(fault::Step::DirSync);
    if (dirErr == 0) {
        const int dfd = ::open(m_dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
        if (dfd >= 0) {
            if (::fsync(dfd) != 0 && errno != EINVAL && errno != EROFS) dirErr = errno;
            ::close(dfd);
        }
    }
    return dirErr;
}

WriteOutcome Writer::run() {
    if (auto end = inspectTarget()) return *end;

    removeStaleTemporaries(m_dir, m_base);
    std::optional<std::string> previous;
    if (m_exists && m_options.keepBackup) {
        previous = readFile(m_target);
        // Already exactly these bytes: nothing to write, and the backup stays the older version.
        if (previous && *previous == m_bytes) return {};
    }

    Attempt a;
    bool retryNamed = false;
    if (auto f = writeTemporary(a, true)) return failure(*f);
    if (auto f = nameTemporary(a, retryNamed)) return failure(*f);
    if (retryNamed) {
        ::close(a.fd);
        a.fd = -1;
        if (auto f = writeTemporary(a, false)) return failure(*f);
    }
    if (const int e = injected(fault::Step::Close)) return fromErrno(fault::Step::Close, e);
    const int fd = a.fd;
    a.fd = -1;
    if (::close(fd) != 0) return fromErrno(fault::Step::Close, errno);

    // The previous version: a hard link under a hidden name now, renamed to <path>.bak once the new file is
    // in place (so a failed rename below leaves the older backup as it was).
    const bool backup = m_exists && m_options.keepBackup && (!previous || *previous != m_bytes);
    const std::string bak = backupPathOf(m_target);
    const std::string bakNew = m_dir + "/." + m_base + ".bak-new";
    bool bakLinked = false, bakByRename = false;
    if (backup) {
        if (const int e = injected(fault::Step::Backup)) return fromErrno(fault::Step::Backup, e);
        ::unlink(bakNew.c_str());
        if (::link(m_target.c_str(), bakNew.c_str()) == 0) {
            bakLinked = true;
        } else if (errno == EPERM || errno == EXDEV || errno == ENOTSUP || errno == EOPNOTSUPP ||
                   errno == EMLINK) {
            bakByRename = true;  // a file system without hard links
        } else {
            return fromErrno(fault::Step::Backup, errno);
        }
    }
    if (const int e = injected(fault::Step::Rename)) {
        if (bakLinked) ::unlink(bakNew.c_str());
        return fromErrno(fault::Step::Rename, e);
    }
    if (bakByRename && ::rename(m_target.c_str(), bak.c_str()) != 0)
        return fromErrno(fault::Step::Backup, errno);
    if (::rename(a.named.c_str(), m_target.c_str()) != 0) {
        const int e = errno;
        if (bakLinked) ::unlink(bakNew.c_str());
        if (bakByRename) ::rename(bak.c_str(), m_target.c_str());
        return fromErrno(fault::Step::Rename, e);
    }
    a.named.clear();  // it is the target now

    WriteOutcome r;
    if (bakLinked && ::rename(bakNew.c_str(), bak.c_str()) != 0) {
        r.warning = m_shown + ": saved, but the previous version could not be kept as " + bak + " (" +
                    describeOsError(errno) + "); it is in " + bakNew;
    }
    if (const int dirErr = syncFolder(); dirErr != 0) return fromErrno(fault::Step::DirSync, dirErr);
    return r;
}

}  // namespace

WriteOutcome writeFileSafely(const std::string& path, std::string_view bytes,
                             const SafeWriteOptions& options) {
    if (path.empty()) {
        WriteOutcome r;
        r.fault = WriteFault::Other;
        r.message = "not saved: no file name given";
        return r;
    }
    return Writer(path, bytes, options).run();
}

AppendFile::~AppendFile() {
    if (m_fd >= 0) ::close(m_fd);
}

WriteOutcome AppendFile::open(const std::string& path) {
    m_path = path;
    m_failed = {};
    auto fail = [&](int err) {
        struct stat st {};
        m_failed.fault = classify(err);
        m_failed.osError = err;
        m_failed.message = path + ": not saved: " + describeOsError(err) + " while opening it to append" +
                           (::stat(path.c_str(), &st) == 0 ? "; the previous version is unchanged"
                                                           : "; nothing was written");
        return m_failed;
    };
    if (auto problem = folderProblem(path, folderOf(resolveTarget(path)))) return m_failed = *problem;
    if (const int e = injected(fault::Step::Open)) return fail(e);
    m_fd = ::open(path.c_str(), O_WRONLY | O_APPEND | O_CREAT | O_CLOEXEC, 0666);
    if (m_fd < 0) return fail(errno);
    return {};
}

WriteOutcome AppendFile::append(std::string_view bytes) {
    if (!m_failed.ok()) return m_failed;
    if (m_fd < 0) {
        m_failed.fault = WriteFault::Other;
        m_failed.message = m_path + ": not saved: the file is not open";
        return m_failed;
    }
    // A failed append is cut back to where it began: the log keeps whole entries only.
    struct stat st {};
    const off_t before = ::fstat(m_fd, &st) == 0 ? st.st_size : -1;
    const auto f = currentFault();
    size_t done = 0;
    while (done < bytes.size()) {
        size_t chunk = bytes.size() - done;
        int err = 0;
        if (f && f->step == fault::Step::Write) {
            const auto allowed = static_cast<size_t>(std::max<long long>(0, f->afterBytes));
            if (done >= allowed) err = f->error;
            chunk = std::min(chunk, allowed - std::min(allowed, done));
        }
        if (err == 0) {
            const ssize_t n = ::write(m_fd, bytes.data() + done, chunk);
            if (n < 0 && errno == EINTR) continue;
            if (n > 0) {
                done += static_cast<size_t>(n);
                continue;
            }
            err = n < 0 ? errno : EIO;
        }
        const bool cut = done > 0 && (before < 0 || ::ftruncate(m_fd, before) != 0);
        m_failed.fault = classify(err);
        m_failed.osError = err;
        m_failed.message = m_path + ": not saved: " + describeOsError(err) + " while appending; " +
                           (cut ? "its last entry is cut short" : "the previous version is unchanged") +
                           " and nothing more is written to it";
        return m_failed;
    }
    return {};
}

std::string backupPathOf(const std::string& path) {
    return path + ".bak";
}

std::string describeOsError(int err) {
    const std::string os = std::strerror(err);
    switch (err) {
        case ENOSPC:
            return "the disk is full (" + os + ")";
        case EDQUOT:
            return "the disk quota is used up (" + os + ")";
        case EROFS:
            return "the file system is read-only (" + os + ")";
        case EACCES:
        case EPERM:
            return "permission denied (" + os + ")";
        case EIO:
            return "the device reported an input/output error (" + os + ")";
        case ENOENT:
            return "a folder on the way does not exist (" + os + ")";
        default:
            return os;
    }
}

namespace fault {
void inject(std::optional<Injection> injection) {
    std::lock_guard<std::mutex> lock(g_faultMutex);
    g_fault = injection;
}

const char* stepName(Step step) {
    switch (step) {
        case Step::Open:
            return "open";
        case Step::Write:
            return "write";
        case Step::Sync:
            return "sync";
        case Step::ReadBack:
            return "read-back";
        case Step::Close:
            return "close";
        case Step::Link:
            return "link";
        case Step::Backup:
            return "backup";
        case Step::Rename:
            return "rename";
        case Step::DirSync:
            return "dir-sync";
    }
    return "?";
}
}  // namespace fault

}  // namespace hppm::io
