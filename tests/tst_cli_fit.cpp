// hydroservo-cli with records made by the independent model (tests/reference_servo.hpp) written as
// a rig would, in SI units: a record outside the run refused (exit 2, both ranges named), unknown
// columns named, the fit's table listing the signals used with their R^2.
#include "cli_support.hpp"
#include "reference_servo.hpp"
#include "units.hpp"

#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <QTemporaryDir>
#include <QTest>

#include <cmath>
#include <cstdio>
#include <random>
#include <string>

using namespace hs;
using hstest::runCli;

namespace {

// The reference run as a CSV in s, mm and bar (plus a column `extra` when asked, and the spool
// position in % of its full travel), times shifted by `shift`.
QByteArray siCsv(const std::vector<reference::Point>& points, double shift = 0, bool extra = false, bool spool = false)
{
    const Scales sc = computeScales(PhysicalBase{});
    std::string text =
        std::string("t[s],y[mm],p1[bar],p2[bar]") + (extra ? ",extra" : "") + (spool ? ",z[%]" : "") + "\n";
    char line[200];
    for (const reference::Point& p : points) {
        std::snprintf(line, sizeof line, "%.9g,%.9g,%.9g,%.9g%s", (p.t + shift) * sc.tc, p.y * sc.length * 1e3,
                      p.p1 * sc.pressure * 1e-5, p.p2 * sc.pressure * 1e-5, extra ? ",1" : "");
        text += line;
        if (spool) {
            std::snprintf(line, sizeof line, ",%.9g", 100 * p.z);
            text += line;
        }
        text += '\n';
    }
    return QByteArray::fromStdString(text);
}

std::vector<reference::Point> truthRun()
{
    reference::ServoSpec s;
    s.stiction = 0.24;
    s.viscous = 0.3;
    return reference::ReferenceServo(s).run(157, 0.1234);
}

} // namespace

class TestCliFit : public QObject {
    Q_OBJECT
private slots:
    void recordOutsideTheRunIsAUsageError();
    void fitListsItsSignalsAndNamesUnknownColumns();
    void fitInPhysicalUnits();
    void boundsInPhysicalUnitsRefused();
    void measuredCommandReplayed();
    void severalRecordsWithTimeOffset();
    void misfitWarningIsKeyed();
    void profileIntervalsInPhysicalUnits();
    void ratedFlowInLitresPerMinute();
};

void TestCliFit::recordOutsideTheRunIsAUsageError()
{
    QTemporaryDir dir;
    const QString rec = dir.filePath(QStringLiteral("late.csv"));
    QVERIFY(hstest::writeAll(rec, siCsv(truthRun(), 1000)));
    const auto r = runCli({QStringLiteral("--duration"), QStringLiteral("100"), QStringLiteral("--measured"), rec,
                           QStringLiteral("--csv"), dir.filePath(QStringLiteral("run.csv"))});
    QCOMPARE(r.exitCode, 2);
    QVERIFY2(
        r.err.contains("spans t = 1000 to 1156.96 (1.16349 s to 1.34611 s), outside the run: the run spans t = 0 to "
                       "100 (0 s to 0.116349 s)"),
        r.err.constData());
    // Partly inside: compared where it overlaps, with a notice of the rest.
    const QString ok = dir.filePath(QStringLiteral("ok.csv"));
    QVERIFY(hstest::writeAll(ok, siCsv(truthRun())));
    const auto part = runCli({QStringLiteral("--duration"), QStringLiteral("100"), QStringLiteral("--measured"), ok,
                              QStringLiteral("--csv"), dir.filePath(QStringLiteral("run.csv"))});
    QCOMPARE(part.exitCode, 0);
    QVERIFY2(part.err.contains("lie outside the run and are not compared (0 before it, 462 after it)"),
             part.err.constData());
}

void TestCliFit::fitListsItsSignalsAndNamesUnknownColumns()
{
    QTemporaryDir dir;
    const QString rec = dir.filePath(QStringLiteral("rig.csv"));
    QVERIFY(hstest::writeAll(rec, siCsv(truthRun(), 0, true)));
    const auto r = runCli({QStringLiteral("fit"), QStringLiteral("--measured"), rec, QStringLiteral("--fit"),
                           QStringLiteral("coulomb,stiction"), QStringLiteral("--set"), QStringLiteral("viscous=0.3"),
                           QStringLiteral("--global"), QStringLiteral("none")});
    QVERIFY2(r.exitCode == 0, r.err.constData());
    QVERIFY2(r.err.contains("rig.csv: column \"extra\" not used: the accepted columns are t, y, v, p1 and p2"),
             r.err.constData());
    for (const char* signal : {"signal y ", "signal p1 ", "signal p2 "})
        QVERIFY2(r.out.contains(signal), r.out.constData());
    QVERIFY2(r.out.contains("1273 points"), r.out.constData());
    QVERIFY2(r.out.contains("R^2 1\n") || r.out.contains("R^2 0.99999"), r.out.constData());
}

// --set-physical makes the fit physical: bounds in N, values in N and N s/m, the JSON with its
// units and scales, the fitted CSV in s, mm and bar, read back by --measured as it is.
void TestCliFit::fitInPhysicalUnits()
{
    QTemporaryDir dir;
    const QString rec = dir.filePath(QStringLiteral("rig.csv"));
    QVERIFY(hstest::writeAll(rec, siCsv(truthRun())));
    const QString summary = dir.filePath(QStringLiteral("fit.json")),
                  fitted = dir.filePath(QStringLiteral("fitted.csv"));
    // 0.18 x 7000 N = 1260 N (the default base: P_s A_p = 70 bar x 10 cm^2); stiction 0.24: 1680 N.
    const auto r =
        runCli({QStringLiteral("fit"), QStringLiteral("--measured"), rec, QStringLiteral("--fit"),
                QStringLiteral("coulomb,stiction"), QStringLiteral("--set-physical"), QStringLiteral("coulomb=1000"),
                QStringLiteral("--set-physical"), QStringLiteral("stiction=1300"), QStringLiteral("--set"),
                QStringLiteral("viscous=0.3"), QStringLiteral("--bounds"), QStringLiteral("coulomb=100:1500"),
                QStringLiteral("--summary"), summary, QStringLiteral("--csv"), fitted});
    QVERIFY2(r.exitCode == 0, r.err.constData());
    QVERIFY2(r.out.contains("coulomb           1260          "), r.out.constData());
    QVERIFY2(r.out.contains("stiction          1680          "), r.out.constData());
    QVERIFY2(r.out.contains("N           [100, 1500]"), r.out.constData());
    const QJsonObject fit =
        QJsonDocument::fromJson(hstest::readAll(summary)).object()[QStringLiteral("fit")].toObject();
    QCOMPARE(fit[QStringLiteral("units")].toString(), QStringLiteral("physical"));
    QCOMPARE(fit[QStringLiteral("scales")].toObject()[QStringLiteral("force_n")].toDouble(), 7000.0);
    const QJsonObject coulomb = fit[QStringLiteral("parameters")].toObject()[QStringLiteral("coulomb")].toObject();
    QCOMPARE(coulomb[QStringLiteral("unit")].toString(), QStringLiteral("N"));
    QVERIFY(std::abs(coulomb[QStringLiteral("value")].toDouble() / 1260 - 1) < 1e-4);
    QVERIFY(std::abs(coulomb[QStringLiteral("nondimensional")].toObject()[QStringLiteral("value")].toDouble() / 0.18 -
                     1) < 1e-4);
    QCOMPARE(coulomb[QStringLiteral("bounds")].toArray().at(0).toDouble(), 100.0);
    QCOMPARE(coulomb[QStringLiteral("initial")].toDouble(), 1000.0);
    const QByteArray csv = hstest::readAll(fitted);
    QVERIFY2(csv.startsWith("t[s],z[mm],y[mm],v[mm/s],p1[bar],p2[bar],friction[N]"), csv.left(100).constData());
    // The fitted CSV is a measurement in those units: the record compared with it at its own times.
    const auto back =
        runCli({QStringLiteral("--duration"), QStringLiteral("157"), QStringLiteral("--set"),
                QStringLiteral("stiction=0.24"), QStringLiteral("--set"), QStringLiteral("viscous=0.3"),
                QStringLiteral("--measured"), fitted, QStringLiteral("--csv"), dir.filePath(QStringLiteral("x.csv"))});
    QVERIFY2(back.exitCode == 0, back.err.constData());
    QVERIFY2(back.out.contains("R^2 1\n"), back.out.constData());
}

void TestCliFit::boundsInPhysicalUnitsRefused()
{
    QTemporaryDir dir;
    const QString rec = dir.filePath(QStringLiteral("rig.csv"));
    QVERIFY(hstest::writeAll(rec, siCsv(truthRun())));
    const auto r = runCli({QStringLiteral("fit"), QStringLiteral("--measured"), rec, QStringLiteral("--fit"),
                           QStringLiteral("coulomb"), QStringLiteral("--units"), QStringLiteral("physical"),
                           QStringLiteral("--bounds"), QStringLiteral("coulomb=100:8000")});
    QCOMPARE(r.exitCode, 2);
    QVERIFY2(r.err.contains(
                 "--bounds coulomb=100:8000 N: must lie inside the table's range [0, 7000] N (at this physical base)"),
             r.err.constData());
    const auto u = runCli({QStringLiteral("fit"), QStringLiteral("--measured"), rec, QStringLiteral("--fit"),
                           QStringLiteral("coulomb"), QStringLiteral("--units"), QStringLiteral("si")});
    QCOMPARE(u.exitCode, 2);
    QVERIFY2(u.err.contains("--units si: one of physical, nondimensional"), u.err.constData());
}

// A record with the rig's spool command (z[%], a command unlike the preset's sine): --set
// input=measured replays it in the plain run's comparison and in the fit; without the column, or
// without a record, input=measured is a usage error.
void TestCliFit::measuredCommandReplayed()
{
    reference::ServoSpec spec;
    spec.stiction = 0.24;
    spec.viscous = 0.3;
    spec.command = [](double t) { return 0.7 * std::sin(0.11 * t) + 0.5 * std::sin(0.37 * t); };
    QTemporaryDir dir;
    const QString rec = dir.filePath(QStringLiteral("rig.csv"));
    QVERIFY(hstest::writeAll(rec, siCsv(reference::ReferenceServo(spec).run(157, 0.1234), 0, false, true)));
    const auto run = runCli({QStringLiteral("--duration"), QStringLiteral("157"), QStringLiteral("--set"),
                             QStringLiteral("input=measured"), QStringLiteral("--set"), QStringLiteral("stiction=0.24"),
                             QStringLiteral("--set"), QStringLiteral("viscous=0.3"), QStringLiteral("--measured"), rec,
                             QStringLiteral("--csv"), dir.filePath(QStringLiteral("x.csv"))});
    QVERIFY2(run.exitCode == 0, run.err.constData());
    QVERIFY2(run.out.contains("R^2 1\n") || run.out.contains("R^2 0.99999"), run.out.constData());
    const auto fit = runCli({QStringLiteral("fit"), QStringLiteral("--measured"), rec, QStringLiteral("--fit"),
                             QStringLiteral("coulomb,stiction,viscous"), QStringLiteral("--set"),
                             QStringLiteral("input=measured"), QStringLiteral("--set"), QStringLiteral("viscous=0.2"),
                             QStringLiteral("--summary"), dir.filePath(QStringLiteral("fit.json"))});
    QVERIFY2(fit.exitCode == 0, fit.err.constData());
    const QJsonObject params = QJsonDocument::fromJson(hstest::readAll(dir.filePath(QStringLiteral("fit.json"))))
                                   .object()[QStringLiteral("fit")]
                                   .toObject()[QStringLiteral("parameters")]
                                   .toObject();
    QVERIFY(std::abs(params[QStringLiteral("stiction")].toObject()[QStringLiteral("value")].toDouble() / 0.24 - 1) <
            0.005);
    QVERIFY(std::abs(params[QStringLiteral("viscous")].toObject()[QStringLiteral("value")].toDouble() / 0.3 - 1) <
            0.005);
    // No command column; no record at all.
    const QString plain = dir.filePath(QStringLiteral("plain.csv"));
    QVERIFY(hstest::writeAll(plain, siCsv(truthRun())));
    const auto noColumn =
        runCli({QStringLiteral("fit"), QStringLiteral("--measured"), plain, QStringLiteral("--fit"),
                QStringLiteral("coulomb"), QStringLiteral("--set"), QStringLiteral("input=measured")});
    QCOMPARE(noColumn.exitCode, 2);
    QVERIFY2(noColumn.err.contains("has no command column: add a column z"), noColumn.err.constData());
    const auto noRecord =
        runCli({QStringLiteral("--set"), QStringLiteral("input=measured"), QStringLiteral("--duration"),
                QStringLiteral("1"), QStringLiteral("--csv"), dir.filePath(QStringLiteral("y.csv"))});
    QCOMPARE(noRecord.exitCode, 2);
    QVERIFY2(noRecord.err.contains("give --measured FILE with a column z or u"), noRecord.err.constData());
}

// A record delayed by 50 ms: the fit warns of a misfit, printed with its kind and written to the
// summary as a keyed object with its figures; the diagnostics and the corrected errors beside.
void TestCliFit::misfitWarningIsKeyed()
{
    reference::ServoSpec spec;
    spec.stiction = 0.24;
    spec.viscous = 0.3;
    spec.delay = 0.050 / computeScales(PhysicalBase{}).tc;
    QTemporaryDir dir;
    const QString rec = dir.filePath(QStringLiteral("late.csv"));
    QVERIFY(hstest::writeAll(rec, siCsv(reference::ReferenceServo(spec).run(157, 0.1234))));
    const QString summary = dir.filePath(QStringLiteral("fit.json"));
    const auto r = runCli({QStringLiteral("fit"), QStringLiteral("--measured"), rec, QStringLiteral("--fit"),
                           QStringLiteral("coulomb,stiction"), QStringLiteral("--set"), QStringLiteral("viscous=0.3"),
                           QStringLiteral("--summary"), summary});
    QVERIFY2(r.exitCode == 0, r.err.constData());
    QVERIFY2(r.err.contains("times the noise the record shows by itself") && r.err.contains("[misfit]"),
             r.err.constData());
    const QJsonObject fit =
        QJsonDocument::fromJson(hstest::readAll(summary)).object()[QStringLiteral("fit")].toObject();
    bool misfit = false;
    for (const QJsonValue& w : fit[QStringLiteral("warnings")].toArray())
        if (w.toObject()[QStringLiteral("kind")].toString() == QStringLiteral("misfit"))
            misfit = w.toObject()[QStringLiteral("figures")].toObject()[QStringLiteral("ratio")].toDouble() > 3;
    QVERIFY(misfit);
    QVERIFY(fit[QStringLiteral("diagnostics")]
                .toObject()[QStringLiteral("p1")]
                .toObject()[QStringLiteral("lag1")]
                .toDouble() > 0.5);
    QVERIFY(fit[QStringLiteral("starts")].toArray().size() >= 2);
    QVERIFY(fit[QStringLiteral("parameters")].toObject()[QStringLiteral("coulomb")].toObject().contains(
        QStringLiteral("std_error_corrected")));
}

// Two --measured records of the same servo, the second 20 T_c (23.3 ms) late: one parameter set,
// time_offset@2 in s within 0.5 ms, each record's RMS and R^2 in the table and the JSON.
void TestCliFit::severalRecordsWithTimeOffset()
{
    QTemporaryDir dir;
    const QString a = dir.filePath(QStringLiteral("a.csv")), b = dir.filePath(QStringLiteral("b.csv"));
    QVERIFY(hstest::writeAll(a, siCsv(truthRun())));
    QVERIFY(hstest::writeAll(b, siCsv(truthRun(), 20)));
    const QString summary = dir.filePath(QStringLiteral("fit.json"));
    const auto r = runCli({QStringLiteral("fit"), QStringLiteral("--measured"), a, QStringLiteral("--measured"), b,
                           QStringLiteral("--fit"), QStringLiteral("coulomb,stiction,time_offset@2"),
                           QStringLiteral("--set"), QStringLiteral("coulomb=0.15"), QStringLiteral("--set"),
                           QStringLiteral("stiction=0.28"), QStringLiteral("--set"), QStringLiteral("viscous=0.3"),
                           QStringLiteral("--units"), QStringLiteral("physical"), QStringLiteral("--bounds"),
                           QStringLiteral("time_offset@2=0:0.04"), QStringLiteral("--summary"), summary});
    QVERIFY2(r.exitCode == 0, r.err.constData());
    QVERIFY2(r.out.contains("time_offset@2"), r.out.constData());
    QVERIFY2(r.out.contains("record 2 " + b.toUtf8() + ":\n  signal y"), r.out.constData());
    const QJsonObject fit =
        QJsonDocument::fromJson(hstest::readAll(summary)).object()[QStringLiteral("fit")].toObject();
    const QJsonObject tau = fit[QStringLiteral("parameters")].toObject()[QStringLiteral("time_offset@2")].toObject();
    QCOMPARE(tau[QStringLiteral("unit")].toString(), QStringLiteral("s"));
    const double expected = 20 * computeScales(PhysicalBase{}).tc;
    QVERIFY2(std::abs(tau[QStringLiteral("value")].toDouble() - expected) < 0.5e-3,
             QByteArray::number(tau[QStringLiteral("value")].toDouble()).constData());
    QCOMPARE(tau[QStringLiteral("bounds")].toArray().at(1).toDouble(), 0.04);
    const QJsonArray records = fit[QStringLiteral("records")].toArray();
    QCOMPARE(records.size(), 2);
    QCOMPARE(records.at(1).toObject()[QStringLiteral("source")].toString(), b);
    for (const QJsonValue& rec : records)
        for (const QString& signal : {QStringLiteral("y"), QStringLiteral("p1"), QStringLiteral("p2")})
            QVERIFY(rec.toObject()[QStringLiteral("signals")]
                        .toObject()[signal]
                        .toObject()[QStringLiteral("r2")]
                        .toDouble() > 0.9999);
    const QJsonObject coulomb = fit[QStringLiteral("parameters")].toObject()[QStringLiteral("coulomb")].toObject();
    QVERIFY(std::abs(coulomb[QStringLiteral("nondimensional")].toObject()[QStringLiteral("value")].toDouble() / 0.18 -
                     1) < 1e-3);
}

// --profile: the 95 % profile-likelihood intervals in the table and the JSON, in N with the
// nondimensional ones beside them (a factor of the force scale, 7000 N at the default base),
// each about the value (within +-3 standard errors: the quadratic limit gives +-1.96).
void TestCliFit::profileIntervalsInPhysicalUnits()
{
    QTemporaryDir dir;
    std::vector<reference::Point> points = truthRun();
    std::mt19937 gen(5);
    std::normal_distribution<double> noise(0, 0.005);
    for (reference::Point& p : points) {
        p.y += noise(gen);
        p.p1 += noise(gen);
        p.p2 += noise(gen);
    }
    const QString rec = dir.filePath(QStringLiteral("rig.csv")), summary = dir.filePath(QStringLiteral("fit.json"));
    QVERIFY(hstest::writeAll(rec, siCsv(points)));
    const auto r =
        runCli({QStringLiteral("fit"), QStringLiteral("--measured"), rec, QStringLiteral("--fit"),
                QStringLiteral("coulomb,stiction"), QStringLiteral("--set-physical"), QStringLiteral("coulomb=1100"),
                QStringLiteral("--set-physical"), QStringLiteral("stiction=1800"), QStringLiteral("--set"),
                QStringLiteral("viscous=0.3"), QStringLiteral("--global"), QStringLiteral("none"),
                QStringLiteral("--profile"), QStringLiteral("--summary"), summary});
    QVERIFY2(r.exitCode == 0, r.err.constData());
    QVERIFY2(r.out.contains("PROFILE LOWER  PROFILE UPPER"), r.out.constData());
    QVERIFY2(r.out.contains("95 % profile-likelihood intervals"), r.out.constData());
    const QJsonObject params = QJsonDocument::fromJson(hstest::readAll(summary))
                                   .object()[QStringLiteral("fit")]
                                   .toObject()[QStringLiteral("parameters")]
                                   .toObject();
    for (const QString& key : {QStringLiteral("coulomb"), QStringLiteral("stiction")}) {
        const QJsonObject p = params[key].toObject();
        const QJsonObject profile = p[QStringLiteral("profile")].toObject();
        const QJsonObject nd = p[QStringLiteral("nondimensional")].toObject()[QStringLiteral("profile")].toObject();
        const double value = p[QStringLiteral("value")].toDouble(), se = p[QStringLiteral("std_error")].toDouble();
        const double lower = profile[QStringLiteral("lower")].toDouble(),
                     upper = profile[QStringLiteral("upper")].toDouble();
        QVERIFY2(lower < value && value < upper, qPrintable(key));
        QVERIFY2(value - lower < 3 * se && upper - value < 3 * se, qPrintable(key));
        QVERIFY2(value - lower > 1.5 * se && upper - value > 1.5 * se, qPrintable(key));
        QVERIFY(std::abs(nd[QStringLiteral("lower")].toDouble() * 7000 / lower - 1) < 1e-12);
        QVERIFY(std::abs(profile[QStringLiteral("threshold")].toDouble() - 3.841458820694124) < 1e-9);
        QVERIFY(profile[QStringLiteral("points")].toArray().size() >= 3);
    }
}

// The valve's rated flow (docs/model.md section 13.7): a record of the reference model whose valve
// passes 1.3 times the default base's (its flows times 1.3), fitted as rated_flow in l/min. The
// default base gives no datasheet, so its rated flow at dp_N = 70 bar is B_v Z_max sqrt(dp_N / 2)
// = 0.61 pi 5 mm sqrt(2 / 870) 0.5 mm sqrt(35 bar) = 25.8 l/min; the fit finds 1.3 times that, its
// profile interval in l/min too, and --save-scenario writes flow_gain = 1.3 on the unchanged base.
void TestCliFit::ratedFlowInLitresPerMinute()
{
    QTemporaryDir dir;
    reference::ServoSpec spec;
    spec.stiction = 0.24;
    spec.viscous = 0.3;
    spec.flowGain = 1.3;
    std::vector<reference::Point> points = reference::ReferenceServo(spec).run(157, 0.1234);
    std::mt19937 gen(7);
    std::normal_distribution<double> noise(0, 0.002);
    for (reference::Point& p : points) {
        p.y += noise(gen);
        p.p1 += noise(gen);
        p.p2 += noise(gen);
    }
    const QString rec = dir.filePath(QStringLiteral("rig.csv")), summary = dir.filePath(QStringLiteral("fit.json")),
                  saved = dir.filePath(QStringLiteral("fitted.json"));
    QVERIFY(hstest::writeAll(rec, siCsv(points)));
    const auto r = runCli({QStringLiteral("fit"), QStringLiteral("--measured"), rec, QStringLiteral("--fit"),
                           QStringLiteral("rated_flow"), QStringLiteral("--units"), QStringLiteral("physical"),
                           QStringLiteral("--set"), QStringLiteral("stiction=0.24"), QStringLiteral("--set"),
                           QStringLiteral("viscous=0.3"), QStringLiteral("--bounds"),
                           QStringLiteral("rated_flow=15:60"), QStringLiteral("--profile"), QStringLiteral("--summary"),
                           summary, QStringLiteral("--save-scenario"), saved});
    QVERIFY2(r.exitCode == 0, r.err.constData());
    const double rated = 0.61 * 3.141592653589793 * 5e-3 * std::sqrt(2.0 / 870.0) * 0.5e-3 * std::sqrt(35e5) * 6e4;
    const QJsonObject p = QJsonDocument::fromJson(hstest::readAll(summary))
                              .object()[QStringLiteral("fit")]
                              .toObject()[QStringLiteral("parameters")]
                              .toObject()[QStringLiteral("rated_flow")]
                              .toObject();
    QCOMPARE(p[QStringLiteral("unit")].toString(), QStringLiteral("l/min"));
    const double value = p[QStringLiteral("value")].toDouble();
    qInfo("rated flow %.6f l/min, expected %.6f (1.3 x %.6f)", value, 1.3 * rated, rated);
    QVERIFY2(std::abs(value / (1.3 * rated) - 1) < 0.01, qPrintable(QString::number(value)));
    QVERIFY(std::abs(p[QStringLiteral("initial")].toDouble() / rated - 1) < 1e-9);
    QCOMPARE(p[QStringLiteral("bounds")].toArray().at(0).toDouble(), 15.0);
    const QJsonObject profile = p[QStringLiteral("profile")].toObject();
    const QJsonObject nd = p[QStringLiteral("nondimensional")].toObject();
    QVERIFY(profile[QStringLiteral("lower")].toDouble() < value && value < profile[QStringLiteral("upper")].toDouble());
    QVERIFY(std::abs(nd[QStringLiteral("profile")].toObject()[QStringLiteral("upper")].toDouble() * rated /
                         profile[QStringLiteral("upper")].toDouble() -
                     1) < 1e-9);
    QVERIFY(std::abs(nd[QStringLiteral("std_error")].toDouble() * rated / p[QStringLiteral("std_error")].toDouble() -
                     1) < 1e-9);
    const QJsonObject scenario = QJsonDocument::fromJson(hstest::readAll(saved)).object();
    const double gain = scenario[QStringLiteral("parameters")].toObject()[QStringLiteral("flow_gain")].toDouble();
    QVERIFY2(std::abs(gain / 1.3 - 1) < 0.01, qPrintable(QString::number(gain)));
    QVERIFY(std::abs(gain * rated / value - 1) < 1e-12);
}

QTEST_GUILESS_MAIN(TestCliFit)
#include "tst_cli_fit.moc"
