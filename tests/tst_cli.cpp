// hydroservo-cli end to end, run through QProcess (HS_CLI_PATH): exit codes and one-line errors
// naming the key, the CSV row count, a parseable summary, atomic writes, byte-identical reruns,
// the scenario written by --save-scenario reproducing its run, and the listings.
#include "cli_support.hpp"
#include "parameters.hpp"

#include <QFile>
#include <QJsonDocument>
#include <QJsonObject>
#include <QProcess>
#include <QTemporaryDir>
#include <QTest>

#include <cmath>

namespace {

using hstest::readAll;
using hstest::runCli;
using hstest::writeAll;
using Run = hstest::CliRun;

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
    QTest::newRow("negative mass") << "mass=-1" << "mass";
    QTest::newRow("not a number") << "k1=abc" << "k1";
    QTest::newRow("unknown key") << "masss=1" << "masss";
    QTest::newRow("unknown input") << "input=ramp" << "input";
    QTest::newRow("stiction below coulomb") << "coulomb=0.5" << "stiction";
    QTest::newRow("no equals sign") << "mass" << "mass";
    QTest::newRow("non-finite") << "omega=inf" << "omega";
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
        << QByteArray(R"({"format": "hydroservo-scenario", "version": 1, "duration": 5, "parameters": {"dampingg": 1}})")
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
    QTest::newRow("step 30 / 0.25")
        << QStringList{"--preset", "step-hunting", "--duration", "30", "--output-step", "0.25"} << 121;
    QTest::newRow("sine 1 cycle of w = pi/4, 0.5")
        << QStringList{"--set", "omega=0.78539816339744828", "--cycles", "1", "--output-step", "0.5"}
        << 17;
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

    // An existing file whose temporary sibling cannot be created (its name would exceed the
    // 255-byte limit of a file name) is kept as it was.
    const QString existing = path(QString(250, 'a') + ".csv");
    QVERIFY(writeAll(existing, "keep me\n"));
    const Run r2 = runCli({"--duration", "5", "--csv", existing});
    QCOMPARE(r2.exitCode, 2);
    QVERIFY2(QString::fromUtf8(r2.err).contains(existing), r2.err.constData());
    QCOMPARE(readAll(existing), QByteArray("keep me\n"));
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
    QTest::newRow("step-hunting with dither")
        << QStringList{"--preset", "step-hunting", "--set", "dither_amplitude=0.1", "--duration", "40",
                       "--output-step", "0.1"};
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
    const std::string massRange =
        "[" + hs::formatNumber(mass->minimum) + ", " + hs::formatNumber(mass->maximum) + "]";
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

QTEST_GUILESS_MAIN(TestCli)
#include "tst_cli.moc"
