// hydroservo-cli's memory cap and cost estimate (issue 27 item 4), through QProcess (HS_CLI_PATH):
// a sweep of 32 values over 1e6 time units, and the same at the GUI's 780,000, are refused at once
// (exit 2, nothing written) with a message that names the estimate, the cap and the ways out; the
// cap comes from --max-memory, else HYDROSERVO_MAX_MEMORY (a bad size is a usage error);
// --summary-only writes the same summary.csv alone; a plain run holding its samples (--summary)
// is refused beyond the cap while the same run streamed to --csv FILE is not, and writes the same
// bytes; freqresp is refused at its worst case; a long stiff LuGre run warns on stderr with its
// expected time and "Ctrl+C to stop" (the test waits for that text, then stops the run); and fit
// --max-time shorter than one run stops that run and says so (exit 3).
#include "cli_support.hpp"

#include <QDir>
#include <QElapsedTimer>
#include <QProcess>
#include <QProcessEnvironment>
#include <QTemporaryDir>
#include <QTest>

namespace {

using hstest::readAll;

using Run = hstest::CliRun;

// The CLI with HYDROSERVO_MAX_MEMORY set to `cap` (empty: unset).
Run cli(const QStringList& args, const QString& cap, const QString& workDir = {})
{
    QProcessEnvironment env = QProcessEnvironment::systemEnvironment();
    env.remove(QStringLiteral("HYDROSERVO_MAX_MEMORY"));
    if (!cap.isEmpty())
        env.insert(QStringLiteral("HYDROSERVO_MAX_MEMORY"), cap);
    return hstest::runCli(args, workDir, 300000, env);
}

// 0.5, 0.75, ..., 8.25: 32 masses.
QString thirtyTwoMasses()
{
    QStringList values;
    for (int i = 0; i < 32; ++i)
        values << QString::number(0.5 + 0.25 * i);
    return values.join(QLatin1Char(','));
}

bool contains(const QByteArray& text, const char* part)
{
    return text.contains(part);
}

} // namespace

class TestCliLimits : public QObject {
    Q_OBJECT
private slots:
    void hugeSweepIsRefusedAtOnce();
    void guiSizedSweepIsRefusedToo();
    void optionOverridesTheVariable();
    void badSizeIsAUsageError();
    void summaryOnlyWritesTheSameSummary();
    void heldRunIsRefusedStreamedRunIsNot();
    void frequencyResponseWorstCaseIsRefused();
    void longStiffRunWarnsWithItsCost();
    void fitTimeLimitStopsARunInProgress();
};

// The case: 32 runs of 5,000,001 samples (1e6 / 0.2) would hold 14.3 GiB.
void TestCliLimits::hugeSweepIsRefusedAtOnce()
{
    QTemporaryDir dir;
    const QString out = dir.filePath(QStringLiteral("sweep"));
    const Run r =
        cli({QStringLiteral("sweep"), QStringLiteral("--param"), QStringLiteral("mass"), QStringLiteral("--values"),
             thirtyTwoMasses(), QStringLiteral("--duration"), QStringLiteral("1e6"), QStringLiteral("--output-step"),
             QStringLiteral("0.2"), QStringLiteral("--out"), out},
            QStringLiteral("8G"));
    QCOMPARE(r.exitCode, 2);
    for (const char* part :
         {"sweep: the 32 runs would hold about 14.3 GiB in memory (32 runs x 5,000,001 samples x 96 bytes)",
          "more than the memory cap of 8 GiB (HYDROSERVO_MAX_MEMORY=8G)", "a coarser --output-step (at least 0.358)",
          "fewer values (at most 17)", "a shorter --duration (at most 559000)", "--summary-only (summary.csv alone",
          "raise the cap with --max-memory SIZE or HYDROSERVO_MAX_MEMORY=SIZE"})
        QVERIFY2(contains(r.err, part), r.err.constData());
    QVERIFY(r.out.isEmpty());
    // Refused before anything ran: not even the output directory was made.
    QVERIFY(!QDir(out).exists());
}

// The GUI's case, from the CLI: 32 x 780,000 time units at the default step (4,965,635 samples each).
void TestCliLimits::guiSizedSweepIsRefusedToo()
{
    QTemporaryDir dir;
    const QString out = dir.filePath(QStringLiteral("sweep"));
    const Run r =
        cli({QStringLiteral("sweep"), QStringLiteral("--param"), QStringLiteral("mass"), QStringLiteral("--values"),
             thirtyTwoMasses(), QStringLiteral("--duration"), QStringLiteral("780000"), QStringLiteral("--out"), out},
            QStringLiteral("8G"));
    QCOMPARE(r.exitCode, 2);
    QVERIFY2(contains(r.err, "would hold about 14.2 GiB in memory (32 runs x 4,965,635 samples x 96 bytes)"),
             r.err.constData());
    QVERIFY(!QDir(out).exists());
}

void TestCliLimits::optionOverridesTheVariable()
{
    QTemporaryDir dir;
    const QStringList sweep{QStringLiteral("sweep"),    QStringLiteral("--param"), QStringLiteral("mass"),
                            QStringLiteral("--values"), QStringLiteral("1,2"),     QStringLiteral("--duration"),
                            QStringLiteral("100"),      QStringLiteral("--out"),   dir.filePath(QStringLiteral("a"))};
    // 2 x 638 samples x 96 bytes = 120 KiB: over a cap of 100K, within 1M.
    Run r = cli(sweep, QStringLiteral("100K"));
    QCOMPARE(r.exitCode, 2);
    QVERIFY2(contains(r.err, "more than the memory cap of 100 KiB (HYDROSERVO_MAX_MEMORY=100K)"), r.err.constData());
    r = cli(sweep + QStringList{QStringLiteral("--max-memory"), QStringLiteral("1M")}, QStringLiteral("100K"));
    QVERIFY2(r.exitCode == 0, r.err.constData());
    r = cli(sweep + QStringList{QStringLiteral("--max-memory"), QStringLiteral("50K")}, QString());
    QCOMPARE(r.exitCode, 2);
    QVERIFY2(contains(r.err, "(--max-memory 50K)"), r.err.constData());
    // 0: no cap.
    r = cli(sweep, QStringLiteral("0"));
    QVERIFY2(r.exitCode == 0, r.err.constData());
}

void TestCliLimits::badSizeIsAUsageError()
{
    QTemporaryDir dir;
    Run r = cli({QStringLiteral("--duration"), QStringLiteral("10"), QStringLiteral("--max-memory"),
                 QStringLiteral("8X"), QStringLiteral("--csv"), dir.filePath(QStringLiteral("a.csv"))},
                QString());
    QCOMPARE(r.exitCode, 2);
    QVERIFY2(contains(r.err, "--max-memory 8X: '8X': expected a size in bytes"), r.err.constData());
    r = cli({QStringLiteral("--duration"), QStringLiteral("10"), QStringLiteral("--csv"),
             dir.filePath(QStringLiteral("a.csv"))},
            QStringLiteral("lots"));
    QCOMPARE(r.exitCode, 2);
    QVERIFY2(contains(r.err, "HYDROSERVO_MAX_MEMORY=lots: 'lots'"), r.err.constData());
    QVERIFY(!QFile::exists(dir.filePath(QStringLiteral("a.csv"))));
}

void TestCliLimits::summaryOnlyWritesTheSameSummary()
{
    QTemporaryDir dir;
    const QString full = dir.filePath(QStringLiteral("full")), summary = dir.filePath(QStringLiteral("summary"));
    const QStringList sweep{QStringLiteral("sweep"),    QStringLiteral("--param"), QStringLiteral("mass"),
                            QStringLiteral("--values"), QStringLiteral("0.5,1,2"), QStringLiteral("--duration"),
                            QStringLiteral("200")};
    Run r = cli(sweep + QStringList{QStringLiteral("--out"), full}, QString());
    QVERIFY2(r.exitCode == 0, r.err.constData());
    r = cli(sweep + QStringList{QStringLiteral("--out"), summary, QStringLiteral("--summary-only")}, QString());
    QVERIFY2(r.exitCode == 0, r.err.constData());
    QCOMPARE(QDir(summary).entryList(QDir::Files), QStringList{QStringLiteral("summary.csv")});
    QCOMPARE(QDir(full).entryList(QDir::Files).size(), 4);
    QCOMPARE(readAll(QDir(summary).filePath(QStringLiteral("summary.csv"))),
             readAll(QDir(full).filePath(QStringLiteral("summary.csv"))));
}

// 20,000 time units at the default step: 127,324 samples, 11.7 MiB.
void TestCliLimits::heldRunIsRefusedStreamedRunIsNot()
{
    QTemporaryDir dir;
    const QString streamed = dir.filePath(QStringLiteral("streamed.csv")),
                  held = dir.filePath(QStringLiteral("held.csv"));
    const QStringList run{QStringLiteral("--duration"), QStringLiteral("20000")};
    Run r = cli(run + QStringList{QStringLiteral("--csv"), held, QStringLiteral("--summary"),
                                  dir.filePath(QStringLiteral("s.json"))},
                QStringLiteral("4M"));
    QCOMPARE(r.exitCode, 2);
    for (const char* part : {"the run would hold about 11.7 MiB in memory (127,324 samples x 96 bytes)",
                             "more than the memory cap of 4 MiB", "a coarser --output-step", "a shorter --duration",
                             "--csv FILE without --summary and --measured"})
        QVERIFY2(contains(r.err, part), r.err.constData());
    QVERIFY(!QFile::exists(held));
    // Streamed to its file: no samples held, nothing to refuse; the same bytes as the run held.
    r = cli(run + QStringList{QStringLiteral("--csv"), streamed}, QStringLiteral("4M"));
    QVERIFY2(r.exitCode == 0, r.err.constData());
    QVERIFY2(contains(r.out, "(127324 samples, t = 0 to 20000)"), r.out.constData());
    r = cli(run + QStringList{QStringLiteral("--csv"), held, QStringLiteral("--summary"),
                              dir.filePath(QStringLiteral("s.json"))},
            QString());
    QVERIFY2(r.exitCode == 0, r.err.constData());
    const QByteArray bytes = readAll(streamed);
    QCOMPARE(bytes.count('\n'), 127325);
    QVERIFY(bytes == readAll(held));
}

void TestCliLimits::frequencyResponseWorstCaseIsRefused()
{
    QTemporaryDir dir;
    const Run r = cli({QStringLiteral("freqresp"), QStringLiteral("--omega-from"), QStringLiteral("0.1"),
                       QStringLiteral("--omega-to"), QStringLiteral("1"), QStringLiteral("--max-cycles"),
                       QStringLiteral("100000"), QStringLiteral("--max-memory"), QStringLiteral("1G"),
                       QStringLiteral("--csv"), dir.filePath(QStringLiteral("f.csv"))},
                      QString());
    QCOMPARE(r.exitCode, 2);
    QVERIFY2(contains(r.err, "freqresp: the runs would hold about"), r.err.constData());
    QVERIFY2(contains(r.err, "use a lower --max-cycles (at most"), r.err.constData());
    QVERIFY(!QFile::exists(dir.filePath(QStringLiteral("f.csv"))));
}

// A stiff LuGre set (about 11,000 steps per time unit) allowed 1e7 time units: days. The warning
// comes after the first half second; the test waits for its text (not for a time), then stops the
// run with SIGTERM, which writes nothing.
void TestCliLimits::longStiffRunWarnsWithItsCost()
{
    QTemporaryDir dir;
    const QString csv = dir.filePath(QStringLiteral("long.csv"));
    QProcess process;
    process.start(QStringLiteral(HS_CLI_PATH),
                  {QStringLiteral("--preset"), QStringLiteral("lugre"), QStringLiteral("--set"),
                   QStringLiteral("lugre_stiffness=10000"), QStringLiteral("--set"), QStringLiteral("rtol=1e-12"),
                   QStringLiteral("--set"), QStringLiteral("atol=1e-14"), QStringLiteral("--duration"),
                   QStringLiteral("1e7"), QStringLiteral("--output-step"), QStringLiteral("2"), QStringLiteral("--csv"),
                   csv});
    QVERIFY(process.waitForStarted());
    QByteArray err;
    QElapsedTimer timer;
    timer.start();
    while (!err.contains("Ctrl+C to stop") && process.state() == QProcess::Running && timer.elapsed() < 120000) {
        process.waitForReadyRead(1000);
        err += process.readAllStandardError();
    }
    const bool warned = err.contains("Ctrl+C to stop");
    process.terminate();
    QVERIFY(process.waitForFinished(60000));
    err += process.readAllStandardError();
    QVERIFY2(warned, err.constData());
    QVERIFY2(err.contains("hydroservo-cli: warning: this run will take about "), err.constData());
    QVERIFY2(err.contains(" steps per time unit over the first "), err.constData());
    // Hours at least (5.6 h measured with the corrected Rosenbrock table, 1,527 steps per time unit;
    // days with Boost's, whose first-order steps were many more).
    QVERIFY2(err.contains(" h (") || err.contains(" days (") || err.contains(" years ("), err.constData());
    QCOMPARE(process.exitCode(), 143);
    QVERIFY2(err.contains("interrupted (SIGTERM)"), err.constData());
    QVERIFY(!QFile::exists(csv));
}

// A fit whose every run lasts far longer than --max-time: the run is stopped at the limit.
void TestCliLimits::fitTimeLimitStopsARunInProgress()
{
    QTemporaryDir dir;
    const QString measured = dir.filePath(QStringLiteral("measured.csv"));
    // 3,000 T_c: the first LuGre run at rtol 1e-12 takes seconds (about 1,500 steps per time unit
    // at 1.3 us), ten times the limit at least.
    Run r = cli({QStringLiteral("--duration"), QStringLiteral("3000"), QStringLiteral("--csv"), measured}, QString());
    QVERIFY2(r.exitCode == 0, r.err.constData());
    r = cli({QStringLiteral("fit"), QStringLiteral("--measured"), measured, QStringLiteral("--fit"),
             QStringLiteral("coulomb"), QStringLiteral("--set"), QStringLiteral("friction_model=lugre"),
             QStringLiteral("--set"), QStringLiteral("lugre_stiffness=10000"), QStringLiteral("--set"),
             QStringLiteral("rtol=1e-12"), QStringLiteral("--set"), QStringLiteral("atol=1e-14"),
             QStringLiteral("--max-time"), QStringLiteral("0.3")},
            QString());
    QCOMPARE(r.exitCode, 3);
    QVERIFY2(contains(r.err, "fit: the time limit of 0.3 s ran out during the first run"), r.err.constData());
}

QTEST_GUILESS_MAIN(TestCliLimits)
#include "tst_cli_limits.moc"
