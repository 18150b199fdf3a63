// Guided lessons: the strict reader (every refusal names the step, the key and the reason), the
// chain of step setups, the comparisons, a seek landing on the simulator's own event time, the
// claims of physics a lesson can make (two stick phases per period under the slow sine; more
// stiction, more time stuck) holding and a contradicted claim failing, and `hydroservo-cli lesson`
// on every shipped lesson and on a deliberately wrong one; the choices and their order. The event
// checks are in tst_lesson_events.cpp.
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
    QTest::newRow("format") << R"({"format": "hydroservo-scenario", "version": 1})"
                            << "t.json: format must be \"hydroservo-lesson\"";
    QTest::newRow("version") << R"({"format": "hydroservo-lesson", "version": 2})"
                             << "version must be 1, got 2";
    QTest::newRow("unknown top key") << QString::fromStdString("{" + hstest::kLessonHeader +
                                                               R"("steps": [{"text": "a"}], "level": 3})")
                                     << "unknown key 'level' (allowed: format, version, title, summary, author, steps)";
    QTest::newRow("no steps") << QString::fromStdString("{" + hstest::kLessonHeader + R"("steps": []})")
                              << "steps must be an array of 1 to 64 steps";
    QTest::newRow("step key") << step(R"({"text": "a", "cheque": {}})") << "step 1: unknown key 'cheque'";
    QTest::newRow("no text") << step(R"({"title": "a"})") << "step 1: text is missing";
    QTest::newRow("unknown parameter") << step(R"({"text": "a", "set": {"mas": 2}})")
                                       << "step 1: set: unknown parameter 'mas'";
    QTest::newRow("out of range") << step(R"({"text": "a", "set": {"mass": -1}})") << "step 1: set: mass must be in";
    QTest::newRow("bad choice") << step(R"({"text": "a", "set": {"input": "square"}})") << "step 1: set: ";
    QTest::newRow("run") << step(R"({"text": "a", "run": {"periods": 3}})")
                         << "step 1: run must be {\"cycles\": N} or {\"duration\": T}";
    QTest::newRow("answer out of range")
        << step(R"({"text": "a", "predict": {"question": "q", "choices": ["x", "y"], "answer": 2}})")
        << "step 1: predict: answer must be the index of the right choice, 0 to 1, got 2";
    QTest::newRow("one choice") << step(R"({"text": "a", "predict": {"question": "q", "choices": ["x"], "answer": 0}})")
                                << "choices must be an array of 2 to 8 strings or {\"text\", \"because\"} objects";
    QTest::newRow("unknown measure")
        << step(R"({"text": "a", "check": {"measure": "stick_time", "compare": "less", "than": 1}})")
        << "step 1: check: measure 'stick_time' does not exist (the analysis has: window_from";
    QTest::newRow("compare") << step(R"({"text": "a", "check": {"measure": "peak_p1", "compare": "equal", "than": 1}})")
                             << "compare must be \"greater\", \"less\" or \"about\", got \"equal\"";
    QTest::newRow("about without tolerance")
        << step(R"({"text": "a", "check": {"measure": "peak_p1", "compare": "about", "than": 1}})")
        << "compare \"about\" needs a tolerance > 0";
    QTest::newRow("previous in first step")
        << step(R"({"text": "a", "check": {"measure": "peak_p1", "compare": "less", "than": "previous"}})")
        << "step 1: check: than \"previous\" in the first step";
    QTest::newRow("second check")
        << step(
               R"({"text": "a"}, {"text": "b", "check": [{"measure": "peak_p1", "compare": "less", "than": 1}, {"measure": "peak_p1", "compare": "less"}]})")
        << "step 2: check[2]: than is missing";
    QTest::newRow("event kind") << step(R"({"text": "a", "seek": {"event": "slip", "number": 1}})")
                                << "step 1: seek: event 'slip' is no event kind (one of stick, breakaway, reversal";
    QTest::newRow("event number") << step(R"({"text": "a", "seek": {"event": "stick", "number": 0}})")
                                  << "step 1: seek: number must be a whole number from 1";
    QTest::newRow("seek keys") << step(R"({"text": "a", "seek": {"time": 3, "event": "stick"}})")
                               << "step 1: seek: unknown key 'event'";
    QTest::newRow("duplicate key") << step(R"({"text": "a", "text": "b"})") << "t.json: duplicate key 'text'";
    QTest::newRow("syntax") << "{\"format\": \n \"hydroservo-lesson\",, }"
                            << "t.json: JSON syntax error at line 2, column";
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
    const hstest::CliRun run =
        hstest::runCli({"--cycles", "2", "--csv", QDir::temp().filePath("tst_lesson.csv"), "--summary", "-"});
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
    const Lesson l = hstest::parsedLesson(R"({"text": "a", "set": {"mass": 2}, "run": {"cycles": 3}},
                               {"text": "b", "set": {"coulomb": 0.1}},
                               {"text": "c", "preset": "fig06", "set": {"viscous": 1}},
                               {"text": "d", "run": {"duration": 50}})");
    const ScenarioResult base = loadPreset(HS_PRESET_DIR, "default");
    const ScenarioResult fig06 = loadPreset(HS_PRESET_DIR, "fig06");
    QVERIFY(base.error.empty() && fig06.error.empty());
    const Scenario s1 = lessonStepScenario(l, 1, HS_PRESET_DIR).scenario;
    QCOMPARE(s1.parameters.mass, 2.0); // kept from step 1
    QCOMPARE(s1.parameters.coulomb, 0.1);
    QCOMPARE(s1.cycles, 3.0); // the run of step 1 carries on
    QCOMPARE(s1.parameters.omega, base.scenario.parameters.omega);
    const Scenario s3 = lessonStepScenario(l, 3, HS_PRESET_DIR).scenario;
    QCOMPARE(s3.parameters.mass, fig06.scenario.parameters.mass); // a preset starts afresh
    QCOMPARE(s3.parameters.viscous, 1.0);
    QCOMPARE(s3.duration, 50.0);
    // Settings that break a cross-parameter rule are refused at setup, naming the step.
    const Lesson bad = hstest::parsedLesson(R"({"text": "a", "set": {"coulomb": 0.3, "stiction": 0.2}})");
    const ScenarioResult r = lessonStepScenario(bad, 0, HS_PRESET_DIR);
    QVERIFY2(QString::fromStdString(r.error).startsWith("step 1: the settings give an invalid set"), r.error.c_str());
    QVERIFY(
        QString::fromStdString(
            lessonStepScenario(hstest::parsedLesson(R"({"text": "a", "preset": "nonesuch"})"), 0, HS_PRESET_DIR).error)
            .startsWith("step 1: preset nonesuch"));
}

void TestLesson::setupsAreCheckedBeforeRuns()
{
    // Every step that cannot be set up makes the lesson malformed (the CLI refuses it, exit 2).
    QCOMPARE(
        checkLessonSetups(hstest::parsedLesson(R"({"text": "a"}, {"text": "b", "set": {"mass": 6}})"), HS_PRESET_DIR),
        std::string());
    const std::string unknown = checkLessonSetups(
        hstest::parsedLesson(R"({"text": "a"}, {"text": "b", "preset": "no\u001bne"})"), HS_PRESET_DIR);
    QVERIFY2(QString::fromStdString(unknown).startsWith("step 2: preset no\\x1bne: unknown preset 'no\\x1bne'"),
             unknown.c_str());
    const std::string invalid = checkLessonSetups(
        hstest::parsedLesson(R"({"text": "a", "set": {"coulomb": 0.3, "stiction": 0.2}})"), HS_PRESET_DIR);
    QVERIFY2(QString::fromStdString(invalid).startsWith("step 1: the settings give an invalid set"), invalid.c_str());
    const std::string tooLong =
        checkLessonSetups(hstest::parsedLesson(R"({"text": "a", "run": {"duration": 1e7}})"), HS_PRESET_DIR);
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
    const Lesson l = hstest::parsedLesson(R"({"text": "a", "preset": "default", "run": {"cycles": 6},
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
    const Lesson l = hstest::parsedLesson(R"({"text": "a", "preset": "default", "run": {"cycles": 6}},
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
    const Lesson l = hstest::parsedLesson(
        R"({"text": "a", "preset": "default", "run": {"cycles": 3}, "seek": {"event": "breakaway", "number": 2}})");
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
    const Lesson l = hstest::parsedLesson(
        R"({"text": "a", "preset": "default", "run": {"cycles": 2}, "seek": {"event": "stop_hit", "number": 1}})");
    const LessonVerification v = verifyLesson(l, HS_PRESET_DIR);
    QVERIFY(!v.ok());
    QVERIFY2(QString::fromStdString(v.steps[0].seekProblem).contains("has 0 stop_hit event(s), not 1"),
             v.steps[0].seekProblem.c_str());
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
    QVERIFY(
        hstest::writeAll(file, QByteArray::fromStdString(lessonText(
                                   R"({"text": "a", "check": {"measure": "nope", "compare": "less", "than": 1}})"))));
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
        "predict": {"question": "q", "choices": [{"text": "a", "why": "w"}, "b"], "answer": 0}}]})")
                .error.find("why") != std::string::npos);
    QVERIFY(!hs::parseLesson(R"({"format": "hydroservo-lesson", "version": 1, "title": "x", "steps": [{"text": "t",
        "predict": {"question": "q", "choices": [{"because": "w"}, "b"], "answer": 0}}]})")
                 .error.empty());
}

QTEST_GUILESS_MAIN(TestLesson)
#include "tst_lesson.moc"
