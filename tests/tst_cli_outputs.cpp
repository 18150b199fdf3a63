// hydroservo-cli's outputs end to end, through QProcess (HS_CLI_PATH):
//   sinks     /dev/null, /dev/stdout, a FIFO and a pipe take any output (checked writes, no
//             atomic replace), byte for byte what a regular file gets; a folder and a socket are
//             refused naming them; /dev/full is "no space left on device" and never a success; a
//             reader that closes the pipe early ends the run with 141 and leaves nothing behind
//   sets      --csv, --summary and --save-scenario are replaced together or not at all, on a small
//             disk filled to many levels and on Ctrl+C
//   (the helper process, hydroservo-figures, under signals and on a full disk: tst_cli_helper)
// Each wait is on a state (a temporary appearing, a process running, a signal pending), never on
// a fixed sleep.
#include "cli_support.hpp"
#include "process_support.hpp"
#include "small_disk.hpp"

#include <QDir>
#include <QDirIterator>
#include <QElapsedTimer>
#include <QFile>
#include <QFileInfo>
#include <QJsonDocument>
#include <QJsonObject>
#include <QProcess>
#include <QProcessEnvironment>
#include <QTemporaryDir>
#include <QTest>

#include <csignal>
#include <cstring>
#include <functional>

#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/un.h>
#include <unistd.h>

namespace {

using hstest::readAll;
using hstest::runCli;
using hstest::writeAll;
using Run = hstest::CliRun;
using namespace hstest;

} // namespace

class TestCliOutputs : public QObject {
    Q_OBJECT
private slots:
    void init();
    void standardSinks_data();
    void standardSinks();
    void summaryToDevStdout();
    void readmeCheckCommand();
    void fifoGetsTheWholeFile_data();
    void fifoGetsTheWholeFile();
    void pipeGetsTheWholeFile_data();
    void pipeGetsTheWholeFile();
    void closedPipeLeavesNothing_data();
    void closedPipeLeavesNothing();
    void folderRefused_data();
    void folderRefused();
    void socketRefused();
    void fullDevice_data();
    void fullDevice();
    void outputsAllOrNothingOnAFullDisk_data();
    void outputsAllOrNothingOnAFullDisk();
    void interruptKeepsEveryOutput_data();
    void interruptKeepsEveryOutput();

private:
    std::unique_ptr<QTemporaryDir> m_dir;
    QString path(const QString& name) const { return m_dir->filePath(name); }
};

void TestCliOutputs::init()
{
    m_dir = std::make_unique<QTemporaryDir>();
    QVERIFY(m_dir->isValid());
}

// Every output into /dev/null: exit 0, nothing written anywhere else, nothing on stderr.
void TestCliOutputs::standardSinks_data()
{
    QTest::addColumn<QStringList>("args");
    const QStringList run{"--cycles", "2"};
    QTest::newRow("csv") << run + QStringList{"--csv", "/dev/null"};
    QTest::newRow("summary") << run + QStringList{"--csv", "/dev/null", "--summary", "/dev/null"};
    QTest::newRow("save-scenario") << run + QStringList{"--csv", "/dev/null", "--save-scenario", "/dev/null"};
    QTest::newRow("freqresp") << QStringList{"freqresp",   "--points", "3",     "--omega-from", "0.1",
                                             "--omega-to", "1",        "--csv", "/dev/null"};
    QTest::newRow("zero") << run + QStringList{"--csv", "/dev/zero"};
}

void TestCliOutputs::standardSinks()
{
    QFETCH(QStringList, args);
    const Run r = runCli(args, m_dir->path());
    QVERIFY2(r.exitCode == 0, r.err.constData());
    QVERIFY2(r.err.isEmpty(), r.err.constData());
    QCOMPARE(entries(m_dir->path()), QStringList());
}

// --summary /dev/stdout: stdout is the JSON and nothing else (the notice goes to stderr).
void TestCliOutputs::summaryToDevStdout()
{
    const Run r = runCli({"--cycles", "2", "--csv", path("run.csv"), "--summary", "/dev/stdout"});
    QVERIFY2(r.exitCode == 0, r.err.constData());
    QJsonParseError error;
    const QJsonObject summary = QJsonDocument::fromJson(r.out, &error).object();
    QVERIFY2(error.error == QJsonParseError::NoError, qPrintable(error.errorString() + ": " + r.out));
    QCOMPARE(summary["samples"].toInt(), 401);
    QVERIFY2(r.err.contains("CSV written to"), r.err.constData());
    QVERIFY(readAll(path("run.csv")).startsWith("t,z,y,v"));
}

// The README's check of a scenario in SI: the scenario on stdout, the CSV discarded.
void TestCliOutputs::readmeCheckCommand()
{
    QVERIFY(QFile::copy(QStringLiteral(HS_SOURCE_DIR "/docs/examples/servo-si.json"), path("mine.json")));
    const Run r =
        runCli({"--scenario", "mine.json", "--save-scenario", "/dev/stdout", "--duration", "1", "--csv", "/dev/null"},
               m_dir->path());
    QVERIFY2(r.exitCode == 0, r.err.constData());
    const QJsonObject scenario = QJsonDocument::fromJson(r.out).object();
    QCOMPARE(scenario["format"].toString(), QStringLiteral("hydroservo-scenario"));
    QVERIFY(scenario["parameters"].toObject().contains("mass"));
    QCOMPARE(entries(m_dir->path()), QStringList{"mine.json"});
}

// A FIFO with a reader (cat) receives the whole output, the same bytes as a regular file.
void TestCliOutputs::fifoGetsTheWholeFile_data()
{
    QTest::addColumn<QString>("option");
    QTest::addColumn<QStringList>("args");
    QTest::newRow("csv") << "--csv" << QStringList{"--cycles", "5"};
    QTest::newRow("save-scenario") << "--save-scenario"
                                   << QStringList{"--set", "mass=2", "--cycles", "1", "--csv", "@DIR@/x.csv"};
    QTest::newRow("freqresp") << "--csv"
                              << QStringList{"freqresp", "--points", "3", "--omega-from", "0.1", "--omega-to", "1"};
}

void TestCliOutputs::fifoGetsTheWholeFile()
{
    QFETCH(QString, option);
    QFETCH(QStringList, args);
    args.replaceInStrings("@DIR@", m_dir->path());
    const Run reference = runCli(args + QStringList{option, path("reference")});
    QVERIFY2(reference.exitCode == 0, reference.err.constData());
    const QByteArray expected = readAll(path("reference"));
    QVERIFY(expected.size() > 100);

    const QString fifo = path("fifo");
    QVERIFY(::mkfifo(QFile::encodeName(fifo).constData(), 0600) == 0);
    // The reader's output goes to a file, so that it never waits for this process to read it.
    QProcess reader;
    reader.setStandardOutputFile(path("received"));
    reader.start(QStringLiteral("cat"), {fifo});
    QVERIFY(reader.waitForStarted());
    const Run r = runCli(args + QStringList{option, fifo});
    QVERIFY2(r.exitCode == 0, r.err.constData());
    QVERIFY(reader.waitForFinished(30000));
    QCOMPARE(reader.exitCode(), 0);
    QVERIFY(readAll(path("received")) == expected);
    QStringList left = entries(m_dir->path());
    left.removeAll("x.csv");
    QCOMPARE(left, (QStringList{"fifo", "received", "reference"}));
}

// /dev/stdout and - into a pipe (QProcess's): the same bytes as the file, nothing else on stdout.
void TestCliOutputs::pipeGetsTheWholeFile_data()
{
    QTest::addColumn<QString>("target");
    QTest::newRow("/dev/stdout") << "/dev/stdout";
    QTest::newRow("/dev/fd/1") << "/dev/fd/1";
    QTest::newRow("-") << "-";
}

void TestCliOutputs::pipeGetsTheWholeFile()
{
    QFETCH(QString, target);
    const QStringList args{"--cycles", "5", "--summary", path("s.json"), "--csv"};
    QVERIFY(runCli(args + QStringList{path("reference.csv")}).exitCode == 0);
    const Run r = runCli(args + QStringList{target});
    QVERIFY2(r.exitCode == 0, r.err.constData());
    QVERIFY(r.out == readAll(path("reference.csv")));
    QCOMPARE(entries(m_dir->path()), (QStringList{"reference.csv", "s.json"}));
}

// A reader that stops early (head): the run ends with 141 (as SIGPIPE would end it), without a
// message, and the summary's temporary is gone with the old summary kept.
void TestCliOutputs::closedPipeLeavesNothing_data()
{
    QTest::addColumn<QString>("target");
    QTest::newRow("/dev/stdout") << "/dev/stdout";
    QTest::newRow("-") << "-";
}

void TestCliOutputs::closedPipeLeavesNothing()
{
    QFETCH(QString, target);
    QVERIFY(writeAll(path("s.json"), "old\n"));
    QProcess cli, head;
    cli.setStandardOutputProcess(&head);
    head.start(QStringLiteral("head"), {"-c", "100"});
    cli.start(QStringLiteral(HS_CLI_PATH),
              {"--duration", "2e5", "--output-step", "1", "--summary", path("s.json"), "--csv", target});
    QVERIFY(head.waitForFinished(60000));
    QCOMPARE(head.readAllStandardOutput().size(), 100);
    QVERIFY(cli.waitForFinished(60000));
    QCOMPARE(cli.exitStatus(), QProcess::NormalExit);
    QCOMPARE(cli.exitCode(), 141);
    QCOMPARE(cli.readAllStandardError(), QByteArray());
    QCOMPARE(readAll(path("s.json")), QByteArray("old\n"));
    QCOMPARE(entries(m_dir->path()), QStringList{"s.json"});
}

// A folder as a file output: exit 2, the message names the folder.
void TestCliOutputs::folderRefused_data()
{
    QTest::addColumn<QString>("option");
    QTest::newRow("csv") << "--csv";
    QTest::newRow("summary") << "--summary";
    QTest::newRow("save-scenario") << "--save-scenario";
}

void TestCliOutputs::folderRefused()
{
    QFETCH(QString, option);
    const QString folder = path("a folder");
    QVERIFY(QDir().mkpath(folder));
    QStringList args{"--duration", "2", option, folder};
    if (option != "--csv")
        args << "--csv" << path("x.csv");
    const Run r = runCli(args);
    QCOMPARE(r.exitCode, 2);
    QVERIFY2(r.err.contains((folder + " is a folder, not a file").toUtf8()), r.err.constData());
    QCOMPARE(QString::fromUtf8(r.err).count('\n'), 1);
    QCOMPARE(entries(m_dir->path()), QStringList{"a folder"});
}

void TestCliOutputs::socketRefused()
{
    const QString socketPath = path("socket");
    const int sock = ::socket(AF_UNIX, SOCK_STREAM, 0);
    QVERIFY(sock >= 0);
    struct sockaddr_un address {};
    address.sun_family = AF_UNIX;
    const QByteArray bytes = QFile::encodeName(socketPath);
    QVERIFY(std::size_t(bytes.size()) < sizeof address.sun_path);
    std::memcpy(address.sun_path, bytes.constData(), std::size_t(bytes.size()));
    QVERIFY(::bind(sock, reinterpret_cast<const sockaddr*>(&address), sizeof address) == 0);
    const Run r = runCli({"--duration", "2", "--csv", socketPath});
    ::close(sock);
    QCOMPARE(r.exitCode, 2);
    QVERIFY2(r.err.contains((socketPath + " is a socket, not a file").toUtf8()), r.err.constData());
}

// /dev/full (every write ENOSPC) as one output of three: exit 2 with the reason, and the other
// two targets unchanged (the old file of the third too), no temporary left.
void TestCliOutputs::fullDevice_data()
{
    QTest::addColumn<QString>("option");
    QTest::newRow("csv") << "--csv";
    QTest::newRow("summary") << "--summary";
    QTest::newRow("save-scenario") << "--save-scenario";
}

void TestCliOutputs::fullDevice()
{
    QFETCH(QString, option);
    QMap<QString, QString> targets{
        {"--csv", path("out.csv")}, {"--summary", path("s.json")}, {"--save-scenario", path("scen.json")}};
    for (const QString& file : targets)
        QVERIFY(writeAll(file, "old\n"));
    targets[option] = QStringLiteral("/dev/full");
    QStringList args{"--cycles", "3"};
    for (auto it = targets.begin(); it != targets.end(); ++it)
        args << it.key() << it.value();
    const Run r = runCli(args);
    QCOMPARE(r.exitCode, 2);
    QVERIFY2(r.err.contains("cannot write /dev/full: no space left on device"), r.err.constData());
    QCOMPARE(QString::fromUtf8(r.err).count("hydroservo-cli: "), 1);
    for (const QString& file : targets)
        if (file != "/dev/full")
            QCOMPARE(readAll(file), QByteArray("old\n"));
    QCOMPARE(entries(m_dir->path()), (QStringList{"out.csv", "s.json", "scen.json"})); // no temporary
}

// --csv, --summary and --save-scenario on a small disk filled to many levels (the 5-cycle CSV is
// 208,529 bytes, the summary and the scenario a few kB): all three are the new files, or all
// three the old ones with exit 2, "no space left on device" and no temporary.
void TestCliOutputs::outputsAllOrNothingOnAFullDisk_data()
{
    QTest::addColumn<int>("free");
    QList<int> levels{0, 1000, 4096, 8192, 12288, 100000, 180000};
    for (int free = 200704; free <= 237568; free += 4096)
        levels << free;
    levels << 300000 << 800000;
    for (const int free : levels)
        QTest::addRow("%d bytes free", free) << free;
}

void TestCliOutputs::outputsAllOrNothingOnAFullDisk()
{
    QFETCH(int, free);
    hstest::SmallDisk disk;
    HS_MOUNT_SMALL_DISK(disk, 2 << 20);
    hstest::OldFiles old(disk);
    for (const char* name : {"out.csv", "s.json", "scen.json"})
        QVERIFY(old.put(QString::fromLatin1(name)));
    disk.leaveFree(free);
    const Run r = runCli({"--cycles", "5", "--set", "mass=0.6", "--csv", disk.file("out.csv"), "--summary",
                          disk.file("s.json"), "--save-scenario", disk.file("scen.json")});
    QVERIFY2(r.exitCode == 0 || r.exitCode == 2, r.err.constData());
    QCOMPARE(old.found(), old.names());
    if (r.exitCode == 0) {
        QCOMPARE(old.changed(), 3);
        QVERIFY(readAll(disk.file("scen.json")).contains("\"mass\": 0.6"));
    } else {
        QVERIFY2(r.err.contains("no space left on device"), r.err.constData());
        QCOMPARE(QString::fromUtf8(r.err).count("hydroservo-cli: "), 1);
        QCOMPARE(old.changed(), 0);
    }
    if (free == 0)
        QCOMPARE(r.exitCode, 2);
    if (free >= 800000)
        QVERIFY2(r.exitCode == 0, r.err.constData());
}

// Ctrl+C or SIGTERM during the run, once the three outputs' temporaries exist: exit 130 or 143,
// every old file as it was (the scenario too: it is written after the run), no temporary.
void TestCliOutputs::interruptKeepsEveryOutput_data()
{
    QTest::addColumn<int>("signo");
    QTest::addColumn<int>("exitCode");
    QTest::newRow("SIGINT") << int(SIGINT) << 130;
    QTest::newRow("SIGTERM") << int(SIGTERM) << 143;
}

void TestCliOutputs::interruptKeepsEveryOutput()
{
    QFETCH(int, signo);
    QFETCH(int, exitCode);
    const QStringList names{"out.csv", "s.json", "scen.json"};
    for (const QString& name : names)
        QVERIFY(writeAll(path(name), "old\n"));
    QProcess process;
    process.start(QStringLiteral(HS_CLI_PATH), {"--duration", "1e7", "--output-step", "5", "--csv", path("out.csv"),
                                                "--summary", path("s.json"), "--save-scenario", path("scen.json")});
    QVERIFY(process.waitForStarted());
    QVERIFY(waitFor([&] { return entries(m_dir->path()).size() == 6; })); // the three and their temporaries
    QCOMPARE(process.state(), QProcess::Running);
    ::kill(static_cast<pid_t>(process.processId()), signo);
    QVERIFY(process.waitForFinished(20000));
    QCOMPARE(process.exitStatus(), QProcess::NormalExit);
    QCOMPARE(process.exitCode(), exitCode);
    const QByteArray err = process.readAllStandardError();
    QVERIFY2(err.contains("interrupted") && err.contains("no output was written"), err.constData());
    for (const QString& name : names)
        QCOMPARE(readAll(path(name)), QByteArray("old\n"));
    QCOMPARE(entries(m_dir->path()), (QStringList{"out.csv", "s.json", "scen.json"}));
}

QTEST_GUILESS_MAIN(TestCliOutputs)
#include "tst_cli_outputs.moc"
