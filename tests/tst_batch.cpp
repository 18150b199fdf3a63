// The batch runner (model/batch.hpp): every row equals the same run made on its own (samples and
// events bit for bit), in the input order whatever the threads; a refused or failed row keeps its
// message and never stops the batch; cancel and progress; the override tables. Qt-free model code
// only, so that the ThreadSanitizer build runs it; the CLI's side is tst_cli_batch.
#include "batch.hpp"
#include "batch_cases.hpp"
#include "model_support.hpp"
#include "units.hpp"

#include <QtTest>

#include <atomic>
#include <thread>

using namespace hs;

namespace {

using hstest::sameBits;
using hstest::sameSample;

using hstest::baseScenario;
using hstest::mixedCases;
using hstest::mixedTable;

} // namespace

class TestBatch : public QObject {
    Q_OBJECT
private slots:
    void rowsEqualSingleRunsInOrder_data();
    void rowsEqualSingleRunsInOrder();
    void refusedAndFailedRowsKeepTheirMessage();
    void cancelEndsTheBatchAndMarksTheRest();
    void progressOnTheCallingThread();
    void reduceSeesEachRunsSamples();
    void overrideTables();
    void overrideKeys();
};

void TestBatch::rowsEqualSingleRunsInOrder_data()
{
    QTest::addColumn<unsigned>("threads");
    QTest::newRow("1 thread") << 1u;
    QTest::newRow("2 threads") << 2u;
    QTest::newRow("8 threads") << 8u;
}

// Each row is runScenario() of its case, unsliced, on this thread: the same samples and events bit
// for bit, and the analysis of those samples.
void TestBatch::rowsEqualSingleRunsInOrder()
{
    QFETCH(unsigned, threads);
    const std::vector<BatchCase> cases = mixedCases();
    BatchOptions options;
    options.threads = threads;
    options.keepSamples = true;
    options.keepEvents = true;
    const BatchResult result = runBatch(cases, options);
    QVERIFY(!result.cancelled);
    QCOMPARE(result.runs.size(), cases.size());
    for (std::size_t i = 0; i < cases.size(); ++i) {
        const BatchRun& run = result.runs[i];
        QCOMPARE(run.index, i);
        QVERIFY2(run.summary.status == RunStatus::Ok, run.summary.message.c_str());
        const RunOutcome single = runScenario(cases[i].scenario);
        QVERIFY(single.ok());
        QCOMPARE(run.samples.size(), single.samples.size());
        QCOMPARE(run.summary.samples, single.samples.size());
        for (std::size_t k = 0; k < single.samples.size(); ++k)
            QVERIFY2(sameSample(run.samples[k], single.samples[k]),
                     qPrintable(QString("row %1 sample %2").arg(i).arg(k)));
        QCOMPARE(run.events.size(), single.events.size());
        for (std::size_t k = 0; k < single.events.size(); ++k) {
            QVERIFY(sameBits(run.events[k].t, single.events[k].t));
            QVERIFY(run.events[k].kind == single.events[k].kind);
            for (std::size_t j = 0; j < kStateCount; ++j)
                QVERIFY(sameBits(run.events[k].state[j], single.events[k].state[j]));
        }
        const Analysis a = analyse(single.samples, cases[i].scenario.parameters);
        for (const AnalysisMeasure& m : analysisMeasures())
            QVERIFY2(sameBits(m.read(run.summary.analysis), m.read(a)), std::string(m.path).c_str());
        QCOMPARE(run.summary.counters.acceptedSteps, single.counters.acceptedSteps);
        QVERIFY(sameBits(run.summary.time, single.time));
    }
    // Without samples the summaries are the same.
    options.keepSamples = false;
    options.keepEvents = false;
    const BatchResult light = runBatch(cases, options);
    for (std::size_t i = 0; i < cases.size(); ++i) {
        QVERIFY(light.runs[i].samples.empty());
        const std::vector<RunCell> x = runRow(light.runs[i].summary), y = runRow(result.runs[i].summary);
        for (std::size_t c = 0; c < x.size(); ++c)
            QVERIFY(sameBits(x[c].number, y[c].number) && x[c].text == y[c].text);
    }
}

void TestBatch::refusedAndFailedRowsKeepTheirMessage()
{
    std::vector<BatchCase> cases = mixedCases();
    cases[2].error = "row 3: refused on purpose";
    BatchOptions options;
    options.threads = 2;
    options.maxAttempts = 300; // the 1.5-period runs need about 1,000-3,000 attempts
    options.keepSamples = true;
    const BatchResult capped = runBatch(cases, options);
    QVERIFY(!capped.cancelled);
    QVERIFY(capped.runs[2].summary.status == RunStatus::Refused);
    QCOMPARE(capped.runs[2].summary.message, std::string("row 3: refused on purpose"));
    const std::vector<RunCell> refusedRow = runRow(capped.runs[2].summary);
    const std::vector<RunColumn>& columns = runColumns();
    for (std::size_t c = 0; c < columns.size(); ++c)
        if (columns[c].name.starts_with("velocity.") || columns[c].name == "samples")
            QVERIFY(refusedRow[c].missing && runCellText(columns[c], refusedRow[c]).empty());
    std::size_t failed = 0;
    for (const BatchRun& run : capped.runs) {
        if (run.summary.status != RunStatus::Failed)
            continue;
        ++failed;
        QVERIFY2(run.summary.message.find("more than 300 step attempts for the run") != std::string::npos,
                 run.summary.message.c_str());
        QVERIFY(run.summary.message.find("last good state at t = ") != std::string::npos);
        // The partial run is what the same run does up to where it ended.
        QVERIFY(run.summary.time < run.summary.duration);
        QVERIFY(!run.samples.empty());
        const RunOutcome single = runScenario(cases[run.index].scenario);
        for (std::size_t k = 0; k < run.samples.size(); ++k)
            QVERIFY(sameSample(run.samples[k], single.samples[k]));
        QVERIFY(!runRow(run.summary)[4].missing);
    }
    QVERIFY2(failed >= 8, qPrintable(QString::number(failed)));
    // Without the cap, the rows around the refused one run to the end.
    options.maxAttempts = 0;
    const BatchResult free = runBatch(cases, options);
    for (std::size_t i = 0; i < cases.size(); ++i)
        QVERIFY(free.runs[i].summary.status == (i == 2 ? RunStatus::Refused : RunStatus::Ok));
}

// A cancel from the progress callback: the runs going on stop, none start, the rest say so.
void TestBatch::cancelEndsTheBatchAndMarksTheRest()
{
    std::vector<BatchCase> cases;
    for (int i = 0; i < 40; ++i) {
        BatchCase c{baseScenario(), {}};
        c.scenario.cycles = 3;
        cases.push_back(c);
    }
    std::atomic<bool> cancel{false};
    BatchOptions options;
    options.threads = 2;
    options.cancel = &cancel;
    options.progress = [&](std::size_t done, std::size_t) {
        if (done >= 2)
            cancel = true;
    };
    const BatchResult result = runBatch(cases, options);
    QVERIFY(result.cancelled);
    QCOMPARE(result.runs.size(), cases.size());
    std::size_t ok = 0, cancelled = 0;
    for (std::size_t i = 0; i < cases.size(); ++i) {
        QCOMPARE(result.runs[i].index, i);
        ok += result.runs[i].summary.status == RunStatus::Ok ? 1 : 0;
        cancelled += result.runs[i].summary.status == RunStatus::Cancelled ? 1 : 0;
    }
    QCOMPARE(ok + cancelled, cases.size());
    QVERIFY(ok >= 2 && ok < cases.size());
}

void TestBatch::progressOnTheCallingThread()
{
    const std::vector<BatchCase> cases = mixedCases();
    const std::thread::id caller = std::this_thread::get_id();
    std::size_t last = 0, calls = 0;
    bool elsewhere = false, backwards = false;
    BatchOptions options;
    options.threads = 2;
    options.progress = [&](std::size_t done, std::size_t total) {
        elsewhere = elsewhere || std::this_thread::get_id() != caller || total != cases.size();
        backwards = backwards || done < last;
        last = done;
        ++calls;
    };
    runBatch(cases, options);
    QVERIFY(!elsewhere && !backwards && calls > 0);
    QCOMPARE(last, cases.size());
}

// BatchOptions::reduce: once per case that ran (never a refused one), on a worker, with the
// run's own samples (those a keepSamples batch keeps) before they are dropped.
void TestBatch::reduceSeesEachRunsSamples()
{
    std::vector<BatchCase> cases = mixedCases();
    cases.push_back({cases.front().scenario, "refused before the batch"});
    const BatchResult kept = [&] {
        BatchOptions o;
        o.keepSamples = true;
        return runBatch(cases, o);
    }();
    std::vector<int> calls(cases.size(), 0);
    std::vector<char> same(cases.size(), 0);
    BatchOptions options;
    options.threads = 2;
    options.reduce = [&](std::size_t index, const Scenario& scenario, std::span<const Sample> samples,
                         const BatchRun& run) {
        ++calls[index];
        const std::vector<Sample>& expected = kept.runs[index].samples;
        bool equal = samples.size() == expected.size() && &scenario == &cases[index].scenario &&
                     run.summary.samples == samples.size();
        for (std::size_t k = 0; equal && k < samples.size(); ++k)
            equal = sameSample(samples[k], expected[k]);
        same[index] = equal ? 1 : 0;
    };
    const BatchResult result = runBatch(cases, options);
    std::size_t refused = 0;
    for (std::size_t i = 0; i < cases.size(); ++i) {
        if (!cases[i].error.empty()) {
            ++refused;
            QCOMPARE(calls[i], 0);
            continue;
        }
        QCOMPARE(calls[i], 1);
        QVERIFY2(same[i], qPrintable(QString("case %1").arg(i)));
        QVERIFY(result.runs[i].samples.empty());
    }
    QVERIFY(refused > 0 && refused < cases.size());
}

void TestBatch::overrideTables()
{
    const OverrideRead r = parseOverrides("# a comment\n mass , coulomb\n\n2, 0.1\r\n\"3\",\"0.2\"\n");
    QVERIFY2(r.error.empty(), r.error.c_str());
    QCOMPARE(r.table.keys, (std::vector<std::string>{"mass", "coulomb"}));
    QCOMPARE(r.table.rows.size(), std::size_t(2));
    QCOMPARE(r.table.rows[1], (std::vector<std::string>{"3", "0.2"}));
    const OverrideRead quoted = parseOverrides("input\n\"st\"\"ep\"\n");
    QCOMPARE(quoted.table.rows[0][0], std::string("st\"ep"));

    const OverrideRead shortRow = parseOverrides("mass,coulomb\n2,0.1\n3\n", "rows.csv");
    QCOMPARE(shortRow.error, std::string("rows.csv:3: 1 cells, the header has 2"));
    QVERIFY(parseOverrides("mass\n\"2\n").error.find(":2: an unterminated quoted cell") != std::string::npos);
    QVERIFY(parseOverrides("# only a comment\n").error.find("no header line") != std::string::npos);
    QVERIFY(parseOverrides("mass\n\"2\"x\n").error.find("text after a quoted cell") != std::string::npos);
}

// Parameter keys (numbers and choice names), physical keys in SI and the run's numbers; a bad
// header refuses the table, a bad value its row only.
void TestBatch::overrideKeys()
{
    OverrideTable t;
    t.keys = {"physical.mass", "input", "duration", "physical.supply_pressure", "mass"};
    t.rows = {{"2.5", "step", "40", "1e7", "3"}, {"1", "sine", "x", "2e7", "1"}, {"1", "sine", "50", "1e7", "-7"}};
    const OverrideCases c = applyOverrides(baseScenario(), t);
    QVERIFY2(c.error.empty(), c.error.c_str());
    QCOMPARE(c.cases.size(), std::size_t(3));
    // Row 1: the nondimensional mass column comes after the physical one, and wins; the base is
    // the new supply pressure; the duration replaces the base's cycles.
    const Scenario& s = c.cases[0].scenario;
    QVERIFY2(c.cases[0].error.empty(), c.cases[0].error.c_str());
    QCOMPARE(s.parameters.mass, 3.0);
    QVERIFY(s.parameters.input == InputKind::Step);
    QCOMPARE(s.effectiveDuration(), 40.0);
    QVERIFY(s.physical && s.physical->supplyPressure == 1e7);
    QCOMPARE(c.cases[1].error, std::string("row 2: duration = x: expected a number, got 'x'"));
    QVERIFY2(c.cases[2].error.find("row 3: mass = -7: ") == 0, c.cases[2].error.c_str());

    OverrideTable bad;
    bad.keys = {"mass", "no_such_key"};
    QVERIFY(applyOverrides(baseScenario(), bad).error.find("column 2 'no_such_key': unknown key") == 0);
    bad.keys = {"mass", "mass"};
    QCOMPARE(applyOverrides(baseScenario(), bad).error, std::string("column 2 'mass' is given twice"));
    bad.keys = {"mass"};
    bad.rows = {{"2"}, {"0.5"}};
    bad.keys = {"supply_pressure"}; // a physical key needs its prefix
    QVERIFY(applyOverrides(baseScenario(), bad).error.find("physical.KEY") != std::string::npos);
}

QTEST_GUILESS_MAIN(TestBatch)
#include "tst_batch.moc"
