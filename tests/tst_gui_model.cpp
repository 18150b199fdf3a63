// The GUI's model thread through its controller (no window): samples arrive, pause stops them,
// reset starts again from the initial state, the history stays within its cap over a long fast
// run, an exported CSV equals the CLI's CSV for the same scenario and duration number for number,
// and a failing export leaves the old file as it was.
#include "decimate.hpp"
#include "exporter.hpp"
#include "presets.hpp"
#include "simcontroller.hpp"

#include <QDir>
#include <QFile>
#include <QProcess>
#include <QSignalSpy>
#include <QTemporaryDir>
#include <QTest>

#include <cmath>

using hsui::SimController;

namespace {

hs::Scenario defaultPreset()
{
    const hs::ScenarioResult r = hs::loadPreset(HS_PRESET_DIR, "default");
    return r.scenario;
}

QByteArray readAll(const QString& path)
{
    QFile f(path);
    return f.open(QIODevice::ReadOnly) ? f.readAll() : QByteArray();
}

bool writeAll(const QString& path, const QByteArray& data)
{
    QFile f(path);
    return f.open(QIODevice::WriteOnly) && f.write(data) == data.size();
}

// Pause and wait until the model thread has stopped and everything it produced is drained.
void pauseAndSettle(SimController& c)
{
    c.setRunning(false);
    QTRY_VERIFY(!c.modelStatus().running);
    QTRY_VERIFY(!c.history().empty() && c.history().back().t == c.modelStatus().time);
}

} // namespace

class TestGuiModel : public QObject {
    Q_OBJECT
private slots:
    void receivesSamples();
    void pauseStopsSamples();
    void resetRestartsFromInitialState();
    void parameterSnapshotAppliedInModelThread();
    void historyStaysWithinCap();
    void exportedCsvEqualsCli();
    void failingExportLeavesOldFile();
    void decimationKeepsExtremesAndShading();
    void failurePausesAndKeepsData();
};

void TestGuiModel::receivesSamples()
{
    SimController c;
    QSignalSpy frames(&c, &SimController::frameReady);
    c.loadScenario(defaultPreset());
    c.setSpeed(0.5);
    c.setRunning(true);
    QTRY_VERIFY(c.samplesReceived() > 100);
    QVERIFY(frames.count() > 0);
    // Samples in time order, one output step apart.
    const auto& h = c.history();
    QCOMPARE(h.at(0).t, 0.0);
    for (std::size_t i = 1; i < h.size(); ++i)
        QVERIFY(h.at(i).t > h.at(i - 1).t);
}

void TestGuiModel::pauseStopsSamples()
{
    SimController c;
    c.loadScenario(defaultPreset());
    c.setMaxSpeed(true);
    c.setRunning(true);
    QTRY_VERIFY(c.samplesReceived() > 1000);
    pauseAndSettle(c);
    const std::uint64_t before = c.samplesReceived();
    const double t = c.modelStatus().time;
    QTest::qWait(400); // nothing may arrive while paused: waiting is the test
    QCOMPARE(c.samplesReceived(), before);
    QCOMPARE(c.modelStatus().time, t);
    // Running again continues from the same time.
    c.setRunning(true);
    QTRY_VERIFY(c.samplesReceived() > before);
    QVERIFY(c.history().back().t > t);
}

void TestGuiModel::resetRestartsFromInitialState()
{
    SimController c;
    hs::Scenario s = defaultPreset();
    c.loadScenario(s);
    c.setMaxSpeed(true);
    c.setRunning(true);
    QTRY_VERIFY(c.modelStatus().time > 50);
    pauseAndSettle(c);
    QSignalSpy cleared(&c, &SimController::historyCleared);
    c.reset();
    QCOMPARE(cleared.count(), 1);
    QTRY_VERIFY(!c.history().empty());
    const hs::Sample& first = c.history().at(0);
    QCOMPARE(first.t, 0.0);
    QCOMPARE(first.p1, s.parameters.p1_initial);
    QCOMPARE(first.p2, s.parameters.p2_initial);
    QCOMPARE(first.y, s.parameters.y_initial);
    QCOMPARE(first.v, 0.0);
    QVERIFY(first.stuck());
    QTRY_VERIFY(c.modelStatus().time < 50);
}

void TestGuiModel::parameterSnapshotAppliedInModelThread()
{
    SimController c;
    c.loadScenario(defaultPreset());
    c.setRunning(true);
    QTRY_VERIFY(c.samplesReceived() > 10);
    hs::Parameters p = c.parameters();
    p.mass = 2.0;
    c.setParameters(p);
    QTRY_COMPARE(c.modelStatus().parameterVersion, c.parameterVersion());
    QVERIFY(c.modelStatus().parameters == p);
    // The run went on: no restart.
    QVERIFY(c.history().at(0).t == 0.0 && c.modelStatus().time > 0);
    QVERIFY(!c.historyReproducible());
}

void TestGuiModel::historyStaysWithinCap()
{
    constexpr std::size_t cap = 20'000;
    SimController c(cap);
    c.loadScenario(defaultPreset());
    c.setMaxSpeed(true);
    c.setRunning(true);
    QTRY_VERIFY_WITH_TIMEOUT(c.samplesReceived() > 10 * cap, 60000);
    pauseAndSettle(c);
    QCOMPARE(c.history().size(), cap);
    QCOMPARE(c.history().capacity(), cap);
    QVERIFY(c.history().dropped() >= 9 * cap);
    // The newest samples survive, in order and without gaps.
    const double step = c.modelStatus().outputStep;
    for (std::size_t i = 1; i < c.history().size(); ++i)
        QVERIFY(std::abs(c.history().at(i).t - c.history().at(i - 1).t - step) < 1e-9 * c.history().at(i).t + 1e-12);
    QCOMPARE(c.history().back().t, c.modelStatus().time);
    QVERIFY(!c.historyReproducible());
}

void TestGuiModel::exportedCsvEqualsCli()
{
    SimController c;
    c.loadScenario(defaultPreset());
    c.setMaxSpeed(true);
    c.setRunning(true);
    QTRY_VERIFY(c.modelStatus().time > 1000);
    pauseAndSettle(c);
    QVERIFY(c.historyReproducible());

    QTemporaryDir dir;
    const QString guiCsv = dir.filePath(QStringLiteral("gui.csv"));
    const hs::Scenario scenario = c.recordedScenario();
    const hsui::ExportResult result = hsui::exportCsv(guiCsv, c.historySamples(), scenario);
    QVERIFY2(result.ok, qPrintable(result.message));
    const QString json = hsui::scenarioPathFor(guiCsv);
    QVERIFY(QFile::exists(json));

    const QString cliCsv = dir.filePath(QStringLiteral("cli.csv"));
    QProcess cli;
    cli.start(QStringLiteral(HS_CLI_PATH), {QStringLiteral("--scenario"), json, QStringLiteral("--duration"),
                                            QString::fromStdString(hs::formatNumber(scenario.duration)),
                                            QStringLiteral("--csv"), cliCsv});
    QVERIFY(cli.waitForFinished(120000));
    QVERIFY2(cli.exitCode() == 0, cli.readAllStandardError().constData());

    // The scenario file carries the duration too: without --duration the CLI writes the same file.
    const QString cliCsv2 = dir.filePath(QStringLiteral("cli2.csv"));
    QProcess cli2;
    cli2.start(QStringLiteral(HS_CLI_PATH), {QStringLiteral("--scenario"), json, QStringLiteral("--csv"), cliCsv2});
    QVERIFY(cli2.waitForFinished(120000));
    QVERIFY2(cli2.exitCode() == 0, cli2.readAllStandardError().constData());
    QCOMPARE(readAll(cliCsv2), readAll(cliCsv));

    const QList<QByteArray> gui = readAll(guiCsv).split('\n');
    const QList<QByteArray> ref = readAll(cliCsv).split('\n');
    QVERIFY(gui.size() > 1000);
    QCOMPARE(gui.size(), ref.size());
    // Number for number: the same text in every cell (shortest round-trip formatting).
    for (qsizetype i = 0; i < gui.size(); ++i) {
        if (gui[i] != ref[i])
            QFAIL(qPrintable(QStringLiteral("line %1 differs:\nGUI %2\nCLI %3").arg(i + 1).arg(QString::fromUtf8(gui[i]), QString::fromUtf8(ref[i]))));
    }
}

void TestGuiModel::failingExportLeavesOldFile()
{
    QTemporaryDir dir;
    std::vector<hs::Sample> samples(3);
    samples[1].t = 0.5;
    samples[2].t = 1.0;
    hs::Scenario scenario = defaultPreset();

    // A name of the longest length the file system allows: the file exists, but QSaveFile's
    // temporary file beside it (name + suffix) cannot be created, even for root.
    const QString longName = QString(251, QLatin1Char('x')) + QStringLiteral(".csv");
    const QString path = dir.filePath(longName);
    const QByteArray old = "old content\n";
    QVERIFY(writeAll(path, old));
    hsui::ExportResult result = hsui::exportCsv(path, samples, scenario);
    QVERIFY(!result.ok);
    QVERIFY(result.message.contains(QStringLiteral("unchanged")));
    QCOMPARE(readAll(path), old);

    // A folder that does not exist: a message, and nothing written.
    const QString missing = dir.filePath(QStringLiteral("no/such/folder/run.csv"));
    result = hsui::exportCsv(missing, samples, scenario);
    QVERIFY(!result.ok);
    QVERIFY(!QFile::exists(missing));

    // And a good export overwrites atomically.
    const QString good = dir.filePath(QStringLiteral("run.csv"));
    QVERIFY(writeAll(good, old));
    result = hsui::exportCsv(good, samples, scenario);
    QVERIFY2(result.ok, qPrintable(result.message));
    QVERIFY(readAll(good).startsWith("t,z,y,v,p1,p2,friction,stuck"));
}

void TestGuiModel::decimationKeepsExtremesAndShading()
{
    // 100,000 samples of a sine over 100 columns, stuck in [60, 70) and in every tenth sample.
    hsui::History h(48'000); // wraps: the window comes in two pieces
    std::vector<hs::Sample> samples(100'000);
    for (std::size_t i = 0; i < samples.size(); ++i) {
        hs::Sample& s = samples[i];
        s.t = 0.001 * static_cast<double>(i);
        s.v = std::sin(s.t);
        s.motion = (s.t >= 60 && s.t < 70) ? hs::Motion::Stuck : hs::Motion::SlipForward;
        s.cavitating1 = i % 10 == 0;
    }
    for (std::size_t i = 0; i < samples.size(); i += 7'000)
        h.append(std::span(samples).subspan(i, std::min<std::size_t>(7'000, samples.size() - i)));
    QCOMPARE(h.size(), std::size_t(48'000));
    QCOMPARE(h.at(0).t, samples[52'000].t);
    QVERIFY(h.segments(0, h.size())[1].size() > 0);

    hsui::DigestRequest request;
    request.t0 = h.at(0).t;
    request.t1 = h.back().t;
    request.columns = 100;
    request.values = {[](const hs::Sample& s) { return s.v; }};
    request.yFactors = {2.0};
    request.flags = {[](const hs::Sample& s) { return s.stuck(); }, [](const hs::Sample& s) { return s.cavitating1; }};
    hsui::Digest d;
    hsui::digest(h, 0, h.size(), request, d);

    // At most two points per column, in time order, with the true extremes (scaled).
    QVERIFY(d.points[0].size() <= 200);
    for (qsizetype i = 1; i < d.points[0].size(); ++i)
        QVERIFY(d.points[0][i].x() > d.points[0][i - 1].x());
    double vMin = 1e9, vMax = -1e9;
    for (std::size_t i = 0; i < h.size(); ++i) {
        vMin = std::min(vMin, h.at(i).v);
        vMax = std::max(vMax, h.at(i).v);
    }
    QCOMPARE(d.ranges[0].min, 2 * vMin);
    QCOMPARE(d.ranges[0].max, 2 * vMax);

    // One wide stuck run: drawn as it is. Cavitation in every tenth sample: as a 10 % density.
    QCOMPARE(d.shadings[0].intervals.size(), std::size_t(1));
    QCOMPARE(d.shadings[0].intervals[0].from, 60.0);
    QVERIFY(std::abs(d.shadings[0].intervals[0].to - 69.999) < 1e-9);
    QCOMPARE(d.shadings[1].intervals.size(), std::size_t(100));
    for (float w : d.shadings[1].weights)
        QVERIFY(std::abs(w - 0.1f) < 0.01f);
}

void TestGuiModel::failurePausesAndKeepsData()
{
    // A step budget too small for one output step of a stick-slip cycle: the run fails.
    hs::SimulatorOptions options;
    options.maxAttemptsPerAdvance = 40;
    SimController c(hsui::History::defaultCapacity, options);
    QSignalSpy failed(&c, &SimController::failed);
    QSignalSpy running(&c, &SimController::runningChanged);
    c.loadScenario(defaultPreset());
    c.setMaxSpeed(true);
    c.setRunning(true);
    QTRY_VERIFY_WITH_TIMEOUT(failed.count() == 1, 20000);
    QVERIFY(!failed.at(0).at(0).toString().isEmpty());
    // Paused, with the samples before the failure kept and no more arriving.
    QVERIFY(!c.isRunning());
    QCOMPARE(running.last().at(0).toBool(), false);
    QTRY_VERIFY(!c.modelStatus().running);
    const std::uint64_t kept = c.samplesReceived();
    QVERIFY(kept > 0);
    QCOMPARE(c.history().at(0).t, 0.0);
    // Run again without a change: refused with a message, nothing computed.
    c.setRunning(true);
    QTRY_COMPARE(failed.count(), 2);
    QVERIFY(!c.isRunning());
    QTest::qWait(100);
    QCOMPARE(c.samplesReceived(), kept);
}

QTEST_GUILESS_MAIN(TestGuiModel)
#include "tst_gui_model.moc"
