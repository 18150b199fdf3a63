// hydroservo-cli's readers end to end (issue 27 item 5), run through QProcess (HS_CLI_PATH):
// --measured is bounded (/dev/zero, a 50 MB field, a header of 200,000 columns, UTF-16, quoted
// numbers, values near the largest double) and a SIGTERM or Ctrl+C during a long read (a FIFO
// that blocks in open or in read, a FIFO fed without end) ends it at once with nothing written;
// file content never reaches the terminal raw (a lesson title with ESC and BEL in `lesson --list`,
// a preset name with a NUL, a scenario with control characters, a preset's name in
// --list-presets); a malformed lesson (an unknown preset, settings that make an invalid set, a run
// too long) is refused with exit 2 and its reason, before any run.
#include "cli_support.hpp"

#include <QProcess>
#include <QProcessEnvironment>
#include <QTemporaryDir>
#include <QTest>

#include <atomic>
#include <chrono>
#include <csignal>
#include <string>
#include <thread>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

namespace {

using hstest::readAll;
using hstest::runCli;
using hstest::writeAll;
using Run = hstest::CliRun;

// Run with extra environment variables.
Run runWith(const QStringList& args, const QStringList& environment)
{
    QProcessEnvironment env = QProcessEnvironment::systemEnvironment();
    for (const QString& entry : environment)
        env.insert(entry.section('=', 0, 0), entry.section('=', 1));
    return runCli(args, {}, 300000, env);
}

// A byte a terminal would act on: C0 but newline, DEL, or the start of a C1 control in UTF-8.
bool hasControlByte(const QByteArray& text)
{
    for (qsizetype i = 0; i < text.size(); ++i) {
        const auto c = static_cast<unsigned char>(text[i]);
        if ((c < 0x20 && c != '\n') || c == 0x7f)
            return true;
        if (c == 0xc2 && i + 1 < text.size() && static_cast<unsigned char>(text[i + 1]) < 0xa0)
            return true;
    }
    return false;
}

const QByteArray kLessonHeader = R"("format": "hydroservo-lesson", "version": 1, )";

QByteArray lesson(const QByteArray& title, const QByteArray& steps)
{
    return "{" + kLessonHeader + "\"title\": \"" + title + "\", \"steps\": [" + steps + "]}\n";
}

} // namespace

class TestCliReaders : public QObject {
    Q_OBJECT
private slots:
    void init();
    void measuredDevZeroStopsAtTheLimit();
    void measuredHugeFieldGivesAShortMessage();
    void measuredWideHeader();
    void measuredEncodingsQuotesAndLargeValues();
    void interruptDuringARead_data();
    void interruptDuringARead();
    void lessonListingEscapesTitles();
    void presetNameWithANulIsEscaped();
    void scenarioControlCharactersAreEscaped();
    void listPresetsEscapesNames();
    void malformedLessonIsRefused_data();
    void malformedLessonIsRefused();

private:
    std::unique_ptr<QTemporaryDir> m_dir;
    QString path(const QString& name) const { return m_dir->filePath(name); }
};

void TestCliReaders::init()
{
    m_dir = std::make_unique<QTemporaryDir>();
    QVERIFY(m_dir->isValid());
}

void TestCliReaders::measuredDevZeroStopsAtTheLimit()
{
    // Once read until memory ran out; now refused at the line limit, naming it.
    const Run r = runCli({"--duration", "1", "--measured", "/dev/zero", "--csv", path("x.csv")});
    QCOMPARE(r.exitCode, 2);
    QVERIFY2(r.err.contains("/dev/zero: line 1: the line is longer than the limit of 16777216 bytes (16 MiB)"),
             r.err.constData());
    QVERIFY(!QFile::exists(path("x.csv")));
}

void TestCliReaders::measuredHugeFieldGivesAShortMessage()
{
    // A bad field of 50 MB (letters, then NULs) gave a message of 50 MB (200 MB of escapes).
    for (const char fill : {'a', '\0'}) {
        const QString file = path("huge.csv");
        QVERIFY(writeAll(file, "t,y\n0,1\n1," + QByteArray(50'000'000, fill) + "\n"));
        const Run r = runCli({"--duration", "1", "--measured", file, "--csv", path("x.csv")});
        QCOMPARE(r.exitCode, 2);
        QVERIFY2(r.err.size() < 200 + file.size(), r.err.left(400).constData());
        QVERIFY2(r.err.contains("line 3: the line is longer than the limit"), r.err.constData());
        QVERIFY(!hasControlByte(r.err));
    }
    // A bad field under the limits: an excerpt of it, with the line and the column.
    const QString file = path("bad.csv");
    QVERIFY(writeAll(file, "t,y\n0,1\n1,\x1b[2J\a" + QByteArray(30'000, 'z') + "\n"));
    const Run r = runCli({"--duration", "1", "--measured", file, "--csv", path("x.csv")});
    QCOMPARE(r.exitCode, 2);
    QVERIFY2(r.err.size() < 200 + file.size(), r.err.constData());
    QVERIFY2(r.err.contains("line 3: column 2 (y): \"\\x1b[2J\\x07zzzz"), r.err.constData());
    QVERIFY(!hasControlByte(r.err));
}

void TestCliReaders::measuredWideHeader()
{
    // 200,000 columns: the header's check is linear (it was quadratic: 10 s).
    QByteArray text = "t,y";
    for (int i = 0; i < 200'000; ++i)
        text += ",c" + QByteArray::number(i);
    text += "\n0,0" + QByteArray(200'000, ',') + "\n1,0.5" + QByteArray(200'000, ',') + "\n";
    QVERIFY(writeAll(path("wide.csv"), text));
    const Run r = runCli({"--duration", "2", "--measured", path("wide.csv"), "--csv", path("x.csv")});
    QVERIFY2(r.exitCode == 0, r.err.constData());
    QVERIFY2(r.out.contains("measured y (" + path("wide.csv").toUtf8() + "): 2 points"), r.out.constData());
}

void TestCliReaders::measuredEncodingsQuotesAndLargeValues()
{
    // UTF-16 (as a spreadsheet may save it): named, with the way out.
    QByteArray utf16("\xFF\xFE", 2);
    for (const char c : QByteArray("t,y\n0,1\n1,2\n"))
        utf16.append(c).append('\0');
    QVERIFY(writeAll(path("utf16.csv"), utf16));
    Run r = runCli({"--duration", "1", "--measured", path("utf16.csv"), "--csv", path("x.csv")});
    QCOMPARE(r.exitCode, 2);
    QVERIFY2(r.err.contains("the file is UTF-16 (little-endian, with a byte-order mark) text; save it as UTF-8"),
             r.err.constData());
    // Quoted numbers, as RFC 4180 allows (a quoted header was accepted, quoted numbers were not).
    QVERIFY(writeAll(path("quoted.csv"), "\"t\",\"y\",\"note\"\n\"0\",\"0.25\",\"a, b\"\n\"1\",\"0.5\",\"\"\n"));
    r = runCli({"--duration", "2", "--measured", path("quoted.csv"), "--csv", path("x.csv")});
    QVERIFY2(r.exitCode == 0, r.err.constData());
    QVERIFY2(r.out.contains("): 2 points"), r.out.constData());
    // Values near the largest double: a finite RMS (it was "RMS inf").
    QVERIFY(writeAll(path("large.csv"), "t,y\n0,1e308\n0.5,-1e308\n1,1e308\n"));
    r = runCli({"--duration", "2", "--measured", path("large.csv"), "--csv", path("x.csv")});
    QVERIFY2(r.exitCode == 0, r.err.constData());
    QVERIFY2(r.out.contains("3 points, RMS 1e+308"), r.out.constData());
    QVERIFY(!r.out.contains("inf"));
}

void TestCliReaders::interruptDuringARead_data()
{
    QTest::addColumn<QString>("how");
    QTest::addColumn<int>("signo");
    QTest::addColumn<int>("exitCode");
    // No writer yet: hydroservo-cli waits in open().
    QTest::newRow("SIGTERM in open") << "open" << SIGTERM << 143;
    // A writer that writes the header and then nothing: it waits in read().
    QTest::newRow("SIGTERM in read") << "read" << SIGTERM << 143;
    QTest::newRow("Ctrl+C in read") << "read" << SIGINT << 130;
    // A writer that never stops (up to 4 GiB would be read): the cancel flag is polled.
    QTest::newRow("SIGTERM in an endless stream") << "endless" << SIGTERM << 143;
}

void TestCliReaders::interruptDuringARead()
{
    QFETCH(QString, how);
    QFETCH(int, signo);
    QFETCH(int, exitCode);
    const std::string fifo = path("fifo").toStdString();
    QCOMPARE(::mkfifo(fifo.c_str(), 0600), 0);
    QVERIFY(writeAll(path("x.csv"), "old\n"));
    std::signal(SIGPIPE, SIG_IGN);

    QProcess process;
    process.start(QStringLiteral(HS_CLI_PATH), {"--duration", "1", "--measured", path("fifo"), "--csv", path("x.csv")});
    QVERIFY(process.waitForStarted());
    std::atomic<bool> stop{false};
    std::thread writer;
    int fd = -1;
    if (how != "open") {
        // Read and write, not blocking: the open does not wait for hydroservo-cli, and no write
        // blocks once it is gone.
        fd = ::open(fifo.c_str(), O_RDWR | O_NONBLOCK);
        QVERIFY(fd >= 0);
        QVERIFY(::write(fd, "t,y\n", 4) == 4);
        if (how == "endless")
            writer = std::thread([fd, &stop] {
                std::string rows;
                for (long i = 0; !stop; ++i) {
                    rows += std::to_string(i) + ",1\n";
                    if (rows.size() < 1 << 12)
                        continue;
                    // About 4 MB/s: far from the limits of rows and bytes in the time the test
                    // waits, so that only the signal ends the read.
                    while (!stop && !rows.empty()) {
                        const ssize_t n = ::write(fd, rows.data(), rows.size()); // may be partial
                        if (n > 0)
                            rows.erase(0, static_cast<std::size_t>(n));
                        std::this_thread::sleep_for(std::chrono::milliseconds(1));
                    }
                }
            });
    }
    // The writer stops and the FIFO closes however the test ends.
    struct Cleanup {
        std::atomic<bool>& stop;
        std::thread& writer;
        int fd;
        ~Cleanup()
        {
            stop = true;
            if (writer.joinable())
                writer.join();
            if (fd >= 0)
                ::close(fd);
        }
    } cleanup{stop, writer, fd};
    // Signalled once its SIGINT and SIGTERM handlers are in place (the reader's interrupt scope),
    // not after a fixed time: it is then in the open or the read of the FIFO, which nothing ends.
    const quint64 both = (1ull << (SIGINT - 1)) | (1ull << (SIGTERM - 1));
    const qint64 pid = process.processId();
    QTRY_VERIFY_WITH_TIMEOUT(process.state() != QProcess::Running || (hstest::caughtSignals(pid) & both) == both,
                             20000);
    QVERIFY2(process.state() == QProcess::Running, process.readAllStandardError().constData());
    ::kill(static_cast<pid_t>(process.processId()), signo);
    QVERIFY(process.waitForFinished(20000));
    QCOMPARE(process.exitStatus(), QProcess::NormalExit);
    QCOMPARE(process.exitCode(), exitCode);
    const QByteArray err = process.readAllStandardError();
    QVERIFY2(err.contains("interrupted") && err.contains("while reading the measurement") &&
                 err.contains("no output was written"),
             err.constData());
    QCOMPARE(readAll(path("x.csv")), QByteArray("old\n"));
}

void TestCliReaders::lessonListingEscapesTitles()
{
    // A title that set the terminal's title (OSC ... BEL) and cleared the screen (CSI 2J).
    QVERIFY(writeAll(path("hostile.json"), lesson(R"(\u001b]0;owned\u0007\u001b[2J\u009b1mX)", R"({"text": "x"})")));
    const Run r = runWith({"lesson", "--list"}, {"HYDROSERVO_LESSON_DIR=" + m_dir->path()});
    QVERIFY2(r.exitCode == 0, r.err.constData());
    QVERIFY2(!hasControlByte(r.out), r.out.constData());
    QVERIFY2(r.out.contains("  \\x1b]0;owned\\x07\\x1b[2J\\xc2\\x9b1mX"), r.out.constData());
}

void TestCliReaders::presetNameWithANulIsEscaped()
{
    QVERIFY(writeAll(path("nul.json"), lesson("T", R"({"text": "x", "preset": "a\u0000b\u001b[2J"})")));
    const Run r = runCli({"lesson", "--verify", path("nul.json")});
    QCOMPARE(r.exitCode, 2);
    QVERIFY2(!hasControlByte(r.err) && !hasControlByte(r.out), r.err.constData());
    QVERIFY2(r.err.contains("unknown preset 'a\\x00b\\x1b[2J'"), r.err.constData());
}

void TestCliReaders::scenarioControlCharactersAreEscaped()
{
    // A bad value with control characters, a key with them, and raw control bytes in the text.
    const QByteArray head = R"({"format": "hydroservo-scenario", "version": 1, )";
    for (const QByteArray& body : {QByteArray(R"("duration": "\u001b[2J\u0007"})"), QByteArray(R"("\u001b[2Jkey": 1})"),
                                   QByteArray("\"name\": \"\x1b[2J\a\"}"), QByteArray("\"dura\x1b\x07tion\": 1}")}) {
        QVERIFY(writeAll(path("s.json"), head + body));
        const Run r = runCli({"--scenario", path("s.json"), "--csv", path("x.csv")});
        QCOMPARE(r.exitCode, 2);
        QVERIFY2(!hasControlByte(r.err), r.err.constData());
        QVERIFY2(r.err.startsWith("hydroservo-cli: "), r.err.constData());
    }
}

void TestCliReaders::listPresetsEscapesNames()
{
    QVERIFY(
        writeAll(path("p.json"),
                 R"({"format": "hydroservo-scenario", "version": 1, "name": "\u001b[2J\u0007Bad", "duration": 1})"));
    const Run r = runWith({"--list-presets"}, {"HYDROSERVO_PRESET_DIR=" + m_dir->path()});
    QVERIFY2(r.exitCode == 0, r.err.constData());
    QVERIFY2(!hasControlByte(r.out), r.out.constData());
    QVERIFY2(r.out.contains("\\x1b[2J\\x07Bad"), r.out.constData());
}

void TestCliReaders::malformedLessonIsRefused_data()
{
    QTest::addColumn<QByteArray>("steps");
    QTest::addColumn<QString>("reason");
    QTest::newRow("unknown preset")
        << QByteArray(
               R"({"text": "a", "preset": "nonesuch", "check": {"measure": "stuck_fraction", "compare": "greater", "than": 0}})")
        << "step 1: preset nonesuch: unknown preset 'nonesuch'";
    QTest::newRow("invalid settings")
        << QByteArray(R"({"text": "a", "run": {"cycles": 1}}, {"text": "b", "set": {"coulomb": 0.3, "stiction": 0.2},)"
                      R"( "check": {"measure": "stuck_fraction", "compare": "greater", "than": 0}})")
        << "step 2: the settings give an invalid set";
    QTest::newRow("run too long")
        << QByteArray(R"({"text": "a", "run": {"cycles": 1}}, {"text": "b", "run": {"duration": 10000000},)"
                      R"( "check": {"measure": "stuck_fraction", "compare": "greater", "than": 0}})")
        << "step 2: duration 1e+07 / output step";
}

void TestCliReaders::malformedLessonIsRefused()
{
    QFETCH(QByteArray, steps);
    QFETCH(QString, reason);
    QVERIFY(writeAll(path("bad.json"), lesson("Bad", steps)));
    const Run r = runCli({"lesson", "--verify", path("bad.json")});
    QCOMPARE(r.exitCode, 2);
    const QString err = QString::fromUtf8(r.err);
    QVERIFY2(err.contains(reason), qPrintable(err));
    QVERIFY2(err.contains("the lesson is malformed; nothing was run"), qPrintable(err));
    QVERIFY2(!err.contains("did not hold"), qPrintable(err));
    QVERIFY2(r.out.isEmpty(), r.out.constData()); // refused before any step was run or printed
}

QTEST_GUILESS_MAIN(TestCliReaders)
#include "tst_cli_readers.moc"
