// hydroservo-cli's subcommands end to end, through QProcess (HS_CLI_PATH): sweep writes one CSV
// per value, each byte for byte the plain run with --set KEY=value, and a summary row per value;
// bad --param / --values exit 2 naming them; freqresp writes one row per frequency in increasing
// order, and a frictionless critical-centre valve follows v -> z at low frequency (docs/model.md (6.1));
// figures writes a PNG of the requested size, and refuses an unwritable --out with exit 2; with
// --views a slide (PNG, PDF) of that size; animate writes the asked number of frames and refuses
// bad views, sizes, ranges and a missing ffmpeg with exit 2, naming the value.
#include "cli_support.hpp"

#include <QDir>
#include <QFile>
#include <QFileInfo>
#include <QImage>
#include <QProcess>
#include <QTemporaryDir>
#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <QTest>

#include <cmath>

namespace {

using hstest::readAll;
using hstest::runCli;
using Run = hstest::CliRun;

// Rows of a CSV without its header, each split at the commas.
QList<QStringList> csvRows(const QByteArray& text)
{
    QList<QStringList> rows;
    const QList<QByteArray> lines = text.trimmed().split('\n');
    for (qsizetype i = 1; i < lines.size(); ++i)
        rows.append(QString::fromUtf8(lines[i]).split(QLatin1Char(',')));
    return rows;
}

} // namespace

class TestCliStudy : public QObject {
    Q_OBJECT
private slots:
    void init();
    void sweepEqualsPlainRuns_data();
    void sweepEqualsPlainRuns();
    void sweepOfPresetFamily();
    void sweepErrors_data();
    void sweepErrors();
    void freqrespRows();
    void freqrespErrors_data();
    void freqrespErrors();
    void figuresPng();
    void figuresUnwritable();
    void figuresUnknownPreset();
    void fitRecoversFriction();
    void fitErrors_data();
    void fitErrors();
    void figuresSlides();
    void animateFrames();
    void animateErrors_data();
    void animateErrors();

private:
    std::unique_ptr<QTemporaryDir> m_dir;
    QString path(const QString& name) const { return m_dir->filePath(name); }
};

void TestCliStudy::init()
{
    m_dir = std::make_unique<QTemporaryDir>();
    QVERIFY(m_dir->isValid());
}

void TestCliStudy::sweepEqualsPlainRuns_data()
{
    QTest::addColumn<QString>("key");
    QTest::addColumn<QStringList>("values");
    QTest::addColumn<QStringList>("runOptions");
    QTest::newRow("mass, cycles") << "mass" << QStringList{"0.5", "2", "4"} << QStringList{"--cycles", "3"};
    // omega changes the default output step and the length of N cycles: both follow the value.
    QTest::newRow("omega, cycles") << "omega" << QStringList{"0.1", "0.4"} << QStringList{"--cycles", "2"};
    QTest::newRow("coulomb, duration, step")
        << "coulomb" << QStringList{"0", "0.1"} << QStringList{"--duration", "40", "--output-step", "0.1"};
    QTest::newRow("input choice") << "input" << QStringList{"sine", "step"} << QStringList{"--duration", "30"};
}

void TestCliStudy::sweepEqualsPlainRuns()
{
    QFETCH(QString, key);
    QFETCH(QStringList, values);
    QFETCH(QStringList, runOptions);
    const QString out = path(QStringLiteral("sweep"));
    const Run sweep =
        runCli(QStringList{"sweep", "--param", key, "--values", values.join(','), "--out", out} + runOptions);
    QCOMPARE(sweep.exitCode, 0);
    QVERIFY2(sweep.err.isEmpty(), sweep.err.constData());

    // One CSV per value, the same bytes as the plain run with --set KEY=value.
    for (const QString& value : values) {
        const QString file = out + QStringLiteral("/%1=%2.csv").arg(key, value);
        QVERIFY2(QFileInfo::exists(file), qPrintable(file));
        const QString plain = path(QStringLiteral("plain-%1.csv").arg(value));
        const Run single = runCli(QStringList{"--set", key + "=" + value, "--csv", plain} + runOptions);
        QCOMPARE(single.exitCode, 0);
        const QByteArray expected = readAll(plain);
        QVERIFY(expected.size() > 100);
        QVERIFY2(readAll(file) == expected, qPrintable(key + "=" + value));
    }

    // The summary: a header beginning with the key, then one row per value, in order.
    const QByteArray summary = readAll(out + QStringLiteral("/summary.csv"));
    QVERIFY(summary.startsWith(key.toUtf8() + ",stuck_fraction,"));
    const QList<QStringList> rows = csvRows(summary);
    QCOMPARE(rows.size(), values.size());
    for (qsizetype i = 0; i < rows.size(); ++i)
        QCOMPARE(rows[i].first(), values[i]);
}

void TestCliStudy::sweepOfPresetFamily()
{
    // Without --param the family of the preset is swept: fig07 varies the mass.
    const QString out = path(QStringLiteral("family"));
    const Run r = runCli({"sweep", "--preset", "fig07", "--cycles", "2", "--out", out});
    QCOMPARE(r.exitCode, 0);
    const QList<QStringList> rows = csvRows(readAll(out + QStringLiteral("/summary.csv")));
    QVERIFY(rows.size() >= 2);
    for (const QStringList& row : rows)
        QVERIFY(QFileInfo::exists(out + QStringLiteral("/mass=%1.csv").arg(row.first())));

    // The default preset has no family: the error says what to give.
    const Run none = runCli({"sweep", "--out", out});
    QCOMPARE(none.exitCode, 2);
    QVERIFY(none.err.contains("--param"));
}

// A record of the model with known friction (the plain run's CSV is a valid measurement), fitted
// back in one command; the summary's keys of issue 12.
void TestCliStudy::fitRecoversFriction()
{
    const QString record = path(QStringLiteral("record.csv"));
    QCOMPARE(runCli({"--cycles", "5", "--set", "stiction=0.24", "--set", "viscous=0.3", "--csv", record}).exitCode, 0);
    const QString summary = path(QStringLiteral("fit.json"));
    const Run r = runCli({"fit", "--measured", record, "--fit", "coulomb,stiction,viscous", "--weight", "v=0",
                          "--summary", summary, "--csv", path(QStringLiteral("fitted.csv"))});
    QVERIFY2(r.exitCode == 0, r.err.constData());
    QVERIFY(r.out.contains("stiction"));
    const QJsonObject fit = QJsonDocument::fromJson(readAll(summary)).object().value("fit").toObject();
    const QJsonObject params = fit.value("parameters").toObject();
    for (const auto& [key, truth] : {std::pair{"coulomb", 0.18}, {"stiction", 0.24}, {"viscous", 0.3}}) {
        const QJsonObject p = params.value(QLatin1String(key)).toObject();
        QVERIFY2(std::abs(p.value("value").toDouble() - truth) < 0.005 * truth, key);
        QVERIFY(p.value("std_error").isDouble());
        QVERIFY(p.value("initial").isDouble());
        QCOMPARE(p.value("bounds").toArray().size(), 2);
    }
    QVERIFY(fit.value("cost").toDouble() < 1e-8);
    QVERIFY(fit.value("evaluations").toInt() > 0);
    QVERIFY(fit.value("converged").toBool());
    QVERIFY(!fit.value("weights").toObject().contains("v"));
    QVERIFY(readAll(path(QStringLiteral("fitted.csv"))).startsWith("t,"));
}

void TestCliStudy::fitErrors_data()
{
    QTest::addColumn<QStringList>("args");
    QTest::addColumn<QStringList>("mentions");
    QTest::newRow("unknown key") << QStringList{"--fit", "coulom"} << QStringList{"coulom", "unknown", "--list-params"};
    QTest::newRow("choice key") << QStringList{"--fit", "input"} << QStringList{"input", "not a number"};
    QTest::newRow("bounds lo >= hi") << QStringList{"--fit", "mass", "--bounds", "mass=2:1"}
                                     << QStringList{"mass=2:1", "LO must be below HI"};
    QTest::newRow("bounds outside the range")
        << QStringList{"--fit", "mass", "--bounds", "mass=0:1"} << QStringList{"mass", "[0.01, 100]"};
    QTest::newRow("no signals") << QStringList{"--fit", "mass",     "--weight", "y=0",      "--weight",
                                               "v=0",   "--weight", "p1=0",     "--weight", "p2=0"}
                                << QStringList{"no signals to match"};
    QTest::newRow("bad signal") << QStringList{"--fit", "mass", "--weight", "x=1"}
                                << QStringList{"x=1", "y, v, p1, p2"};
    QTest::newRow("no --fit") << QStringList{} << QStringList{"--fit"};
    QTest::newRow("missing file") << QStringList{"--fit", "mass", "--measured", "/nonexistent/rig.csv"}
                                  << QStringList{"/nonexistent/rig.csv", "cannot open"};
}

void TestCliStudy::fitErrors()
{
    QFETCH(QStringList, args);
    QFETCH(QStringList, mentions);
    const QString record = path(QStringLiteral("record.csv"));
    QCOMPARE(runCli({"--cycles", "1", "--csv", record}).exitCode, 0);
    QStringList all = QStringList{"fit"} + args + QStringList{"--summary", path(QStringLiteral("fit.json"))};
    if (!all.contains(QStringLiteral("--measured")))
        all << QStringLiteral("--measured") << record;
    const Run r = runCli(all);
    QCOMPARE(r.exitCode, 2);
    QCOMPARE(r.err.count('\n'), 1);
    for (const QString& word : mentions)
        QVERIFY2(r.err.contains(word.toUtf8()), r.err.constData());
    QVERIFY(!QFileInfo::exists(path(QStringLiteral("fit.json"))));
}

void TestCliStudy::sweepErrors_data()
{
    QTest::addColumn<QStringList>("args");
    QTest::addColumn<QStringList>("mentions");
    QTest::newRow("unknown key") << QStringList{"--param", "mas", "--values", "1"} << QStringList{"mas", "unknown"};
    QTest::newRow("out of range") << QStringList{"--param", "mass", "--values", "1,-3"}
                                  << QStringList{"mass", "-3", "[0.01, 100]"};
    QTest::newRow("not a number") << QStringList{"--param", "k2", "--values", "200,abc"} << QStringList{"k2", "abc"};
    QTest::newRow("empty value") << QStringList{"--param", "mass", "--values", "1,,2"} << QStringList{"empty"};
    QTest::newRow("bad choice") << QStringList{"--param", "input", "--values", "sine,ramp"}
                                << QStringList{"input", "ramp"};
    QTest::newRow("breaks stiction >= coulomb")
        << QStringList{"--param", "coulomb", "--values", "0.1,0.3"} << QStringList{"coulomb=0.3", "stiction"};
    QTest::newRow("values without param") << QStringList{"--values", "1,2"} << QStringList{"--param"};
    QTest::newRow("no out") << QStringList{"--param", "mass", "--values", "1", "--out", ""} << QStringList{"--out"};
}

void TestCliStudy::sweepErrors()
{
    QFETCH(QStringList, args);
    QFETCH(QStringList, mentions);
    QStringList all = QStringList{"sweep"} + args;
    if (!all.contains(QStringLiteral("--out")))
        all << QStringLiteral("--out") << path(QStringLiteral("bad"));
    const Run r = runCli(all);
    QCOMPARE(r.exitCode, 2);
    QCOMPARE(r.err.count('\n'), 1);
    for (const QString& word : mentions)
        QVERIFY2(r.err.contains(word.toUtf8()), r.err.constData());
    // Nothing is written when the arguments are refused.
    QVERIFY(!QFileInfo::exists(path(QStringLiteral("bad/summary.csv"))));
}

void TestCliStudy::freqrespRows()
{
    // A frictionless critical-centre valve without leakage: at a slow sine v follows z, so the
    // velocity amplitude ratio at the lowest frequency is near 1 (docs/model.md (6.1)).
    const int points = 6;
    const QString csv = path(QStringLiteral("fr.csv"));
    const Run r = runCli({"freqresp", "--omega-from", "0.01", "--omega-to", "2", "--points", QString::number(points),
                          "--set", "coulomb=0", "--set", "stiction=0", "--csv", csv});
    QCOMPARE(r.exitCode, 0);
    QVERIFY(r.out.contains("natural frequency"));
    const QByteArray text = readAll(csv);
    QVERIFY(text.startsWith("omega,cycles,steady,v_ratio,v_phase,"));
    const QList<QStringList> rows = csvRows(text);
    QCOMPARE(rows.size(), points);
    double previous = 0;
    for (const QStringList& row : rows) {
        QCOMPARE(row.size(), 17); // hs::frequencyResponseCsv: with the linear p1 and p2 (as the GUI's export)
        const double omega = row[0].toDouble();
        QVERIFY(omega > previous);
        previous = omega;
        QVERIFY(row[1].toInt() >= 5);
    }
    QCOMPARE(rows.first()[0].toDouble(), 0.01);
    QVERIFY(std::abs(rows.last()[0].toDouble() - 2.0) < 1e-12);
    const double ratio = rows.first()[3].toDouble();
    QVERIFY2(std::abs(ratio - 1.0) < 0.01, qPrintable(rows.first()[3]));
    QVERIFY(std::abs(rows.first()[4].toDouble()) < 0.05);
    // The linear model agrees there.
    QVERIFY(std::abs(rows.first()[11].toDouble() - 1.0) < 0.01);
    // The linear pressures are filled in, and are not the velocity's columns.
    for (int column = 13; column < 17; ++column)
        QVERIFY2(!rows.first()[column].isEmpty(), qPrintable(QString::number(column)));
    QVERIFY(rows.first()[13] != rows.first()[11]);

    // To standard output: the same table, the linear summary on stderr.
    const Run toStdout = runCli({"freqresp", "--omega-from", "0.01", "--omega-to", "2", "--points",
                                 QString::number(points), "--set", "coulomb=0", "--set", "stiction=0", "--csv", "-"});
    QCOMPARE(toStdout.exitCode, 0);
    QCOMPARE(toStdout.out, text);
    QVERIFY(toStdout.err.contains("natural frequency"));
}

void TestCliStudy::freqrespErrors_data()
{
    QTest::addColumn<QStringList>("args");
    QTest::addColumn<QString>("mentions");
    QTest::newRow("zero from") << QStringList{"--omega-from", "0", "--omega-to", "1"} << "--omega-from 0";
    QTest::newRow("reversed") << QStringList{"--omega-from", "2", "--omega-to", "1", "--points", "3"} << "--omega-to";
    QTest::newRow("points") << QStringList{"--omega-from", "1", "--omega-to", "2", "--points", "0"} << "--points 0";
    QTest::newRow("missing range") << QStringList{"--points", "3"} << "--omega-from";
    QTest::newRow("bad set") << QStringList{"--omega-from", "1", "--omega-to", "2", "--set", "mass=-1"} << "mass";
}

void TestCliStudy::freqrespErrors()
{
    QFETCH(QStringList, args);
    QFETCH(QString, mentions);
    const Run r = runCli(QStringList{"freqresp", "--csv", path(QStringLiteral("x.csv"))} + args);
    QCOMPARE(r.exitCode, 2);
    QVERIFY2(r.err.contains(mentions.toUtf8()), r.err.constData());
    QVERIFY(!QFileInfo::exists(path(QStringLiteral("x.csv"))));
}

void TestCliStudy::figuresPng()
{
    const QString out = path(QStringLiteral("figs"));
    const Run r = runCli({"figures", "--out", out, "--preset", "default", "--preset", "fig07", "--size", "800x500"});
    QCOMPARE(r.exitCode, 0);
    QCOMPARE(r.out.count(".png:"), 2);
    for (const char* name : {"default", "fig07"}) {
        const QString file = out + QStringLiteral("/%1.png").arg(QLatin1String(name));
        QVERIFY(QFileInfo(file).size() > 1000);
        const QImage image(file);
        QCOMPARE(image.size(), QSize(800, 500));
    }
    // No temporary files are left beside them.
    QCOMPARE(QDir(out).entryList(QDir::Files).size(), 2);
}

void TestCliStudy::figuresUnwritable()
{
    // A regular file where the directory should be, and a directory that cannot be created.
    const QString file = path(QStringLiteral("plain-file"));
    QFile f(file);
    QVERIFY(f.open(QIODevice::WriteOnly));
    f.close();
    for (const QString& out : {file, file + QStringLiteral("/sub")}) {
        const Run r = runCli({"figures", "--out", out, "--preset", "default"});
        QCOMPARE(r.exitCode, 2);
        QVERIFY2(r.err.contains("--out"), r.err.constData());
        QVERIFY(r.out.isEmpty());
    }
}

void TestCliStudy::figuresUnknownPreset()
{
    const Run r = runCli({"figures", "--out", path(QStringLiteral("f")), "--preset", "nope"});
    QCOMPARE(r.exitCode, 2);
    QVERIFY(r.err.contains("nope"));
    QVERIFY(r.err.contains("default"));
}

void TestCliStudy::figuresSlides()
{
    const QString out = path(QStringLiteral("slides"));
    Run r =
        runCli({"figures", "--out", out, "--preset", "default", "--size", "1000x600", "--views", "servo,v,friction"});
    QCOMPARE(r.exitCode, 0);
    const QImage image(out + QStringLiteral("/default.png"));
    QCOMPARE(image.size(), QSize(1000, 600));
    r = runCli({"figures", "--out", out, "--preset", "fig07", "--format", "pdf", "--views", "v,y"});
    QCOMPARE(r.exitCode, 0);
    QVERIFY(readAll(out + QStringLiteral("/fig07.pdf")).startsWith("%PDF"));
}

void TestCliStudy::animateFrames()
{
    const QString out = path(QStringLiteral("frames"));
    const Run r = runCli({"animate", "--out", out, "--from", "0", "--to", "20", "--fps", "5", "--speed", "10", "--size",
                          "320x200", "--views", "servo,v"});
    QCOMPARE(r.exitCode, 0);
    QVERIFY2(r.out.contains("wrote 10 frames"), r.out.constData());
    const QStringList files = QDir(out).entryList(QDir::Files, QDir::Name);
    QCOMPARE(files.size(), 10);
    QCOMPARE(files.back(), QStringLiteral("frame_00009.png"));
    for (const QString& f : files)
        QCOMPARE(QImage(out + QLatin1Char('/') + f).size(), QSize(320, 200));
}

void TestCliStudy::animateErrors_data()
{
    QTest::addColumn<QStringList>("args");
    QTest::addColumn<QString>("mentions");
    QTest::newRow("unknown view") << QStringList{"--views", "servo,torque"} << "unknown view 'torque'";
    QTest::newRow("size 0") << QStringList{"--size", "0x720"} << "--size 0x720";
    QTest::newRow("fps 0") << QStringList{"--fps", "0"} << "--fps 0";
    QTest::newRow("empty range") << QStringList{"--from", "30", "--to", "10"} << "the end must be after the start";
    QTest::newRow("no ffmpeg") << QStringList{"--out", "PLACEHOLDER.mp4"}
                               << "MP4/GIF need ffmpeg: apt-get install ffmpeg";
}

void TestCliStudy::animateErrors()
{
    QFETCH(QStringList, args);
    QFETCH(QString, mentions);
    QStringList all{"animate"};
    if (!args.contains(QStringLiteral("--out")))
        all << "--out" << path(QStringLiteral("never"));
    for (QString a : args)
        all << a.replace(QStringLiteral("PLACEHOLDER"), path(QStringLiteral("never")));
    // Without ffmpeg on PATH (the program finds it there at run time).
    QProcess process;
    QProcessEnvironment env = QProcessEnvironment::systemEnvironment();
    env.insert(QStringLiteral("PATH"), QStringLiteral("/nonexistent"));
    process.setProcessEnvironment(env);
    process.start(QStringLiteral(HS_CLI_PATH), all);
    QVERIFY(process.waitForFinished(120000));
    const QByteArray err = process.readAllStandardError();
    QCOMPARE(process.exitCode(), 2);
    QVERIFY2(err.contains(mentions.toUtf8()), err.constData());
    QVERIFY(!QFileInfo::exists(path(QStringLiteral("never"))));
    QVERIFY(!QFileInfo::exists(path(QStringLiteral("never.mp4"))));
}

QTEST_GUILESS_MAIN(TestCliStudy)
#include "tst_cli_study.moc"
