// Guided lessons: the strict reader (every refusal names the step, the key and the reason), the
// chain of step setups, the comparisons, a seek landing on the simulator's own event time, the
// claims of physics a lesson can make (two stick phases per period under the slow sine; more
// stiction, more time stuck) holding and a contradicted claim failing, and `hydroservo-cli lesson`
// on every shipped lesson and on a deliberately wrong one. Event checks ("at": "KIND:N") against
// the stick-slip rules of docs/model.md section 3, judged here on the simulator's own event record:
// |F_d| = f_s at every breakaway (with a spring, so K y counts, and f_s > f_c, so friction is not
// F_d), v = 0 and |F_d| <= f_s at a stick, |F_d| > f_s at a reversal, the dwell from a stick to its
// breakaway; an event beyond the run is a malformed lesson (exit 2), a false claim at an exact
// event fails (exit 1, tests/lessons/false-breakaway-force.json); "from" against the samples.
#include "analysis.hpp"
#include "cli_support.hpp"
#include "lesson.hpp"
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

namespace {

const std::string kHeader = R"("format": "hydroservo-lesson", "version": 1, "title": "T", )";

std::string lessonText(const std::string& steps)
{
    return "{" + kHeader + R"("steps": [)" + steps + "]}";
}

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

Lesson parsed(const std::string& steps)
{
    const LessonResult r = parseLesson(lessonText(steps), "t.json");
    if (!r.error.empty())
        qFatal("lesson refused: %s", r.error.c_str());
    return r.lesson;
}

} // namespace

class TestLesson : public QObject {
    Q_OBJECT
private slots:
    void readsEveryField();
    void choicesAndTheirOrder();
    void refusals_data();
    void refusals();
    void measuresAreTheSummaryPaths();
    void setupChain();
    void setupsAreCheckedBeforeRuns();
    void comparisons();
    void physicsClaimsHold();
    void contradictedClaimFails();
    void seekLandsOnTheEventTime();
    void seekOfAMissingEventFails();
    void cliVerifiesShippedLessons();
    void cliFailsAWrongLesson();
    void cliRefusesAMalformedLesson();
    void cliLists();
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

void TestLesson::readsEveryField()
{
    const LessonResult r = parseLesson(R"({"format": "hydroservo-lesson", "version": 1, "title": "Stick-slip",
        "summary": "S", "author": "A", "steps": [
        {"title": "one", "text": "look", "preset": "default", "set": {"coulomb": 0.1, "input": "step"},
         "run": {"duration": 40}, "predict": {"question": "Q", "choices": ["a", "b", "c"], "answer": 2},
         "check": [{"measure": "stuck_fraction", "compare": "greater", "than": 0.1, "tolerance": 0.01, "claim": "C"}],
         "explain": "E", "seek": {"event": "breakaway", "number": 3}},
        {"text": "two", "run": {"cycles": 4}, "check": {"measure": "velocity.amplitude", "compare": "about", "than": "previous", "tolerance": 0.2},
         "seek": {"time": 12.5}}]})",
                                       "x.json");
    QVERIFY2(r.error.empty(), r.error.c_str());
    const Lesson& l = r.lesson;
    QCOMPARE(l.title, std::string("Stick-slip"));
    QCOMPARE(l.summary, std::string("S"));
    QCOMPARE(l.steps.size(), std::size_t(2));
    const LessonStep& a = l.steps[0];
    QCOMPARE(a.preset, std::string("default"));
    QCOMPARE(a.set.size(), std::size_t(2));
    QCOMPARE(a.set[0].key, std::string("coulomb"));
    QCOMPARE(a.set[0].value, 0.1);
    QCOMPARE(a.set[1].value, 1.0); // "step" is the second choice of input
    QCOMPARE(a.duration, 40.0);
    QVERIFY(a.predict && a.predict->answer == 2 && a.predict->choices.size() == 3);
    QCOMPARE(a.checks.size(), std::size_t(1));
    QCOMPARE(a.checks[0].tolerance, 0.01);
    QCOMPARE(a.checks[0].claim, std::string("C"));
    QVERIFY(a.seek && a.seek->byEvent && a.seek->kind == EventKind::Breakaway && a.seek->number == 3);
    const LessonStep& b = l.steps[1];
    QVERIFY(b.preset.empty());
    QCOMPARE(b.cycles, 4.0);
    QVERIFY(b.checks[0].thanPrevious);
    QCOMPARE(b.checks[0].compare, LessonCompare::About);
    QVERIFY(b.seek && !b.seek->byEvent && b.seek->time == 12.5);
}

void TestLesson::refusals_data()
{
    QTest::addColumn<QString>("text");
    QTest::addColumn<QString>("message");
    const auto step = [](const char* s) { return QString::fromStdString(lessonText(s)); };
    QTest::newRow("format") << R"({"format": "hydroservo-scenario", "version": 1})" << "t.json: format must be \"hydroservo-lesson\"";
    QTest::newRow("version") << R"({"format": "hydroservo-lesson", "version": 2})" << "version must be 1, got 2";
    QTest::newRow("unknown top key") << QString::fromStdString("{" + kHeader + R"("steps": [{"text": "a"}], "level": 3})")
                                     << "unknown key 'level' (allowed: format, version, title, summary, author, steps)";
    QTest::newRow("no steps") << QString::fromStdString("{" + kHeader + R"("steps": []})") << "steps must be an array of 1 to 64 steps";
    QTest::newRow("step key") << step(R"({"text": "a", "cheque": {}})") << "step 1: unknown key 'cheque'";
    QTest::newRow("no text") << step(R"({"title": "a"})") << "step 1: text is missing";
    QTest::newRow("unknown parameter") << step(R"({"text": "a", "set": {"mas": 2}})") << "step 1: set: unknown parameter 'mas'";
    QTest::newRow("out of range") << step(R"({"text": "a", "set": {"mass": -1}})") << "step 1: set: mass must be in";
    QTest::newRow("bad choice") << step(R"({"text": "a", "set": {"input": "square"}})") << "step 1: set: ";
    QTest::newRow("run") << step(R"({"text": "a", "run": {"periods": 3}})") << "step 1: run must be {\"cycles\": N} or {\"duration\": T}";
    QTest::newRow("answer out of range") << step(R"({"text": "a", "predict": {"question": "q", "choices": ["x", "y"], "answer": 2}})")
                                         << "step 1: predict: answer must be the index of the right choice, 0 to 1, got 2";
    QTest::newRow("one choice") << step(R"({"text": "a", "predict": {"question": "q", "choices": ["x"], "answer": 0}})")
                                << "choices must be an array of 2 to 8 strings or {\"text\", \"because\"} objects";
    QTest::newRow("unknown measure") << step(R"({"text": "a", "check": {"measure": "stick_time", "compare": "less", "than": 1}})")
                                     << "step 1: check: measure 'stick_time' does not exist (the analysis has: window_from";
    QTest::newRow("compare") << step(R"({"text": "a", "check": {"measure": "peak_p1", "compare": "equal", "than": 1}})")
                             << "compare must be \"greater\", \"less\" or \"about\", got \"equal\"";
    QTest::newRow("about without tolerance") << step(R"({"text": "a", "check": {"measure": "peak_p1", "compare": "about", "than": 1}})")
                                             << "compare \"about\" needs a tolerance > 0";
    QTest::newRow("previous in first step") << step(R"({"text": "a", "check": {"measure": "peak_p1", "compare": "less", "than": "previous"}})")
                                            << "step 1: check: than \"previous\" in the first step";
    QTest::newRow("second check") << step(R"({"text": "a"}, {"text": "b", "check": [{"measure": "peak_p1", "compare": "less", "than": 1}, {"measure": "peak_p1", "compare": "less"}]})")
                                  << "step 2: check[2]: than is missing";
    QTest::newRow("event kind") << step(R"({"text": "a", "seek": {"event": "slip", "number": 1}})")
                                << "step 1: seek: event 'slip' is no event kind (one of stick, breakaway, reversal";
    QTest::newRow("event number") << step(R"({"text": "a", "seek": {"event": "stick", "number": 0}})")
                                  << "step 1: seek: number must be a whole number from 1";
    QTest::newRow("seek keys") << step(R"({"text": "a", "seek": {"time": 3, "event": "stick"}})") << "step 1: seek: unknown key 'event'";
    QTest::newRow("duplicate key") << step(R"({"text": "a", "text": "b"})") << "t.json: duplicate key 'text'";
    QTest::newRow("syntax") << "{\"format\": \n \"hydroservo-lesson\",, }" << "t.json: JSON syntax error at line 2, column";
}

void TestLesson::refusals()
{
    QFETCH(QString, text);
    QFETCH(QString, message);
    const LessonResult r = parseLesson(text.toStdString(), "t.json");
    QVERIFY2(QString::fromStdString(r.error).contains(message), r.error.c_str());
    QVERIFY(r.lesson.steps.empty());
}

void TestLesson::measuresAreTheSummaryPaths()
{
    // Every measure a check may name is in the CLI's summary, at its dotted path, with its kind.
    const hstest::CliRun run = hstest::runCli({"--cycles", "2", "--csv", QDir::temp().filePath("tst_lesson.csv"), "--summary", "-"});
    QCOMPARE(run.exitCode, 0);
    const QJsonObject analysis = QJsonDocument::fromJson(run.out).object().value("analysis").toObject();
    int paths = 0;
    for (const AnalysisMeasure& m : analysisMeasures()) {
        QJsonValue v = analysis;
        for (const QString& part : QString::fromUtf8(m.path.data(), qsizetype(m.path.size())).split('.'))
            v = v.toObject().value(part);
        QVERIFY2(m.kind == MeasureKind::Flag ? v.isBool() : v.isDouble(), m.path.data());
        ++paths;
    }
    QVERIFY(paths >= 30);
    QVERIFY(findAnalysisMeasure("velocity.phase") && !findAnalysisMeasure("velocity"));
}

void TestLesson::setupChain()
{
    const Lesson l = parsed(R"({"text": "a", "set": {"mass": 2}, "run": {"cycles": 3}},
                               {"text": "b", "set": {"coulomb": 0.1}},
                               {"text": "c", "preset": "fig06", "set": {"viscous": 1}},
                               {"text": "d", "run": {"duration": 50}})");
    const ScenarioResult base = loadPreset(HS_PRESET_DIR, "default");
    const ScenarioResult fig06 = loadPreset(HS_PRESET_DIR, "fig06");
    QVERIFY(base.error.empty() && fig06.error.empty());
    const Scenario s1 = lessonStepScenario(l, 1, HS_PRESET_DIR).scenario;
    QCOMPARE(s1.parameters.mass, 2.0);        // kept from step 1
    QCOMPARE(s1.parameters.coulomb, 0.1);
    QCOMPARE(s1.cycles, 3.0);                 // the run of step 1 carries on
    QCOMPARE(s1.parameters.omega, base.scenario.parameters.omega);
    const Scenario s3 = lessonStepScenario(l, 3, HS_PRESET_DIR).scenario;
    QCOMPARE(s3.parameters.mass, fig06.scenario.parameters.mass); // a preset starts afresh
    QCOMPARE(s3.parameters.viscous, 1.0);
    QCOMPARE(s3.duration, 50.0);
    // Settings that break a cross-parameter rule are refused at setup, naming the step.
    const Lesson bad = parsed(R"({"text": "a", "set": {"coulomb": 0.3, "stiction": 0.2}})");
    const ScenarioResult r = lessonStepScenario(bad, 0, HS_PRESET_DIR);
    QVERIFY2(QString::fromStdString(r.error).startsWith("step 1: the settings give an invalid set"), r.error.c_str());
    QVERIFY(QString::fromStdString(lessonStepScenario(parsed(R"({"text": "a", "preset": "nonesuch"})"), 0, HS_PRESET_DIR).error)
                .startsWith("step 1: preset nonesuch"));
}

void TestLesson::setupsAreCheckedBeforeRuns()
{
    // Every step that cannot be set up makes the lesson malformed (the CLI refuses it, exit 2).
    QCOMPARE(checkLessonSetups(parsed(R"({"text": "a"}, {"text": "b", "set": {"mass": 6}})"), HS_PRESET_DIR), std::string());
    const std::string unknown = checkLessonSetups(parsed(R"({"text": "a"}, {"text": "b", "preset": "no\u001bne"})"), HS_PRESET_DIR);
    QVERIFY2(QString::fromStdString(unknown).startsWith("step 2: preset no\\x1bne: unknown preset 'no\\x1bne'"), unknown.c_str());
    const std::string invalid = checkLessonSetups(parsed(R"({"text": "a", "set": {"coulomb": 0.3, "stiction": 0.2}})"), HS_PRESET_DIR);
    QVERIFY2(QString::fromStdString(invalid).startsWith("step 1: the settings give an invalid set"), invalid.c_str());
    const std::string tooLong = checkLessonSetups(parsed(R"({"text": "a", "run": {"duration": 1e7}})"), HS_PRESET_DIR);
    QVERIFY2(QString::fromStdString(tooLong).contains("step 1: duration 1e+07 / output step"), tooLong.c_str());
    // The shipped lessons all set up.
    for (const QString& f : QDir(HS_LESSON_DIR).entryList({"*.json"}, QDir::Files)) {
        const LessonResult r = loadLessonFile((QString(HS_LESSON_DIR) + "/" + f).toStdString());
        QVERIFY2(r.error.empty(), r.error.c_str());
        QCOMPARE(checkLessonSetups(r.lesson, HS_PRESET_DIR), std::string());
    }
}

void TestLesson::comparisons()
{
    LessonCheck c;
    c.compare = LessonCompare::Greater;
    QVERIFY(checkHolds(c, 2, 1));
    QVERIFY(!checkHolds(c, 1, 1));
    c.tolerance = 0.5;
    QVERIFY(!checkHolds(c, 1.4, 1));
    QVERIFY(checkHolds(c, 1.6, 1));
    c.compare = LessonCompare::Less;
    QVERIFY(checkHolds(c, 0.4, 1));
    QVERIFY(!checkHolds(c, 0.6, 1));
    c.compare = LessonCompare::About;
    QVERIFY(checkHolds(c, 1.5, 1));
    QVERIFY(checkHolds(c, 0.5, 1));
    QVERIFY(!checkHolds(c, 1.51, 1));
    QVERIFY(!checkHolds(c, std::nan(""), 1));
}

void TestLesson::physicsClaimsHold()
{
    // Under the slow sine the piston stops at each reversal of the valve: two stick phases a
    // period, so 2 N in N periods; with no friction at all it never sticks; with more stiction the
    // driving force takes longer to reach it, so more of the run is spent stuck.
    const Lesson l = parsed(R"({"text": "a", "preset": "default", "run": {"cycles": 6},
                                "check": {"measure": "stick_phases", "compare": "about", "than": 12, "tolerance": 0.5}},
                               {"text": "b", "set": {"stiction": 0.3},
                                "check": {"measure": "stuck_fraction", "compare": "greater", "than": "previous"}},
                               {"text": "c", "set": {"coulomb": 0, "stiction": 0},
                                "check": {"measure": "stick_phases", "compare": "about", "than": 0, "tolerance": 0.5}})");
    const LessonVerification v = verifyLesson(l, HS_PRESET_DIR);
    QCOMPARE(v.steps.size(), std::size_t(3));
    QVERIFY(v.ok());
    QCOMPARE(v.steps[0].checks[0].value, 12.0);
    // "previous" is the same measure of the step before.
    QCOMPARE(v.steps[1].checks[0].than, v.steps[0].analysis.stuckFraction);
}

void TestLesson::contradictedClaimFails()
{
    const Lesson l = parsed(R"({"text": "a", "preset": "default", "run": {"cycles": 6}},
                               {"text": "b", "set": {"stiction": 0.3},
                                "check": {"measure": "stuck_fraction", "compare": "less", "than": "previous", "claim": "more stiction, less sticking"}})");
    const LessonVerification v = verifyLesson(l, HS_PRESET_DIR);
    QVERIFY(!v.ok());
    QVERIFY(v.steps[0].ok());
    QVERIFY(!v.steps[1].checks[0].held);
    QVERIFY(v.steps[1].checks[0].value > v.steps[1].checks[0].than);
}

void TestLesson::seekLandsOnTheEventTime()
{
    const Lesson l = parsed(R"({"text": "a", "preset": "default", "run": {"cycles": 3}, "seek": {"event": "breakaway", "number": 2}})");
    const LessonVerification v = verifyLesson(l, HS_PRESET_DIR);
    QVERIFY(v.ok() && v.steps[0].seekTime);
    // The simulator's own event record, from a run made here.
    Scenario s = loadPreset(HS_PRESET_DIR, "default").scenario;
    s.cycles = 3;
    s.duration = 0;
    Simulator sim(s.parameters);
    std::vector<Sample> out;
    QVERIFY(sim.runTo(s.effectiveDuration(), out).status == AdvanceStatus::Ok);
    int n = 0;
    double t = -1;
    for (const Event& e : sim.events())
        if (e.kind == EventKind::Breakaway && ++n == 2) {
            t = e.t;
            break;
        }
    QVERIFY(t > 0);
    QCOMPARE(*v.steps[0].seekTime, t);
}

void TestLesson::seekOfAMissingEventFails()
{
    const Lesson l = parsed(R"({"text": "a", "preset": "default", "run": {"cycles": 2}, "seek": {"event": "stop_hit", "number": 1}})");
    const LessonVerification v = verifyLesson(l, HS_PRESET_DIR);
    QVERIFY(!v.ok());
    QVERIFY2(QString::fromStdString(v.steps[0].seekProblem).contains("has 0 stop_hit event(s), not 1"), v.steps[0].seekProblem.c_str());
}

void TestLesson::cliVerifiesShippedLessons()
{
    QDir dir(HS_LESSON_DIR);
    const QStringList files = dir.entryList({"*.json"}, QDir::Files, QDir::Name);
    QVERIFY2(files.size() >= 8, "at least eight lessons ship");
    QStringList args{"lesson", "--verify"};
    for (const QString& f : files)
        args << dir.filePath(f);
    const hstest::CliRun run = hstest::runCli(args);
    QVERIFY2(run.exitCode == 0, run.err.constData());
    QVERIFY(!run.out.contains("did not hold"));
    QVERIFY(run.out.contains("held"));
    QVERIFY(run.out.contains(QByteArray::number(files.size()) + " lesson(s)"));
}

void TestLesson::cliFailsAWrongLesson()
{
    QTemporaryDir tmp;
    const QString file = tmp.filePath("wrong.json");
    QVERIFY(hstest::writeAll(file, QByteArray::fromStdString(lessonText(
        R"({"text": "a", "preset": "default", "run": {"cycles": 4}},
           {"text": "b", "set": {"mass": 6}, "check": {"measure": "peak_p1", "compare": "less", "than": "previous", "claim": "heavier loads lower the pressure peaks"}})"))));
    const hstest::CliRun run = hstest::runCli({"lesson", "--verify", file});
    QCOMPARE(run.exitCode, 1);
    QVERIFY(run.out.contains("peak_p1 less than the previous step's"));
    QVERIFY(run.out.contains("did not hold"));
    QVERIFY2(run.err.contains("wrong.json step 2: peak_p1 less than"), run.err.constData());
}

void TestLesson::cliRefusesAMalformedLesson()
{
    QTemporaryDir tmp;
    const QString file = tmp.filePath("bad.json");
    QVERIFY(hstest::writeAll(file, QByteArray::fromStdString(lessonText(R"({"text": "a", "check": {"measure": "nope", "compare": "less", "than": 1}})"))));
    const hstest::CliRun run = hstest::runCli({"lesson", "--verify", file});
    QCOMPARE(run.exitCode, 2);
    QVERIFY2(run.err.contains("bad.json: step 1: check: measure 'nope' does not exist"), run.err.constData());
    QCOMPARE(hstest::runCli({"lesson", "--verify", "no-such-lesson"}).exitCode, 2);
    QCOMPARE(hstest::runCli({"lesson"}).exitCode, 2);
}

void TestLesson::cliLists()
{
    // The user folder is searched too: a lesson there is listed beside the shipped ones.
    QTemporaryDir data;
    QVERIFY(QDir(data.path()).mkpath("hydroservo/lessons"));
    QVERIFY(hstest::writeAll(data.filePath("hydroservo/lessons/zz-mine.json"),
                             QByteArray::fromStdString(lessonText(R"({"text": "a"})"))));
    qputenv("XDG_DATA_HOME", data.path().toUtf8());
    const hstest::CliRun run = hstest::runCli({"lesson", "--list"});
    qunsetenv("XDG_DATA_HOME");
    QCOMPARE(run.exitCode, 0);
    QVERIFY(run.out.contains("01-stick-slip"));
    QVERIFY(run.out.contains("What stick-slip is"));
    QVERIFY(run.out.contains("zz-mine"));
}

void TestLesson::choicesAndTheirOrder()
{
    // A choice is a string or {"text", "because"}; the shown order is a permutation fixed by the
    // file's bytes: the same on every read, another for another file.
    const auto lessonText = [](const std::string& title) {
        return R"({"format": "hydroservo-lesson", "version": 1, "title": ")" + title +
               R"(", "steps": [{"text": "t", "predict": {"question": "q", "choices": ["a", {"text": "b", "because": "why b"},
               "c", "d", "e", "f", "g", "h"], "answer": 1}}]})";
    };
    const hs::LessonResult r = hs::parseLesson(lessonText("one"));
    QVERIFY2(r.error.empty(), r.error.c_str());
    const hs::LessonPredict& p = *r.lesson.steps[0].predict;
    QCOMPARE(p.choices[0].text, std::string("a"));
    QCOMPARE(p.choices[0].because, std::string());
    QCOMPARE(p.choices[1].text, std::string("b"));
    QCOMPARE(p.choices[1].because, std::string("why b"));
    const std::vector<std::size_t> order = hs::choiceOrder(r.lesson, 0);
    std::vector<std::size_t> sorted = order;
    std::sort(sorted.begin(), sorted.end());
    QCOMPARE(sorted, (std::vector<std::size_t>{0, 1, 2, 3, 4, 5, 6, 7}));
    QCOMPARE(hs::choiceOrder(hs::parseLesson(lessonText("one")).lesson, 0), order);
    // Over a few files the order changes (8! orders: the same one twice in 20 is unlikely, and it
    // is a fixed outcome of fixed bytes, so this cannot flake).
    int same = 0;
    for (int k = 0; k < 20; ++k)
        same += hs::choiceOrder(hs::parseLesson(lessonText("file " + std::to_string(k))).lesson, 0) == order ? 1 : 0;
    QVERIFY(same <= 1);
    QVERIFY(hs::choiceOrder(r.lesson, 5).empty());
    // A choice object with an unknown key or without text is refused.
    QVERIFY(hs::parseLesson(R"({"format": "hydroservo-lesson", "version": 1, "title": "x", "steps": [{"text": "t",
        "predict": {"question": "q", "choices": [{"text": "a", "why": "w"}, "b"], "answer": 0}}]})").error.find("why") != std::string::npos);
    QVERIFY(!hs::parseLesson(R"({"format": "hydroservo-lesson", "version": 1, "title": "x", "steps": [{"text": "t",
        "predict": {"question": "q", "choices": [{"because": "w"}, "b"], "answer": 0}}]})").error.empty());
}

void TestLesson::eventCheckRefusals_data()
{
    // Unknown kinds and quantities are refused when the lesson is read, with the valid values.
    QTest::addColumn<QString>("check");
    QTest::addColumn<QString>("message");
    QTest::newRow("kind") << R"({"measure": "F_d", "at": "slip:1", "compare": "less", "than": 1})"
                          << "step 1: check: at: 'slip' is no event kind (one of stick, breakaway, reversal, stop, cavitation (or a full event kind: stick, breakaway, reversal, stop_hit, stop_release, cavitation_start, cavitation_end))";
    QTest::newRow("no number") << R"({"measure": "F_d", "at": "breakaway", "compare": "less", "than": 1})"
                               << "step 1: check: at must be \"KIND:N\"";
    QTest::newRow("zero") << R"({"measure": "F_d", "at": "breakaway:0", "compare": "less", "than": 1})"
                          << "at: N must be a whole number from 1 (the first breakaway)";
    QTest::newRow("not a number") << R"({"measure": "F_d", "at": "stick:2.5", "compare": "less", "than": 1})"
                                  << "at: N must be a whole number from 1";
    QTest::newRow("not a string") << R"({"measure": "F_d", "at": 3, "compare": "less", "than": 1})" << "at must be \"KIND:N\"";
    QTest::newRow("quantity") << R"({"measure": "G", "at": "stick:1", "compare": "less", "than": 1})"
                              << "measure 'G' cannot be read at an event (at an event: t, z, y, v, p1, p2, friction, stuck, driving_force, F_d,";
    QTest::newRow("run measure at an event") << R"({"measure": "stuck_fraction", "at": "stick:1", "compare": "less", "than": 1})"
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
    QTest::newRow("than at without at") << R"({"measure": "peak_p1", "compare": "less", "than": {"at": "stick:1"}})"
                                        << "than {\"at\": ...} compares with another event: the check needs its own \"at\"";
    QTest::newRow("than at kind") << R"({"measure": "v", "at": "stick:2", "compare": "less", "than": {"at": "stuck:1"}})"
                                  << "step 1: check: than: at: 'stuck' is no event kind";
    QTest::newRow("than from with at") << R"({"measure": "v", "at": "stick:2", "compare": "less", "than": {"from": 3}})"
                                       << "than {\"from\": ...} compares a measure of the run over another window";
    QTest::newRow("than keys") << R"({"measure": "F_d", "at": "stick:1", "compare": "less", "than": {"param": "stiction", "factor": 2}})"
                               << "step 1: check: than: unknown key 'factor' (allowed: param, times)";
}

void TestLesson::eventCheckRefusals()
{
    QFETCH(QString, check);
    QFETCH(QString, message);
    const LessonResult r = parseLesson(lessonText(R"({"text": "a", "check": )" + check.toStdString() + "}"), "t.json");
    QVERIFY2(QString::fromStdString(r.error).contains(message), r.error.c_str());
    // The CLI refuses it as malformed, before any run, with the same message.
    QTemporaryDir tmp;
    const QString file = tmp.filePath("bad.json");
    QVERIFY(hstest::writeAll(file, QByteArray::fromStdString(lessonText(R"({"text": "a", "check": )" + check.toStdString() + "}"))));
    const hstest::CliRun run = hstest::runCli({"lesson", "--verify", file});
    QCOMPARE(run.exitCode, 2);
    QVERIFY2(run.err.contains(message.toUtf8()), run.err.constData());
}

void TestLesson::forceAtBreakawayIsStiction()
{
    // Breakaway (docs/model.md section 3): the load leaves stuck when |F_d| rises past f_s, so at
    // every breakaway |F_d| = f_s, to the event's bracket (1e-13 in time). A spring makes
    // F_d = p1 - p2 - K y differ from p1 - p2, so the check must read the spring term too.
    const Lesson l = parsed(R"({"text": "a", "preset": "default", "set": {"spring": 0.02, "stiction": 0.25}, "run": {"cycles": 6},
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
        QVERIFY2(s.checks[std::size_t(k)].held, describeCheck(*s.checks[std::size_t(k)].check, s.checks[std::size_t(k)].than).c_str());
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
    const Lesson wrong = parsed(R"({"text": "a", "preset": "default", "set": {"spring": 0.02, "stiction": 0.25}, "run": {"cycles": 6},
        "check": {"measure": "F_d", "at": "breakaway:3", "abs": true, "compare": "about", "than": {"param": "stiction", "times": 0.9}, "tolerance": 1e-6}})");
    const LessonVerification w = verifyLesson(wrong, HS_PRESET_DIR);
    QVERIFY(!w.ok() && !w.malformed());
    QVERIFY(std::abs(w.steps[0].checks[0].than - 0.9 * p.stiction) < 1e-15);
}

void TestLesson::stickAndReversalByTheRules()
{
    // Stick: v reaches 0 with |F_d| <= f_s, and the stuck load's friction is F_d (3.2).
    // Reversal: v reaches 0 with |F_d| > f_s (the load turns at once): w = 0.7 has only reversals.
    const Lesson l = parsed(R"({"text": "a", "preset": "default", "run": {"cycles": 6},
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
    const Lesson wrong = parsed(R"({"text": "a", "preset": "default", "run": {"cycles": 6},
        "check": {"measure": "F_d", "at": "stick:3", "abs": true, "compare": "greater", "than": "stiction"}})");
    QVERIFY(!verifyLesson(wrong, HS_PRESET_DIR).ok());
}

void TestLesson::dwellIsStickToBreakaway()
{
    // The dwell at a stick is the time to its breakaway, both from the simulator's record; over
    // the run the dwells add up to the time stuck (9.4), to the output grid (one step per phase).
    const Lesson l = parsed(R"({"text": "a", "preset": "default", "run": {"cycles": 6},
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
    QCOMPARE(describeCheck(l.steps[0].checks[2], dwells[2]).substr(0, 45), std::string("dwell at stick 5 about the value at stick 3 ("));
    double stuck = 0;
    for (double d : dwells)
        stuck += d;
    const double window = v.steps[0].analysis.windowTo - v.steps[0].analysis.windowFrom;
    QVERIFY(std::abs(stuck - v.steps[0].analysis.stuckFraction * window) <= double(dwells.size()) * sc.effectiveOutputStep());
}

void TestLesson::thanAParameter()
{
    // "than" a parameter is its value in the step's own setup, times "times".
    const Lesson l = parsed(R"({"text": "a", "preset": "default", "set": {"stiction": 0.3}, "run": {"cycles": 2},
        "check": [{"measure": "F_d", "at": "breakaway:1", "abs": true, "compare": "about", "than": "stiction", "tolerance": 1e-6},
                  {"measure": "peak_p1", "compare": "greater", "than": {"param": "stiction", "times": 2}}]})");
    const LessonVerification v = verifyLesson(l, HS_PRESET_DIR);
    QCOMPARE(v.steps[0].checks[0].than, 0.3);
    QCOMPARE(v.steps[0].checks[1].than, 0.6);
    QVERIFY(v.steps[0].checks[0].held);
    QCOMPARE(describeCheck(l.steps[0].checks[0], 0.3), std::string("|F_d| at breakaway 1 about stiction (0.3) +- 1e-06"));
    QCOMPARE(describeCheck(l.steps[0].checks[1], 0.6), std::string("peak_p1 greater than 2 stiction (0.6)"));
}

void TestLesson::eventBeyondTheRunIsMalformed()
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
    QVERIFY2(run.err.contains("beyond.json step 1: check |F_d| at breakaway 99: at breakaway 99: the run has 12 breakaway event(s), not 99 (the lesson is malformed)"),
             run.err.constData());
    QVERIFY(run.out.contains("cannot be evaluated"));
}

void TestLesson::cliFailsAFalseEventClaim()
{
    // tests/lessons/false-breakaway-force.json: |F_d| at breakaway:3 about f_s holds, about 0.9 f_s
    // does not: exit 1, naming it.
    const hstest::CliRun run = hstest::runCli({"lesson", "--verify", QString(HS_TEST_LESSON_DIR) + "/false-breakaway-force.json"});
    QCOMPARE(run.exitCode, 1);
    QVERIFY2(run.out.contains("check |F_d| at breakaway 3 about stiction (0.18) +- 1e-06: |F_d| at breakaway 3 = 0.18"), run.out.constData());
    QVERIFY(run.out.contains("held\n"));
    QVERIFY(run.out.contains("1 of 2 checks held"));
    QVERIFY2(run.err.contains("false-breakaway-force.json step 1: |F_d| at breakaway 3 about 0.9 stiction (0.162) +- 1e-06 (measured 0.18)"),
             run.err.constData());
}

void TestLesson::fromLeavesTheStartOut()
{
    // With M = 2 the load starts from rest and the first period's p1 peak is the run's highest;
    // "from": {"cycles": 1} takes the analysis over the periods after it: the highest p1 of the
    // samples from t = 2 pi / w on, computed here from the simulator's own samples.
    const Lesson l = parsed(R"({"text": "a", "preset": "default", "set": {"mass": 2}, "run": {"cycles": 6},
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
    const Lesson past = parsed(R"({"text": "a", "preset": "default", "run": {"cycles": 2},
        "check": {"measure": "peak_p1", "from": {"cycles": 3}, "compare": "greater", "than": 0}})");
    const LessonVerification p = verifyLesson(past, HS_PRESET_DIR);
    QVERIFY(p.malformed());
    QVERIFY2(QString::fromStdString(p.steps[0].checks[0].problem).contains("is not before the end of the run"), p.steps[0].checks[0].problem.c_str());
}

QTEST_GUILESS_MAIN(TestLesson)
#include "tst_lesson.moc"
