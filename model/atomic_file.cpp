// Files written whole or not at all (see atomic_file.hpp): POSIX open/write/fsync/close/rename,
// each result checked.
#include "atomic_file.hpp"

#include <atomic>
#include <cctype>
#include <cerrno>
#include <streambuf>
#include <system_error>

#include <fcntl.h>
#include <sys/stat.h>
#include <sys/statfs.h>
#include <unistd.h>

namespace hs {

namespace {

constexpr std::size_t kBufferBytes = 1 << 16;

// File systems whose "files" are views of the kernel, not data (linux/magic.h).
constexpr long kVirtualFileSystems[] = {
    0x9fa0,     // proc
    0x62656572, // sysfs
    0x1cd1,     // devpts
    0x64626720, // debugfs
    0x74726163, // tracefs
    0x73636673, // securityfs
    0x27e0eb,   // cgroup
    0x63677270, // cgroup2
    0xcafe4a11, // bpf
    0x6165676c, // pstore
    0x62656570, // configfs
    0x65735543, // fusectl
};

std::string shown(const std::filesystem::path& p)
{
    return p.string();
}

std::filesystem::path folderOf(const std::filesystem::path& target)
{
    const std::filesystem::path parent = target.parent_path();
    return parent.empty() ? std::filesystem::path(".") : parent;
}

std::atomic<unsigned> g_temporaryCounter{0};

} // namespace

std::string errorText(int errnoValue)
{
    std::string text = std::system_category().message(errnoValue);
    if (!text.empty())
        text[0] = static_cast<char>(std::tolower(static_cast<unsigned char>(text[0])));
    return text;
}

bool isVirtualFileSystem(const std::filesystem::path& folder)
{
    struct statfs fs {};
    if (::statfs(folder.c_str(), &fs) == 0)
        for (long magic : kVirtualFileSystems)
            if (static_cast<long>(fs.f_type) == magic)
                return true;
    // /dev is a devtmpfs, whose magic is tmpfs': recognise it by its place (/dev/shm is real).
    std::error_code ec;
    const std::filesystem::path real = std::filesystem::weakly_canonical(folder, ec);
    if (ec)
        return false;
    const std::string text = real.string();
    const bool inDev = text == "/dev" || text.rfind("/dev/", 0) == 0;
    const bool inShm = text == "/dev/shm" || text.rfind("/dev/shm/", 0) == 0;
    return inDev && !inShm;
}

namespace {

// What a target is, and so how it is written.
enum class TargetKind { Refused, File, Stream, StandardStream };

struct TargetInfo {
    TargetKind kind = TargetKind::Refused;
    std::string reason;  // why it is refused
    int standardFd = -1; // StandardStream: 1 or 2
};

// The standard descriptor (1, then 2) that is the same file as `st`, or -1.
int sameStandardFile(const struct stat& st)
{
    for (int fd : {STDOUT_FILENO, STDERR_FILENO}) {
        struct stat std {};
        if (::fstat(fd, &std) == 0 && std.st_dev == st.st_dev && std.st_ino == st.st_ino)
            return fd;
    }
    return -1;
}

TargetInfo classify(const std::filesystem::path& target, Streams streams)
{
    TargetInfo info;
    if (target.empty()) {
        info.reason = "no file name given";
        return info;
    }
    const std::filesystem::path folder = folderOf(target);
    struct stat st {};
    if (::stat(target.c_str(), &st) == 0) {
        if (S_ISDIR(st.st_mode)) {
            info.reason = shown(target) + " is a folder, not a file";
            return info;
        }
        if (streams == Streams::Direct) {
            // /dev/stdout and its kin: the process's own output, through its descriptor.
            if (!S_ISREG(st.st_mode) || isVirtualFileSystem(folder)) {
                if (const int fd = sameStandardFile(st); fd >= 0) {
                    info.kind = TargetKind::StandardStream;
                    info.standardFd = fd;
                    return info;
                }
            }
            if (S_ISCHR(st.st_mode) || S_ISFIFO(st.st_mode)) {
                info.kind = TargetKind::Stream;
                return info;
            }
            if (S_ISSOCK(st.st_mode)) {
                info.reason = shown(target) + " is a socket, not a file";
                return info;
            }
            if (S_ISBLK(st.st_mode)) {
                info.reason = shown(target) + " is a block device (a disk or partition), not a file";
                return info;
            }
        }
        if (!S_ISREG(st.st_mode)) {
            info.reason = shown(target) + " is not a regular file (a device, FIFO or socket)";
            return info;
        }
    }
    if (::stat(folder.c_str(), &st) != 0)
        info.reason = "the folder " + shown(folder) + " does not exist";
    else if (!S_ISDIR(st.st_mode))
        info.reason = shown(folder) + " is not a folder";
    else if (isVirtualFileSystem(folder))
        info.reason = shown(folder) + " is on a virtual file system of the kernel, which holds no files; "
                                      "choose a folder on a disk";
    else if (::access(folder.c_str(), W_OK) != 0)
        info.reason = "the folder " + shown(folder) + " is not writable (" + errorText(errno) + ")";
    else
        info.kind = TargetKind::File;
    return info;
}

std::atomic<const std::atomic<bool>*> g_streamCancel{nullptr};

// A blocked open or write of a stream interrupted by a signal: give up (true) once the cancel flag is set.
bool streamCancelled()
{
    const std::atomic<bool>* flag = g_streamCancel.load();
    return flag && flag->load();
}

} // namespace

std::string unwritableReason(const std::filesystem::path& target, Streams streams)
{
    return classify(target, streams).reason;
}

void setStreamCancel(const std::atomic<bool>* flag)
{
    g_streamCancel.store(flag);
}

// --- AtomicFile ---

class AtomicFile::StreamBuf : public std::streambuf {
public:
    explicit StreamBuf(AtomicFile& file) : m_file(file) { setp(m_area, m_area + sizeof m_area); }

protected:
    int_type overflow(int_type ch) override
    {
        if (!drain())
            return traits_type::eof();
        if (!traits_type::eq_int_type(ch, traits_type::eof())) {
            *pptr() = traits_type::to_char_type(ch);
            pbump(1);
        }
        return traits_type::not_eof(ch);
    }
    int sync() override { return drain() ? 0 : -1; }

private:
    bool drain()
    {
        const std::ptrdiff_t n = pptr() - pbase();
        setp(m_area, m_area + sizeof m_area);
        return n <= 0 || m_file.write(std::string_view(m_area, static_cast<std::size_t>(n)));
    }
    AtomicFile& m_file;
    char m_area[kBufferBytes];
};

AtomicFile::AtomicFile(std::filesystem::path target, Streams streams) : m_target(std::move(target)), m_streams(streams)
{
}

AtomicFile::~AtomicFile()
{
    discard();
}

std::string AtomicFile::open()
{
    const TargetInfo info = classify(m_target, m_streams);
    if (info.kind == TargetKind::Refused)
        return "cannot write " + shown(m_target) + ": " + info.reason;
    if (info.kind != TargetKind::File)
        return openDirect(info.kind == TargetKind::StandardStream ? info.standardFd : -1);
    // An existing file keeps its permissions; a new one gets 0666 less the umask.
    struct stat existing {};
    const bool exists = ::stat(m_target.c_str(), &existing) == 0;
    const std::string stem = m_target.filename().string().substr(0, 48);
    for (int attempt = 0; attempt < 100; ++attempt) {
        const std::filesystem::path candidate =
            folderOf(m_target) / ("." + stem + "." + std::to_string(::getpid()) + "-" +
                                  std::to_string(g_temporaryCounter.fetch_add(1)) + ".tmp");
        const int fd = ::open(candidate.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
        if (fd < 0 && errno == EEXIST)
            continue;
        if (fd < 0)
            return "cannot write " + shown(m_target) + ": cannot create a file in " + shown(folderOf(m_target)) + " (" +
                   errorText(errno) + ")";
        m_fd = fd;
        m_temporary = candidate;
        if (exists)
            (void)::fchmod(m_fd, existing.st_mode & 07777);
        m_buffer.reserve(kBufferBytes);
        return {};
    }
    return "cannot write " + shown(m_target) + ": no free temporary name in " + shown(folderOf(m_target));
}

// A device or a FIFO opened for writing (a FIFO waits for its reader), or a copy of the standard
// descriptor that the target names.
std::string AtomicFile::openDirect(int standardFd)
{
    int fd = -1;
    if (standardFd >= 0) {
        fd = ::fcntl(standardFd, F_DUPFD_CLOEXEC, 3);
    } else {
        do
            fd = ::open(m_target.c_str(), O_WRONLY | O_CLOEXEC | O_NOCTTY);
        while (fd < 0 && errno == EINTR && !streamCancelled());
    }
    if (fd < 0)
        return "cannot write " + shown(m_target) + ": " + errorText(errno);
    struct stat opened {};
    struct stat out {};
    m_sharesStdout = ::fstat(fd, &opened) == 0 && ::fstat(STDOUT_FILENO, &out) == 0 && opened.st_dev == out.st_dev &&
                     opened.st_ino == out.st_ino;
    m_fd = fd;
    m_direct = true;
    m_buffer.reserve(kBufferBytes);
    return {};
}

bool AtomicFile::flushBuffer()
{
    std::size_t done = 0;
    while (m_errno == 0 && done < m_buffer.size()) {
        const ssize_t n = ::write(m_fd, m_buffer.data() + done, m_buffer.size() - done);
        if (n < 0 && errno == EINTR && !(m_direct && streamCancelled()))
            continue;
        if (n < 0)
            m_errno = errno;
        else if (n == 0)
            m_errno = EIO;
        else
            done += static_cast<std::size_t>(n);
    }
    m_buffer.clear();
    return m_errno == 0;
}

bool AtomicFile::write(std::string_view data)
{
    if (m_fd < 0) {
        if (m_errno == 0)
            m_errno = EBADF;
        return false;
    }
    if (m_errno != 0)
        return false;
    while (!data.empty()) {
        const std::size_t room = kBufferBytes - m_buffer.size();
        const std::size_t take = std::min(room, data.size());
        m_buffer.insert(m_buffer.end(), data.begin(), data.begin() + static_cast<std::ptrdiff_t>(take));
        data.remove_prefix(take);
        if (m_buffer.size() == kBufferBytes && !flushBuffer())
            return false;
    }
    return true;
}

std::ostream& AtomicFile::stream()
{
    if (!m_stream) {
        m_streamBuf = std::make_unique<StreamBuf>(*this);
        m_stream = std::make_unique<std::ostream>(m_streamBuf.get());
    }
    return *m_stream;
}

std::string AtomicFile::fail(std::string_view what, int errnoValue)
{
    const bool direct = m_direct;
    discard();
    if (direct)
        return "cannot write " + shown(m_target) + ": " + std::string(what) + errorText(errnoValue);
    std::error_code ec;
    const bool existed = std::filesystem::exists(m_target, ec);
    return "cannot write " + shown(m_target) + ": " + std::string(what) + errorText(errnoValue) +
           (existed ? " (the existing file was left unchanged)" : " (no file was written)");
}

std::string AtomicFile::finish()
{
    if (m_finished)
        return {};
    if (m_fd < 0)
        return "cannot write " + shown(m_target) + ": the file was not opened";
    if (m_stream)
        m_stream->flush();
    if (m_errno == 0)
        flushBuffer();
    if (m_errno != 0)
        return fail("", m_errno);
    // A stream has nothing to sync (a pipe or a terminal refuses; the data are its reader's now).
    if (!m_direct && ::fsync(m_fd) != 0 && errno != EINVAL && errno != ENOTSUP)
        return fail("cannot sync to disk: ", errno);
    const int fd = m_fd;
    m_fd = -1;
    if (::close(fd) != 0 && errno != EINTR) {
        const int closeErrno = errno;
        m_fd = -1;
        return fail("", closeErrno);
    }
    m_finished = true;
    return {};
}

std::string AtomicFile::publish()
{
    if (!m_finished)
        return "cannot write " + shown(m_target) + ": not finished";
    if (m_direct) {
        m_finished = false;
        return {};
    }
    if (::rename(m_temporary.c_str(), m_target.c_str()) != 0)
        return fail("cannot replace it: ", errno);
    m_temporary.clear();
    m_finished = false;
    // The rename itself made durable (best effort: some file systems refuse to sync a folder).
    const int dir = ::open(folderOf(m_target).c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (dir >= 0) {
        (void)::fsync(dir);
        ::close(dir);
    }
    return {};
}

std::string AtomicFile::commit()
{
    if (std::string error = finish(); !error.empty())
        return error;
    return publish();
}

void AtomicFile::discard()
{
    if (m_fd >= 0) {
        ::close(m_fd);
        m_fd = -1;
    }
    if (!m_temporary.empty()) {
        ::unlink(m_temporary.c_str());
        m_temporary.clear();
    }
    m_buffer.clear();
    m_finished = false;
}

std::string writeFileAtomically(const std::filesystem::path& target, std::string_view data, Streams streams)
{
    AtomicFile file(target, streams);
    if (std::string error = file.open(); !error.empty())
        return error;
    file.write(data);
    return file.commit();
}

// --- FileSet ---

std::string FileSet::add(const std::filesystem::path& target, AtomicFile*& file)
{
    auto member = std::make_unique<AtomicFile>(target, m_streams);
    if (std::string error = member->open(); !error.empty()) {
        file = nullptr;
        return error;
    }
    file = member.get();
    m_files.push_back(std::move(member));
    return {};
}

std::string FileSet::commit()
{
    for (auto& member : m_files) {
        if (std::string error = member->finish(); !error.empty()) {
            for (auto& other : m_files)
                other->discard();
            return error + "; none of the " + std::to_string(m_files.size()) + " files was written";
        }
    }
    std::vector<std::string> placed;
    for (auto& member : m_files) {
        if (std::string error = member->publish(); !error.empty()) {
            for (auto& other : m_files)
                other->discard();
            std::string list;
            for (const auto& name : placed)
                list += (list.empty() ? "" : ", ") + name;
            return error + "; already written: " + (list.empty() ? std::string("none") : list);
        }
        if (!member->direct())
            placed.push_back(member->target().filename().string());
    }
    return {};
}

} // namespace hs
