// hs::AtomicFile and hs::FileSet: a file is replaced whole or not at all. On a small tmpfs filled
// to many levels, every failed write keeps the old file byte for byte, leaves no temporary and
// says "no space left on device"; every write that fits gives exactly the data. Targets that are
// not files (a folder, a device, a FIFO, a virtual file system) are refused with the reason; with
// hs::Streams::Direct a device or a FIFO is written directly (all of the data, every write
// checked: /dev/full says so), a folder, a socket and a file in /proc stay refused.
#include "atomic_file.hpp"
#include "small_disk.hpp"

#include <QDir>
#include <QFile>
#include <QTemporaryDir>
#include <QtTest>

#include <cerrno>
#include <csignal>
#include <cstring>
#include <string>
#include <thread>

#include <fcntl.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/un.h>
#include <unistd.h>

namespace {

QByteArray readAll(const QString& path)
{
    QFile f(path);
    return f.open(QIODevice::ReadOnly) ? f.readAll() : QByteArray();
}

std::string pattern(qsizetype n)
{
    std::string s(static_cast<std::size_t>(n), '\0');
    for (std::size_t i = 0; i < s.size(); ++i)
        s[i] = static_cast<char>('a' + (i * 7 + i / 977) % 26);
    return s;
}

std::filesystem::path fsPath(const QString& p)
{
    return std::filesystem::path(p.toStdString());
}

} // namespace

class TestAtomicFile : public QObject {
    Q_OBJECT

private slots:
    void writesAndReplaces();
    void keepsPermissionsOfTheReplacedFile();
    void errorTextIsWords();
    void refusesWhatIsNotAFile_data();
    void refusesWhatIsNotAFile();
    void virtualFileSystems();
    void fullDisk_data();
    void fullDisk();
    void fullDiskThroughTheStream();
    void fileSetIsAllOrNothing();
    void discardedWhenNotCommitted();
    void streamsRefusedOrDirect_data();
    void streamsRefusedOrDirect();
    void fifoReceivesEverything();
    void fullDeviceIsAnError();
    void fileSetWithAStream();
};

void TestAtomicFile::writesAndReplaces()
{
    QTemporaryDir dir;
    const QString path = dir.filePath(QStringLiteral("out.csv"));
    QVERIFY(hs::writeFileAtomically(fsPath(path), "old").empty());
    const std::string data = pattern(300000);
    QCOMPARE(QString::fromStdString(hs::writeFileAtomically(fsPath(path), data)), QString());
    QCOMPARE(readAll(path), QByteArray::fromStdString(data));
    QCOMPARE(QDir(dir.path()).entryList(QDir::AllEntries | QDir::Hidden | QDir::NoDotAndDotDot),
             QStringList{QStringLiteral("out.csv")});
}

void TestAtomicFile::keepsPermissionsOfTheReplacedFile()
{
    QTemporaryDir dir;
    const QString path = dir.filePath(QStringLiteral("kept.json"));
    QVERIFY(hs::writeFileAtomically(fsPath(path), "old").empty());
    QVERIFY(::chmod(path.toLocal8Bit().constData(), 0640) == 0);
    QVERIFY(hs::writeFileAtomically(fsPath(path), "new").empty());
    struct stat st {};
    QVERIFY(::stat(path.toLocal8Bit().constData(), &st) == 0);
    QCOMPARE(st.st_mode & 07777, 0640u);
}

void TestAtomicFile::errorTextIsWords()
{
    QCOMPARE(QString::fromStdString(hs::errorText(ENOSPC)), QStringLiteral("no space left on device"));
    QCOMPARE(QString::fromStdString(hs::errorText(EACCES)), QStringLiteral("permission denied"));
}

void TestAtomicFile::refusesWhatIsNotAFile_data()
{
    QTest::addColumn<QString>("target");
    QTest::addColumn<QString>("expected");
    QTest::newRow("folder") << QStringLiteral("@DIR@") << QStringLiteral("is a folder, not a file");
    QTest::newRow("missing folder") << QStringLiteral("@DIR@/no/such/out.csv") << QStringLiteral("does not exist");
    QTest::newRow("device") << QStringLiteral("/dev/null") << QStringLiteral("is not a regular file");
    QTest::newRow("fifo") << QStringLiteral("@DIR@/fifo") << QStringLiteral("is not a regular file");
    QTest::newRow("proc") << QStringLiteral("/proc/version") << QStringLiteral("virtual file system");
    QTest::newRow("proc new") << QStringLiteral("/proc/x.csv") << QStringLiteral("virtual file system");
    QTest::newRow("sys") << QStringLiteral("/sys/x.csv") << QStringLiteral("virtual file system");
    QTest::newRow("dev folder") << QStringLiteral("/dev/x.csv") << QStringLiteral("virtual file system");
}

void TestAtomicFile::refusesWhatIsNotAFile()
{
    QFETCH(QString, target);
    QFETCH(QString, expected);
    QTemporaryDir dir;
    QVERIFY(::mkfifo(dir.filePath(QStringLiteral("fifo")).toLocal8Bit().constData(), 0600) == 0);
    target.replace(QStringLiteral("@DIR@"), dir.path());
    hs::AtomicFile file(fsPath(target));
    const QString error = QString::fromStdString(file.open());
    QVERIFY2(error.contains(expected), qPrintable(error));
    QVERIFY2(error.contains(target), qPrintable(error));
}

void TestAtomicFile::virtualFileSystems()
{
    QVERIFY(hs::isVirtualFileSystem("/proc"));
    QVERIFY(hs::isVirtualFileSystem("/proc/self"));
    QVERIFY(hs::isVirtualFileSystem("/sys"));
    QVERIFY(hs::isVirtualFileSystem("/dev"));
    QVERIFY(!hs::isVirtualFileSystem("/dev/shm"));
    QVERIFY(!hs::isVirtualFileSystem("/tmp"));
    QTemporaryDir dir;
    QVERIFY(!hs::isVirtualFileSystem(fsPath(dir.path())));
}

// Rows: the size of the data and how much space is left; the write fits or it does not.
void TestAtomicFile::fullDisk_data()
{
    QTest::addColumn<qint64>("size");
    QTest::addColumn<qint64>("free");
    // Small, one buffer (64 KiB), several buffers; space from none to more than enough, and just
    // below the size so that the last block is the one that fails.
    for (const qint64 size : {qint64(100), qint64(70000), qint64(208529), qint64(400000)})
        for (const qint64 free : {qint64(0), qint64(4096), size / 3, size - 4096, size - 1, size + 8192})
            if (free >= 0)
                QTest::addRow("%lld bytes, %lld free", size, free) << size << free;
}

void TestAtomicFile::fullDisk()
{
    QFETCH(qint64, size);
    QFETCH(qint64, free);
    hstest::SmallDisk disk;
    HS_MOUNT_SMALL_DISK(disk, 1 << 20);
    const QString path = disk.file(QStringLiteral("out.csv"));
    const QByteArray old = "the old file\n";
    QVERIFY(hs::writeFileAtomically(fsPath(path), old.toStdString()).empty());
    const qint64 left = disk.leaveFree(free);
    QVERIFY(left >= 0);
    const std::string data = pattern(size);
    const QString error = QString::fromStdString(hs::writeFileAtomically(fsPath(path), data));
    if (error.isEmpty()) {
        QCOMPARE(readAll(path), QByteArray::fromStdString(data));
        QVERIFY(left >= size);
    } else {
        QVERIFY2(error.contains(QStringLiteral("no space left on device")), qPrintable(error));
        QVERIFY2(error.contains(QStringLiteral("left unchanged")), qPrintable(error));
        QCOMPARE(readAll(path), old);
        QVERIFY(left < size + 4096);
    }
    QCOMPARE(disk.entries(), QStringList{QStringLiteral("out.csv")});
}

void TestAtomicFile::fullDiskThroughTheStream()
{
    hstest::SmallDisk disk;
    HS_MOUNT_SMALL_DISK(disk, 256 << 10);
    const QString path = disk.file(QStringLiteral("new.csv"));
    for (const qint64 free : {qint64(0), qint64(5000), qint64(60000), qint64(130000)}) {
        disk.leaveFree(free);
        hs::AtomicFile file(fsPath(path));
        QCOMPARE(QString::fromStdString(file.open()), QString());
        std::ostream& out = file.stream();
        for (int i = 0; i < 20000; ++i)
            out << i << ',' << 0.5 * i << '\n';
        const QString error = QString::fromStdString(file.commit());
        QVERIFY2(error.contains(QStringLiteral("no space left on device")), qPrintable(error));
        QVERIFY2(error.contains(QStringLiteral("no file was written")), qPrintable(error));
        QVERIFY(!QFile::exists(path));
        QCOMPARE(disk.entries(), QStringList());
    }
}

void TestAtomicFile::fileSetIsAllOrNothing()
{
    hstest::SmallDisk disk;
    HS_MOUNT_SMALL_DISK(disk, 512 << 10);
    const QString a = disk.file(QStringLiteral("a.csv")), b = disk.file(QStringLiteral("b.csv"));
    QVERIFY(hs::writeFileAtomically(fsPath(a), "old a").empty());
    QVERIFY(hs::writeFileAtomically(fsPath(b), "old b").empty());
    // A set of the two files with this data; the message of its commit.
    const auto writeBoth = [&](const std::string& da, const std::string& db) {
        hs::FileSet set;
        hs::AtomicFile* fa = nullptr;
        hs::AtomicFile* fb = nullptr;
        if (!set.add(fsPath(a), fa).empty() || !set.add(fsPath(b), fb).empty())
            return QStringLiteral("cannot open");
        fa->write(da);
        fb->write(db);
        return QString::fromStdString(set.commit());
    };
    // The first member fits, the second does not: neither changes.
    disk.leaveFree(100000);
    const QString error = writeBoth(pattern(50000), pattern(90000));
    QVERIFY2(error.contains(QStringLiteral("no space left on device")), qPrintable(error));
    QVERIFY2(error.contains(QStringLiteral("none of the 2 files")), qPrintable(error));
    QCOMPARE(readAll(a), QByteArray("old a"));
    QCOMPARE(readAll(b), QByteArray("old b"));
    QCOMPARE(disk.entries(), (QStringList{QStringLiteral("a.csv"), QStringLiteral("b.csv")}));
    // With room for both, both are replaced.
    disk.leaveFree(300000);
    QCOMPARE(writeBoth("new a", "new b"), QString());
    QCOMPARE(readAll(a), QByteArray("new a"));
    QCOMPARE(readAll(b), QByteArray("new b"));
}

void TestAtomicFile::discardedWhenNotCommitted()
{
    QTemporaryDir dir;
    const QString path = dir.filePath(QStringLiteral("never.csv"));
    {
        hs::AtomicFile file(fsPath(path));
        QVERIFY(file.open().empty());
        file.write("half of it");
    }
    QVERIFY(!QFile::exists(path));
    QCOMPARE(QDir(dir.path()).entryList(QDir::AllEntries | QDir::Hidden | QDir::NoDotAndDotDot), QStringList());
}

// The same targets refused by default (the GUI) and, with Streams::Direct (the CLI), written
// directly when they are a device or a FIFO; what is refused says what it is and names it.
void TestAtomicFile::streamsRefusedOrDirect_data()
{
    QTest::addColumn<QString>("target");
    QTest::addColumn<QString>("refused"); // the message by default
    QTest::addColumn<QString>("direct");  // with Streams::Direct: empty when it opens
    QTest::newRow("null") << QStringLiteral("/dev/null") << QStringLiteral("is not a regular file") << QString();
    QTest::newRow("zero") << QStringLiteral("/dev/zero") << QStringLiteral("is not a regular file") << QString();
    QTest::newRow("folder") << QStringLiteral("@DIR@") << QStringLiteral("is a folder, not a file")
                            << QStringLiteral("is a folder, not a file");
    QTest::newRow("socket") << QStringLiteral("@DIR@/socket") << QStringLiteral("is not a regular file")
                            << QStringLiteral("is a socket, not a file");
    QTest::newRow("proc file") << QStringLiteral("/proc/version") << QStringLiteral("virtual file system")
                               << QStringLiteral("virtual file system");
    QTest::newRow("new file in /dev") << QStringLiteral("/dev/x.csv") << QStringLiteral("virtual file system")
                                      << QStringLiteral("virtual file system");
    QTest::newRow("regular file") << QStringLiteral("@DIR@/plain.csv") << QString() << QString();
}

void TestAtomicFile::streamsRefusedOrDirect()
{
    QFETCH(QString, target);
    QFETCH(QString, refused);
    QFETCH(QString, direct);
    QTemporaryDir dir;
    target.replace(QStringLiteral("@DIR@"), dir.path());
    // A Unix socket bound in the folder.
    const int sock = ::socket(AF_UNIX, SOCK_STREAM, 0);
    QVERIFY(sock >= 0);
    struct sockaddr_un address {};
    address.sun_family = AF_UNIX;
    const QByteArray socketPath = QFile::encodeName(dir.filePath(QStringLiteral("socket")));
    QVERIFY(std::size_t(socketPath.size()) < sizeof address.sun_path);
    std::memcpy(address.sun_path, socketPath.constData(), std::size_t(socketPath.size()));
    QVERIFY(::bind(sock, reinterpret_cast<const sockaddr*>(&address), sizeof address) == 0);
    for (const hs::Streams streams : {hs::Streams::Refused, hs::Streams::Direct}) {
        const QString expected = streams == hs::Streams::Refused ? refused : direct;
        hs::AtomicFile file(fsPath(target), streams);
        const QString error = QString::fromStdString(file.open());
        if (expected.isEmpty()) {
            QCOMPARE(error, QString());
            QVERIFY(file.write("some data\n"));
            QCOMPARE(QString::fromStdString(file.commit()), QString());
            QCOMPARE(file.direct(), !target.startsWith(dir.path()));
        } else {
            QVERIFY2(error.contains(expected), qPrintable(error));
            QVERIFY2(error.contains(target), qPrintable(error));
        }
    }
    ::close(sock);
    // Nothing left beside the targets: no temporary.
    QStringList left =
        QDir(dir.path()).entryList(QDir::AllEntries | QDir::Hidden | QDir::NoDotAndDotDot | QDir::System);
    left.removeAll(QStringLiteral("socket"));
    left.removeAll(QStringLiteral("plain.csv"));
    QCOMPARE(left, QStringList());
}

// A FIFO with a reader gets every byte, in order, as the data are written (more than the pipe
// holds, so the writer waits for the reader), and no temporary is made beside it.
void TestAtomicFile::fifoReceivesEverything()
{
    QTemporaryDir dir;
    const QString fifo = dir.filePath(QStringLiteral("pipe.csv"));
    QVERIFY(::mkfifo(QFile::encodeName(fifo).constData(), 0600) == 0);
    const std::string data = pattern(1 << 20);
    std::string received;
    std::thread reader([&] {
        const int fd = ::open(QFile::encodeName(fifo).constData(), O_RDONLY);
        char buffer[8192];
        for (ssize_t n; fd >= 0 && (n = ::read(fd, buffer, sizeof buffer)) > 0;)
            received.append(buffer, std::size_t(n));
        if (fd >= 0)
            ::close(fd);
    });
    hs::AtomicFile file(fsPath(fifo), hs::Streams::Direct);
    QCOMPARE(QString::fromStdString(file.open()), QString());
    QVERIFY(file.direct());
    file.stream() << data.substr(0, 1000) << std::flush; // the stream buffers apart from write()
    QVERIFY(file.write(std::string_view(data).substr(1000)));
    QCOMPARE(QString::fromStdString(file.commit()), QString());
    reader.join();
    QVERIFY(received == data);
    QCOMPARE(QDir(dir.path()).entryList(QDir::AllEntries | QDir::Hidden | QDir::NoDotAndDotDot | QDir::System),
             QStringList{QStringLiteral("pipe.csv")});
}

// A device that takes no data (/dev/full: ENOSPC) is an error with the reason, never a success;
// so is a FIFO whose reader left (EPIPE, with SIGPIPE ignored as the CLI does).
void TestAtomicFile::fullDeviceIsAnError()
{
    for (const std::size_t size : {std::size_t(10), std::size_t(200000)}) {
        hs::AtomicFile file("/dev/full", hs::Streams::Direct);
        QCOMPARE(QString::fromStdString(file.open()), QString());
        file.write(pattern(qsizetype(size)));
        const QString error = QString::fromStdString(file.commit());
        QVERIFY2(error.contains(QStringLiteral("cannot write /dev/full: no space left on device")), qPrintable(error));
        QCOMPARE(file.error(), ENOSPC);
    }
    // The reader takes a little and leaves; the rest cannot go anywhere.
    QTemporaryDir dir;
    const QString fifo = dir.filePath(QStringLiteral("gone"));
    QVERIFY(::mkfifo(QFile::encodeName(fifo).constData(), 0600) == 0);
    std::thread reader([&] {
        const int fd = ::open(QFile::encodeName(fifo).constData(), O_RDONLY);
        char buffer[16];
        if (fd >= 0) {
            (void)!::read(fd, buffer, sizeof buffer);
            ::close(fd);
        }
    });
    struct sigaction ignore {
    }, previous{};
    ignore.sa_handler = SIG_IGN;
    sigemptyset(&ignore.sa_mask);
    ::sigaction(SIGPIPE, &ignore, &previous);
    hs::AtomicFile file(fsPath(fifo), hs::Streams::Direct);
    QCOMPARE(QString::fromStdString(file.open()), QString());
    file.write(pattern(4 << 20));
    const QString error = QString::fromStdString(file.commit());
    reader.join();
    ::sigaction(SIGPIPE, &previous, nullptr);
    QVERIFY2(error.contains(QStringLiteral("broken pipe")), qPrintable(error));
    QCOMPARE(file.error(), EPIPE);
}

// A set with a FIFO member: the FIFO receives its data, the regular member is replaced at the
// commit, and a failure of the regular member still leaves its old file.
void TestAtomicFile::fileSetWithAStream()
{
    QTemporaryDir dir;
    const QString fifo = dir.filePath(QStringLiteral("summary.csv"));
    const QString plain = dir.filePath(QStringLiteral("run.csv"));
    QVERIFY(::mkfifo(QFile::encodeName(fifo).constData(), 0600) == 0);
    QVERIFY(hs::writeFileAtomically(fsPath(plain), "old").empty());
    std::string received;
    std::thread reader([&] {
        const int fd = ::open(QFile::encodeName(fifo).constData(), O_RDONLY);
        char buffer[4096];
        for (ssize_t n; fd >= 0 && (n = ::read(fd, buffer, sizeof buffer)) > 0;)
            received.append(buffer, std::size_t(n));
        if (fd >= 0)
            ::close(fd);
    });
    hs::FileSet set(hs::Streams::Direct);
    hs::AtomicFile* a = nullptr;
    hs::AtomicFile* b = nullptr;
    QCOMPARE(QString::fromStdString(set.add(fsPath(plain), a)), QString());
    QCOMPARE(QString::fromStdString(set.add(fsPath(fifo), b)), QString());
    a->write("new run");
    b->write("new summary");
    QCOMPARE(QString::fromStdString(set.commit()), QString());
    reader.join();
    QCOMPARE(QByteArray::fromStdString(received), QByteArray("new summary"));
    QCOMPARE(readAll(plain), QByteArray("new run"));
    QCOMPARE(QDir(dir.path()).entryList(QDir::AllEntries | QDir::Hidden | QDir::NoDotAndDotDot | QDir::System),
             (QStringList{QStringLiteral("run.csv"), QStringLiteral("summary.csv")}));
}

QTEST_GUILESS_MAIN(TestAtomicFile)
#include "tst_atomic_file.moc"
