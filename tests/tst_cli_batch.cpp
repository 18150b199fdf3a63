// `hydroservo-cli batch` (app/cli_batch.cpp) against the batch runner and the plain run: a row's
// analysis is the CLI's --summary for the same settings, the table's cells are the model's rows,
// standard input and devices, refusals.
#include "batch.hpp"
#include "batch_cases.hpp"
#include "cli_support.hpp"
#include "model_support.hpp"
#include "units.hpp"

#include <QJsonDocument>
#include <QJsonObject>
#include <QTemporaryDir>
#include <QtTest>

using namespace hs;

namespace {

using hstest::sameBits;
using hstest::sameSample;

using hstest::baseScenario;
using hstest::mixedCases;
using hstest::mixedTable;

} // namespace

class TestCliBatch : public QObject {
    Q_OBJECT
private slots:
    void summaryIsTheClisSummary();
    void physicalOverrideIsTheClisSetPhysical();
    void cliBatchTable();
    void cliBatchReadsStdinAndWritesDevices();
    void cliBatchRefusesBadInput();
};

// A row's analysis cells are the "analysis" object of `hydroservo-cli --summary` for the same
// settings (a separate process, its JSON read back).
void TestCliBatch::summaryIsTheClisSummary()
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
                     qPrintable(
                         QString("row %1 %2").arg(i).arg(QString::fromUtf8(m.path.data(), qsizetype(m.path.size())))));
        }
        QCOMPARE(summary["samples"].toInteger(), qint64(result.runs[i].summary.samples));
        QCOMPARE(summary["counters"].toObject()["accepted_steps"].toInteger(),
                 qint64(result.runs[i].summary.counters.acceptedSteps));
    }
}

// A refused case and a run over its work cap keep their row and message; the rows after them run.

void TestCliBatch::physicalOverrideIsTheClisSetPhysical()
{
    // physical.mass alone gives the nondimensional mass the CLI's --set-physical gives.
    OverrideTable m;
    m.keys = {"physical.mass"};
    m.rows = {{"12.5"}};
    const Scenario massCase = applyOverrides(baseScenario(), m).cases.at(0).scenario;
    const hstest::CliRun cli =
        hstest::runCli({"--set-physical", "mass=12.5", "--cycles", "0.01", "--csv", "/dev/null", "--summary", "-"});
    QCOMPARE(cli.exitCode, 0);
    QVERIFY(sameBits(massCase.parameters.mass,
                     QJsonDocument::fromJson(cli.out).object()["parameters"].toObject()["mass"].toDouble()));
}

// The CLI's table: the override cells, then the summary columns; a refused row exits 3 after the
// whole table is written.
void TestCliBatch::cliBatchTable()
{
    QTemporaryDir dir;
    const QString rows = dir.filePath("rows.csv"), out = dir.filePath("out.csv");
    QVERIFY(hstest::writeAll(rows, "coulomb,stiction\n0.1,0.2\n0.5,0.1\n0.2,0.3\n"));
    const hstest::CliRun r =
        hstest::runCli({"batch", "--overrides", rows, "--cycles", "1.5", "--threads", "2", "--csv", out});
    QCOMPARE(r.exitCode, 3);
    QVERIFY2(r.err.contains("1 row(s) refused and 0 run(s) failed of 3") &&
                 r.err.contains("row 2: stiction must be >= coulomb"),
             r.err.constData());
    const QList<QByteArray> lines = hstest::readAll(out).split('\n');
    QCOMPARE(lines.size(), 5); // header, three rows, the final newline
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

void TestCliBatch::cliBatchReadsStdinAndWritesDevices()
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
    QCOMPARE(
        runWithInput({"batch", "--overrides", "/dev/stdin", "--cycles", "0.5", "--csv", "/dev/null"}, "mass\n1\n", out),
        0);
    QVERIFY2(out.contains("CSV written to /dev/null (1 runs"), out.constData());
    QCOMPARE(runWithInput({"batch", "--overrides", "-", "--csv", "/dev/null"}, "", out), 2);
    QVERIFY2(out.contains("standard input: no header line"), out.constData());
}

void TestCliBatch::cliBatchRefusesBadInput()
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

QTEST_GUILESS_MAIN(TestCliBatch)
#include "tst_cli_batch.moc"
