// Test support: a small disk that can be filled to any level, for the tests of full-disk
// behaviour (every writer must fail cleanly with "no space left on device", keep the old file and
// leave no temporary).
//
// It is a tmpfs of a given size mounted in a mount namespace of the test process alone
// (unshare(CLONE_NEWNS), with a user namespace when not root), so it is gone with the process
// even after a crash, and the programs the test starts (QProcess) see it too. Where neither
// namespace can be had, mount() says why and the test skips.
#pragma once

#include <QDir>
#include <QDirIterator>
#include <QFile>
#include <QFileInfo>
#include <QMap>
#include <QString>
#include <QStringList>

#include <cerrno>
#include <cstring>
#include <string>

#include <fcntl.h>
#include <sched.h>
#include <sys/mount.h>
#include <sys/stat.h>
#include <sys/statvfs.h>
#include <unistd.h>

// Mount `disk` with `bytes`, or skip the test function saying why it cannot be had here.
#define HS_MOUNT_SMALL_DISK(disk, bytes)                                      \
    do {                                                                      \
        if (const QString why_ = (disk).mount(bytes); !why_.isEmpty())        \
            QSKIP(qPrintable(QStringLiteral("no small disk here: ") + why_)); \
    } while (false)

namespace hstest {

class SmallDisk {
public:
    SmallDisk() = default;
    SmallDisk(const SmallDisk&) = delete;
    SmallDisk& operator=(const SmallDisk&) = delete;
    ~SmallDisk()
    {
        if (!m_path.isEmpty()) {
            ::umount2(m_path.toLocal8Bit().constData(), MNT_DETACH);
            ::rmdir(m_path.toLocal8Bit().constData());
        }
    }

    // Mount a fresh tmpfs of `bytes`; an empty string on success, else why not.
    QString mount(qint64 bytes)
    {
        if (const QString why = enterPrivateNamespace(); !why.isEmpty())
            return why;
        char dir[] = "/tmp/hs-small-disk-XXXXXX";
        if (!::mkdtemp(dir))
            return QStringLiteral("mkdtemp: %1").arg(QString::fromLocal8Bit(std::strerror(errno)));
        const std::string options = "size=" + std::to_string(bytes) + ",mode=0777";
        if (::mount("tmpfs", dir, "tmpfs", 0, options.c_str()) != 0) {
            const QString why = QString::fromLocal8Bit(std::strerror(errno));
            ::rmdir(dir);
            return QStringLiteral("mount tmpfs: %1").arg(why);
        }
        m_path = QString::fromLocal8Bit(dir);
        return {};
    }

    QString path() const { return m_path; }
    QString file(const QString& name) const { return QDir(m_path).filePath(name); }

    qint64 freeBytes() const
    {
        struct statvfs fs {};
        if (::statvfs(m_path.toLocal8Bit().constData(), &fs) != 0)
            return -1;
        return static_cast<qint64>(fs.f_bavail) * static_cast<qint64>(fs.f_frsize);
    }

    // Fill the disk with a filler file so that about `bytes` stay free (tmpfs counts whole pages,
    // so the result is rounded to a page); returns the free bytes then.
    qint64 leaveFree(qint64 bytes)
    {
        const QByteArray filler = file(QStringLiteral(".filler")).toLocal8Bit();
        ::unlink(filler.constData());
        const int fd = ::open(filler.constData(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
        if (fd < 0)
            return -1;
        static const char page[4096] = {};
        qint64 written = 0;
        for (;;) {
            const ssize_t n = ::write(fd, page, sizeof page);
            if (n <= 0)
                break;
            written += n;
        }
        const qint64 keep = written > bytes ? written - bytes : 0;
        const int truncated = ::ftruncate(fd, static_cast<off_t>(keep));
        ::close(fd);
        return truncated == 0 ? freeBytes() : -1;
    }

    // The names in the disk other than the filler (to check that no temporary was left).
    QStringList entries() const
    {
        QStringList names = QDir(m_path).entryList(QDir::AllEntries | QDir::Hidden | QDir::NoDotAndDotDot);
        names.removeAll(QStringLiteral(".filler"));
        return names;
    }

private:
    static QString enterPrivateNamespace()
    {
        static QString result = [] {
            if (::geteuid() == 0) {
                if (::unshare(CLONE_NEWNS) != 0)
                    return QStringLiteral("unshare(CLONE_NEWNS): %1").arg(QString::fromLocal8Bit(std::strerror(errno)));
            } else {
                const uid_t uid = ::geteuid();
                const gid_t gid = ::getegid();
                if (::unshare(CLONE_NEWUSER | CLONE_NEWNS) != 0)
                    return QStringLiteral("unshare(CLONE_NEWUSER | CLONE_NEWNS): %1")
                        .arg(QString::fromLocal8Bit(std::strerror(errno)));
                auto put = [](const char* file, const std::string& text) {
                    const int fd = ::open(file, O_WRONLY);
                    if (fd < 0)
                        return false;
                    const bool ok = ::write(fd, text.data(), text.size()) == static_cast<ssize_t>(text.size());
                    ::close(fd);
                    return ok;
                };
                put("/proc/self/setgroups", "deny");
                if (!put("/proc/self/uid_map", "0 " + std::to_string(uid) + " 1") ||
                    !put("/proc/self/gid_map", "0 " + std::to_string(gid) + " 1"))
                    return QStringLiteral("cannot map the user into its namespace");
            }
            // Mounts made here stay in this namespace.
            if (::mount("none", "/", nullptr, MS_REC | MS_PRIVATE, nullptr) != 0)
                return QStringLiteral("make / private: %1").arg(QString::fromLocal8Bit(std::strerror(errno)));
            return QString();
        }();
        return result;
    }

    QString m_path;
};

// Files put on a disk before a write, with their bytes: afterwards, whether the write left
// nothing else beside them and replaced all of them or none.
class OldFiles {
public:
    explicit OldFiles(const SmallDisk& disk) : m_disk(disk) {}

    // Write "old <name>" to name (folders made as needed); false if it could not be written.
    bool put(const QString& name)
    {
        const QString path = m_disk.file(name);
        m_bytes[name] = "old " + name.toUtf8() + "\n";
        QFile f(path);
        return QDir().mkpath(QFileInfo(path).path()) && f.open(QIODevice::WriteOnly) &&
               f.write(m_bytes[name]) == m_bytes[name].size();
    }
    QStringList names() const { return m_bytes.keys(); } // sorted (a QMap)
    // Every file on the disk but the filler, as paths relative to it, sorted.
    QStringList found() const
    {
        QStringList files;
        const QDir root(m_disk.path());
        for (QDirIterator it(m_disk.path(), QDir::Files | QDir::Hidden, QDirIterator::Subdirectories); it.hasNext();)
            files << root.relativeFilePath(it.next());
        files.removeAll(QStringLiteral(".filler"));
        files.sort();
        return files;
    }
    // How many of the files no longer hold their old bytes.
    int changed() const
    {
        int n = 0;
        for (auto it = m_bytes.begin(); it != m_bytes.end(); ++it) {
            QFile f(m_disk.file(it.key()));
            n += (f.open(QIODevice::ReadOnly) && f.readAll() == it.value()) ? 0 : 1;
        }
        return n;
    }

private:
    const SmallDisk& m_disk;
    QMap<QString, QByteArray> m_bytes;
};

} // namespace hstest
