// The memory and time budgets of runs and studies (model/memory_budget.hpp, model/cost_estimate.hpp):
// sizes read and written; the cap from the option, the variable and the default (half of the
// memory available); the samples a run holds counted exactly as the simulator emits them; a
// sweep's estimate (all members, or the largest per worker when it keeps summaries only) and the
// limits its message offers; the cost estimator on a synthetic progress (a model run whose cost
// per step and steps per time unit are known) and its one-time warning; and what the studies do
// with it: a summary-only sweep drops the samples and keeps the same summary, a sweep's tick sums
// its runs' progress, the simulator's watch changes no sample, and the CSV streamed a sample at a
// time is the bytes of writeCsv.
#include "cost_estimate.hpp"
#include "csv.hpp"
#include "memory_budget.hpp"
#include "simulator.hpp"
#include "study.hpp"
#include "study_io.hpp"

#include <QTest>

#include <cmath>
#include <cstddef>
#include <cstdlib>
#include <cstring>
#include <sstream>

using namespace hs;

class TestBudget : public QObject {
    Q_OBJECT
private slots:
    void byteSizes_data();
    void byteSizes();
    void formattedBytes();
    void capFromOptionVariableAndDefault();
    void runSamplesAreCountedExactly();
    void sweepEstimateAndLimits();
    void checkNamesEstimateCapAndWaysOut();
    void costEstimatorOnASyntheticRun();
    void costWatchWarnsOnceForALongRun();
    void wallTimes();
    void summaryOnlySweepDropsSamplesKeepsSummary();
    void sweepTickSumsItsRuns();
    void watchChangesNoSample();
    void streamedCsvIsWriteCsv();
};

void TestBudget::byteSizes_data()
{
    QTest::addColumn<QString>("text");
    QTest::addColumn<qulonglong>("bytes");
    QTest::addColumn<bool>("ok");
    QTest::newRow("plain") << "1000" << 1000ull << true;
    QTest::newRow("K") << "4K" << 4096ull << true;
    QTest::newRow("MiB") << "512MiB" << 512ull * 1024 * 1024 << true;
    QTest::newRow("G") << "8G" << (8ull << 30) << true;
    QTest::newRow("g lower, blank") << " 8 gb " << (8ull << 30) << true;
    QTest::newRow("fraction") << "1.5G" << (3ull << 29) << true;
    QTest::newRow("T") << "2T" << (2ull << 40) << true;
    QTest::newRow("none") << "none" << 0ull << true;
    QTest::newRow("zero") << "0" << 0ull << true;
    QTest::newRow("bad suffix") << "8X" << 0ull << false;
    QTest::newRow("negative") << "-1G" << 0ull << false;
    QTest::newRow("empty") << "" << 0ull << false;
    QTest::newRow("word") << "lots" << 0ull << false;
}

void TestBudget::byteSizes()
{
    QFETCH(QString, text);
    QFETCH(qulonglong, bytes);
    QFETCH(bool, ok);
    const ByteSize size = parseByteSize(text.toStdString());
    QCOMPARE(size.error.empty(), ok);
    if (ok)
        QCOMPARE(static_cast<qulonglong>(size.bytes), bytes);
    else
        QVERIFY2(size.error.find("8G") != std::string::npos, size.error.c_str());
}

void TestBudget::formattedBytes()
{
    QCOMPARE(formatBytes(96), std::string("96 bytes"));
    QCOMPARE(formatBytes(8.0 * (1ull << 30)), std::string("8 GiB"));
    QCOMPARE(formatBytes(32.0 * 4965635 * 96), std::string("14.2 GiB"));
    QCOMPARE(formatBytes(1536), std::string("1.5 KiB"));
}

void TestBudget::capFromOptionVariableAndDefault()
{
    qunsetenv(kMaxMemoryVariable);
    const MemoryCap standard = memoryCap();
    QVERIFY(standard.error.empty());
    QCOMPARE(standard.bytes, defaultMemoryCap().bytes);
    if (availableMemory() > 0) {
        // Half of what was available at the first call (once per process): within the machine's memory.
        QVERIFY2(standard.origin.find("half of the") != std::string::npos, standard.origin.c_str());
        QVERIFY(standard.bytes > 0 && standard.bytes <= availableMemory() * 2);
    }

    qputenv(kMaxMemoryVariable, "3G");
    MemoryCap cap = memoryCap();
    QCOMPARE(cap.bytes, std::uint64_t(3) << 30);
    QCOMPARE(cap.origin, std::string("HYDROSERVO_MAX_MEMORY=3G"));
    // The option wins over the variable.
    cap = memoryCap("512M");
    QCOMPARE(cap.bytes, std::uint64_t(512) << 20);
    QCOMPARE(cap.origin, std::string("--max-memory 512M"));
    // A bad variable is an error, naming it (the default stays in force).
    qputenv(kMaxMemoryVariable, "huge");
    cap = memoryCap();
    QVERIFY2(cap.error.find("HYDROSERVO_MAX_MEMORY=huge") != std::string::npos, cap.error.c_str());
    QCOMPARE(cap.bytes, defaultMemoryCap().bytes);
    qunsetenv(kMaxMemoryVariable);
}

// floor(T / h) + 1: what the simulator emits, counted on real runs.
void TestBudget::runSamplesAreCountedExactly()
{
    for (const auto& [duration, step] : {std::pair{10.0, 0.1}, {31.4159, 0.157}, {7.0, 0.05}, {100.0, 3.0}}) {
        Scenario s;
        s.duration = duration;
        s.outputStep = step;
        const RunOutcome run = runScenario(s);
        QVERIFY(run.ok());
        QCOMPARE(runSampleCount(duration, step), static_cast<double>(run.samples.size()));
        QCOMPARE(runMemory(s).bytes, static_cast<double>(run.samples.size() * sizeof(Sample)));
    }
    QCOMPARE(kBytesPerSample, std::uint64_t(96));
    QCOMPARE(runSampleCount(0, 0.1), 0.0);
}

void TestBudget::sweepEstimateAndLimits()
{
    Scenario base;
    base.duration = 1e6;
    base.outputStep = 0.2;
    const ParamSpec& mass = *findParameter("mass");
    std::vector<double> values;
    for (int i = 0; i < 32; ++i)
        values.push_back(0.5 + 0.25 * i);
    const double perRun = 5'000'001.0 * 96;
    const MemoryEstimate all = sweepMemory(base, mass, values);
    QCOMPARE(all.bytes, 32 * perRun);
    QVERIFY2(all.detail == "32 runs x 5,000,001 samples x 96 bytes", all.detail.c_str());
    // Summaries only: the runs going at once (one per worker).
    const MemoryEstimate two = sweepMemory(base, mass, values, 2);
    QCOMPARE(two.bytes, 2 * perRun);

    // An omega sweep in cycles: each member its own duration and step (the counts differ only by rounding).
    Scenario cycles;
    cycles.cycles = 10;
    const std::vector<double> omegas{0.1, 0.2, 0.4};
    const MemoryEstimate omega = sweepMemory(cycles, *findParameter("omega"), omegas);
    QCOMPARE(omega.bytes, 3 * 2001.0 * 96);

    MemoryCap cap;
    cap.bytes = std::uint64_t(8) << 30;
    cap.origin = "test";
    const double capBytes = static_cast<double>(cap.bytes);
    const SweepLimits limits = sweepLimits(base, mass, values, cap, 2);
    QCOMPARE(limits.values, std::size_t(17)); // 17 x 480 MB <= 8 GiB < 18 x
    QVERIFY(limits.outputStep >= 0.2 * all.bytes / capBytes && limits.outputStep < 0.2 * all.bytes / capBytes * 1.01);
    QVERIFY(limits.duration <= 1e6 * capBytes / all.bytes && limits.duration > 1e6 * capBytes / all.bytes * 0.99);
    QCOMPARE(limits.summaryOnly.bytes, 2 * perRun);
    // The limits do fit.
    Scenario coarser = base;
    coarser.outputStep = limits.outputStep;
    QVERIFY(sweepMemory(coarser, mass, values).bytes <= capBytes);
    Scenario shorter = base;
    shorter.duration = limits.duration;
    QVERIFY(sweepMemory(shorter, mass, values).bytes <= capBytes);
    QVERIFY(sweepMemory(base, mass, std::span(values).first(limits.values)).bytes <= capBytes);
    QCOMPARE(roundUp3(0.27301), 0.274);
    QCOMPARE(roundDown3(734567.0), 734000.0);
}

void TestBudget::checkNamesEstimateCapAndWaysOut()
{
    MemoryCap cap;
    cap.bytes = std::uint64_t(8) << 30;
    cap.origin = "HYDROSERVO_MAX_MEMORY=8G";
    const MemoryEstimate need{32 * 5'000'001.0 * 96, "32 runs x 5,000,001 samples x 96 bytes"};
    const std::string e = checkMemory("sweep: the 32 runs", need, cap, "use fewer values");
    QCOMPARE(e, std::string("sweep: the 32 runs would hold about 14.3 GiB in memory (32 runs x 5,000,001 samples x 96 "
                            "bytes), more than the memory cap of 8 GiB (HYDROSERVO_MAX_MEMORY=8G); use fewer values"));
    QVERIFY(checkMemory("x", {1e9, ""}, cap, "").empty());
    cap.bytes = 0; // no cap
    QVERIFY(checkMemory("x", need, cap, "").empty());
    // A frequency response: the worst case of every running point going to max-cycles.
    FrequencyResponseOptions fr;
    fr.maxCycles = 100000;
    fr.samplesPerCycle = 100000;
    cap.bytes = std::uint64_t(64) << 30;
    QVERIFY(!checkMemory("freqresp", frequencyResponseMemory(fr, 2), cap, "").empty());
    QVERIFY(checkMemory("freqresp", frequencyResponseMemory(FrequencyResponseOptions{}, 2), cap, "").empty());
}

// A model run: s steps per time unit at c seconds a step, observed every so often. The estimate
// is not ready during the warm-up, then extrapolates exactly: (T - t) s c.
void TestBudget::costEstimatorOnASyntheticRun()
{
    const double s = 82'000, c = 1.8e-6, total = 1e7;
    // The progress after `steps` steps: steps / s time units done in steps x c seconds.
    const auto at = [&](std::uint64_t steps) {
        return estimateCost(static_cast<double>(steps) * c, static_cast<double>(steps) / s, total, steps);
    };
    QVERIFY(!at(50'000).ready);                     // 0.09 s
    QVERIFY(!at(270'000).ready);                    // 0.486 s
    QVERIFY(!estimateCost(1.0, 0, total, 0).ready); // nothing done yet
    const CostEstimate e = at(444'444);             // 0.8 s
    QVERIFY(e.ready);
    QVERIFY(std::abs(e.stepsPerTime / s - 1) < 1e-6);
    QVERIFY(std::abs(e.secondsPerStep / c - 1) < 1e-6);
    const double expected = (total - e.done) * s * c;
    QVERIFY(std::abs(e.remainingSeconds / expected - 1) < 1e-9);
    QVERIFY(std::abs(e.totalSeconds() / (total * s * c) - 1) < 1e-6); // 1.48e6 s, about 17 days
    QCOMPARE(formatWallTime(e.totalSeconds()), std::string("17 days"));
    const std::string warning = costWarning("this run", e);
    QVERIFY2(warning.starts_with("this run will take about 17 days (82,000 steps per time unit over the first 0.8 s, "
                                 "1.8 us a step"),
             warning.c_str());
    QVERIFY2(warning.ends_with("; Ctrl+C to stop"), warning.c_str());
    QVERIFY2(costProgressText(e) == "about 17 days left (82,000 steps per time unit)", costProgressText(e).c_str());
    // Half-way through, what is left is half.
    const CostEstimate half = estimateCost(100, total / 2, total, 1000);
    QVERIFY(std::abs(half.remainingSeconds - 100) < 1e-9);
    // Done: nothing left.
    QCOMPARE(estimateCost(5, total, total, 10).remainingSeconds, 0.0);
}

void TestBudget::costWatchWarnsOnceForALongRun()
{
    // 1000 steps per time unit at 1 ms a step over 1e4 time units: 1e4 s.
    CostWatch longRun(1e4);
    QVERIFY(!longRun.observe(0.2, 0.2, 200));
    const std::optional<CostEstimate> warned = longRun.observe(0.6, 0.6, 600);
    QVERIFY(warned);
    QVERIFY(std::abs(warned->totalSeconds() - 1e4) < 1e-6);
    QVERIFY(!longRun.observe(0.7, 0.7, 700)); // once
    QVERIFY(longRun.decided());
    // A run of 20 s in all says nothing.
    CostWatch shortRun(20);
    QVERIFY(!shortRun.observe(0.6, 0.6, 600));
    QVERIFY(shortRun.decided());
}

void TestBudget::wallTimes()
{
    QCOMPARE(formatWallTime(40), std::string("40 s"));
    QCOMPARE(formatWallTime(600), std::string("10 min"));
    QCOMPARE(formatWallTime(3.5 * 3600), std::string("3.5 h"));
    QCOMPARE(formatWallTime(12 * 86400), std::string("12 days"));
    QCOMPARE(formatWallTime(3 * 365.25 * 86400), std::string("3 years"));
}

void TestBudget::summaryOnlySweepDropsSamplesKeepsSummary()
{
    Scenario base;
    base.duration = 60;
    const std::vector<double> values{0.5, 1, 2};
    const SweepResult full = runSweep(base, "mass", values);
    StudyOptions options;
    options.keepSamples = false;
    const SweepResult summary = runSweep(base, "mass", values, options);
    QCOMPARE(summary.runs.size(), full.runs.size());
    for (std::size_t i = 0; i < full.runs.size(); ++i) {
        QVERIFY(!full.runs[i].samples.empty());
        QVERIFY(summary.runs[i].samples.empty());
        QCOMPARE(summary.runs[i].samples.capacity(), std::size_t(0));
    }
    QCOMPARE(sweepSummaryCsv(summary), sweepSummaryCsv(full));
}

void TestBudget::sweepTickSumsItsRuns()
{
    Scenario base;
    base.duration = 3000;
    const std::vector<double> values{0.5, 1, 2, 4};
    StudyOptions options;
    options.workers = 2;
    options.tickSeconds = 0.01;
    std::vector<StudyMeter> ticks;
    options.tick = [&](const StudyMeter& m) { ticks.push_back(m); };
    const SweepResult result = runSweep(base, "mass", values, options);
    QCOMPARE(result.runs.size(), values.size());
    for (const StudyMeter& m : ticks) {
        QCOMPARE(m.total, 4 * 3000.0);
        QVERIFY(m.done >= 0 && m.done <= m.total);
    }
    // The sums never go back.
    for (std::size_t i = 1; i < ticks.size(); ++i) {
        QVERIFY(ticks[i].done >= ticks[i - 1].done);
        QVERIFY(ticks[i].steps >= ticks[i - 1].steps);
    }
}

void TestBudget::watchChangesNoSample()
{
    Parameters p;
    std::vector<Sample> plain, watched;
    {
        Simulator sim(p);
        QVERIFY(sim.runTo(200, plain).status == AdvanceStatus::Ok);
    }
    SimulatorOptions o;
    std::uint64_t calls = 0, lastAttempts = 0;
    double lastT = 0;
    o.watch = [&](double t, std::uint64_t attempts) {
        ++calls;
        QVERIFY(t >= lastT && attempts > lastAttempts);
        lastT = t;
        lastAttempts = attempts;
    };
    Simulator sim(p, o);
    QVERIFY(sim.runTo(200, watched).status == AdvanceStatus::Ok);
    QVERIFY(calls > 0);
    const std::uint64_t attempts = sim.counters().acceptedSteps + sim.counters().rejectedSteps;
    QVERIFY(calls <= attempts / 256 + 1);
    QCOMPARE(watched.size(), plain.size());
    for (std::size_t i = 0; i < plain.size(); ++i)
        QVERIFY(std::memcmp(&plain[i], &watched[i], offsetof(Sample, motion)) == 0);
}

void TestBudget::streamedCsvIsWriteCsv()
{
    Scenario s;
    s.duration = 3000; // > 64 KiB of rows: several flushes
    const RunOutcome run = runScenario(s);
    std::ostringstream whole, streamed;
    writeCsv(whole, run.samples);
    {
        CsvWriter writer(streamed);
        for (const Sample& x : run.samples)
            writer.add(x);
        QCOMPARE(writer.rows(), run.samples.size());
    }
    QVERIFY(whole.str().size() > (1u << 17));
    QVERIFY(whole.str() == streamed.str());
    std::ostringstream empty, emptyStreamed;
    writeCsv(empty, {});
    {
        CsvWriter writer(emptyStreamed);
    }
    QCOMPARE(emptyStreamed.str(), empty.str());
}

QTEST_GUILESS_MAIN(TestBudget)
#include "tst_budget.moc"
