#pragma once
// Test support: a real, tiny file system to fill up (root only, as in CI): a tmpfs of a few KiB mounted on a
// fresh folder, filled to the last byte, remounted read-only. The full-disk reproductions of issue #26.

#include <sys/mount.h>
#include <unistd.h>

#include <QFile>
#include <QTemporaryDir>
#include <cerrno>
#include <cstring>
#include <string>

namespace hppm::test {

inline bool canMount() {
    return ::geteuid() == 0;
}

/// A tmpfs of `kb` KiB mounted at a fresh folder; unmounted at destruction.
struct TinyDisk {
    QTemporaryDir dir;
    bool mounted = false;
    std::string error;
    explicit TinyDisk(int kb) {
        const std::string opts = "size=" + std::to_string(kb) + "k";
        if (::mount("tmpfs", dir.path().toLocal8Bit().constData(), "tmpfs", 0, opts.c_str()) == 0)
            mounted = true;
        else
            error = std::strerror(errno);
    }
    ~TinyDisk() {
        if (mounted) ::umount2(dir.path().toLocal8Bit().constData(), MNT_DETACH);
    }
    TinyDisk(const TinyDisk&) = delete;
    TinyDisk& operator=(const TinyDisk&) = delete;
    QString path(const char* name) const { return dir.filePath(QString::fromLatin1(name)); }
    /// Fills the disk to the last byte.
    void fill() const {
        QFile f(path("fill"));
        if (!f.open(QIODevice::WriteOnly | QIODevice::Unbuffered)) return;
        const QByteArray block(512, 'x');
        while (f.write(block) == block.size()) {
        }
        QByteArray one(1, 'x');
        while (f.write(one) == 1) {
        }
    }
    /// Remounts it read-only; false when that fails.
    bool makeReadOnly() const {
        return ::mount(nullptr, dir.path().toLocal8Bit().constData(), nullptr, MS_REMOUNT | MS_RDONLY,
                       nullptr) == 0;
    }
};

}  // namespace hppm::test
