// hs::AtomicFile and hs::FileSet: a file is replaced whole or not at all. On a small tmpfs filled
// to many levels, every failed write keeps the old file byte for byte, leaves no temporary and
// says "no space left on device"; every write that fits gives exactly the data. Targets that are
// not files (a folder, a device, a FIFO, a virtual file system) are refused with the reason.
#include "atomic_file.hpp"
#include "small_disk.hpp"

#include <QDir>
#include <QFile>
#include <QTemporaryDir>
#include <QtTest>

#include <cerrno>
#include <string>

#include <sys/stat.h>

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

QTEST_GUILESS_MAIN(TestAtomicFile)
#include "tst_atomic_file.moc"
