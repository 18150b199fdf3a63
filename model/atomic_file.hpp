// Files written whole or not at all. Every output of the programs (CSV, summary, scenario, sweep
// and family sets, figures, GUI exports) goes through here:
//
//   open     a temporary file is created beside the target (same folder, so the final rename is
//            atomic); a target that is a folder, a device, a FIFO or on a virtual file system
//            (/proc, /sys, ...) is refused with a message that says which, unless streams are
//            allowed (Streams::Direct, below)
//   write    buffered; the result of every write(2) is checked, partial writes are continued,
//            the first error is kept
//   commit   the last buffer is flushed and checked, the data are fsync'ed and the file closed
//            (both checked), then renamed over the target; on any failure the temporary file is
//            removed and the target stays as it was
//
// Why not QSaveFile: with Qt 6.4.2, QSaveFile::commit() returns true when the flush of its last
// buffered block fails (ENOSPC), leaving a short file in place (reproduced on a 1 MiB tmpfs); and
// model/ is Qt-free. Messages name the path and the reason in words ("no space left on device").
//
// A set of files (a sweep, a family export) is a FileSet: every member is written and synced as a
// temporary first, and only when all of them are complete are they renamed into place; a failure
// before that leaves no file changed. If a rename fails after others succeeded, the message lists
// the files already in place.
//
// Streams (Streams::Direct, the command line's choice; the GUI keeps Streams::Refused): a target
// that is a character device or a FIFO (/dev/null, /dev/full, a terminal, a named pipe) is opened
// and written directly, with the same checked writes and flush, and no temporary, sync or rename
// (an atomic replace only exists for regular files). A FIFO's open waits for its reader, as a
// shell's redirection does. /dev/stdout, /dev/stderr, /dev/fd/N and /proc/self/fd/N that name the
// process's own standard output or error are written through that descriptor, whatever it is (a
// file, a pipe, a terminal, a socket), at its offset, as "-" would be. A folder, a socket, a block
// device and a file on a virtual file system stay refused. In a FileSet a stream member receives
// its data as they are written, before the regular members are renamed: all or nothing holds for
// the regular files only.
#pragma once

#include <atomic>

#include <filesystem>
#include <memory>
#include <ostream>
#include <string>
#include <string_view>
#include <vector>

namespace hs {

// The reason of an errno value in lower-case words ("no space left on device").
std::string errorText(int errnoValue);

// Whether a character device or a FIFO may be a target (see above).
enum class Streams { Refused, Direct };

// Why `target` cannot be written, or empty when it can be tried: it is a folder, a special file
// (any, or with Streams::Direct a socket or a block device), in a missing folder, or on a virtual
// file system.
std::string unwritableReason(const std::filesystem::path& target, Streams streams = Streams::Refused);

// A stream target (a FIFO without a reader, a pipe nobody drains) can block open() and write();
// a signal (EINTR) then ends the wait with "interrupted system call" once *flag is true (the
// command line's Ctrl+C flag), and is otherwise retried. Null: always retried.
void setStreamCancel(const std::atomic<bool>* flag);

// True when `folder` is on a file system whose files are not data (proc, sysfs, devtmpfs, ...):
// never offer or remember such a folder for saving.
bool isVirtualFileSystem(const std::filesystem::path& folder);

class AtomicFile {
public:
    explicit AtomicFile(std::filesystem::path target, Streams streams = Streams::Refused);
    ~AtomicFile(); // discards anything not committed
    AtomicFile(const AtomicFile&) = delete;
    AtomicFile& operator=(const AtomicFile&) = delete;

    // Create the temporary file. Empty on success, else the message.
    std::string open();
    // Buffered write; false once any write has failed (the error is kept for commit()).
    bool write(std::string_view data);
    // A stream over write(), e.g. for hs::writeCsv; its failures also reach commit().
    std::ostream& stream();
    // Flush, sync, close and rename over the target. Empty on success, else the message.
    std::string commit();
    // Flush, sync and close without renaming (the first half of commit, for a FileSet).
    std::string finish();
    // Rename the finished temporary over the target (the second half of commit).
    std::string publish();
    // Remove the temporary; the target is untouched.
    void discard();

    const std::filesystem::path& target() const { return m_target; }
    // After open(): written directly (a device, a FIFO, the own standard output or error).
    bool direct() const { return m_direct; }
    // After open(): the same file as this process's standard output (so that a command prints
    // its notices elsewhere, as for "-").
    bool sharesStandardOutput() const { return m_sharesStdout; }
    // The errno of the first failed write, flush or close (0: none), e.g. EPIPE.
    int error() const { return m_errno; }

private:
    std::string fail(std::string_view what, int errnoValue);
    bool flushBuffer();

    class StreamBuf;
    std::string openDirect(int standardFd);

    std::filesystem::path m_target;
    std::filesystem::path m_temporary;
    Streams m_streams = Streams::Refused;
    bool m_direct = false;
    bool m_sharesStdout = false;
    int m_fd = -1;
    int m_errno = 0; // first write error
    bool m_finished = false;
    std::vector<char> m_buffer;
    std::unique_ptr<StreamBuf> m_streamBuf;
    std::unique_ptr<std::ostream> m_stream;
};

// The whole of `data` written atomically to `target` (or directly to a stream with
// Streams::Direct). Empty on success, else the message.
std::string writeFileAtomically(const std::filesystem::path& target, std::string_view data,
                                Streams streams = Streams::Refused);

// Several files replaced together: add() each, write into it, then commit() once.
class FileSet {
public:
    explicit FileSet(Streams streams = Streams::Refused) : m_streams(streams) {}
    // A new member; empty message and a file to write into, or the message of the failed open.
    std::string add(const std::filesystem::path& target, AtomicFile*& file);
    // Finish every member, then rename all into place. Empty on success, else the message (with
    // the files already in place when a rename failed part way).
    std::string commit();
    std::size_t size() const { return m_files.size(); }

private:
    Streams m_streams;
    std::vector<std::unique_ptr<AtomicFile>> m_files;
};

} // namespace hs
