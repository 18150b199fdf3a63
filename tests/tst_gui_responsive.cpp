// The GUI thread never blocks on an export or a stiff run:
//   - an export dialog lists a folder without opening any file in it (a FIFO named like a data
//     file, files whose name does not tell their type, /proc): the listing runs in a child
//     process, which the test kills after a timeout, so a regression fails instead of hanging;
//   - the export folder is remembered only after a successful write, never on /proc, and a
//     remembered folder that is missing or virtual gives way to the home folder;
//   - a CSV export of 1,000,000 samples runs while the event loop goes on ticking, writes the
//     complete file, and a cancel leaves no file, no temporary and the old target as it was;
//   - the stiff case M = 0.01, K1 = 1000, K2 = 10, w = 100 keeps every GUI-thread stall short.
// The bounds are on what a loaded machine does not inflate (timing_support.hpp): the GUI thread's
// own CPU time between two ticks, and the time it spent blocked (off the CPU, not waiting for
// one). The wall-time gaps are printed (qInfo) for docs/performance.md, and bounded only in the
// perf mode (HS_PERF_FULL=1).
#include "appsettings.hpp"
#include "controls/controlbar.hpp"
#include "csv.hpp"
#include "io/csvexport.hpp"
#include "io/exportdialog.hpp"
#include "mainwindow.hpp"
#include "plot/plotpanel.hpp"
#include "sim/history.hpp"
#include "sim/simcontroller.hpp"
#include "timing_support.hpp"

#include <QAbstractItemView>
#include <QAction>
#include <QApplication>
#include <QDir>
#include <QElapsedTimer>
#include <QEventLoop>
#include <QFile>
#include <QFileDialog>
#include <QFileSystemModel>
#include <QProcess>
#include <QSettings>
#include <QSignalSpy>
#include <QStandardPaths>
#include <QTemporaryDir>
#include <QTest>
#include <QTimer>

#include <sys/inotify.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <vector>

namespace {

using hstest::threadCpuNs;

// A GUI-thread stall: the longest gap between the ticks of a 10 ms timer. CTest bounds the GUI
// thread's work between two ticks (its CPU time) and the time it was blocked meanwhile (in a read,
// on a lock: the gap less its CPU time and less its wait for a CPU); neither grows with the other
// processes of a loaded machine, which only make the thread wait for a core. The wall-time gap,
// which does, is bounded in the perf mode (HS_PERF_FULL=1).
constexpr int stallBoundMs = 250;
constexpr int blockedBoundMs = 1000;
constexpr int wallStallBoundMs = 1000;

// Gaps between the ticks of a 10 ms timer on the GUI thread, from construction to stop(): in wall
// time (what the user sees), in the GUI thread's CPU time (the work done between two ticks), and
// blocked (wall less CPU less the wait for a CPU; the timer's own 10 ms included).
class TickGaps : public QObject {
public:
    TickGaps()
    {
        m_clock.start();
        m_lastCpu = threadCpuNs();
        m_lastWait = hstest::threadRunQueueWaitNs();
        m_timer.setTimerType(Qt::PreciseTimer);
        m_timer.setInterval(10);
        connect(&m_timer, &QTimer::timeout, this, [this] { record(); });
        m_timer.start();
    }
    void stop()
    {
        m_timer.stop();
        record();
    }
    double max() const { return maxOf(m_gaps); }
    double maxCpu() const { return maxOf(m_cpuGaps); }
    // Negative when the kernel does not report the wait for a CPU.
    double maxBlocked() const { return m_lastWait < 0 ? -1.0 : maxOf(m_blockedGaps); }
    double percentile(double q) const
    {
        std::vector<double> v = m_gaps;
        std::sort(v.begin(), v.end());
        return v.empty() ? 0.0 : v[static_cast<std::size_t>(q * static_cast<double>(v.size() - 1))];
    }

private:
    static double maxOf(const std::vector<double>& v)
    {
        return v.empty() ? 0.0 : *std::max_element(v.begin(), v.end());
    }
    void record()
    {
        const qint64 now = m_clock.nsecsElapsed();
        const qint64 cpu = threadCpuNs();
        const qint64 wait = hstest::threadRunQueueWaitNs();
        const double gap = static_cast<double>(now - m_last) / 1e6;
        const double cpuGap = static_cast<double>(cpu - m_lastCpu) / 1e6;
        m_gaps.push_back(gap);
        m_cpuGaps.push_back(cpuGap);
        if (wait >= 0 && m_lastWait >= 0)
            m_blockedGaps.push_back(gap - cpuGap - static_cast<double>(wait - m_lastWait) / 1e6);
        m_last = now;
        m_lastCpu = cpu;
        m_lastWait = wait;
    }

    QElapsedTimer m_clock;
    qint64 m_last = 0;
    qint64 m_lastCpu = 0;
    qint64 m_lastWait = 0;
    QTimer m_timer;
    std::vector<double> m_gaps;
    std::vector<double> m_cpuGaps;
    std::vector<double> m_blockedGaps;
};

// Counts the paint events of the widgets it filters.
class PaintCounter : public QObject {
public:
    explicit PaintCounter(int& paints) : m_paints(paints) {}
    bool eventFilter(QObject* watched, QEvent* event) override
    {
        if (event->type() == QEvent::Paint)
            ++m_paints;
        return QObject::eventFilter(watched, event);
    }

private:
    int& m_paints;
};

void runEventLoop(int ms)
{
    QEventLoop loop;
    QTimer::singleShot(ms, &loop, &QEventLoop::quit);
    loop.exec();
}

// The child process: list `folder` in a non-native save dialog with the program's icon provider
// (or Qt's own with "qt"), and print the longest tick gap and the files of the folder that were
// opened meanwhile (inotify IN_OPEN on anything but the folder itself).
int listFolderChild(const QString& folder, bool qtProvider)
{
    const int watch = inotify_init1(IN_NONBLOCK);
    const bool watching = watch >= 0 && inotify_add_watch(watch, QFile::encodeName(folder).constData(), IN_OPEN) >= 0;
    TickGaps gaps;
    QFileDialog dialog(nullptr, QStringLiteral("listing"), folder, QStringLiteral("CSV files (*.csv)"));
    dialog.setOption(QFileDialog::DontUseNativeDialog);
    if (!qtProvider)
        hsui::makeListingSafe(dialog);
    dialog.setAcceptMode(QFileDialog::AcceptSave);
    dialog.setNameFilter(QString()); // list every entry, not only *.csv
    dialog.open();
    auto* model = dialog.findChild<QFileSystemModel*>();
    bool loaded = false;
    if (model)
        QObject::connect(model, &QFileSystemModel::directoryLoaded, [&loaded](const QString&) { loaded = true; });
    static_cast<void>(QTest::qWaitFor([&loaded] { return loaded; }, 10000)); // reported below
    // Icons and types are asked for as the view paints: wait for a paint of the listing after the
    // folder is loaded. Then, about elapsed time: a second in which the view and Qt's file info
    // thread may go on asking (whatever they open shows in the report; nothing to wait for when
    // nothing is opened).
    int paints = 0;
    PaintCounter counter(paints);
    for (QAbstractItemView* view : dialog.findChildren<QAbstractItemView*>())
        if (view->isVisible()) {
            view->viewport()->installEventFilter(&counter);
            view->viewport()->update();
        }
    static_cast<void>(QTest::qWaitFor([&paints] { return paints > 0; }, 10000)); // reported below
    runEventLoop(1000);
    gaps.stop();
    dialog.reject();

    QStringList opened;
    if (watching) {
        alignas(inotify_event) char buffer[16384];
        for (ssize_t n; (n = read(watch, buffer, sizeof buffer)) > 0;)
            for (char* p = buffer; p < buffer + n;) {
                const auto* event = reinterpret_cast<const inotify_event*>(p);
                if (!(event->mask & IN_ISDIR) && event->len > 0)
                    opened << QString::fromLocal8Bit(event->name);
                p += sizeof(inotify_event) + event->len;
            }
    }
    opened.removeDuplicates();
    std::printf("loaded=%d watching=%d painted=%d gap=%.1f cpu=%.1f blocked=%.1f opened=%s\n", loaded ? 1 : 0,
                watching ? 1 : 0, paints > 0 ? 1 : 0, gaps.max(), gaps.maxCpu(), gaps.maxBlocked(),
                qPrintable(opened.join(QLatin1Char(','))));
    return 0;
}

struct ChildReport {
    bool finished = false;
    bool loaded = false;
    bool watching = false;
    bool painted = false;
    double gapMs = 0;
    double cpuMs = 0;
    double blockedMs = 0; // negative: not known here
    QStringList opened;
};

// The child's GUI thread stalls, against the load-independent bounds (and the wall-time bound
// in the perf mode).
void checkStalls(const ChildReport& report)
{
    QVERIFY2(report.cpuMs < stallBoundMs,
             qPrintable(QStringLiteral("the GUI thread worked %1 ms between two ticks").arg(report.cpuMs)));
    QVERIFY2(report.blockedMs < blockedBoundMs,
             qPrintable(QStringLiteral("the GUI thread was blocked %1 ms").arg(report.blockedMs)));
    if (hstest::perfMode())
        QVERIFY2(report.gapMs < wallStallBoundMs,
                 qPrintable(QStringLiteral("GUI thread stalled %1 ms").arg(report.gapMs)));
}

ChildReport listFolderInChild(const QString& folder, bool qtProvider)
{
    QProcess child;
    QStringList args{QStringLiteral("--list-folder"), folder};
    if (qtProvider)
        args << QStringLiteral("qt");
    child.start(QCoreApplication::applicationFilePath(), args);
    ChildReport report;
    if (!child.waitForFinished(30000)) {
        child.kill();
        child.waitForFinished(5000);
        return report;
    }
    report.finished = true;
    const QString line = QString::fromLocal8Bit(child.readAllStandardOutput()).trimmed().section(QLatin1Char('\n'), -1);
    for (const QString& field : line.split(QLatin1Char(' '))) {
        const QString key = field.section(QLatin1Char('='), 0, 0);
        const QString value = field.section(QLatin1Char('='), 1);
        if (key == QLatin1String("loaded"))
            report.loaded = value == QLatin1String("1");
        else if (key == QLatin1String("watching"))
            report.watching = value == QLatin1String("1");
        else if (key == QLatin1String("painted"))
            report.painted = value == QLatin1String("1");
        else if (key == QLatin1String("gap"))
            report.gapMs = value.toDouble();
        else if (key == QLatin1String("cpu"))
            report.cpuMs = value.toDouble();
        else if (key == QLatin1String("blocked"))
            report.blockedMs = value.toDouble();
        else if (key == QLatin1String("opened") && !value.isEmpty())
            report.opened = value.split(QLatin1Char(','));
    }
    return report;
}

// A folder of traps: FIFOs named like data files, and regular files whose names do not tell
// their type (so Qt's provider sniffs their contents).
void fillTrapFolder(const QTemporaryDir& dir)
{
    for (const char* name : {"data.csv", "kmsg"})
        QVERIFY(::mkfifo(QFile::encodeName(dir.filePath(QString::fromLatin1(name))).constData(), 0600) == 0);
    for (const char* name : {"notes", "run.dat", "hydroservo.csv"}) {
        QFile file(dir.filePath(QString::fromLatin1(name)));
        QVERIFY(file.open(QIODevice::WriteOnly));
        file.write("t,z\n0,1\n");
    }
}

std::vector<hs::Sample> syntheticSamples(std::size_t count)
{
    std::vector<hs::Sample> samples(count);
    for (std::size_t i = 0; i < count; ++i) {
        hs::Sample& s = samples[i];
        s.t = static_cast<double>(i) * 0.01;
        s.spool = std::sin(s.t);
        s.y = std::cos(s.t) / 3.0;
        s.v = s.spool * s.y;
        s.p1 = 0.5 + 0.25 * s.spool;
        s.p2 = 0.5 - 0.25 * s.spool;
    }
    return samples;
}

QByteArray readFile(const QString& path)
{
    QFile file(path);
    return file.open(QIODevice::ReadOnly) ? file.readAll() : QByteArray();
}

void useTestSettings()
{
    QStandardPaths::setTestModeEnabled(true);
    QCoreApplication::setOrganizationName(QStringLiteral("HydroServoTest"));
    QCoreApplication::setApplicationName(QStringLiteral("tst_gui_responsive"));
    QSettings().clear();
}

hsui::MainWindowOptions windowOptions(bool running)
{
    hsui::MainWindowOptions o;
    o.useSettings = false;
    o.startRunning = running;
    return o;
}

} // namespace

class TestGuiResponsive : public QObject {
    Q_OBJECT
private slots:
    void initTestCase() { useTestSettings(); }
    void cleanupTestCase() { QSettings().clear(); }
    void dialogListsWithoutOpeningFiles();
    void dialogListsProcWithoutBlocking();
    void exportFolderRule();
    void failedExportKeepsRememberedFolder();
    void csvExportKeepsEventLoopRunning();
    void cancelledExportLeavesNothing();
    void imageExportsAreQuick();
    void stiffRunKeepsGuiResponsive_data();
    void stiffRunKeepsGuiResponsive();
};

void TestGuiResponsive::dialogListsWithoutOpeningFiles()
{
    QTemporaryDir dir;
    fillTrapFolder(dir);
    const ChildReport report = listFolderInChild(dir.path(), false);
    QVERIFY2(report.finished, "the dialog blocked the GUI thread for 30 s (child killed)");
    QVERIFY2(report.loaded, "the dialog never finished listing the folder");
    QVERIFY2(report.painted, "the listing was never painted");
    QVERIFY2(report.opened.isEmpty(),
             qPrintable(QStringLiteral("listing opened %1").arg(report.opened.join(QStringLiteral(", ")))));
    qInfo("safe provider: longest tick gap %.1f ms (CPU %.1f ms, blocked %.1f ms), files opened: none; load %s",
          report.gapMs, report.cpuMs, report.blockedMs, hstest::loadAverage().constData());
    checkStalls(report);

    // The same listing with Qt's own provider opens files: the check above can see a regression.
    if (!report.watching)
        QSKIP("inotify unavailable: cannot show that Qt's provider would be caught");
    const ChildReport qt = listFolderInChild(dir.path(), true);
    if (qt.finished && qt.opened.isEmpty())
        QSKIP("this Qt lists a folder without reading files; the check has nothing to catch");
    qInfo("Qt's provider: finished %d, files opened: %s", qt.finished ? 1 : 0,
          qPrintable(qt.opened.join(QStringLiteral(", "))));
}

void TestGuiResponsive::dialogListsProcWithoutBlocking()
{
    // /proc holds /proc/kmsg, whose read blocks until the kernel logs something.
    if (!QFileInfo(QStringLiteral("/proc/kmsg")).exists())
        QSKIP("no /proc/kmsg here");
    const ChildReport report = listFolderInChild(QStringLiteral("/proc"), false);
    QVERIFY2(report.finished, "listing /proc blocked the GUI thread for 30 s (child killed)");
    QVERIFY(report.loaded);
    QVERIFY(report.painted);
    qInfo("/proc: longest tick gap %.1f ms (CPU %.1f ms, blocked %.1f ms); load %s", report.gapMs, report.cpuMs,
          report.blockedMs, hstest::loadAverage().constData());
    checkStalls(report);
}

void TestGuiResponsive::exportFolderRule()
{
    QTemporaryDir dir;
    const QString home = QDir::homePath();
    hsui::AppSettings::setExportFolder(dir.path());
    QCOMPARE(hsui::exportStartFolder(), dir.path());
    // Stored by an older version or by hand: a virtual, a missing folder, a file.
    hsui::AppSettings::setExportFolder(QStringLiteral("/proc"));
    QCOMPARE(hsui::exportStartFolder(), home);
    hsui::AppSettings::setExportFolder(dir.filePath(QStringLiteral("gone")));
    QCOMPARE(hsui::exportStartFolder(), home);
    QFile file(dir.filePath(QStringLiteral("file.csv")));
    QVERIFY(file.open(QIODevice::WriteOnly));
    file.close();
    hsui::AppSettings::setExportFolder(file.fileName());
    QCOMPARE(hsui::exportStartFolder(), home);
    // Remembering: the folder of a written file, or a written folder; never one in /proc or /sys.
    hsui::rememberExportFolder(file.fileName());
    QCOMPARE(hsui::AppSettings::exportFolder(), dir.path());
    hsui::rememberExportFolder(QStringLiteral("/proc/x.csv"));
    hsui::rememberExportFolder(QStringLiteral("/sys"));
    QCOMPARE(hsui::AppSettings::exportFolder(), dir.path());
    QVERIFY(QDir(dir.path()).mkdir(QStringLiteral("family")));
    hsui::rememberExportFolder(dir.filePath(QStringLiteral("family")));
    QCOMPARE(hsui::AppSettings::exportFolder(), dir.filePath(QStringLiteral("family")));
}

void TestGuiResponsive::failedExportKeepsRememberedFolder()
{
    QTemporaryDir first;
    QTemporaryDir second;
    hsui::AppSettings::setExportFolder(first.path());
    hsui::MainWindow window(windowOptions(false));
    QSignalSpy done(&window, &hsui::MainWindow::csvExportFinished);
    QTRY_VERIFY(!window.controller().history().empty());

    window.exportCsvTo(QStringLiteral("/proc/x.csv"));
    QVERIFY(done.wait(10000));
    QVERIFY(!done.takeFirst().at(0).value<hsui::ExportResult>().ok);
    QCOMPARE(hsui::AppSettings::exportFolder(), first.path());
    QCOMPARE(hsui::exportStartFolder(), first.path());

    window.exportCsvTo(second.filePath(QStringLiteral("run.csv")));
    QVERIFY(done.wait(10000));
    const auto result = done.takeFirst().at(0).value<hsui::ExportResult>();
    QVERIFY2(result.ok, qPrintable(result.message));
    QCOMPARE(hsui::AppSettings::exportFolder(), second.path());
    QVERIFY(QFile::exists(second.filePath(QStringLiteral("run.json"))));
}

void TestGuiResponsive::csvExportKeepsEventLoopRunning()
{
    constexpr std::size_t count = 1'000'000;
    const std::vector<hs::Sample> samples = syntheticSamples(count);
    hsui::History history(count);
    history.append(samples);
    // The copy of a full history, as SimController::copyHistory makes it: measured here on the
    // GUI thread only to show why the export makes it on its own thread.
    const auto copyOf = [&history] {
        std::vector<hs::Sample> copy;
        copy.reserve(history.size());
        for (const auto piece : history.segments(0, history.size()))
            copy.insert(copy.end(), piece.begin(), piece.end());
        return std::optional(std::move(copy));
    };
    QElapsedTimer copyClock;
    copyClock.start();
    QCOMPARE(copyOf()->size(), count);
    qInfo("copy of a full history (%zu samples): %.1f ms", count, static_cast<double>(copyClock.nsecsElapsed()) / 1e6);

    QTemporaryDir dir;
    const QString path = dir.filePath(QStringLiteral("big.csv"));
    hsui::CsvExport job(path, copyOf, hs::Scenario{});
    QSignalSpy finished(&job, &hsui::CsvExport::finished);
    QSignalSpy progress(&job, &hsui::CsvExport::progress);
    TickGaps gaps;
    QElapsedTimer clock;
    clock.start();
    job.start();
    QVERIFY(finished.wait(300000));
    gaps.stop();
    const auto result = finished.at(0).at(0).value<hsui::ExportResult>();
    QVERIFY2(result.ok, qPrintable(result.message));
    qInfo("export of %zu samples: %.2f s, longest tick gap %.1f ms (CPU %.1f ms, blocked %.1f ms), p99 %.1f ms, %lld "
          "progress "
          "signals; load %s",
          count, static_cast<double>(clock.elapsed()) / 1e3, gaps.max(), gaps.maxCpu(), gaps.maxBlocked(),
          gaps.percentile(0.99), static_cast<long long>(progress.size()), hstest::loadAverage().constData());
    QVERIFY2(gaps.maxCpu() < stallBoundMs,
             qPrintable(QStringLiteral("the GUI thread worked %1 ms between two ticks").arg(gaps.maxCpu())));
    QVERIFY2(gaps.maxBlocked() < blockedBoundMs,
             qPrintable(QStringLiteral("the GUI thread was blocked %1 ms during the export").arg(gaps.maxBlocked())));
    if (hstest::perfMode())
        QVERIFY2(gaps.max() < wallStallBoundMs,
                 qPrintable(QStringLiteral("GUI thread stalled %1 ms during the export").arg(gaps.max())));
    QVERIFY(progress.size() > 10);
    QCOMPARE(progress.last().at(0).toInt(), 1000);

    // Complete and correct: the header, every row, the first and the last exactly.
    const QByteArray text = readFile(path);
    QCOMPARE(text.count('\n'), static_cast<qsizetype>(count + 1));
    const QList<QByteArray> lines = text.left(4096).split('\n');
    QCOMPARE(lines.at(0).toStdString(), hs::csvHeader());
    QCOMPARE(lines.at(1).toStdString(), hs::csvRow(samples.front()));
    QVERIFY(text.endsWith(QByteArray::fromStdString("\n" + hs::csvRow(samples.back()) + "\n")));
    QVERIFY(QFile::exists(dir.filePath(QStringLiteral("big.json"))));
}

void TestGuiResponsive::cancelledExportLeavesNothing()
{
    QTemporaryDir dir;
    const QString path = dir.filePath(QStringLiteral("old.csv"));
    {
        QFile old(path);
        QVERIFY(old.open(QIODevice::WriteOnly));
        old.write("the previous export\n");
    }
    hsui::CsvExport job(
        path, [] { return std::optional(syntheticSamples(400'000)); }, hs::Scenario{});
    QSignalSpy finished(&job, &hsui::CsvExport::finished);
    connect(&job, &hsui::CsvExport::progress, &job, &hsui::CsvExport::cancel);
    job.start();
    QVERIFY(finished.wait(60000));
    const auto result = finished.at(0).at(0).value<hsui::ExportResult>();
    QVERIFY(!result.ok);
    QVERIFY2(result.cancelled, qPrintable(result.message));
    QCOMPARE(readFile(path), QByteArray("the previous export\n"));
    // No temporary, no scenario: the folder holds the old file only.
    QCOMPARE(QDir(dir.path()).entryList(QDir::AllEntries | QDir::Hidden | QDir::NoDotAndDotDot),
             QStringList{QStringLiteral("old.csv")});
}

// PNG and SVG stay on the GUI thread: a rendering of the plot panel, measured here.
void TestGuiResponsive::imageExportsAreQuick()
{
    hsui::MainWindow window(windowOptions(true));
    window.resize(1400, 900);
    window.show();
    QVERIFY(QTest::qWaitForWindowExposed(&window));
    window.controlBar().maxSpeedAction()->setChecked(true);
    QTRY_VERIFY_WITH_TIMEOUT(window.controller().history().size() > 200'000, 30000);
    QTemporaryDir dir;
    for (const bool svg : {false, true}) {
        const QString path = dir.filePath(svg ? QStringLiteral("plots.svg") : QStringLiteral("plots.png"));
        const qint64 cpu = threadCpuNs();
        QElapsedTimer clock;
        clock.start();
        const hsui::ExportResult result =
            svg ? hsui::exportSvg(path, window.plotPanel()) : hsui::exportPng(path, window.plotPanel());
        const double cpuMs = static_cast<double>(threadCpuNs() - cpu) / 1e6;
        qInfo("%s export of the plots: %.1f ms (GUI CPU %.1f ms), %lld bytes; load %s", svg ? "SVG" : "PNG",
              static_cast<double>(clock.nsecsElapsed()) / 1e6, cpuMs, static_cast<long long>(QFileInfo(path).size()),
              hstest::loadAverage().constData());
        QVERIFY2(result.ok, qPrintable(result.message));
        QVERIFY2(cpuMs < stallBoundMs,
                 qPrintable(
                     QStringLiteral("the %1 export took %2 ms of the GUI thread").arg(svg ? "SVG" : "PNG").arg(cpuMs)));
    }
}

void TestGuiResponsive::stiffRunKeepsGuiResponsive_data()
{
    QTest::addColumn<bool>("maxSpeed");
    QTest::addColumn<bool>("reset"); // after Reset the output step follows w = 100 (1/200 period)
    QTest::newRow("default speed, slider values") << false << false;
    QTest::newRow("default speed, after reset") << false << true;
    QTest::newRow("max speed, after reset") << true << true;
}

void TestGuiResponsive::stiffRunKeepsGuiResponsive()
{
    QFETCH(bool, maxSpeed);
    QFETCH(bool, reset);
    const int seconds =
        qEnvironmentVariableIsSet("HS_STALL_SECONDS") ? qEnvironmentVariableIntValue("HS_STALL_SECONDS") : 6;
    hsui::MainWindow window(windowOptions(true));
    window.resize(1400, 900);
    window.show();
    QVERIFY(QTest::qWaitForWindowExposed(&window));
    hsui::SimController& controller = window.controller();
    hs::Parameters p = controller.parameters();
    p.mass = 0.01;
    p.k1 = 1000;
    p.k2 = 10;
    p.omega = 100;
    controller.setParameters(p);
    if (reset)
        controller.reset();
    window.controlBar().maxSpeedAction()->setChecked(maxSpeed);
    // The model thread on the stiff parameters before the measurement starts.
    QTRY_VERIFY(controller.modelStatus().parameterVersion == controller.parameterVersion() &&
                controller.modelStatus().running);

    TickGaps gaps;
    const std::uint64_t before = controller.samplesReceived();
    // About elapsed time: the stalls are measured over `seconds` of the stiff run.
    runEventLoop(seconds * 1000);
    gaps.stop();
    const std::uint64_t received = controller.samplesReceived() - before;
    qInfo("stiff case %s: longest GUI stall %.1f ms (CPU %.1f ms, blocked %.1f ms), p99 %.1f ms, median %.1f ms; %llu "
          "samples in %d s, "
          "t = %g; load %s",
          QTest::currentDataTag(), gaps.max(), gaps.maxCpu(), gaps.maxBlocked(), gaps.percentile(0.99),
          gaps.percentile(0.5), static_cast<unsigned long long>(received), seconds, controller.modelStatus().time,
          hstest::loadAverage().constData());
    QVERIFY2(received > 0, "the stiff run produced no samples");
    QVERIFY2(gaps.maxCpu() < stallBoundMs,
             qPrintable(QStringLiteral("the GUI thread worked %1 ms between two ticks").arg(gaps.maxCpu())));
    QVERIFY2(gaps.maxBlocked() < blockedBoundMs,
             qPrintable(QStringLiteral("the GUI thread was blocked %1 ms").arg(gaps.maxBlocked())));
    if (hstest::perfMode())
        QVERIFY2(gaps.max() < wallStallBoundMs, qPrintable(QStringLiteral("GUI thread stalled %1 ms").arg(gaps.max())));
}

int main(int argc, char** argv)
{
    QApplication app(argc, argv);
    if (argc >= 3 && QByteArray(argv[1]) == "--list-folder")
        return listFolderChild(QString::fromLocal8Bit(argv[2]), argc >= 4 && QByteArray(argv[3]) == "qt");
    TestGuiResponsive test;
    QTEST_SET_MAIN_SOURCE_PATH
    return QTest::qExec(&test, argc, argv);
}

#include "tst_gui_responsive.moc"
