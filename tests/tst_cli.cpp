// hydroservo-cli end to end, run through QProcess (HS_CLI_PATH): exit codes and one-line errors
// naming the key, the CSV row count, a parseable summary, atomic writes, byte-identical reruns,
// the scenario written by --save-scenario reproducing its run, and the listings.
#include "cli_support.hpp"
#include "small_disk.hpp"
#include "parameters.hpp"

#include <QDir>
#include <QDirIterator>
#include <QFileInfo>
#include <QMap>
#include <QStandardPaths>
#include <QFile>
#include <QJsonDocument>
#include <QJsonObject>
#include <QProcess>
#include <QTemporaryDir>
#include <QTest>

#include <cmath>

#include <csignal>
#include <sys/stat.h>
#include <unistd.h>

namespace {

using hstest::caughtSignals;
using hstest::readAll;
using hstest::runCli;
using hstest::writeAll;
using Run = hstest::CliRun;

// The CPU time process `pid` has used so far [s] (utime + stime in /proc/PID/stat), or 0.
double cpuSeconds(qint64 pid)
{
    QFile stat(QStringLiteral("/proc/%1/stat").arg(pid));
    if (!stat.open(QIODevice::ReadOnly))
        return 0;
    const QByteArray line = stat.readAll();
    // After the command name in parentheses: state is field 3, utime 14 and stime 15.
    const QList<QByteArray> fields = line.mid(line.lastIndexOf(')') + 2).split(' ');
    if (fields.size() < 13)
        return 0;
    return static_cast<double>(fields[11].toLongLong() + fields[12].toLongLong()) /
           static_cast<double>(::sysconf(_SC_CLK_TCK));
}

} // namespace

class TestCli : public QObject {
    Q_OBJECT
private slots:
    void init();
    void badSet_data();
    void badSet();
    void badScenario_data();
    void badScenario();
    void usageErrors_data();
    void usageErrors();
    void rowCount_data();
    void rowCount();
    void defaultCsvLocation();
    void csvToStdout();
    void summaryToStdout();
    void unwritableCsv();
    void existingFileKeptOnFailure();
    void identicalRuns();
    void saveScenarioReproduces_data();
    void saveScenarioReproduces();
    void listParams();
    void listPresets();
    void outputsOnAFullDisk_data();
    void outputsOnAFullDisk();
    void fullStandardOutput_data();
    void fullStandardOutput();
    void targetsThatAreNotFiles_data();
    void targetsThatAreNotFiles();
    void hostileScenarioFiles_data();
    void hostileScenarioFiles();
    void runLengthChecks_data();
    void runLengthChecks();
    void interruptWritesNothing_data();
    void interruptWritesNothing();
    void progressOnATerminal();

private:
    std::unique_ptr<QTemporaryDir> m_dir;
    QString path(const QString& name) const { return m_dir->filePath(name); }
};

void TestCli::init()
{
    m_dir = std::make_unique<QTemporaryDir>();
    QVERIFY(m_dir->isValid());
}

void TestCli::badSet_data()
{
    QTest::addColumn<QString>("assignment");
    QTest::addColumn<QString>("key");
    QTest::newRow("negative mass") << "mass=-1"
                                   << "mass";
    QTest::newRow("not a number") << "k1=abc"
                                  << "k1";
    QTest::newRow("unknown key") << "masss=1"
                                 << "masss";
    QTest::newRow("unknown input") << "input=ramp"
                                   << "input";
    QTest::newRow("stiction below coulomb") << "coulomb=0.5"
                                            << "stiction";
    QTest::newRow("no equals sign") << "mass"
                                    << "mass";
    QTest::newRow("non-finite") << "omega=inf"
                                << "omega";
}

void TestCli::badSet()
{
    QFETCH(QString, assignment);
    QFETCH(QString, key);
    const Run r = runCli({"--set", assignment, "--csv", path("x.csv")});
    QCOMPARE(r.exitCode, 2);
    const QString err = QString::fromUtf8(r.err);
    QVERIFY2(err.startsWith("hydroservo-cli: "), qPrintable(err));
    QVERIFY2(err.contains(key), qPrintable(err));
    QCOMPARE(err.count('\n'), 1);
    QVERIFY(!QFile::exists(path("x.csv")));
}

void TestCli::badScenario_data()
{
    QTest::addColumn<QByteArray>("json");
    QTest::addColumn<QString>("mustContain");
    QTest::newRow("syntax") << QByteArray("{\n  \"format\": \"hydroservo-scenario\",\n  oops\n}") << "line 3, column 3";
    QTest::newRow("unknown parameter")
        << QByteArray(
               R"({"format": "hydroservo-scenario", "version": 1, "duration": 5, "parameters": {"dampingg": 1}})")
        << "dampingg";
    QTest::newRow("out of range")
        << QByteArray(R"({"format": "hydroservo-scenario", "version": 1, "duration": 5, "parameters": {"k2": -3}})")
        << "k2";
}

void TestCli::badScenario()
{
    QFETCH(QByteArray, json);
    QFETCH(QString, mustContain);
    QVERIFY(writeAll(path("bad.json"), json));
    const Run r = runCli({"--scenario", path("bad.json"), "--csv", path("x.csv")});
    QCOMPARE(r.exitCode, 2);
    const QString err = QString::fromUtf8(r.err);
    QVERIFY2(err.contains(mustContain), qPrintable(err));
    QVERIFY2(err.contains("bad.json"), qPrintable(err));
    QCOMPARE(err.count('\n'), 1);
}

void TestCli::usageErrors_data()
{
    QTest::addColumn<QStringList>("args");
    QTest::newRow("unknown option") << QStringList{"--frobnicate"};
    QTest::newRow("preset and scenario") << QStringList{"--preset", "default", "--scenario", "x.json"};
    QTest::newRow("duration and cycles") << QStringList{"--duration", "5", "--cycles", "2"};
    QTest::newRow("negative duration") << QStringList{"--duration", "-5"};
    QTest::newRow("zero output step") << QStringList{"--output-step", "0"};
    QTest::newRow("unknown preset") << QStringList{"--preset", "nope"};
    QTest::newRow("stray argument") << QStringList{"extra"};
    QTest::newRow("both to stdout") << QStringList{"--csv", "-", "--summary", "-"};
}

void TestCli::usageErrors()
{
    QFETCH(QStringList, args);
    const Run r = runCli(args, m_dir->path());
    QCOMPARE(r.exitCode, 2);
    QCOMPARE(QString::fromUtf8(r.err).count('\n'), 1);
    QVERIFY(!QFile::exists(path("hydroservo.csv")));
}

// One row per output step from t = 0 to the duration inclusive, plus the header line. The
// durations are whole multiples of steps that are exact in binary.
void TestCli::rowCount_data()
{
    QTest::addColumn<QStringList>("args");
    QTest::addColumn<int>("samples");
    QTest::newRow("sine 20 / 0.125") << QStringList{"--duration", "20", "--output-step", "0.125"} << 161;
    QTest::newRow("step 30 / 0.25") << QStringList{"--preset", "step-hunting",  "--duration",
                                                   "30",       "--output-step", "0.25"}
                                    << 121;
    QTest::newRow("sine 1 cycle of w = pi/4, 0.5")
        << QStringList{"--set", "omega=0.78539816339744828", "--cycles", "1", "--output-step", "0.5"} << 17;
}

void TestCli::rowCount()
{
    QFETCH(QStringList, args);
    QFETCH(int, samples);
    const Run r = runCli(args + QStringList{"--csv", path("out.csv")});
    QVERIFY2(r.exitCode == 0, r.err.constData());
    const QList<QByteArray> lines = readAll(path("out.csv")).split('\n');
    QCOMPARE(lines.size(), samples + 2); // header, rows, and the empty piece after the last '\n'
    QVERIFY(lines.first().startsWith("t,z,y,v,p1,p2,friction,stuck"));
    QVERIFY(lines.last().isEmpty());
    QCOMPARE(lines[1].split(',').first(), QByteArray("0"));
    QVERIFY(!readAll(path("out.csv")).contains("nan"));
}

// Without --csv the CSV goes to ./hydroservo.csv, and stdout says where.
void TestCli::defaultCsvLocation()
{
    const Run r = runCli({"--duration", "5"}, m_dir->path());
    QVERIFY2(r.exitCode == 0, r.err.constData());
    QVERIFY(QFile::exists(path("hydroservo.csv")));
    QVERIFY2(QString::fromUtf8(r.out).contains(QFileInfo(path("hydroservo.csv")).absoluteFilePath()),
             r.out.constData());
}

void TestCli::csvToStdout()
{
    const Run r = runCli({"--duration", "5", "--output-step", "0.5", "--csv", "-"}, m_dir->path());
    QVERIFY2(r.exitCode == 0, r.err.constData());
    QVERIFY(r.out.startsWith("t,z,y,v,p1,p2,friction,stuck"));
    QCOMPARE(r.out.count('\n'), 12);
    QVERIFY(!QFile::exists(path("hydroservo.csv")));
}

// --summary - prints JSON only on stdout, with the analysis, counters and wall time.
void TestCli::summaryToStdout()
{
    const Run r = runCli({"--cycles", "2", "--summary", "-", "--csv", path("s.csv")});
    QVERIFY2(r.exitCode == 0, r.err.constData());
    QJsonParseError error;
    const QJsonDocument doc = QJsonDocument::fromJson(r.out, &error);
    QVERIFY2(error.error == QJsonParseError::NoError, qPrintable(error.errorString()));
    const QJsonObject o = doc.object();
    for (const char* key : {"analysis", "counters", "events", "warnings", "wall_time_s", "duration", "samples"})
        QVERIFY2(o.contains(key), key);
    // Two periods of w = 0.2 at 200 samples per period, plus t = 0.
    QCOMPARE(o["samples"].toInt(), 401);
    QVERIFY(std::abs(o["duration"].toDouble() - 2 * 2 * M_PI / 0.2) < 1e-12);
    QVERIFY(o["counters"].toObject()["accepted_steps"].toDouble() > 0);
    QVERIFY(o["analysis"].toObject().contains("stuck_fraction"));
    QVERIFY(o["wall_time_s"].toObject()["simulation"].toDouble() >= 0);
}

// A path that cannot be written is an error naming it; an existing file beside it is untouched.
void TestCli::unwritableCsv()
{
    const QString target = path("no-such-dir/out.csv");
    const Run r = runCli({"--duration", "5", "--csv", target});
    QCOMPARE(r.exitCode, 2);
    QVERIFY2(QString::fromUtf8(r.err).contains(target), r.err.constData());
    QCOMPARE(QString::fromUtf8(r.err).count('\n'), 1);

    // A file name of the longest length a name may have is written (its temporary sibling has a
    // short name of its own), and nothing else is left beside it.
    const QString existing = path(QString(251, 'a') + ".csv");
    QVERIFY(writeAll(existing, "replace me\n"));
    const Run r2 = runCli({"--duration", "5", "--csv", existing});
    QCOMPARE(r2.exitCode, 0);
    QVERIFY(readAll(existing).startsWith("t,z,y,v"));
    QCOMPARE(QDir(m_dir->path()).entryList(QDir::Files | QDir::Hidden), QStringList{QString(251, 'a') + ".csv"});
}

// A run refused after the outputs were named leaves an existing CSV as it was.
void TestCli::existingFileKeptOnFailure()
{
    QVERIFY(writeAll(path("old.csv"), "old content\n"));
    const Run r = runCli({"--set", "mass=0", "--csv", path("old.csv")});
    QCOMPARE(r.exitCode, 2);
    QCOMPARE(readAll(path("old.csv")), QByteArray("old content\n"));
    // A successful run replaces it whole.
    const Run ok = runCli({"--duration", "2", "--output-step", "0.5", "--csv", path("old.csv")});
    QCOMPARE(ok.exitCode, 0);
    QVERIFY(readAll(path("old.csv")).startsWith("t,z,y,v"));
}

void TestCli::identicalRuns()
{
    const QStringList args{"--preset", "default", "--cycles", "3"};
    QCOMPARE(runCli(args + QStringList{"--csv", path("a.csv")}).exitCode, 0);
    QCOMPARE(runCli(args + QStringList{"--csv", path("b.csv")}).exitCode, 0);
    const QByteArray a = readAll(path("a.csv"));
    QVERIFY(a.size() > 1000);
    QVERIFY(a == readAll(path("b.csv")));
}

void TestCli::saveScenarioReproduces_data()
{
    QTest::addColumn<QStringList>("args");
    QTest::newRow("default with overrides")
        << QStringList{"--set", "mass=0.73", "--set", "omega=0.31", "--set", "stiction=0.25", "--cycles", "2"};
    QTest::newRow("step-hunting with dither") << QStringList{
        "--preset", "step-hunting", "--set", "dither_amplitude=0.1", "--duration", "40", "--output-step", "0.1"};
}

// The scenario saved with --save-scenario runs to the same CSV, byte for byte.
void TestCli::saveScenarioReproduces()
{
    QFETCH(QStringList, args);
    const Run first = runCli(args + QStringList{"--save-scenario", path("s.json"), "--csv", path("a.csv")});
    QVERIFY2(first.exitCode == 0, first.err.constData());
    const Run second = runCli({"--scenario", path("s.json"), "--csv", path("b.csv")});
    QVERIFY2(second.exitCode == 0, second.err.constData());
    const QByteArray a = readAll(path("a.csv"));
    QVERIFY(!a.isEmpty());
    QVERIFY(a == readAll(path("b.csv")));
}

void TestCli::listParams()
{
    const Run r = runCli({"--list-params"});
    QCOMPARE(r.exitCode, 0);
    const QList<QByteArray> lines = r.out.split('\n');
    for (const hs::ParamSpec& spec : hs::parameterTable()) {
        const QByteArray key = QByteArray(spec.key.data(), qsizetype(spec.key.size()));
        bool found = false;
        for (const QByteArray& line : lines)
            found = found || line.startsWith(key + ' ');
        QVERIFY2(found, key.constData());
    }
    const hs::ParamSpec* mass = hs::findParameter("mass");
    const std::string massRange = "[" + hs::formatNumber(mass->minimum) + ", " + hs::formatNumber(mass->maximum) + "]";
    QVERIFY(r.out.contains(massRange.c_str()));
    QVERIFY(r.out.contains("sine|step"));
}

void TestCli::listPresets()
{
    const Run r = runCli({"--list-presets"});
    QCOMPARE(r.exitCode, 0);
    QVERIFY(r.out.contains("default"));
    QVERIFY(r.out.contains("step-hunting"));
}

// Every kind of file the CLI writes, on a small disk filled to many levels (the 5-cycle CSV is
// 208,529 bytes): a write that does not fit exits 2 with "no space left on device", keeps every
// old file byte for byte and leaves no temporary; one that fits replaces them all.
void TestCli::outputsOnAFullDisk_data()
{
    QTest::addColumn<QString>("kind");
    QTest::addColumn<int>("free");
    for (const char* kind : {"csv", "summary", "scenario", "sweep", "freqresp", "figures"})
        for (const int free : {0, 4096, 100000, 204800, 208528, 300000, 800000})
            QTest::addRow("%s, %d bytes free", kind, free) << QString::fromLatin1(kind) << free;
}

void TestCli::outputsOnAFullDisk()
{
    QFETCH(QString, kind);
    QFETCH(int, free);
    hstest::SmallDisk disk;
    HS_MOUNT_SMALL_DISK(disk, 2 << 20);
    // The old files, and the command that replaces them.
    hstest::OldFiles old(disk);
    const auto put = [&](const QString& name) { QVERIFY(old.put(name)); };
    const QStringList cycles{"--cycles", "5"};
    QStringList args;
    if (kind == "csv") {
        put("out.csv");
        args = cycles + QStringList{"--csv", disk.file("out.csv")};
    } else if (kind == "summary") {
        put("summary.json");
        args = cycles + QStringList{"--csv", path("elsewhere.csv"), "--summary", disk.file("summary.json")};
    } else if (kind == "scenario") {
        put("scenario.json");
        args = cycles + QStringList{"--csv", path("elsewhere.csv"), "--save-scenario", disk.file("scenario.json")};
    } else if (kind == "sweep") {
        for (const char* name : {"set/mass=0.5.csv", "set/mass=1.csv", "set/summary.csv"})
            put(QString::fromLatin1(name));
        args = QStringList{"sweep", "--param", "mass", "--values", "0.5,1", "--cycles", "3", "--out", disk.file("set")};
    } else if (kind == "freqresp") {
        put("fr.csv");
        args = QStringList{"freqresp",   "--points", "3",     "--omega-from",     "0.1",
                           "--omega-to", "1",        "--csv", disk.file("fr.csv")};
    } else {
        for (const char* name : {"figs/default.png", "figs/fig06.png"})
            put(QString::fromLatin1(name));
        args = QStringList{"figures", "--preset", "default", "--preset",       "fig06",
                           "--size",  "900x600",  "--out",   disk.file("figs")};
    }
    disk.leaveFree(free);
    const Run r = runCli(args);
    QVERIFY2(r.exitCode == 0 || r.exitCode == 2, r.err.constData());
    // Nothing beside the files (no temporary), and all of them replaced or none.
    QCOMPARE(old.found(), old.names());
    if (r.exitCode == 0) {
        QCOMPARE(old.changed(), old.names().size());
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

// Standard output that cannot take the data (/dev/full): exit 2 with the reason, for the CSV, the
// summary and the listings alike.
void TestCli::fullStandardOutput_data()
{
    QTest::addColumn<QStringList>("args");
    QTest::newRow("csv") << QStringList{"--cycles", "3", "--csv", "-"};
    QTest::newRow("summary") << QStringList{"--cycles", "1", "--csv", "@DIR@/x.csv", "--summary", "-"};
    QTest::newRow("list-params") << QStringList{"--list-params"};
    QTest::newRow("list-presets") << QStringList{"--list-presets"};
    QTest::newRow("help") << QStringList{"--help"};
    QTest::newRow("freqresp") << QStringList{"freqresp", "--points", "3", "--omega-from", "0.1", "--omega-to",
                                             "1",        "--csv",    "-"};
}

void TestCli::fullStandardOutput()
{
    QFETCH(QStringList, args);
    args.replaceInStrings("@DIR@", m_dir->path());
    QProcess process;
    process.setStandardOutputFile(QStringLiteral("/dev/full"));
    process.start(QStringLiteral(HS_CLI_PATH), args);
    QVERIFY(process.waitForFinished(120000));
    const QByteArray err = process.readAllStandardError();
    QCOMPARE(process.exitCode(), 2);
    QVERIFY2(err.contains("cannot write to standard output: no space left on device"), err.constData());
    // Nothing written to a file beside it either.
    QVERIFY(!QFile::exists(path("x.csv")));
}

// Outputs that are not files say what they are instead.
void TestCli::targetsThatAreNotFiles_data()
{
    QTest::addColumn<QString>("target");
    QTest::addColumn<QString>("expected");
    QTest::newRow("proc file") << "/proc/version"
                               << "virtual file system";
    QTest::newRow("proc new file") << "/proc/x.csv"
                                   << "virtual file system";
    QTest::newRow("sysfs") << "/sys/x.csv"
                           << "virtual file system";
    QTest::newRow("folder") << "@DIR@"
                            << "is a folder, not a file";
    QTest::newRow("new file in /dev") << "/dev/x.csv"
                                      << "virtual file system"; // a device is written (tst_cli_outputs)
    QTest::newRow("missing folder") << "@DIR@/no/such/x.csv"
                                    << "does not exist";
}

void TestCli::targetsThatAreNotFiles()
{
    QFETCH(QString, target);
    QFETCH(QString, expected);
    target.replace("@DIR@", m_dir->path());
    for (const char* option : {"--csv", "--summary", "--save-scenario"}) {
        QStringList args{"--duration", "2", QString::fromLatin1(option), target};
        if (QLatin1String(option) != QLatin1String("--csv"))
            args << "--csv" << path("ok.csv");
        const Run r = runCli(args);
        QCOMPARE(r.exitCode, 2);
        QVERIFY2(r.err.contains(expected.toUtf8()), r.err.constData());
        QVERIFY2(r.err.contains(target.toUtf8()), r.err.constData());
        QVERIFY(!QFile::exists(path("ok.csv")));
    }
}

// Scenario files that are not scenarios are refused at once with what they are: a folder, a
// device, a FIFO (never opened for reading, so nothing blocks), a file too large or nested too
// deep (refused before parsing: the 15 MB file of '[' cost 10 s and 776 MB before), and bytes
// that are not UTF-8 are escaped in the message, never echoed raw.
void TestCli::hostileScenarioFiles_data()
{
    QTest::addColumn<QString>("file");
    QTest::addColumn<QByteArray>("content"); // written to @DIR@/file unless empty
    QTest::addColumn<QString>("expected");
    QTest::newRow("folder") << "@DIR@" << QByteArray() << "is a folder, not a scenario file";
    QTest::newRow("device") << "/dev/zero" << QByteArray() << "is not a regular file";
    QTest::newRow("fifo") << "@DIR@/fifo" << QByteArray() << "is not a regular file";
    QTest::newRow("missing") << "@DIR@/none.json" << QByteArray() << "no such scenario file";
    QTest::newRow("15 MB of [") << "@DIR@/deep.json" << QByteArray(15'000'000, '[') << "at most 1048576 bytes";
    QTest::newRow("900 kB of [") << "@DIR@/deep.json" << QByteArray(900'000, '[') << "nested deeper than 16 levels";
    QTest::newRow("deep objects") << "@DIR@/deep.json"
                                  << QByteArray(R"({"format": "hydroservo-scenario", "x": )") + QByteArray(40, '{')
                                  << "nested deeper than 16 levels at line 1";
    QTest::newRow("invalid UTF-8")
        << "@DIR@/u.json"
        << QByteArray(
               "{\"format\": \"hydroservo-scenario\", \"version\": 1, \"parameters\": {\"m\xff\x1b[31mass\": 1}}")
        << "\\xff";
    QTest::newRow("control character in a key")
        << "@DIR@/c.json"
        << QByteArray("{\"format\": \"hydroservo-scenario\", \"version\": 1, \"parameters\": {\"m\xc3\xa4ss\": 1}}")
        << "unknown parameter 'm\xc3\xa4ss'";
}

void TestCli::hostileScenarioFiles()
{
    QFETCH(QString, file);
    QFETCH(QByteArray, content);
    QFETCH(QString, expected);
    QVERIFY(::mkfifo(path("fifo").toLocal8Bit().constData(), 0600) == 0);
    file.replace("@DIR@", m_dir->path());
    if (!content.isEmpty())
        QVERIFY(writeAll(file, content));
    const Run r = runCli({"--scenario", file, "--csv", path("x.csv")}, {}, 20000);
    QCOMPARE(r.exitCode, 2);
    const QString err = QString::fromUtf8(r.err);
    QVERIFY2(err.contains(expected), qPrintable(err));
    QCOMPARE(err.count('\n'), 1);
    // Only printable text reaches the terminal: no escape character, no invalid byte.
    QVERIFY2(!r.err.contains('\x1b'), r.err.constData());
    QVERIFY(QString::fromUtf8(r.err).toUtf8() == r.err);
    QVERIFY(!QFile::exists(path("x.csv")));
}

// What is refused before a run agrees with what the simulator can do: the effective duration
// of --cycles counts against the limit of --duration.
void TestCli::runLengthChecks_data()
{
    QTest::addColumn<QStringList>("args");
    QTest::addColumn<QString>("expected");
    QTest::newRow("cycles beyond the duration limit")
        << QStringList{"--cycles", "1e6", "--set", "omega=0.001"} << "more than the limit of 1e+07";
    QTest::newRow("too many samples") << QStringList{"--duration", "1e7", "--output-step", "0.5"}
                                      << "more than 5e+06 samples; raise --output-step to at least 2";
    QTest::newRow("duration beyond the limit") << QStringList{"--duration", "2e7"} << "must be a number in (0, 1e+07]";
}

void TestCli::runLengthChecks()
{
    QFETCH(QStringList, args);
    QFETCH(QString, expected);
    const Run r = runCli(args + QStringList{"--csv", path("x.csv")});
    QCOMPARE(r.exitCode, 2);
    QVERIFY2(r.err.contains(expected.toUtf8()), r.err.constData());
    QVERIFY(!QFile::exists(path("x.csv")));
}

// Ctrl+C (SIGINT) or SIGTERM during a long run: the command stops within a moment, exits 130 (or
// 143), says so, and writes nothing: the old CSV stays as it was and no temporary is left.
void TestCli::interruptWritesNothing_data()
{
    QTest::addColumn<int>("signo");
    QTest::addColumn<int>("exitCode");
    QTest::addColumn<QStringList>("command");
    const QStringList plain{"--duration", "1e7", "--output-step", "5", "--csv", "@DIR@/run.csv"};
    QTest::newRow("SIGINT run") << int(SIGINT) << 130 << plain;
    QTest::newRow("SIGTERM run") << int(SIGTERM) << 143 << plain;
    QTest::newRow("SIGINT sweep") << int(SIGINT) << 130
                                  << QStringList{"sweep", "--param",       "mass", "--values", "0.5,1",    "--duration",
                                                 "1e7",   "--output-step", "5",    "--out",    "@DIR@/set"};
}

void TestCli::interruptWritesNothing()
{
    QFETCH(int, signo);
    QFETCH(int, exitCode);
    QFETCH(QStringList, command);
    command.replaceInStrings("@DIR@", m_dir->path());
    QVERIFY(writeAll(path("run.csv"), "old\n"));
    QProcess process;
    process.start(QStringLiteral(HS_CLI_PATH), command);
    QVERIFY(process.waitForStarted());
    // The signal is sent once the command has taken over SIGINT and SIGTERM (its InterruptScope,
    // installed before the run starts) and is running: 0.3 s of its own CPU time, far more than
    // reading the arguments takes, however loaded the machine.
    const qint64 pid = process.processId();
    const quint64 both = (quint64{1} << (SIGINT - 1)) | (quint64{1} << (SIGTERM - 1));
    QTRY_VERIFY_WITH_TIMEOUT(
        process.state() != QProcess::Running || ((caughtSignals(pid) & both) == both && cpuSeconds(pid) >= 0.3), 60000);
    QCOMPARE(process.state(), QProcess::Running);
    ::kill(static_cast<pid_t>(process.processId()), signo);
    QVERIFY(process.waitForFinished(10000));
    QCOMPARE(process.exitStatus(), QProcess::NormalExit);
    QCOMPARE(process.exitCode(), exitCode);
    const QByteArray err = process.readAllStandardError();
    QVERIFY2(err.contains("interrupted") && err.contains("no output was written"), err.constData());
    QCOMPARE(readAll(path("run.csv")), QByteArray("old\n"));
    QStringList left = QDir(m_dir->path()).entryList(QDir::AllEntries | QDir::Hidden | QDir::NoDotAndDotDot);
    left.removeAll("set"); // the sweep's output folder is made before the runs
    QCOMPARE(left, QStringList{"run.csv"});
    QCOMPARE(QDir(path("set")).entryList(QDir::Files | QDir::Hidden), QStringList());
}

// On a terminal a long run draws a progress bar on stderr with the simulated time and an
// estimate of what is left (util-linux's script gives the program a terminal); without one,
// stderr stays empty.
void TestCli::progressOnATerminal()
{
    const QString script = QStandardPaths::findExecutable(QStringLiteral("script"));
    if (script.isEmpty())
        QSKIP("no script(1) here to give the program a terminal");
    const QString command =
        QStringLiteral("%1 --duration 2e5 --output-step 1 --csv %2").arg(QStringLiteral(HS_CLI_PATH), path("p.csv"));
    QProcess process;
    process.start(script, {"-qfec", command, "/dev/null"});
    QVERIFY(process.waitForFinished(120000));
    const QByteArray shown = process.readAllStandardOutput();
    QCOMPARE(process.exitCode(), 0);
    QVERIFY2(shown.contains("] ") && shown.contains(" %  t = ") && shown.contains("of 2e+05"), shown.constData());
    QVERIFY2(shown.contains("CSV written"), shown.constData());
    // Not a terminal: no bar.
    const Run plain = runCli({"--duration", "2e5", "--output-step", "1", "--csv", path("q.csv")});
    QCOMPARE(plain.exitCode, 0);
    QVERIFY2(plain.err.isEmpty(), plain.err.constData());
}

QTEST_GUILESS_MAIN(TestCli)
#include "tst_cli.moc"
