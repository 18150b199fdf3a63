// Event checks of guided lessons ("at": "KIND:N") against the stick-slip rules of docs/model.md
// section 3, judged here on the simulator's own event record: |F_d| = f_s at every breakaway (with
// a spring, so K y counts, and f_s > f_c, so friction is not F_d), v = 0 and |F_d| <= f_s at a
// stick, |F_d| > f_s at a reversal, the dwell from a stick to its breakaway; the refusals (exit 2
// with the valid values); an event beyond the run is a malformed lesson (exit 2), a false claim at
// an exact event fails (exit 1, tests/lessons/false-breakaway-force.json); "from" against the
// samples.
#include "analysis.hpp"
#include "cli_support.hpp"
#include "lesson.hpp"
#include "lesson_support.hpp"
#include "presets.hpp"
#include "simulator.hpp"
#include "study.hpp"

#include <QDir>
#include <QJsonDocument>
#include <QJsonObject>
#include <QTemporaryDir>
#include <QTest>

#include <algorithm>
#include <cmath>
#include <string>

using namespace hs;
using hstest::lessonText;

namespace {

// The events of a run of `s` made here, by the Simulator itself (not through the lesson code).
std::vector<Event> eventsOf(const Scenario& s)
{
    Simulator sim(s.parameters);
    std::vector<Sample> out;
    if (sim.runTo(s.effectiveDuration(), out).status != AdvanceStatus::Ok)
        qFatal("the run failed");
    return sim.events();
}

// F_d = p1 - p2 - K y (docs/model.md (2.10)) of an event's recorded state, computed here.
double drivingForceOf(const Event& e, const Parameters& p)
{
    return e.state[P1] - e.state[P2] - p.spring * e.state[Y];
}

} // namespace

class TestLessonEvents : public QObject {
    Q_OBJECT
private slots:
    void eventCheckRefusals_data();
    void eventCheckRefusals();
    void forceAtBreakawayIsStiction();
    void stickAndReversalByTheRules();
    void dwellIsStickToBreakaway();
    void thanAParameter();
    void eventBeyondTheRunIsMalformed();
    void cliFailsAFalseEventClaim();
    void fromLeavesTheStartOut();
};

void TestLessonEvents::eventCheckRefusals_data()
{
    // Unknown kinds and quantities are refused when the lesson is read, with the valid values.
    QTest::addColumn<QString>("check");
    QTest::addColumn<QString>("message");
    QTest::newRow("kind")
        << R"({"measure": "F_d", "at": "slip:1", "compare": "less", "than": 1})"
        << "step 1: check: at: 'slip' is no event kind (one of stick, breakaway, reversal, stop, cavitation (or a full "
           "event kind: stick, breakaway, reversal, stop_hit, stop_release, cavitation_start, cavitation_end))";
    QTest::newRow("no number") << R"({"measure": "F_d", "at": "breakaway", "compare": "less", "than": 1})"
                               << "step 1: check: at must be \"KIND:N\"";
    QTest::newRow("zero") << R"({"measure": "F_d", "at": "breakaway:0", "compare": "less", "than": 1})"
                          << "at: N must be a whole number from 1 (the first breakaway)";
    QTest::newRow("not a number") << R"({"measure": "F_d", "at": "stick:2.5", "compare": "less", "than": 1})"
                                  << "at: N must be a whole number from 1";
    QTest::newRow("not a string") << R"({"measure": "F_d", "at": 3, "compare": "less", "than": 1})"
                                  << "at must be \"KIND:N\"";
    QTest::newRow("quantity") << R"({"measure": "G", "at": "stick:1", "compare": "less", "than": 1})"
                              << "measure 'G' cannot be read at an event (at an event: t, z, y, v, p1, p2, friction, "
                                 "stuck, driving_force, F_d,";
    QTest::newRow("run measure at an event")
        << R"({"measure": "stuck_fraction", "at": "stick:1", "compare": "less", "than": 1})"
        << "measure 'stuck_fraction' cannot be read at an event (it is a measure of the whole run;";
    QTest::newRow("signal without at") << R"({"measure": "F_d", "compare": "less", "than": 1})"
                                       << "measure 'F_d' is read at an event: give \"at\": \"KIND:N\"";
    QTest::newRow("abs") << R"({"measure": "F_d", "at": "stick:1", "abs": 1, "compare": "less", "than": 1})"
                         << "abs must be true or false, got 1";
    QTest::newRow("unknown parameter") << R"({"measure": "F_d", "at": "stick:1", "compare": "less", "than": "f_s"})"
                                       << "than: 'f_s' is neither \"previous\" nor a parameter";
    QTest::newRow("choice parameter") << R"({"measure": "F_d", "at": "stick:1", "compare": "less", "than": "input"})"
                                      << "than: 'input' is a choice parameter";
    QTest::newRow("from with at") << R"({"measure": "F_d", "at": "stick:1", "from": 10, "compare": "less", "than": 1})"
                                  << "from is for a measure of the run";
    QTest::newRow("from keys") << R"({"measure": "peak_p1", "from": {"periods": 1}, "compare": "less", "than": 1})"
                               << "step 1: check: from: unknown key 'periods' (allowed: cycles)";
    QTest::newRow("than at without at")
        << R"({"measure": "peak_p1", "compare": "less", "than": {"at": "stick:1"}})"
        << "than {\"at\": ...} compares with another event: the check needs its own \"at\"";
    QTest::newRow("than at kind")
        << R"({"measure": "v", "at": "stick:2", "compare": "less", "than": {"at": "stuck:1"}})"
        << "step 1: check: than: at: 'stuck' is no event kind";
    QTest::newRow("than from with at") << R"({"measure": "v", "at": "stick:2", "compare": "less", "than": {"from": 3}})"
                                       << "than {\"from\": ...} compares a measure of the run over another window";
    QTest::newRow("than keys")
        << R"({"measure": "F_d", "at": "stick:1", "compare": "less", "than": {"param": "stiction", "factor": 2}})"
        << "step 1: check: than: unknown key 'factor' (allowed: param, times)";
}

void TestLessonEvents::eventCheckRefusals()
{
    QFETCH(QString, check);
    QFETCH(QString, message);
    const LessonResult r = parseLesson(lessonText(R"({"text": "a", "check": )" + check.toStdString() + "}"), "t.json");
    QVERIFY2(QString::fromStdString(r.error).contains(message), r.error.c_str());
    // The CLI refuses it as malformed, before any run, with the same message.
    QTemporaryDir tmp;
    const QString file = tmp.filePath("bad.json");
    QVERIFY(hstest::writeAll(
        file, QByteArray::fromStdString(lessonText(R"({"text": "a", "check": )" + check.toStdString() + "}"))));
    const hstest::CliRun run = hstest::runCli({"lesson", "--verify", file});
    QCOMPARE(run.exitCode, 2);
    QVERIFY2(run.err.contains(message.toUtf8()), run.err.constData());
}

void TestLessonEvents::forceAtBreakawayIsStiction()
{
    // Breakaway (docs/model.md section 3): the load leaves stuck when |F_d| rises past f_s, so at
    // every breakaway |F_d| = f_s, to the event's bracket (1e-13 in time). A spring makes
    // F_d = p1 - p2 - K y differ from p1 - p2, so the check must read the spring term too.
    const Lesson l = hstest::parsedLesson(
        R"({"text": "a", "preset": "default", "set": {"spring": 0.02, "stiction": 0.25}, "run": {"cycles": 6},
        "check": [{"measure": "F_d", "at": "breakaway:1", "abs": true, "compare": "about", "than": "stiction", "tolerance": 1e-6},
                  {"measure": "F_d", "at": "breakaway:2", "abs": true, "compare": "about", "than": "stiction", "tolerance": 1e-6},
                  {"measure": "F_d", "at": "breakaway:3", "abs": true, "compare": "about", "than": "stiction", "tolerance": 1e-6},
                  {"measure": "F_d", "at": "breakaway:3", "compare": "about", "than": "stiction", "tolerance": 1e-6},
                  {"measure": "F_d", "at": "breakaway:4", "compare": "about", "than": {"param": "stiction", "times": -1}, "tolerance": 1e-6},
                  {"measure": "y", "at": "breakaway:3", "compare": "greater", "than": -1e9},
                  {"measure": "p1", "at": "breakaway:3", "compare": "greater", "than": -1e9},
                  {"measure": "p2", "at": "breakaway:3", "compare": "greater", "than": -1e9}]})");
    const LessonVerification v = verifyLesson(l, HS_PRESET_DIR);
    QCOMPARE(v.steps.size(), std::size_t(1));
    const StepVerification& s = v.steps[0];
    for (int k = 0; k < 5; ++k)
        QVERIFY2(s.checks[std::size_t(k)].held,
                 describeCheck(*s.checks[std::size_t(k)].check, s.checks[std::size_t(k)].than).c_str());
    // The values are those of the simulator's own event record, computed here.
    Scenario sc = lessonStepScenario(l, 0, HS_PRESET_DIR).scenario;
    const std::vector<Event> events = eventsOf(sc);
    std::vector<const Event*> breakaways;
    for (const Event& e : events)
        if (e.kind == EventKind::Breakaway)
            breakaways.push_back(&e);
    QVERIFY(breakaways.size() >= 4);
    const Parameters& p = sc.parameters;
    for (int k = 0; k < 4; ++k) {
        const double fd = drivingForceOf(*breakaways[std::size_t(k)], p);
        QVERIFY2(std::abs(std::abs(fd) - p.stiction) <= 1e-6, std::to_string(fd).c_str());
        QVERIFY(std::abs(std::abs(s.checks[std::size_t(k < 3 ? k : 4)].value) - std::abs(fd)) <= 1e-12);
    }
    // The exact state, not a sample: y, p1, p2 of the record.
    QCOMPARE(s.checks[5].value, breakaways[2]->state[Y]);
    QCOMPARE(s.checks[6].value, breakaways[2]->state[P1]);
    QCOMPARE(s.checks[7].value, breakaways[2]->state[P2]);
    // The spring term matters here: p1 - p2 alone is off f_s by K |y| at that breakaway.
    QVERIFY(p.spring * std::abs(breakaways[2]->state[Y]) > 1e-3);
    // Breakaways alternate in direction: the third forward (F_d = +f_s), the fourth backward.
    QVERIFY(drivingForceOf(*breakaways[2], p) > 0 && drivingForceOf(*breakaways[3], p) < 0);
    // A claim of 0.9 f_s at the same instant does not hold.
    const Lesson wrong = hstest::parsedLesson(
        R"({"text": "a", "preset": "default", "set": {"spring": 0.02, "stiction": 0.25}, "run": {"cycles": 6},
        "check": {"measure": "F_d", "at": "breakaway:3", "abs": true, "compare": "about", "than": {"param": "stiction", "times": 0.9}, "tolerance": 1e-6}})");
    const LessonVerification w = verifyLesson(wrong, HS_PRESET_DIR);
    QVERIFY(!w.ok() && !w.malformed());
    QVERIFY(std::abs(w.steps[0].checks[0].than - 0.9 * p.stiction) < 1e-15);
}

void TestLessonEvents::stickAndReversalByTheRules()
{
    // Stick: v reaches 0 with |F_d| <= f_s, and the stuck load's friction is F_d (3.2).
    // Reversal: v reaches 0 with |F_d| > f_s (the load turns at once): w = 0.7 has only reversals.
    const Lesson l = hstest::parsedLesson(R"({"text": "a", "preset": "default", "run": {"cycles": 6},
        "check": [{"measure": "v", "at": "stick:3", "compare": "about", "than": 0, "tolerance": 1e-300},
                  {"measure": "F_d", "at": "stick:3", "abs": true, "compare": "less", "than": "stiction"},
                  {"measure": "friction", "at": "stick:3", "compare": "greater", "than": -1e9},
                  {"measure": "F_d", "at": "stick:3", "compare": "greater", "than": -1e9},
                  {"measure": "stuck", "at": "stick:3", "compare": "about", "than": 1, "tolerance": 1e-300}]},
        {"text": "b", "set": {"omega": 0.7}, "run": {"cycles": 10},
        "check": [{"measure": "v", "at": "reversal:5", "compare": "about", "than": 0, "tolerance": 1e-300},
                  {"measure": "F_d", "at": "reversal:5", "abs": true, "compare": "greater", "than": "stiction"},
                  {"measure": "stick_phases", "compare": "about", "than": 0, "tolerance": 0.5}]})");
    const LessonVerification v = verifyLesson(l, HS_PRESET_DIR);
    QVERIFY(!v.malformed());
    for (const StepVerification& s : v.steps)
        for (const CheckOutcome& c : s.checks)
            QVERIFY2(c.held, (describeCheck(*c.check, c.than) + " measured " + std::to_string(c.value)).c_str());
    QCOMPARE(v.steps[0].checks[2].value, v.steps[0].checks[3].value);
    // And the same instants in the simulator's record, judged here by the rules.
    Scenario sc = lessonStepScenario(l, 1, HS_PRESET_DIR).scenario;
    int reversals = 0;
    for (const Event& e : eventsOf(sc))
        if (e.kind == EventKind::Reversal) {
            ++reversals;
            QCOMPARE(e.state[V], 0.0);
            QVERIFY(std::abs(drivingForceOf(e, sc.parameters)) > sc.parameters.stiction);
        }
    QVERIFY(reversals >= 5);
    // A stick claimed where there is none (|F_d| above f_s at a stick) does not hold.
    const Lesson wrong = hstest::parsedLesson(R"({"text": "a", "preset": "default", "run": {"cycles": 6},
        "check": {"measure": "F_d", "at": "stick:3", "abs": true, "compare": "greater", "than": "stiction"}})");
    QVERIFY(!verifyLesson(wrong, HS_PRESET_DIR).ok());
}

void TestLessonEvents::dwellIsStickToBreakaway()
{
    // The dwell at a stick is the time to its breakaway, both from the simulator's record; over
    // the run the dwells add up to the time stuck (9.4), to the output grid (one step per phase).
    const Lesson l = hstest::parsedLesson(R"({"text": "a", "preset": "default", "run": {"cycles": 6},
        "check": [{"measure": "dwell", "at": "stick:2", "compare": "greater", "than": 0},
                  {"measure": "dwell", "at": "stick:5", "compare": "greater", "than": 0},
                  {"measure": "dwell", "at": "stick:5", "compare": "about", "than": {"at": "stick:3"}, "tolerance": 0.01}]})");
    const LessonVerification v = verifyLesson(l, HS_PRESET_DIR);
    QVERIFY(v.ok());
    Scenario sc = lessonStepScenario(l, 0, HS_PRESET_DIR).scenario;
    const std::vector<Event> events = eventsOf(sc);
    std::vector<double> dwells;
    for (std::size_t k = 0; k < events.size(); ++k)
        if (events[k].kind == EventKind::Stick)
            for (std::size_t j = k + 1; j < events.size(); ++j)
                if (events[j].kind == EventKind::Breakaway) {
                    dwells.push_back(events[j].t - events[k].t);
                    break;
                }
    QVERIFY(dwells.size() >= 5);
    QCOMPARE(v.steps[0].checks[0].value, dwells[1]);
    QCOMPARE(v.steps[0].checks[1].value, dwells[4]);
    // "than": {"at": ...}: the same quantity at another event of the run.
    QCOMPARE(v.steps[0].checks[2].than, dwells[2]);
    QCOMPARE(describeCheck(l.steps[0].checks[2], dwells[2]).substr(0, 45),
             std::string("dwell at stick 5 about the value at stick 3 ("));
    double stuck = 0;
    for (double d : dwells)
        stuck += d;
    const double window = v.steps[0].analysis.windowTo - v.steps[0].analysis.windowFrom;
    QVERIFY(std::abs(stuck - v.steps[0].analysis.stuckFraction * window) <=
            double(dwells.size()) * sc.effectiveOutputStep());
}

void TestLessonEvents::thanAParameter()
{
    // "than" a parameter is its value in the step's own setup, times "times".
    const Lesson l =
        hstest::parsedLesson(R"({"text": "a", "preset": "default", "set": {"stiction": 0.3}, "run": {"cycles": 2},
        "check": [{"measure": "F_d", "at": "breakaway:1", "abs": true, "compare": "about", "than": "stiction", "tolerance": 1e-6},
                  {"measure": "peak_p1", "compare": "greater", "than": {"param": "stiction", "times": 2}}]})");
    const LessonVerification v = verifyLesson(l, HS_PRESET_DIR);
    QCOMPARE(v.steps[0].checks[0].than, 0.3);
    QCOMPARE(v.steps[0].checks[1].than, 0.6);
    QVERIFY(v.steps[0].checks[0].held);
    QCOMPARE(describeCheck(l.steps[0].checks[0], 0.3),
             std::string("|F_d| at breakaway 1 about stiction (0.3) +- 1e-06"));
    QCOMPARE(describeCheck(l.steps[0].checks[1], 0.6), std::string("peak_p1 greater than 2 stiction (0.6)"));
}

void TestLessonEvents::eventBeyondTheRunIsMalformed()
{
    // Six periods of the default servo have 12 breakaways: a 99th is a malformed lesson (exit 2),
    // not a claim that did not hold (exit 1).
    const std::string text = lessonText(R"({"text": "a", "preset": "default", "run": {"cycles": 6},
        "check": {"measure": "F_d", "at": "breakaway:99", "abs": true, "compare": "about", "than": "stiction", "tolerance": 1e-6}})");
    const LessonResult r = parseLesson(text, "t.json");
    QVERIFY(r.error.empty());
    const LessonVerification v = verifyLesson(r.lesson, HS_PRESET_DIR);
    QVERIFY(v.malformed() && !v.ok());
    QVERIFY2(QString::fromStdString(v.steps[0].checks[0].problem).contains("the run has 12 breakaway event(s), not 99"),
             v.steps[0].checks[0].problem.c_str());
    QTemporaryDir tmp;
    const QString file = tmp.filePath("beyond.json");
    QVERIFY(hstest::writeAll(file, QByteArray::fromStdString(text)));
    const hstest::CliRun run = hstest::runCli({"lesson", "--verify", file});
    QCOMPARE(run.exitCode, 2);
    QVERIFY2(run.err.contains("beyond.json step 1: check |F_d| at breakaway 99: at breakaway 99: the run has 12 "
                              "breakaway event(s), not 99 (the lesson is malformed)"),
             run.err.constData());
    QVERIFY(run.out.contains("cannot be evaluated"));
}

void TestLessonEvents::cliFailsAFalseEventClaim()
{
    // tests/lessons/false-breakaway-force.json: |F_d| at breakaway:3 about f_s holds, about 0.9 f_s
    // does not: exit 1, naming it.
    const hstest::CliRun run =
        hstest::runCli({"lesson", "--verify", QString(HS_TEST_LESSON_DIR) + "/false-breakaway-force.json"});
    QCOMPARE(run.exitCode, 1);
    QVERIFY2(run.out.contains("check |F_d| at breakaway 3 about stiction (0.18) +- 1e-06: |F_d| at breakaway 3 = 0.18"),
             run.out.constData());
    QVERIFY(run.out.contains("held\n"));
    QVERIFY(run.out.contains("1 of 2 checks held"));
    QVERIFY2(run.err.contains("false-breakaway-force.json step 1: |F_d| at breakaway 3 about 0.9 stiction (0.162) +- "
                              "1e-06 (measured 0.18)"),
             run.err.constData());
}

void TestLessonEvents::fromLeavesTheStartOut()
{
    // With M = 2 the load starts from rest and the first period's p1 peak is the run's highest;
    // "from": {"cycles": 1} takes the analysis over the periods after it: the highest p1 of the
    // samples from t = 2 pi / w on, computed here from the simulator's own samples.
    const Lesson l =
        hstest::parsedLesson(R"({"text": "a", "preset": "default", "set": {"mass": 2}, "run": {"cycles": 6},
        "check": [{"measure": "peak_p1", "from": {"cycles": 1}, "compare": "greater", "than": 0},
                  {"measure": "whole_cycles", "from": {"cycles": 1}, "compare": "about", "than": 5, "tolerance": 0.5},
                  {"measure": "peak_p1", "from": 20, "compare": "greater", "than": 0},
                  {"measure": "peak_p1", "compare": "greater", "than": {"from": {"cycles": 5}}}]},
        {"text": "b", "set": {"mass": 6}, "check": {"measure": "peak_p1", "from": {"cycles": 1}, "compare": "greater", "than": "previous"}})");
    const LessonVerification v = verifyLesson(l, HS_PRESET_DIR);
    QVERIFY(v.ok());
    Scenario sc = lessonStepScenario(l, 0, HS_PRESET_DIR).scenario;
    Simulator sim(sc.parameters);
    std::vector<Sample> out;
    QVERIFY(sim.runTo(sc.effectiveDuration(), out).status == AdvanceStatus::Ok);
    const double period = 2 * M_PI / sc.parameters.omega;
    double later = 0, all = 0, last = 0;
    for (const Sample& s : out) {
        all = std::max(all, s.p1);
        if (s.t >= period - 1e-9)
            later = std::max(later, s.p1);
        if (s.t >= 5 * period - 1e-9)
            last = std::max(last, s.p1);
    }
    // "than": {"from": ...}: the same measure over another window of the same run.
    QCOMPARE(v.steps[0].checks[3].than, last);
    QCOMPARE(v.steps[0].checks[3].value, all);
    QCOMPARE(v.steps[0].checks[0].value, later);
    QVERIFY(all > later + 0.01); // the start is what "from" leaves out
    QCOMPARE(v.steps[0].analysis.peakP1, all);
    // The previous step is analysed over its own window.
    QCOMPARE(v.steps[1].checks[0].than, later);
    // "from" past the end of the run: malformed.
    const Lesson past = hstest::parsedLesson(R"({"text": "a", "preset": "default", "run": {"cycles": 2},
        "check": {"measure": "peak_p1", "from": {"cycles": 3}, "compare": "greater", "than": 0}})");
    const LessonVerification p = verifyLesson(past, HS_PRESET_DIR);
    QVERIFY(p.malformed());
    QVERIFY2(QString::fromStdString(p.steps[0].checks[0].problem).contains("is not before the end of the run"),
             p.steps[0].checks[0].problem.c_str());
}

QTEST_GUILESS_MAIN(TestLessonEvents)
#include "tst_lesson_events.moc"
