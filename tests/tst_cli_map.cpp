// `hydroservo-cli map` (app/cli_map.cpp) against the model's map (regime_map.hpp): the CSV's
// header and rows are buildMap's points with every digit, a physical axis, standard output, the
// presets of the map, the picture (--png through hydroservo-figures: the same CSV, the asked size,
// standard output), and the refusals (exit 2, naming the option, the value and what is valid).
#include "cli_support.hpp"
#include "map_overlay.hpp"
#include "model_support.hpp"
#include "presets.hpp"
#include "regime_map.hpp"
#include "text.hpp"

#include <QTemporaryDir>
#include <QtTest>

using namespace hs;

namespace {

QList<QByteArray> lines(const QByteArray& text)
{
    QList<QByteArray> out = text.split('\n');
    if (!out.isEmpty() && out.back().isEmpty())
        out.pop_back();
    return out;
}

} // namespace

class TestCliMap : public QObject {
    Q_OBJECT
private slots:
    void rowsAreTheModelsPoints();
    void physicalAxisAndStdout();
    void presetsMapTheirRegimes();
    void overlayIsTheModelsLine();
    void pictureIsWritten();
    void overlayHasTheFrictionlessLine();
    void refusals_data();
    void refusals();
};

void TestCliMap::rowsAreTheModelsPoints()
{
    QTemporaryDir dir;
    const QString csv = dir.filePath("map.csv");
    const hstest::CliRun cli = hstest::runCli({"map", "--x", "stiction=0.18:0.6", "--y", "omega=0.2:3:log", "--n", "4",
                                               "--refine", "1", "--cycles", "4", "--threads", "2", "--csv", csv});
    QCOMPARE(cli.exitCode, 0);
    QVERIFY(cli.out.contains("runs of the 7 x 7 finest grid"));
    const QList<QByteArray> rows = lines(hstest::readAll(csv));
    QCOMPARE(rows.front(),
             QByteArray("stiction,omega,i,j,level,status,stuck_fraction,stick_phases_per_cycle,breakaways,"
                        "hunting_amplitude,end_stop_fraction,cavitation_fraction,late_stick_phases,"
                        "late_swing_trend,class,message"));

    const ScenarioResult base = loadPreset(HS_PRESET_DIR, "default");
    QVERIFY(base.error.empty());
    Scenario s = base.scenario;
    s.cycles = 4;
    MapOptions o;
    QVERIFY(parseMapAxis("stiction=0.18:0.6", o.x).empty());
    QVERIFY(parseMapAxis("omega=0.2:3:log", o.y).empty());
    o.n = 4;
    o.levels = 1;
    BatchOptions batch;
    batch.threads = 1;
    const MapResult map = buildMap(o, scenarioEvaluator(s, o, batch));
    QCOMPARE(rows.size(), qsizetype(map.points.size() + 1));
    for (std::size_t k = 0; k < map.points.size(); ++k) {
        const MapPoint& p = map.points[k];
        std::string expected = formatNumber(p.x) + ',' + formatNumber(p.y) + ',' + std::to_string(p.i) + ',' +
                               std::to_string(p.j) + ',' + std::to_string(p.level) + ",ok";
        for (const MapMetricSpec& m : mapMetricTable())
            expected += ',' + formatNumber(m.read(p.value.metrics));
        expected += ',' + std::string(regimeName(p.value.regime)) + ',';
        QCOMPARE(rows[qsizetype(k) + 1], QByteArray::fromStdString(expected));
        // The values read back are the bits of the run's (round-trip printing).
        const QList<QByteArray> cells = rows[qsizetype(k) + 1].split(',');
        QVERIFY(hstest::sameBits(cells[0].toDouble(), p.x));
        QVERIFY(hstest::sameBits(cells[1].toDouble(), p.y));
    }
    QVERIFY(rows.join('\n').contains(",stick_slip,"));
    QVERIFY(rows.join('\n').contains(",no_stick,"));
}

void TestCliMap::physicalAxisAndStdout()
{
    const hstest::CliRun cli = hstest::runCli(
        {"map", "--x", "physical.mass=5:50:log", "--y", "coulomb=0:0.18", "--n", "2", "--cycles", "2", "--csv", "-"});
    QCOMPARE(cli.exitCode, 0);
    const QList<QByteArray> rows = lines(cli.out);
    QCOMPARE(rows.size(), qsizetype(5));
    QVERIFY(rows[0].startsWith("physical.mass,coulomb,i,j,level,"));
    QVERIFY(rows[1].startsWith("5,0,0,0,0,ok,"));
    QVERIFY(rows[4].startsWith("50,0.18,1,1,0,ok,"));
    QVERIFY(cli.err.contains("map: 4 runs of the 2 x 2 finest grid"));

    // A point refused by the model keeps its row (status, message, class none); exit 3.
    const hstest::CliRun refused = hstest::runCli(
        {"map", "--x", "coulomb=0.1:0.3", "--y", "omega=0.2:0.3", "--n", "2", "--cycles", "1", "--csv", "-"});
    QCOMPARE(refused.exitCode, 3);
    QVERIFY(refused.out.contains(",refused,,,,,,,,,none,"));
    QVERIFY(refused.out.contains(",none,"));
    QVERIFY(refused.err.contains("2 point(s) refused or failed of 4"));
}

void TestCliMap::presetsMapTheirRegimes()
{
    const hstest::CliRun sine = hstest::runCli({"map", "--preset", "map-stick-slip", "--x", "stiction=0.18:0.6", "--y",
                                                "omega=0.05:2:log", "--n", "3", "--cycles", "6", "--csv", "-"});
    QCOMPARE(sine.exitCode, 0);
    QVERIFY(sine.out.contains(",stick_slip,"));
    QVERIFY(sine.out.contains(",no_stick,"));
    const hstest::CliRun step = hstest::runCli({"map", "--preset", "map-hunting", "--x", "feedback_gain=0.05:1.2",
                                                "--y", "stiction=0.18:0.6", "--n", "3", "--csv", "-"});
    QCOMPARE(step.exitCode, 0);
    QVERIFY(step.out.contains(",hunting,"));
    QVERIFY(step.out.contains(",cavitating,"));
}

void TestCliMap::overlayIsTheModelsLine()
{
    QTemporaryDir dir;
    const QStringList set{"--set", "input=step",  "--set", "friction_model=stribeck",
                          "--set", "coulomb=0.1", "--set", "stiction=0.2",
                          "--set", "step=1000",   "--set", "feedback_gain=0.0001"};
    const hstest::CliRun cli = hstest::runCli(
        QStringList{"map", "--x", "stribeck_velocity=0.02:1:log", "--y", "viscous=0:0.8", "--n", "3", "--duration",
                    "20", "--csv", dir.filePath("m.csv"), "--overlay", dir.filePath("line.csv")} +
        set);
    QCOMPARE(cli.exitCode, 0);
    const QList<QByteArray> rows = lines(hstest::readAll(dir.filePath("line.csv")));
    QCOMPARE(rows.front(), QByteArray("line,segment,stribeck_velocity,viscous"));
    Scenario base = loadPreset(HS_PRESET_DIR, "default").scenario;
    base.parameters.input = InputKind::Step;
    base.parameters.friction_model = FrictionModel::Stribeck;
    base.parameters.coulomb = 0.1;
    base.parameters.stiction = 0.2;
    base.parameters.step = 1000;
    base.parameters.feedback_gain = 0.0001;
    base.cycles = 0;
    base.duration = 20;
    MapOptions o;
    QVERIFY(parseMapAxis("stribeck_velocity=0.02:1:log", o.x).empty());
    QVERIFY(parseMapAxis("viscous=0:0.8", o.y).empty());
    o.n = 3;
    // The sliding line's rows are slidingBoundary's points, in order, every sample with one root.
    const std::vector<std::array<double, 2>> line = slidingBoundary(base, o, 0.0, 4 * finestPoints(o) - 3, 512);
    QVERIFY(line.size() > 2);
    QList<QByteArray> sliding;
    for (const QByteArray& row : rows.mid(1))
        if (row.startsWith("sliding,"))
            sliding.push_back(row.mid(row.indexOf(',', 8) + 1));
    QCOMPARE(sliding.size(), qsizetype(line.size()));
    for (std::size_t k = 0; k < line.size(); ++k)
        QCOMPARE(sliding[qsizetype(k)],
                 QByteArray::fromStdString(formatNumber(line[k][0]) + ',' + formatNumber(line[k][1])));
    // The frictionless line does not apply: the target r = 1000 is beyond the end stops.
    for (const QByteArray& row : rows.mid(1))
        QVERIFY(row.startsWith("sliding,"));
    QVERIFY(cli.out.contains("the overlay's " + QByteArray::number(rows.size() - 1) + " points written to"));
}

// The PNG's width and height from its IHDR chunk (bytes 16 to 23, big-endian).
static QSize pngSize(const QByteArray& bytes)
{
    if (bytes.size() < 24 || !bytes.startsWith("\x89PNG\r\n\x1a\n") || bytes.mid(12, 4) != "IHDR")
        return {};
    const auto word = [&](int at) {
        return int((uchar(bytes[at]) << 24) | (uchar(bytes[at + 1]) << 16) | (uchar(bytes[at + 2]) << 8) |
                   uchar(bytes[at + 3]));
    };
    return {word(16), word(20)};
}

void TestCliMap::pictureIsWritten()
{
    // hydroservo-cli hands a map with --png to hydroservo-figures, which runs the same map: the CSV
    // is the one without --png, and the PNG has the asked size.
    QTemporaryDir dir;
    const QStringList map{"map", "--preset", "map-stick-slip", "--x", "stiction=0.18:0.6", "--y", "omega=0.05:2:log",
                          "--n", "3",        "--refine",       "1",   "--cycles",          "3"};
    const hstest::CliRun plain = hstest::runCli(map + QStringList{"--csv", dir.filePath("plain.csv")});
    QCOMPARE(plain.exitCode, 0);
    const hstest::CliRun drawn =
        hstest::runCli(map + QStringList{"--csv", dir.filePath("drawn.csv"), "--png", dir.filePath("map.png"), "--size",
                                         "800x600", "--physical"});
    QCOMPARE(drawn.exitCode, 0);
    QVERIFY(drawn.out.contains("the picture written to " + dir.filePath("map.png").toUtf8()));
    QCOMPARE(hstest::readAll(dir.filePath("drawn.csv")), hstest::readAll(dir.filePath("plain.csv")));
    QCOMPARE(pngSize(hstest::readAll(dir.filePath("map.png"))), QSize(800, 600));
    // To standard output, with the notice on stderr; the default size.
    const hstest::CliRun piped = hstest::runCli(map + QStringList{"--csv", dir.filePath("p.csv"), "--png", "-"});
    QCOMPARE(piped.exitCode, 0);
    QCOMPARE(pngSize(piped.out), QSize(1200, 900));
    QVERIFY(piped.err.contains("map: "));
    const hstest::CliRun both = hstest::runCli(map + QStringList{"--csv", "-", "--png", "-"});
    QCOMPARE(both.exitCode, 2);
    QVERIFY(both.err.contains("--csv - and --png -: only one of them can go to standard output"));
    QVERIFY(piped.err.contains("the picture written to standard output") ||
            piped.err.contains("the picture written to"));
}

void TestCliMap::overlayHasTheFrictionlessLine()
{
    // map-hunting without friction over (K_R, B): the frictionless line's rows are
    // frictionlessBoundary's points, on B = M K_R (a critical valve without leakage, docs/model.md 12.5).
    QTemporaryDir dir;
    const hstest::CliRun cli =
        hstest::runCli({"map", "--preset", "map-hunting", "--set", "coulomb=0", "--set", "stiction=0", "--x",
                        "feedback_gain=0.05:1.2", "--y", "viscous=0:0.8", "--n", "3", "--duration", "20", "--csv",
                        dir.filePath("m.csv"), "--overlay", dir.filePath("line.csv")});
    QCOMPARE(cli.exitCode, 0);
    const QList<QByteArray> rows = lines(hstest::readAll(dir.filePath("line.csv")));
    QCOMPARE(rows.front(), QByteArray("line,segment,feedback_gain,viscous"));
    Scenario base = loadPreset(HS_PRESET_DIR, "map-hunting").scenario;
    base.parameters.coulomb = base.parameters.stiction = 0;
    base.duration = 20;
    MapOptions o;
    QVERIFY(parseMapAxis("feedback_gain=0.05:1.2", o.x).empty());
    QVERIFY(parseMapAxis("viscous=0:0.8", o.y).empty());
    o.n = 3;
    const int samples = 4 * finestPoints(o) - 3;
    const std::vector<std::array<double, 2>> limit = frictionlessBoundary(base, o, samples, 512);
    QCOMPARE(limit.size(), std::size_t(samples));
    QList<QByteArray> frictionless;
    for (const QByteArray& row : rows.mid(1))
        if (row.startsWith("frictionless,0,"))
            frictionless.push_back(row.mid(15));
    QCOMPARE(frictionless.size(), qsizetype(limit.size()));
    for (std::size_t k = 0; k < limit.size(); ++k) {
        QCOMPARE(frictionless[qsizetype(k)],
                 QByteArray::fromStdString(formatNumber(limit[k][0]) + ',' + formatNumber(limit[k][1])));
        QVERIFY(std::abs(limit[k][1] - base.parameters.mass * limit[k][0]) < 1e-8);
    }
}

void TestCliMap::refusals_data()
{
    QTest::addColumn<QStringList>("args");
    QTest::addColumn<QString>("message");
    const QStringList y{"--y", "omega=0.1:1"};
    QTest::newRow("no --x") << y << "map: --x KEY=LO:HI[:log] is required";
    QTest::newRow("no --y") << QStringList{"--x", "stiction=0.2:0.3"} << "map: --y KEY=LO:HI[:log] is required";
    QTest::newRow("unknown key") << (QStringList{"--x", "nonsense=0:1"} + y)
                                 << "--x nonsense=0:1: unknown key 'nonsense' (a parameter of --list-params";
    QTest::newRow("choice key") << (QStringList{"--x", "input=0:1"} + y) << "'input' is a choice, not a number";
    QTest::newRow("bad number") << (QStringList{"--x", "stiction=x:1"} + y)
                                << "--x stiction=x:1: LO: expected a number, got 'x'";
    QTest::newRow("reversed") << (QStringList{"--x", "stiction=0.5:0.2"} + y)
                              << "--x stiction=0.5:0.2: LO must be below HI, got 0.5:0.2";
    QTest::newRow("log at zero") << (QStringList{"--x", "viscous=0:1:log"} + y) << "a log axis needs LO > 0, got 0";
    QTest::newRow("bad scale") << (QStringList{"--x", "viscous=0:1:exp"} + y)
                               << "the scale must be log or lin, got 'exp'";
    QTest::newRow("out of range") << (QStringList{"--x", "stiction=0.2:3"} + y)
                                  << "--x stiction=0.2:3: stiction must be in [0, 1] (-), got 3";
    QTest::newRow("same keys") << QStringList{"--x", "omega=0.1:0.2", "--y", "omega=0.1:1"}
                               << "--x and --y both vary 'omega'";
    QTest::newRow("n too small") << (QStringList{"--x", "stiction=0.2:0.3", "--n", "1"} + y) << "--n";
    QTest::newRow("refine too deep") << (QStringList{"--x", "stiction=0.2:0.3", "--refine", "13"} + y) << "--refine";
    QTest::newRow("grid too fine") << (QStringList{"--x", "stiction=0.2:0.3", "--n", "1025", "--refine", "7"} + y)
                                   << "the finest grid would have more than 65537 points per axis";
    QTest::newRow("unknown metric") << (QStringList{"--x", "stiction=0.2:0.3", "--metric", "speed"} + y)
                                    << "--metric 'speed': unknown metric (one of stuck_fraction,";
    QTest::newRow("tolerance alone") << (QStringList{"--x", "stiction=0.2:0.3", "--tolerance", "0.1"} + y)
                                     << "--tolerance applies to --metric";
    QTest::newRow("threads") << (QStringList{"--x", "stiction=0.2:0.3", "--threads", "0"} + y)
                             << "--threads 0: expected a whole number in [1, 1024]";
    QTest::newRow("twice") << (QStringList{"--x", "stiction=0.2:0.3", "--x", "stiction=0.2:0.4"} + y)
                           << "--x given more than once";
    QTest::newRow("overlay of a sine") << (QStringList{"--x", "stiction=0.2:0.3", "--overlay", "line.csv"} + y)
                                       << "--overlay: no analytic line applies to this map (sliding: the "
                                          "steady-sliding line needs a step input with feedback_gain > 0";
    QTest::newRow("size without png") << (QStringList{"--x", "stiction=0.2:0.3", "--size", "800x600"} + y)
                                      << "--size applies to the picture: give --png FILE too";
    QTest::newRow("physical without png") << (QStringList{"--x", "stiction=0.2:0.3", "--physical"} + y)
                                          << "--physical applies to the picture: give --png FILE too";
    QTest::newRow("tiny size") << (QStringList{"--x", "stiction=0.2:0.3", "--png", "m.png", "--size", "100x100"} + y)
                               << "--size 100x100: expected WIDTHxHEIGHT in whole pixels from 320x240 to 8000x8000";
    QTest::newRow("both lengths") << (QStringList{"--x", "stiction=0.2:0.3", "--cycles", "2", "--duration", "3"} + y)
                                  << "--duration and --cycles exclude each other";
}

void TestCliMap::refusals()
{
    QFETCH(QStringList, args);
    QFETCH(QString, message);
    QTemporaryDir dir;
    const hstest::CliRun cli = hstest::runCli(QStringList{"map"} + args + QStringList{"--csv", dir.filePath("m.csv")});
    QCOMPARE(cli.exitCode, 2);
    QVERIFY2(cli.err.contains(message.toUtf8()), cli.err.constData());
    QVERIFY(!QFile::exists(dir.filePath("m.csv")));
}

QTEST_GUILESS_MAIN(TestCliMap)
#include "tst_cli_map.moc"
