// hydroservo-cli with records made by the independent model (tests/reference_servo.hpp) written as
// a rig would, in SI units: a record outside the run refused (exit 2, both ranges named), unknown
// columns named, the fit's table listing the signals used with their R^2.
#include "cli_support.hpp"
#include "reference_servo.hpp"
#include "units.hpp"

#include <QTemporaryDir>
#include <QTest>

#include <cstdio>
#include <string>

using namespace hs;
using hstest::runCli;

namespace {

// The reference run as a CSV in s, mm and bar (plus a column `extra` when asked), times shifted by `shift`.
QByteArray siCsv(const std::vector<reference::Point>& points, double shift = 0, bool extra = false)
{
    const Scales sc = computeScales(PhysicalBase{});
    std::string text = std::string("t[s],y[mm],p1[bar],p2[bar]") + (extra ? ",extra" : "") + "\n";
    char line[160];
    for (const reference::Point& p : points) {
        std::snprintf(line, sizeof line, "%.9g,%.9g,%.9g,%.9g%s\n", (p.t + shift) * sc.tc, p.y * sc.length * 1e3,
                      p.p1 * sc.pressure * 1e-5, p.p2 * sc.pressure * 1e-5, extra ? ",1" : "");
        text += line;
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
};

void TestCliFit::recordOutsideTheRunIsAUsageError()
{
    QTemporaryDir dir;
    const QString rec = dir.filePath(QStringLiteral("late.csv"));
    QVERIFY(hstest::writeAll(rec, siCsv(truthRun(), 1000)));
    const auto r = runCli({QStringLiteral("--duration"), QStringLiteral("100"), QStringLiteral("--measured"), rec,
                           QStringLiteral("--csv"), dir.filePath(QStringLiteral("run.csv"))});
    QCOMPARE(r.exitCode, 2);
    QVERIFY2(r.err.contains("spans t = 1000 to 1156.96 (1.16349 s to 1.34611 s), outside the run: the run spans t = 0 to "
                            "100 (0 s to 0.116349 s)"),
             r.err.constData());
    // Partly inside: compared where it overlaps, with a notice of the rest.
    const QString ok = dir.filePath(QStringLiteral("ok.csv"));
    QVERIFY(hstest::writeAll(ok, siCsv(truthRun())));
    const auto part = runCli({QStringLiteral("--duration"), QStringLiteral("100"), QStringLiteral("--measured"), ok,
                              QStringLiteral("--csv"), dir.filePath(QStringLiteral("run.csv"))});
    QCOMPARE(part.exitCode, 0);
    QVERIFY2(part.err.contains("lie outside the run and are not compared (0 before it, 462 after it)"), part.err.constData());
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

QTEST_GUILESS_MAIN(TestCliFit)
#include "tst_cli_fit.moc"
