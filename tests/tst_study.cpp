// Parameter sweeps and families (model/study.hpp): each sweep run is bitwise a single run, bad
// value lists are refused, a sweep can be cancelled; the scenario slices, member names and the
// summary table. The frequency response is in tst_frequency_response.cpp.
#include "model_support.hpp"
#include "study.hpp"
#include "study_io.hpp"

#include <QtTest>

#include <cmath>
#include <thread>

using namespace hs;

namespace {

using hstest::sameBits;
using hstest::sameSample;

// The sweep run equals a single run of its parameters, sample for sample, bit for bit.
void verifyEqualsSingleRun(const SweepRun& run)
{
    const auto single = hstest::runSamples(run.parameters, run.duration, run.outputStep);
    QCOMPARE(run.samples.size(), single.size());
    for (size_t i = 0; i < single.size(); ++i)
        QVERIFY2(sameSample(run.samples[i], single[i]), qPrintable(QString("sample %1 differs").arg(i)));
    const Analysis a = analyse(single, run.parameters);
    QVERIFY(sameBits(run.analysis.velocity.amplitude, a.velocity.amplitude));
    QVERIFY(sameBits(run.analysis.stuckFraction, a.stuckFraction));
}

// The stick-slip regime of docs/model.md section 6.7 over one and a half input periods.
Scenario baseScenario()
{
    Scenario s;
    s.name = "sweep base";
    s.cycles = 1.5;
    return s;
}

} // namespace

class TestStudy : public QObject {
    Q_OBJECT
private slots:
    void sweepEqualsSingleRuns_data();
    void sweepEqualsSingleRuns();
    void sweepRefusesBadValues_data();
    void sweepRefusesBadValues();
    void sweepCancel();
    void familyOfScenario();
    void runScenarioSlicesAreOneRun_data();
    void runScenarioSlicesAreOneRun();
    void sameSampleSeesEveryField_data();
    void sameSampleSeesEveryField();
    void valueListRefuses_data();
    void valueListRefuses();
    void valueListAndRange();
    void memberNames();
    void summaryTableFromOneList();
};

void TestStudy::sweepEqualsSingleRuns_data()
{
    QTest::addColumn<QString>("key");
    QTest::addColumn<QList<double>>("values");
    QTest::newRow("mass (Fig. 7)") << "mass" << QList<double>{0.1, 0.5, 2.0};
    QTest::newRow("viscous (Fig. 9)") << "viscous" << QList<double>{0.0, 1.0, 5.0};
    // The duration (cycles) and the default output step both follow omega.
    QTest::newRow("omega") << "omega" << QList<double>{0.1, 0.4, 1.6};
}

void TestStudy::sweepEqualsSingleRuns()
{
    QFETCH(QString, key);
    QFETCH(QList<double>, values);
    const std::vector<double> v(values.begin(), values.end());
    std::vector<std::pair<size_t, size_t>> progress;
    const auto caller = std::this_thread::get_id();
    bool onCaller = true;
    StudyOptions o;
    o.progress = [&](size_t done, size_t total) {
        progress.emplace_back(done, total);
        onCaller = onCaller && std::this_thread::get_id() == caller;
    };
    const SweepResult r = runSweep(baseScenario(), key.toStdString(), v, o);
    QVERIFY2(r.error.empty(), r.error.c_str());
    QVERIFY(!r.cancelled);
    QCOMPARE(r.runs.size(), v.size());
    for (size_t i = 0; i < v.size(); ++i) {
        const SweepRun& run = r.runs[i];
        QCOMPARE(run.index, i);
        QCOMPARE(getValue(run.parameters, *findParameter(key.toStdString())), v[i]);
        QCOMPARE(run.status, AdvanceStatus::Ok);
        QVERIFY(run.duration > 0);
        verifyEqualsSingleRun(run);
    }
    // Progress on the calling thread, counting up to (n, n).
    QVERIFY(onCaller);
    QVERIFY(!progress.empty());
    QCOMPARE(progress.back(), std::make_pair(v.size(), v.size()));
    for (size_t i = 1; i < progress.size(); ++i)
        QVERIFY(progress[i].first > progress[i - 1].first);
}

void TestStudy::sweepRefusesBadValues_data()
{
    QTest::addColumn<QString>("key");
    QTest::addColumn<QList<double>>("values");
    QTest::addColumn<QStringList>("mentions");
    QTest::newRow("unknown key") << "massive" << QList<double>{1.0} << QStringList{"massive"};
    QTest::newRow("out of range") << "mass" << QList<double>{0.5, -1.0} << QStringList{"mass", "-1", "[0.01, 100]"};
    QTest::newRow("coulomb above stiction")
        << "coulomb" << QList<double>{0.1, 0.5} << QStringList{"coulomb = 0.5", "stiction must be >= coulomb"};
    QTest::newRow("no values") << "mass" << QList<double>{} << QStringList{"mass"};
}

// Refused before any run: no progress, no runs, a message naming the key and the value.

void TestStudy::sweepRefusesBadValues()
{
    QFETCH(QString, key);
    QFETCH(QList<double>, values);
    QFETCH(QStringList, mentions);
    const std::vector<double> v(values.begin(), values.end());
    int calls = 0;
    StudyOptions o;
    o.progress = [&](size_t, size_t) { ++calls; };
    const SweepResult r = runSweep(baseScenario(), key.toStdString(), v, o);
    QVERIFY(!r.error.empty());
    for (const QString& m : mentions)
        QVERIFY2(QString::fromStdString(r.error).contains(m), r.error.c_str());
    QVERIFY(r.runs.empty());
    QCOMPARE(calls, 0);
}

// A cancel before the start runs nothing; a cancel after the first run returns what finished.

void TestStudy::sweepCancel()
{
    const std::vector<double> masses{0.1, 0.2, 0.5, 1.0, 2.0, 5.0};
    std::atomic<bool> cancel{true};
    StudyOptions o;
    o.cancel = &cancel;
    SweepResult r = runSweep(baseScenario(), "mass", masses, o);
    QVERIFY(r.error.empty());
    QVERIFY(r.cancelled);
    QVERIFY(r.runs.empty());

    // One worker and runs of many chunks: the cancel set after the first run is seen by the second.
    Scenario longer = baseScenario();
    longer.cycles = 30;
    cancel = false;
    o.workers = 1;
    o.progress = [&](size_t done, size_t) {
        if (done >= 1)
            cancel = true;
    };
    r = runSweep(longer, "mass", masses, o);
    QVERIFY(r.cancelled);
    QVERIFY(!r.runs.empty());
    QVERIFY(r.runs.size() < masses.size());
    for (const SweepRun& run : r.runs) {
        QCOMPARE(run.parameters.mass, masses[run.index]);
        verifyEqualsSingleRun(run);
    }
}

void TestStudy::familyOfScenario()
{
    Scenario s = baseScenario();
    s.parameters.coulomb = 0;
    s.family.parameter = "stiction";
    s.family.values = {0.0, 0.3};
    const SweepResult r = runFamily(s);
    QVERIFY2(r.error.empty(), r.error.c_str());
    QCOMPARE(r.runs.size(), size_t(2));
    QCOMPARE(r.runs[1].parameters.stiction, 0.3);
    verifyEqualsSingleRun(r.runs[1]);
    // Without stiction the piston is (next to) never held; stiction 0.3 holds it at each reversal.
    QVERIFY(r.runs[0].analysis.stuckFraction < 0.01);
    QVERIFY(r.runs[1].analysis.stuckFraction > 0.05);
    QVERIFY(!runFamily(baseScenario()).error.empty());
}

void TestStudy::runScenarioSlicesAreOneRun_data()
{
    QTest::addColumn<double>("slice");
    QTest::addColumn<bool>("useSink");
    QTest::newRow("one advance") << 0.0 << false;
    QTest::newRow("slices of 0.37") << 0.37 << false;
    QTest::newRow("slices of 7, into a sink") << 7.0 << true;
}

void TestStudy::runScenarioSlicesAreOneRun()
{
    QFETCH(double, slice);
    QFETCH(bool, useSink);
    Scenario s = baseScenario();
    Simulator sim(s.parameters, SimulatorOptions{.outputStep = s.effectiveOutputStep()});
    std::vector<Sample> single;
    QVERIFY(sim.runTo(s.effectiveDuration(), single).status == AdvanceStatus::Ok);

    RunOptions o;
    o.slice = slice;
    std::vector<double> reached;
    o.progress = [&](double t) { reached.push_back(t); };
    std::vector<Sample> sunk;
    if (useSink)
        o.sink = [&](const Sample& x) { sunk.push_back(x); };
    const RunOutcome r = runScenario(s, o);
    QVERIFY(r.ok());
    const std::vector<Sample>& got = useSink ? sunk : r.samples;
    QVERIFY(!useSink || r.samples.empty());
    QCOMPARE(got.size(), single.size());
    for (std::size_t i = 0; i < single.size(); ++i)
        QVERIFY2(sameSample(got[i], single[i]), qPrintable(QString("sample %1 differs").arg(i)));
    QCOMPARE(reached.back(), s.effectiveDuration());
    if (slice > 0)
        QCOMPARE(reached.size(), static_cast<std::size_t>(std::ceil(s.effectiveDuration() / slice)));
    QCOMPARE(r.time, sim.time());
    QCOMPARE(r.counters.acceptedSteps, sim.counters().acceptedSteps);
    QCOMPARE(r.outputStep, s.effectiveOutputStep());
}

// sameSample loops over the signal table: a change of any one field of a sample is seen.

void TestStudy::sameSampleSeesEveryField_data()
{
    QTest::addColumn<int>("field");
    const char* names[] = {"t",  "z",  "y", "v",      "p1",          "p2",         "friction", "drivingForce",
                           "qa", "qb", "u", "motion", "cavitating1", "cavitating2"};
    for (int k = 0; k < 14; ++k)
        QTest::newRow(names[k]) << k;
}

void TestStudy::sameSampleSeesEveryField()
{
    QFETCH(int, field);
    Sample a;
    a.t = 1;
    a.spool = 0.1;
    a.y = 0.2;
    a.v = 0.3;
    a.p1 = 0.4;
    a.p2 = 0.5;
    a.friction = 0.6;
    a.drivingForce = 0.7;
    a.qa = 0.8;
    a.qb = 0.9;
    a.u = 0.15;
    a.motion = Motion::SlipForward;
    Sample b = a;
    QVERIFY(sameSample(a, b));
    double* numbers[] = {&b.t, &b.spool, &b.y, &b.v, &b.p1, &b.p2, &b.friction, &b.drivingForce, &b.qa, &b.qb, &b.u};
    if (field < 11)
        *numbers[field] = std::nextafter(*numbers[field], 10.0);
    else if (field == 11)
        b.motion = Motion::SlipBackward;
    else if (field == 12)
        b.cavitating1 = true;
    else
        b.cavitating2 = true;
    QVERIFY(!sameSample(a, b));
    // Motions that differ in neither stuck nor at-stop are told apart by the mode.
    Sample stop = a, other = a;
    stop.motion = Motion::StopHigh;
    other.motion = Motion::StopLow;
    QVERIFY(!sameSample(stop, other));
}

// A value list is refused with the key and the bad item named.

void TestStudy::valueListRefuses_data()
{
    QTest::addColumn<QString>("key");
    QTest::addColumn<QString>("text");
    QTest::addColumn<QStringList>("mentions");
    QTest::newRow("empty item") << "mass"
                                << "1,,2" << QStringList{"mass", "value 2", "empty"};
    QTest::newRow("empty text") << "mass"
                                << "" << QStringList{"mass", "value 1", "empty"};
    QTest::newRow("not a number") << "k2"
                                  << "200, abc" << QStringList{"k2", "value 2", "abc"};
    QTest::newRow("out of range") << "mass"
                                  << "1, -3" << QStringList{"mass", "-3", "[0.01, 100]"};
    QTest::newRow("bad choice") << "input"
                                << "sine, ramp" << QStringList{"input", "ramp"};
    QTest::newRow("too many") << "mass" << QString("1,").repeated(40) + "1" << QStringList{"mass", "41", "at most 32"};
}

void TestStudy::valueListRefuses()
{
    QFETCH(QString, key);
    QFETCH(QString, text);
    QFETCH(QStringList, mentions);
    const ValueList list = parseValueList(*findParameter(key.toStdString()), text.toStdString());
    QVERIFY(!list.error.empty());
    QVERIFY(list.values.empty());
    for (const QString& m : mentions)
        QVERIFY2(QString::fromStdString(list.error).contains(m), list.error.c_str());
}

void TestStudy::valueListAndRange()
{
    const ValueList list = parseValueList(*findParameter("input"), " step ,sine");
    QVERIFY2(list.error.empty(), list.error.c_str());
    QCOMPARE(list.values, (std::vector<double>{1, 0}));
    const ValueList numbers = parseValueList(*findParameter("mass"), "0.5, 1,\t2");
    QCOMPARE(numbers.values, (std::vector<double>{0.5, 1, 2}));
    // A range is the frequency grid, its ends exact.
    const ValueList log = parseValueRange(*findParameter("mass"), "0.5", " 8", 5, true);
    QVERIFY2(log.error.empty(), log.error.c_str());
    QCOMPARE(log.values, frequencyGrid(0.5, 8, 5, true));
    QCOMPARE(log.values.back(), 8.0);
    QVERIFY(std::abs(log.values[1] - 1.0) < 1e-15);
    const ValueList lin = parseValueRange(*findParameter("viscous"), "0", "1", 3, false);
    QCOMPARE(lin.values, (std::vector<double>{0, 0.5, 1}));
    QVERIFY(
        QString::fromStdString(parseValueRange(*findParameter("viscous"), "0", "1", 3, true).error).contains("log"));
    QVERIFY(
        QString::fromStdString(parseValueRange(*findParameter("mass"), "1", "2", 1, false).error).contains("count 1"));
    QVERIFY(
        QString::fromStdString(parseValueRange(*findParameter("input"), "0", "1", 2, false).error).contains("choice"));
    QVERIFY(QString::fromStdString(parseValueRange(*findParameter("mass"), "1", "", 2, false).error).contains("to"));
}

// The limits of a frequency response name the limit and its value, as the CLI's option names.

void TestStudy::memberNames()
{
    const ParamSpec& mass = *findParameter("mass");
    const ParamSpec& input = *findParameter("input");
    QCOMPARE(memberLabel(mass, 2), std::string("mass = 2"));
    QCOMPARE(memberFileStem(mass, 0.05), std::string("mass=0.05"));
    QCOMPARE(memberFileName(input, 1), std::string("input=step.csv"));
    QCOMPARE(memberLabel(input, 0), std::string("input = sine"));
    QCOMPARE(memberValueText(mass, -3), std::string("-3"));
    const SweepMember ok = sweepMember(baseScenario(), mass, 2);
    QVERIFY2(ok.error.empty(), ok.error.c_str());
    QCOMPARE(ok.scenario.parameters.mass, 2.0);
    QVERIFY(ok.scenario.family.empty());
    const SweepMember bad = sweepMember(baseScenario(), *findParameter("coulomb"), 0.5);
    QVERIFY(QString::fromStdString(bad.error).startsWith("coulomb = 0.5: "));
    QCOMPARE(bad.error, "coulomb = 0.5: " + bad.problem);
    // Too many samples for one run (checkRunLength).
    Scenario longRun = baseScenario();
    longRun.cycles = 0;
    longRun.duration = 1e6;
    longRun.outputStep = 0.01;
    const SweepMember tooLong = sweepMember(longRun, mass, 2);
    QVERIFY2(QString::fromStdString(tooLong.error).contains("samples"), tooLong.error.c_str());
}

// Header and rows of the summary come from one column list: same count, in its order.

void TestStudy::summaryTableFromOneList()
{
    const std::vector<double> values{0.5, 2};
    const SweepResult r = runSweep(baseScenario(), "mass", values);
    QVERIFY2(r.error.empty(), r.error.c_str());
    const QStringList lines = QString::fromStdString(sweepSummaryCsv(r)).split('\n', Qt::SkipEmptyParts);
    QCOMPARE(lines.size(), 3);
    QStringList header{"mass"};
    for (const SummaryColumn& c : summaryColumns())
        header << QString::fromUtf8(c.name.data(), static_cast<qsizetype>(c.name.size()));
    QCOMPARE(lines[0], header.join(','));
    QCOMPARE(lines[0], QStringLiteral("mass,stuck_fraction,v_amplitude,v_phase,y_amplitude,peak_p1,min_p1,peak_p2,"
                                      "min_p2,stick_phases,breakaways,cavitation_time,end_stop_contacts,steady"));
    for (int k = 1; k <= 2; ++k) {
        const QStringList cells = lines[k].split(',');
        QCOMPARE(cells.size(), header.size());
        QCOMPARE(cells[0], QString::fromStdString(memberValueText(*findParameter("mass"), values[k - 1])));
        QCOMPARE(cells[1], QString::fromStdString(formatNumber(r.runs[k - 1].analysis.stuckFraction)));
    }
}

// The frequency table: 17 columns; the linear point of a row is the one at its grid index, and a
// non-finite linear value leaves its cells empty.

QTEST_APPLESS_MAIN(TestStudy)
#include "tst_study.moc"
