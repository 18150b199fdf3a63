// The GUI's model thread through its controller (no window): samples arrive, pause stops them,
// reset starts again from the initial state, the history stays within its cap over a long fast
// run, an exported CSV equals the CLI's CSV for the same scenario and duration number for number,
// and a failing export (a folder, a missing folder, a full disk at many fill levels) leaves the
// old files as they were.
#include "plot/historydigest.hpp"
#include "io/exporter.hpp"
#include "presets.hpp"
#include "sim/pagewarmer.hpp"
#include "sim/simcontroller.hpp"
#include "simulator.hpp"
#include "small_disk.hpp"
#include "study.hpp"
#include "study/family.hpp"

#include <QDir>
#include <QFile>
#include <QFileInfo>
#include <QMap>
#include <QWidget>
#include <QProcess>
#include <QSignalSpy>
#include <QTemporaryDir>
#include <QTest>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <vector>

#include <sys/mman.h>
#include <unistd.h>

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
    void pageWarmerWarmsAheadAndNeverBehind();
    void largeHistoryKeepsEverySample();
    void exportedCsvEqualsCli();
    void failingExportLeavesOldFile();
    void exportsOnAFullDisk_data();
    void exportsOnAFullDisk();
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
    // About elapsed time: nothing may arrive while paused, so an interval is watched.
    QTest::qWait(400);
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

// The warmer makes pages resident ahead of the writer's claim, not far beyond it, and never writes
// into claimed bytes: the writer's pattern survives whole whatever the interleaving.
void TestGuiModel::pageWarmerWarmsAheadAndNeverBehind()
{
    const std::size_t page = static_cast<std::size_t>(sysconf(_SC_PAGESIZE));
    constexpr std::size_t bytes = std::size_t(48) << 20, ahead = std::size_t(8) << 20, batch = 3'000'017;
    void* region = mmap(nullptr, bytes, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
    QVERIFY(region != MAP_FAILED);
    auto* base = static_cast<unsigned char*>(region);
    const auto resident = [&](std::size_t from, std::size_t to) { // pages of [from, to) resident
        std::vector<unsigned char> in((to - from + page - 1) / page);
        if (mincore(base + from, to - from, in.data()) != 0)
            return std::size_t(0);
        return static_cast<std::size_t>(std::count_if(in.begin(), in.end(), [](unsigned char c) { return c & 1; }));
    };
    {
        hsui::PageWarmer warmer(region, bytes, ahead);
        warmer.waitIdle();
        // Before any write: the first `ahead` bytes are resident, the far end is not.
        QCOMPARE(resident(0, ahead), ahead / page);
        QCOMPARE(resident(bytes - ahead, bytes), std::size_t(0));
        std::size_t written = 0;
        for (int k = 0; written < bytes; ++k) {
            const std::size_t end = std::min(bytes, written + batch);
            warmer.claim(end);
            std::memset(base + written, 0xA5, end - written);
            written = end;
            if (k == 3) {
                warmer.waitIdle();
                QVERIFY(warmer.covered() >= std::min(bytes, written + ahead) - page);
                const std::size_t aheadFrom = (written + page - 1) / page * page;
                QCOMPARE(resident(aheadFrom, aheadFrom + ahead - page), (ahead - page) / page);
                // Bounded: nothing warmed beyond the claim plus `ahead` (4 MiB of margin: a system
                // with transparent huge pages always on makes a whole 2 MiB page resident at once).
                const std::size_t far = aheadFrom + ahead + (std::size_t(4) << 20);
                QCOMPARE(resident(far, bytes), std::size_t(0));
            }
        }
    }
    QVERIFY(std::all_of(base, base + bytes, [](unsigned char c) { return c == 0xA5; }));
    munmap(region, bytes);
}

// A live-sized history fed frame by frame (warmed, and wrapping twice) keeps every sample in order.
void TestGuiModel::largeHistoryKeepsEverySample()
{
    hsui::History h; // the default capacity: the warmer is on
    std::vector<hs::Sample> batch(32'768);
    std::size_t n = 0;
    const std::size_t total = 2 * h.capacity() + 123'457;
    while (n < total) {
        batch.resize(std::min<std::size_t>(32'768, total - n));
        for (hs::Sample& s : batch) {
            s.t = static_cast<double>(n);
            s.y = -static_cast<double>(n);
            ++n;
        }
        h.append(batch);
    }
    QCOMPARE(h.size(), h.capacity());
    QCOMPARE(h.dropped(), total - h.capacity());
    for (std::size_t i = 0; i < h.size(); ++i) {
        const double expected = static_cast<double>(total - h.capacity() + i);
        if (h.at(i).t != expected || h.at(i).y != -expected)
            QFAIL(qPrintable(QStringLiteral("sample %1 holds t = %2, y = %3").arg(i).arg(h.at(i).t).arg(h.at(i).y)));
    }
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
    cli.start(QStringLiteral(HS_CLI_PATH),
              {QStringLiteral("--scenario"), json, QStringLiteral("--duration"),
               QString::fromStdString(hs::formatNumber(scenario.duration)), QStringLiteral("--csv"), cliCsv});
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
            QFAIL(qPrintable(QStringLiteral("line %1 differs:\nGUI %2\nCLI %3")
                                 .arg(i + 1)
                                 .arg(QString::fromUtf8(gui[i]), QString::fromUtf8(ref[i]))));
    }
}

void TestGuiModel::failingExportLeavesOldFile()
{
    QTemporaryDir dir;
    std::vector<hs::Sample> samples(3);
    samples[1].t = 0.5;
    samples[2].t = 1.0;
    hs::Scenario scenario = defaultPreset();

    // A target that is a folder: refused with the reason, and the folder is untouched.
    const QString folder = dir.filePath(QStringLiteral("folder.csv"));
    QVERIFY(QDir().mkpath(folder));
    hsui::ExportResult result = hsui::exportCsv(folder, samples, scenario);
    QVERIFY(!result.ok);
    QVERIFY2(result.message.contains(QStringLiteral("is a folder")), qPrintable(result.message));
    QVERIFY(QFileInfo(folder).isDir());

    // A folder that does not exist: a message, and nothing written.
    const QString missing = dir.filePath(QStringLiteral("no/such/folder/run.csv"));
    result = hsui::exportCsv(missing, samples, scenario);
    QVERIFY(!result.ok);
    QVERIFY(!QFile::exists(missing));

    // And a good export overwrites atomically.
    const QString good = dir.filePath(QStringLiteral("run.csv"));
    QVERIFY(writeAll(good, "old content\n"));
    result = hsui::exportCsv(good, samples, scenario);
    QVERIFY2(result.ok, qPrintable(result.message));
    QVERIFY(readAll(good).startsWith("t,z,y,v,p1,p2,friction,stuck"));
}

// Every GUI export on a small disk filled to many levels: each either writes whole files or
// fails with "no space left on device", keeping the old files byte for byte and leaving nothing
// else behind (the CSV and its scenario are one set: both or neither).
void TestGuiModel::exportsOnAFullDisk_data()
{
    QTest::addColumn<QString>("kind");
    QTest::addColumn<int>("free");
    for (const char* kind : {"csv", "png", "svg", "family", "figure"})
        for (const int free : {0, 4096, 20000, 60000, 150000, 400000, 900000})
            QTest::addRow("%s, %d bytes free", kind, free) << QString::fromLatin1(kind) << free;
}

void TestGuiModel::exportsOnAFullDisk()
{
    QFETCH(QString, kind);
    QFETCH(int, free);
    hstest::SmallDisk disk;
    HS_MOUNT_SMALL_DISK(disk, 2 << 20);
    hs::Scenario scenario = defaultPreset();
    std::vector<hs::Sample> samples;
    {
        hs::Simulator sim(scenario.parameters);
        QVERIFY(sim.runTo(150.0, samples).status == hs::AdvanceStatus::Ok);
    }
    // The files that exist before, with their old bytes.
    hstest::OldFiles old(disk);
    const auto put = [&](const QString& name) { QVERIFY(old.put(name)); };
    QWidget widget;
    widget.resize(400, 300);
    hsui::Family family;
    hsui::ExportResult result;
    if (kind == QLatin1String("family") || kind == QLatin1String("figure")) {
        family.title = QStringLiteral("two masses");
        family.base = scenario;
        const std::vector<double> values{0.5, 1.0};
        hs::Scenario base = scenario;
        base.duration = 60;
        family.sweep = hs::runSweep(base, "mass", values);
        QVERIFY(family.sweep.error.empty());
        family.base = base;
    }
    if (kind == QLatin1String("csv")) {
        put(QStringLiteral("run.csv"));
        put(QStringLiteral("run.json"));
        disk.leaveFree(free);
        result = hsui::exportCsv(disk.file(QStringLiteral("run.csv")), samples, scenario);
    } else if (kind == QLatin1String("png")) {
        put(QStringLiteral("plots.png"));
        disk.leaveFree(free);
        result = hsui::exportPng(disk.file(QStringLiteral("plots.png")), widget);
    } else if (kind == QLatin1String("svg")) {
        put(QStringLiteral("plots.svg"));
        disk.leaveFree(free);
        result = hsui::exportSvg(disk.file(QStringLiteral("plots.svg")), widget);
    } else if (kind == QLatin1String("family")) {
        for (std::size_t k = 0; k < family.sweep.runs.size(); ++k) {
            const QString name = hsui::familyFileName(family.sweep, k);
            put(name);
            put(QFileInfo(name).completeBaseName() + QStringLiteral(".json"));
        }
        put(QStringLiteral("summary.csv"));
        disk.leaveFree(free);
        result = hsui::exportFamilyCsv(disk.path(), family);
    } else {
        put(QStringLiteral("family.png"));
        disk.leaveFree(free);
        result = hsui::exportFamilyFigure(disk.file(QStringLiteral("family.png")), family);
    }
    if (result.ok) {
        QCOMPARE(old.changed(), old.names().size()); // all replaced
        // New files of the export may stand beside them (a family's summary), no temporary.
        for (const QString& name : old.found())
            QVERIFY2(!QFileInfo(name).fileName().startsWith(QLatin1Char('.')), qPrintable(name));
    } else {
        QCOMPARE(old.found(), old.names()); // nothing left beside the files
        QVERIFY2(result.message.contains(QStringLiteral("no space left on device")), qPrintable(result.message));
        QCOMPARE(old.changed(), 0); // none replaced
    }
    if (free >= 900000)
        QVERIFY2(result.ok, qPrintable(result.message));
    if (free == 0)
        QVERIFY(!result.ok);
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
    // About elapsed time: that nothing arrives after the refusal. The model thread refuses inside
    // its tick and publishes nothing, so there is no state to wait for. A correct program passes
    // however loaded the machine; a regression (a refused run that computes anyway) would publish
    // at the end of that tick and show within a few frames.
    const double t = c.modelStatus().time;
    QTest::qWait(100);
    QCOMPARE(c.samplesReceived(), kept);
    QCOMPARE(c.modelStatus().time, t);
}

QTEST_MAIN(TestGuiModel)
#include "tst_gui_model.moc"
