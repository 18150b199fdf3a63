// The batch runner (model/batch.hpp) and `hydroservo-cli batch`: every row equals the same run
// made on its own (samples and events bit for bit, the summary the CLI's --summary), in the input
// order whatever the threads; a refused or failed row keeps its message and never stops the
// batch; cancel and progress; the override tables; the CLI's table.
#include "batch.hpp"
#include "cli_support.hpp"
#include "model_support.hpp"
#include "units.hpp"

#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <QTemporaryDir>
#include <QtTest>

#include <atomic>
#include <thread>

using namespace hs;

namespace {

using hstest::sameBits;
using hstest::sameSample;

// Twelve runs of different cost and regime: Coulomb, Stribeck and LuGre friction, a step input,
// one run in cycles; 1.5 input periods each, so the suite stays quick.
OverrideTable mixedTable()
{
    OverrideTable t;
    t.keys = {"coulomb", "stiction", "friction_model", "input", "cycles"};
    const char* rows[][5] = {
        {"0.1", "0.2", "coulomb", "sine", "1.5"},   {"0.2", "0.3", "coulomb", "sine", "1.5"},
        {"0", "0", "coulomb", "sine", "1"},         {"0.3", "0.5", "stribeck", "sine", "1.5"},
        {"0.1", "0.15", "lugre", "sine", "0.5"},    {"0.2", "0.2", "coulomb", "step", "1"},
        {"0.05", "0.4", "stribeck", "sine", "2"},   {"0.4", "0.6", "coulomb", "sine", "1.5"},
        {"0.15", "0.25", "coulomb", "sine", "0.75"}, {"0.25", "0.25", "stribeck", "sine", "1"},
        {"0.12", "0.3", "coulomb", "sine", "1.25"}, {"0.3", "0.3", "coulomb", "sine", "1.5"},
    };
    for (const auto& r : rows)
        t.rows.push_back({r[0], r[1], r[2], r[3], r[4]});
    return t;
}

Scenario baseScenario()
{
    Scenario s;
    s.name = "batch base";
    s.cycles = 1.5;
    return s;
}

std::vector<BatchCase> mixedCases()
{
    OverrideCases c = applyOverrides(baseScenario(), mixedTable());
    if (!c.error.empty())
        qFatal("%s", c.error.c_str());
    return std::move(c.cases);
}

} // namespace

class TestBatch : public QObject {
    Q_OBJECT
private slots:
    void rowsEqualSingleRunsInOrder_data();
    void rowsEqualSingleRunsInOrder();
    void summaryIsTheClisSummary();
    void refusedAndFailedRowsKeepTheirMessage();
    void cancelEndsTheBatchAndMarksTheRest();
    void progressOnTheCallingThread();
    void overrideTables();
    void overrideKeys();
    void cliBatchTable();
    void cliBatchReadsStdinAndWritesDevices();
    void cliBatchRefusesBadInput();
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
            QVERIFY2(sameSample(run.samples[k], single.samples[k]), qPrintable(QString("row %1 sample %2").arg(i).arg(k)));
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

// A row's analysis cells are the "analysis" object of `hydroservo-cli --summary` for the same
// settings (a separate process, its JSON read back).
void TestBatch::summaryIsTheClisSummary()
{
    const std::vector<BatchCase> cases = mixedCases();
    const BatchResult result = runBatch(cases);
    const OverrideTable table = mixedTable();
    for (std::size_t i : {0u, 3u, 5u}) {
        QStringList args{"--csv", "/dev/null", "--summary", "-", "--cycles", QString::fromStdString(table.rows[i][4])};
        for (std::size_t k = 0; k < 4; ++k)
            args << "--set" << QString::fromStdString(table.keys[k] + "=" + table.rows[i][k]);
        const hstest::CliRun cli = hstest::runCli(args);
        QCOMPARE(cli.exitCode, 0);
        const QJsonObject summary = QJsonDocument::fromJson(cli.out).object();
        const QJsonObject analysis = summary["analysis"].toObject();
        QVERIFY(!analysis.isEmpty());
        for (const AnalysisMeasure& m : analysisMeasures()) {
            QJsonValue v = analysis;
            for (const QString& part : QString::fromUtf8(m.path.data(), qsizetype(m.path.size())).split('.'))
                v = v.toObject()[part];
            const double expected = v.isBool() ? (v.toBool() ? 1.0 : 0.0) : v.toDouble();
            QVERIFY2(sameBits(m.read(result.runs[i].summary.analysis), expected),
                     qPrintable(QString("row %1 %2").arg(i).arg(QString::fromUtf8(m.path.data(), qsizetype(m.path.size())))));
        }
        QCOMPARE(summary["samples"].toInteger(), qint64(result.runs[i].summary.samples));
        QCOMPARE(summary["counters"].toObject()["accepted_steps"].toInteger(),
                 qint64(result.runs[i].summary.counters.acceptedSteps));
    }
}

// A refused case and a run over its work cap keep their row and message; the rows after them run.
void TestBatch::refusedAndFailedRowsKeepTheirMessage()
{
    std::vector<BatchCase> cases = mixedCases();
    cases[2].error = "row 3: refused on purpose";
    BatchOptions options;
    options.threads = 2;
    options.maxAttempts = 300;   // the 1.5-period runs need about 1,000-3,000 attempts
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

    // physical.mass alone gives the nondimensional mass the CLI's --set-physical gives.
    OverrideTable m;
    m.keys = {"physical.mass"};
    m.rows = {{"12.5"}};
    const Scenario massCase = applyOverrides(baseScenario(), m).cases.at(0).scenario;
    const hstest::CliRun cli = hstest::runCli({"--set-physical", "mass=12.5", "--cycles", "0.01", "--csv", "/dev/null",
                                               "--summary", "-"});
    QCOMPARE(cli.exitCode, 0);
    QVERIFY(sameBits(massCase.parameters.mass,
                     QJsonDocument::fromJson(cli.out).object()["parameters"].toObject()["mass"].toDouble()));

    OverrideTable bad;
    bad.keys = {"mass", "no_such_key"};
    QVERIFY(applyOverrides(baseScenario(), bad).error.find("column 2 'no_such_key': unknown key") == 0);
    bad.keys = {"mass", "mass"};
    QCOMPARE(applyOverrides(baseScenario(), bad).error, std::string("column 2 'mass' is given twice"));
    bad.keys = {"mass"};
    bad.rows = {{"2"}, {"0.5"}};
    bad.keys = {"supply_pressure"};   // a physical key needs its prefix
    QVERIFY(applyOverrides(baseScenario(), bad).error.find("physical.KEY") != std::string::npos);
}

// The CLI's table: the override cells, then the summary columns; a refused row exits 3 after the
// whole table is written.
void TestBatch::cliBatchTable()
{
    QTemporaryDir dir;
    const QString rows = dir.filePath("rows.csv"), out = dir.filePath("out.csv");
    QVERIFY(hstest::writeAll(rows, "coulomb,stiction\n0.1,0.2\n0.5,0.1\n0.2,0.3\n"));
    const hstest::CliRun r = hstest::runCli({"batch", "--overrides", rows, "--cycles", "1.5", "--threads", "2", "--csv", out});
    QCOMPARE(r.exitCode, 3);
    QVERIFY2(r.err.contains("1 row(s) refused and 0 run(s) failed of 3") && r.err.contains("row 2: stiction must be >= coulomb"),
             r.err.constData());
    const QList<QByteArray> lines = hstest::readAll(out).split('\n');
    QCOMPARE(lines.size(), 5);   // header, three rows, the final newline
    QVERIFY(lines[0].startsWith("coulomb,stiction,status,message,time,"));
    QVERIFY(lines[2].startsWith("0.5,0.1,refused,\"row 2: stiction must be >= coulomb"));
    QVERIFY(lines[3].startsWith("0.2,0.3,ok,,"));
    // Every cell of row 3 is the model's own row for that case (written with all digits).
    OverrideTable t;
    t.keys = {"coulomb", "stiction"};
    t.rows = {{"0.2", "0.3"}};
    const BatchResult direct = runBatch(applyOverrides(baseScenario(), t).cases);
    const std::vector<RunCell> cells = runRow(direct.runs[0].summary);
    std::string expected = "0.2,0.3";
    for (std::size_t c = 0; c < cells.size(); ++c)
        expected += "," + runCellText(runColumns()[c], cells[c]);
    QCOMPARE(lines[3].toStdString(), expected);
}

void TestBatch::cliBatchReadsStdinAndWritesDevices()
{
    // The CLI with `input` on its standard input, closed after it.
    const auto runWithInput = [](const QStringList& args, const QByteArray& input, QByteArray& out) {
        QProcess p;
        p.start(QStringLiteral(HS_CLI_PATH), args);
        if (!p.waitForStarted())
            return -1;
        p.write(input);
        p.closeWriteChannel();
        if (!p.waitForFinished(120000))
            return -1;
        out = p.readAllStandardOutput() + p.readAllStandardError();
        return p.exitCode();
    };
    QByteArray out;
    QCOMPARE(runWithInput({"batch", "--overrides", "-", "--cycles", "0.5", "--csv", "-"}, "mass\n1\n2\n", out), 0);
    const QList<QByteArray> lines = out.split('\n');
    QVERIFY2(lines.size() == 4, out.constData());
    QVERIFY(lines[1].startsWith("1,ok,") && lines[2].startsWith("2,ok,"));
    QCOMPARE(runWithInput({"batch", "--overrides", "/dev/stdin", "--cycles", "0.5", "--csv", "/dev/null"}, "mass\n1\n", out), 0);
    QVERIFY2(out.contains("CSV written to /dev/null (1 runs"), out.constData());
    QCOMPARE(runWithInput({"batch", "--overrides", "-", "--csv", "/dev/null"}, "", out), 2);
    QVERIFY2(out.contains("standard input: no header line"), out.constData());
}

void TestBatch::cliBatchRefusesBadInput()
{
    QTemporaryDir dir;
    const QString rows = dir.filePath("rows.csv");
    QVERIFY(hstest::writeAll(rows, "mass,bogus\n1,2\n"));
    hstest::CliRun r = hstest::runCli({"batch", "--overrides", rows, "--csv", dir.filePath("o.csv")});
    QCOMPARE(r.exitCode, 2);
    QVERIFY2(r.err.contains("column 2 'bogus': unknown key"), r.err.constData());
    QVERIFY(!QFile::exists(dir.filePath("o.csv")));
    r = hstest::runCli({"batch", "--overrides", dir.filePath("missing.csv")});
    QCOMPARE(r.exitCode, 2);
    QVERIFY2(r.err.contains("missing.csv: no such file"), r.err.constData());
    r = hstest::runCli({"batch", "--overrides", dir.path()});
    QVERIFY2(r.exitCode == 2 && r.err.contains("is a folder"), r.err.constData());
    r = hstest::runCli({"batch"});
    QVERIFY2(r.exitCode == 2 && r.err.contains("--overrides ROWS.csv is required"), r.err.constData());
    r = hstest::runCli({"batch", "--overrides", rows, "--threads", "0"});
    QVERIFY2(r.exitCode == 2 && r.err.contains("--threads 0: expected a whole number"), r.err.constData());
}

QTEST_GUILESS_MAIN(TestBatch)
#include "tst_batch.moc"
