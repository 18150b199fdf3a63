// Measurements of the GUI (figures for docs/performance.md; the targets are reported, not
// asserted):
//   - redraw rate of the four plots with a full, decimated time window while the model runs
//     at full speed, and the cost of one refresh + repaint of all four plots;
//   - latency from a slider move to the first repaint that shows samples of the new parameters.
// HS_PERF_SECONDS lengthens the redraw measurement (default 4 s); HS_PERF_FULL=1 adds the long
// window and the max-speed rows, and the sanity bounds on wall time (more than 2 frames/s, a
// median latency under 2 s). Under CTest the checks are load-independent: frames with new data
// keep being painted, and every slider move reaches the screen.
#include "controls/controlbar.hpp"
#include "model_support.hpp"
#include "gui_support.hpp"
#include "timing_support.hpp"
#include "mainwindow.hpp"
#include "params/parameterpanel.hpp"
#include "plot/plotpanel.hpp"
#include "sim/simcontroller.hpp"

#include <QAction>
#include <QElapsedTimer>
#include <QFile>
#include <QSlider>
#include <QTimer>
#include <QEventLoop>
#include <QTest>

#include <algorithm>
#include <vector>

using hsui::MainWindow;

namespace {

using hstest::specIndex;

double seconds()
{
    return qEnvironmentVariableIsSet("HS_PERF_SECONDS") ? qEnvironmentVariable("HS_PERF_SECONDS").toDouble() : 4.0;
}

// A real event loop for ms milliseconds (QTest::qWait sleeps between its event batches, which
// would cap the frame rate it measures).
void runEventLoop(int ms)
{
    QEventLoop loop;
    QTimer::singleShot(ms, &loop, &QEventLoop::quit);
    loop.exec();
}

// The machine's load while measuring (other builds on the same 2 cores skew every figure).
using hstest::loadAverage;

double percentile(std::vector<double> v, double q)
{
    std::sort(v.begin(), v.end());
    return v[static_cast<std::size_t>(q * static_cast<double>(v.size() - 1))];
}

} // namespace

class TestGuiPerf : public QObject {
    Q_OBJECT
private slots:
    void redrawRate_data();
    void redrawRate();
    void sliderLatency_data();
    void sliderLatency();
};

void TestGuiPerf::redrawRate_data()
{
    QTest::addColumn<double>("window");
    QTest::addColumn<double>("speed"); // 0: as fast as possible
    QTest::newRow("window 100, 1x") << 100.0 << 1.0;
    QTest::newRow("window 5000 (32k samples per plot), 1x") << 5000.0 << 1.0;
    // The long rows only on request (HS_PERF_FULL=1): CTest, and the sanitizer build, skip them.
    if (!hstest::perfMode())
        return;
    QTest::newRow("window 50000 (320k samples per plot), 1x") << 50000.0 << 1.0;
    QTest::newRow("window 100, max speed") << 100.0 << 0.0;
    QTest::newRow("window 5000 (32k samples per plot), max speed") << 5000.0 << 0.0;
    QTest::newRow("window 50000 (320k samples per plot), max speed") << 50000.0 << 0.0;
}

void TestGuiPerf::redrawRate()
{
    QFETCH(double, window);
    QFETCH(double, speed);
    MainWindow w(hstest::testOptions());
    w.resize(1500, 900);
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    w.controlBar().setWindowLength(window);
    w.controlBar().maxSpeedAction()->setChecked(true);
    // Fill the window first, at full speed; then run at the speed measured.
    QTRY_VERIFY_WITH_TIMEOUT(w.controller().modelStatus().time > 1.2 * window, 120000);
    if (speed > 0) {
        w.controlBar().setSpeed(speed);
        w.controlBar().maxSpeedAction()->setChecked(false);
        QTRY_COMPARE(w.controller().modelStatus().targetSpeed, speed); // the model thread paces at it
    }
    // About elapsed time: half a second at that speed before measuring (the backlog of the
    // max-speed fill drained), a warm-up of the measurement, not a wait for a state.
    runEventLoop(500);

    // Frames actually painted per second while the model runs at full speed.
    const quint64 paints0 = w.plotPanel().framesPainted();
    const std::uint64_t samples0 = w.controller().samplesReceived();
    QElapsedTimer clock;
    clock.start();
    runEventLoop(static_cast<int>(seconds() * 1000));
    const double elapsed = static_cast<double>(clock.nsecsElapsed()) * 1e-9;
    const double fps = static_cast<double>(w.plotPanel().framesPainted() - paints0) / elapsed;
    const double samplesPerSecond = static_cast<double>(w.controller().samplesReceived() - samples0) / elapsed;

    // Cost of one full frame: decimate all four plots and repaint them synchronously.
    std::vector<double> frameMs;
    for (int i = 0; i < 30; ++i) {
        QElapsedTimer t;
        t.start();
        w.plotPanel().refresh(w.controller().history());
        for (int k = 0; k < hsui::PlotPanel::plotCount; ++k)
            w.plotPanel().plotViewport(k)->repaint();
        frameMs.push_back(static_cast<double>(t.nsecsElapsed()) * 1e-6);
        QCoreApplication::processEvents();
    }
    qInfo("PERF redraw %s: %.1f frames/s painted while the model produced %.0f samples/s; "
          "one refresh+repaint of 4 plots: median %.2f ms, 90%% %.2f ms (%d points in the velocity series); load %s",
          QTest::currentDataTag(), fps, samplesPerSecond, percentile(frameMs, 0.5), percentile(frameMs, 0.9),
          w.plotPanel().pointsInSeries(0), loadAverage().constData());
    if (hstest::perfMode())
        QVERIFY(fps > 2);
    // Frames with new curve data go on being painted while the model runs (counted, not timed).
    const quint64 paints1 = w.plotPanel().framesPainted();
    QTRY_VERIFY_WITH_TIMEOUT(w.plotPanel().framesPainted() >= paints1 + 10, 60000);
}

void TestGuiPerf::sliderLatency_data()
{
    QTest::addColumn<bool>("maxSpeed");
    QTest::addColumn<double>("speed");
    QTest::newRow("speed 0.02x (default)") << false << 0.02;
    QTest::newRow("speed 1x") << false << 1.0;
    QTest::newRow("max speed") << true << 1.0;
}

void TestGuiPerf::sliderLatency()
{
    QFETCH(bool, maxSpeed);
    QFETCH(double, speed);
    MainWindow w(hstest::testOptions());
    w.resize(1500, 900);
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    w.controlBar().setSpeed(speed);
    w.controlBar().maxSpeedAction()->setChecked(maxSpeed);
    QTRY_VERIFY(w.controller().modelStatus().time > 20);
    QSlider* slider = w.parameterPanel().slider(specIndex("coulomb"));

    // Move the slider, then wait for the first repaint after samples of the new set arrived. The
    // waits spin the event loop themselves (a QTRY's sleeps would add to the latency measured);
    // their 30 s limit only stops a move that never shows, which fails the test.
    std::vector<double> latencies;
    for (int trial = 0; trial < 20; ++trial) {
        // About elapsed time: the moves are spaced 50 ms apart, as a hand would move the slider.
        runEventLoop(50);
        QElapsedTimer clock;
        clock.start();
        slider->setValue(trial % 2 ? 150 : 250);
        const std::uint64_t version = w.controller().parameterVersion();
        const double changedAt = w.controller().history().back().t;
        const auto applied = [&] {
            return w.controller().modelStatus().parameterVersion == version &&
                   w.controller().history().back().t > changedAt;
        };
        while (!applied() && clock.elapsed() < 30000)
            QCoreApplication::processEvents(QEventLoop::WaitForMoreEvents, 5);
        const quint64 paints = w.plotPanel().paintCount();
        while (w.plotPanel().paintCount() == paints && clock.elapsed() < 30000)
            QCoreApplication::processEvents(QEventLoop::WaitForMoreEvents, 5);
        QVERIFY2(applied() && w.plotPanel().paintCount() != paints,
                 qPrintable(QStringLiteral("move %1 did not reach the screen in 30 s").arg(trial + 1)));
        latencies.push_back(static_cast<double>(clock.nsecsElapsed()) * 1e-6);
    }
    qInfo("PERF slider-to-curve %s: median %.1f ms, 90%% %.1f ms, max %.1f ms over %zu moves; load %s",
          QTest::currentDataTag(), percentile(latencies, 0.5), percentile(latencies, 0.9), percentile(latencies, 1.0),
          latencies.size(), loadAverage().constData());
    if (hstest::perfMode())
        QVERIFY(percentile(latencies, 0.5) < 2000);
}

QTEST_MAIN(TestGuiPerf)
#include "tst_gui_perf.moc"
