// hydroservo-cli with a physical description and measured data: --list-params lists the physical
// keys with their SI units, --set-physical edits the scenario's base or load in SI (saved in its
// physical section), and --measured compares the run with a measurement (RMS and R^2 per signal,
// printed and in the --summary JSON); a bad measurement is refused with its line and reason.
#include "cli_support.hpp"

#include <QJsonDocument>
#include <QJsonObject>
#include <QRegularExpression>
#include <QTemporaryDir>
#include <QTest>

#include <cmath>

using hstest::readAll;
using hstest::runCli;
using hstest::writeAll;

class TestCliPhysical : public QObject {
    Q_OBJECT
private slots:
    void listParamsShowsPhysicalKeys();
    void setPhysical();
    void setPhysicalRefusals_data();
    void setPhysicalRefusals();
    void setPhysicalOrderFree();
    void measuredSameRunIsExact();
    void measuredInPhysicalUnits();
    void measuredRefused();

private:
    QTemporaryDir m_dir;
};

void TestCliPhysical::listParamsShowsPhysicalKeys()
{
    const auto r = runCli({"--list-params"});
    QCOMPARE(r.exitCode, 0);
    const QString out = QString::fromUtf8(r.out);
    QVERIFY(out.contains("Physical keys, in SI"));
    for (const char* line : {"supply_pressure", "port_width", "bulk_modulus", "total_volume"})
        QVERIFY2(out.contains(line), line);
    // Units and the parameter each sets.
    QVERIFY(out.contains(QRegularExpression(R"(supply_pressure\s+P_s\s+Pa\s+7e\+06)")));
    QVERIFY(out.contains(QRegularExpression(R"(mass\s+M\s+kg\s)")));
    QVERIFY(out.contains("(sets k1)"));
}

// 140 bar and 20 kg: the saved scenario has the base, the mass is 20 kg at that base, K1 follows
// beta = 6.67e8 Pa... kept as beta = K1 P_s of the default (95.3 * 70 bar), so K1 = 47.65.
void TestCliPhysical::setPhysical()
{
    const QString saved = m_dir.filePath("saved.json");
    const auto r = runCli({"--set-physical", "supply_pressure=140e5", "--set-physical", "mass=20", "--duration", "1",
                           "--csv", m_dir.filePath("a.csv"), "--save-scenario", saved});
    QCOMPARE(r.exitCode, 0);
    const QJsonObject doc = QJsonDocument::fromJson(readAll(saved)).object();
    QCOMPARE(doc["physical"].toObject()["supply_pressure"].toDouble(), 140e5);
    const QJsonObject p = doc["parameters"].toObject();
    QVERIFY(std::abs(p["k1"].toDouble() - 95.3 / 2) < 1e-12);
    // M_bar = M Z_max / (P_s A_p T_c^2), T_c = sqrt(2) A_p / (C_d pi D sqrt(2/rho) sqrt(P_s))
    const double bv = 0.61 * M_PI * 5e-3 * std::sqrt(2.0 / 870.0);
    const double tc = std::sqrt(2.0) * 10e-4 / (bv * std::sqrt(140e5));
    const double mass = 20 * 0.5e-3 / (140e5 * 10e-4 * tc * tc);
    QVERIFY2(std::abs(p["mass"].toDouble() / mass - 1) < 1e-12, qPrintable(QString::number(p["mass"].toDouble())));
    // The saved scenario runs as it is.
    QCOMPARE(runCli({"--scenario", saved, "--csv", m_dir.filePath("b.csv")}).exitCode, 0);
}

void TestCliPhysical::setPhysicalRefusals_data()
{
    QTest::addColumn<QString>("assignment");
    QTest::addColumn<QString>("expected");
    QTest::newRow("unknown") << "weight=3"
                             << "unknown physical key (known: discharge_coefficient";
    QTest::newRow("no number") << "mass=heavy"
                               << "expected a number in kg";
    QTest::newRow("no equals") << "mass"
                               << "expected KEY=VALUE";
    QTest::newRow("out of range") << "supply_pressure=1"
                                  << "supply_pressure must be in [100000, 1e+08] (Pa), got 1";
    QTest::newRow("mass too big") << "mass=1e9"
                                  << "with this base it must be in";
    // The whole set is checked once, after every key, in the units given (N here).
    QTest::newRow("stiction below coulomb") << "stiction=1000 coulomb=1500"
                                            << "--set-physical stiction=1000 coulomb=1500: stiction = 1000 N is below "
                                               "coulomb = 1500 N once every key is set";
}

// The order of the keys does not matter: coulomb above the default stiction first, then stiction.
void TestCliPhysical::setPhysicalOrderFree()
{
    const QString saved = m_dir.filePath("order.json");
    const auto r = runCli({"--set-physical", "coulomb=1500", "--set-physical", "stiction=1800", "--duration", "1",
                           "--csv", m_dir.filePath("o.csv"), "--save-scenario", saved});
    QVERIFY2(r.exitCode == 0, r.err.constData());
    const QJsonObject p = QJsonDocument::fromJson(readAll(saved)).object()["parameters"].toObject();
    QVERIFY(std::abs(p["coulomb"].toDouble() - 1500.0 / 7000) < 1e-12); // F / (P_s A_p), 70 bar x 10 cm^2
    QVERIFY(std::abs(p["stiction"].toDouble() - 1800.0 / 7000) < 1e-12);
}

void TestCliPhysical::setPhysicalRefusals()
{
    QFETCH(QString, assignment);
    QFETCH(QString, expected);
    QStringList args;
    for (const QString& a : assignment.split(' '))
        args << "--set-physical" << a;
    const auto r = runCli(args + QStringList{"--duration", "1", "--csv", m_dir.filePath("x.csv")});
    QCOMPARE(r.exitCode, 2);
    QVERIFY2(r.err.contains(expected.toUtf8()), r.err.constData());
}

// A CLI CSV is a valid measurement; compared with the same run it is exact: RMS 0, R^2 1, every row.
void TestCliPhysical::measuredSameRunIsExact()
{
    const QString csv = m_dir.filePath("run.csv");
    QCOMPARE(runCli({"--duration", "100", "--csv", csv}).exitCode, 0);
    const QString summary = m_dir.filePath("summary.json");
    const auto r =
        runCli({"--duration", "100", "--csv", m_dir.filePath("again.csv"), "--measured", csv, "--summary", summary});
    QCOMPARE(r.exitCode, 0);
    QVERIFY2(r.out.contains("measured y (" + csv.toUtf8() + "): "), r.out.constData());
    QVERIFY(r.out.contains("RMS 0 = 0 mm, R^2 1"));
    const QJsonObject m = QJsonDocument::fromJson(readAll(summary)).object()["measurement"].toObject();
    for (const char* key : {"y", "v", "p1", "p2"}) {
        const QJsonObject s = m[key].toObject();
        QCOMPARE(s["rms"].toDouble(), 0.0);
        QCOMPARE(s["r2"].toDouble(), 1.0);
        QCOMPARE(s["points"].toInt(), m["rows"].toInt());
    }
}

// A record in s, mm and bar (the default base: T_c = 1.16346 ms, Z_max = 0.5 mm, P_s = 70 bar):
// y = 1 mm is y_bar = 2, p1 = 35 bar is 0.5. A constant model offset shows as the RMS.
void TestCliPhysical::measuredInPhysicalUnits()
{
    const QString file = m_dir.filePath("rig.csv");
    QVERIFY(writeAll(file, "t[ms],y[mm],p1[bar]\n0,0,35\n10,0,35\n20,0,\n"));
    const QString summary = m_dir.filePath("rig.json");
    const auto r =
        runCli({"--duration", "30", "--csv", m_dir.filePath("r.csv"), "--measured", file, "--summary", summary});
    QCOMPARE(r.exitCode, 0);
    const QJsonObject m = QJsonDocument::fromJson(readAll(summary)).object()["measurement"].toObject();
    QCOMPARE(m["rows"].toInt(), 3);
    QCOMPARE(m["y"].toObject()["points"].toInt(), 3);
    QCOMPARE(m["p1"].toObject()["points"].toInt(), 2); // the empty field is a missing value
    QVERIFY(!m.contains("v"));
    QVERIFY(m["y"].toObject()["rms"].toDouble() > 0);
    QVERIFY(r.out.contains("measured p1"));
    QVERIFY(r.out.contains(" bar, R^2 "));
}

void TestCliPhysical::measuredRefused()
{
    const QString file = m_dir.filePath("bad.csv");
    QVERIFY(writeAll(file, "t,y\n0,1\n2,1\n1,1\n"));
    const auto r = runCli({"--duration", "3", "--csv", m_dir.filePath("n.csv"), "--measured", file});
    QCOMPARE(r.exitCode, 2);
    QVERIFY2(r.err.contains("--measured: ") && r.err.contains("line 4"), r.err.constData());
    QVERIFY(!QFile::exists(m_dir.filePath("n.csv")));
    const auto missing =
        runCli({"--duration", "3", "--csv", m_dir.filePath("n.csv"), "--measured", "/nonexistent.csv"});
    QCOMPARE(missing.exitCode, 2);
    QVERIFY(missing.err.contains("/nonexistent.csv"));
}

QTEST_GUILESS_MAIN(TestCliPhysical)
#include "tst_cli_physical.moc"
