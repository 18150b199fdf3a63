// Guided lessons in the GUI (issue 11): the lesson panel walks a lesson step by step (the step on
// show, the prediction's answer hidden until the run, the checks shown equal to the model's own
// verifyLessonStep of that step, the cursor on the seek's event at its exact time), Back, Next,
// Restart and "Let me explore", a step left while running is cancelled, a malformed lesson file is
// refused with the reader's message and changes nothing; the marks' instruments read the history;
// the lab report holds each step's text, prediction, measured values, checks and a figure, as HTML
// and as PDF.
#include "controls/marksreadout.hpp"
#include "gui_support.hpp"
#include "lesson.hpp"
#include "lesson/lessonpanel.hpp"
#include "lesson/lessonreport.hpp"
#include "lesson/lessonsession.hpp"
#include "lesson/lessontext.hpp"
#include "lesson/lessonui.hpp"
#include "mainwindow.hpp"
#include "controls/controlbar.hpp"
#include "sim/eventlog.hpp"
#include "sim/simcontroller.hpp"
#include "timeline/timecursor.hpp"
#include "units/displayunits.hpp"

#include <QAbstractButton>
#include <QAction>
#include <QButtonGroup>
#include <QDate>
#include <QLineEdit>
#include <QPlainTextEdit>
#include <QTextBlock>
#include <QTextDocument>
#include <QDockWidget>
#include <QFile>
#include <QMenu>
#include <QMenuBar>
#include <QProcess>
#include <QPushButton>
#include <QTemporaryDir>
#include <QSignalSpy>
#include <QTest>

#include <fstream>

namespace {

const std::filesystem::path presetDir = HS_PRESET_DIR;
const QString lessonFile = QStringLiteral(HS_LESSON_DIR "/01-stick-slip.json");

hs::Lesson readLesson()
{
    const hs::LessonResult r = hs::loadLessonFile(lessonFile.toStdString());
    if (!r.error.empty())
        qFatal("lesson: %s", r.error.c_str());
    return r.lesson;
}

// Wait for the step on show to finish its run (and its verification).
bool waitDone(const hsui::LessonSession& session)
{
    const bool ended =
        QTest::qWaitFor([&session] { return session.state() != hsui::LessonSession::State::Running; }, 90000);
    return ended && session.state() == hsui::LessonSession::State::Done;
}

// The session alone, as the main window's LessonUi makes it: on a controller (the default preset)
// and a time cursor, with a host that loads a step's scenario into the controller, paused, and
// holds the max-speed switch (the control bar's action in the window).
struct StandaloneSession {
    hsui::SimController controller;
    hsui::TimeCursor cursor{controller};
    bool maxSpeed = false;
    hsui::LessonSession session{controller, cursor,
                                hsui::LessonHost{[this](const hs::Scenario& s) {
                                                     controller.loadScenario(s);
                                                     controller.setRunning(false);
                                                 },
                                                 [this](bool on) {
                                                     maxSpeed = on;
                                                     controller.setMaxSpeed(on);
                                                 }},
                                presetDir};
    StandaloneSession() { controller.loadScenario(hstest::defaultPreset()); }
};

} // namespace

class TestLessonGui : public QObject {
    Q_OBJECT
private slots:
    void walkLesson();
    void stepWithoutItsPreviousRun();
    void leavingCancels();
    void malformedLessonChangesNothing();
    void marksReadout();
    void report();
    void studentsOwnWork();
    void commandLineRefusesBadLesson_data();
    void commandLineRefusesBadLesson();
};

void TestLessonGui::walkLesson()
{
    hsui::MainWindow w(hstest::testOptions(false));
    w.show();
    hsui::LessonSession& session = w.lessons().session();
    hsui::LessonPanel& panel = w.lessons().panel();
    const hs::Lesson lesson = readLesson();
    QVERIFY(!session.isOpen());
    QVERIFY(!w.lessons().reportAction()->isEnabled());

    // Help > Lessons lists the shipped lessons, then "Open lesson file...".
    QMenu* menu = nullptr;
    for (QMenu* m : w.menuBar()->findChildren<QMenu*>())
        if (m->title() == QStringLiteral("&Lessons"))
            menu = m;
    QVERIFY(menu);
    emit menu->aboutToShow();
    QStringList entries;
    for (QAction* a : menu->actions())
        if (!a->isSeparator())
            entries << a->text();
    QCOMPARE(entries.size(), 9);
    QVERIFY(entries.front().startsWith(QStringLiteral("01-stick-slip - What stick-slip is")));
    QCOMPARE(entries.back(), QStringLiteral("&Open lesson file..."));

    // Opened: step 1 on show, the panel's tab shown, the answer hidden.
    QCOMPARE(w.lessons().open(lessonFile), QString());
    QVERIFY(w.lessons().dock().isVisible());
    QVERIFY(w.lessons().reportAction()->isEnabled());
    QCOMPARE(session.stepIndex(), std::size_t{0});
    QCOMPARE(panel.headingText(), QStringLiteral("Step 1 of 2: %1").arg(QString::fromStdString(lesson.steps[0].title)));
    QCOMPARE(panel.stepText(), QString::fromStdString(lesson.steps[0].text));
    QVERIFY(!panel.resultsVisible());
    QVERIFY(panel.answerText().isEmpty());
    QVERIFY(!panel.backButton()->isEnabled());
    QVERIFY(panel.nextButton()->isEnabled());
    QCOMPARE(panel.choices()->buttons().size(), 3);

    // The student predicts "Once per period" (wrong), then runs.
    panel.choices()->button(1)->click();
    QCOMPARE(session.prediction(0), std::optional<int>(1));
    panel.runButton()->click();
    QCOMPARE(session.state(), hsui::LessonSession::State::Running);
    QVERIFY(!panel.resultsVisible()); // the answer only after the run
    QVERIFY(!panel.runButton()->isEnabled());
    QVERIFY(waitDone(session));

    // The checks shown are the model's verification of the step, value for value.
    const hs::StepVerification expected = hs::verifyLessonStep(lesson, 0, presetDir, nullptr);
    QVERIFY(expected.ok());
    const hs::StepVerification* shown = session.verification(0);
    QVERIFY(shown);
    QCOMPARE(shown->checks.size(), expected.checks.size());
    QStringList lines;
    for (std::size_t k = 0; k < expected.checks.size(); ++k) {
        QCOMPARE(shown->checks[k].value, expected.checks[k].value);
        QCOMPARE(shown->checks[k].held, expected.checks[k].held);
        lines << hsui::checkLine(expected.checks[k]);
    }
    QCOMPARE(panel.checkTexts(), lines);
    QVERIFY(panel.checkTexts().front().startsWith(QStringLiteral("held: ")));
    QVERIFY(panel.resultsVisible());
    QVERIFY(panel.answerText().contains(QStringLiteral("You predicted: Once per period")));
    QVERIFY(panel.answerText().contains(QString::fromStdString(lesson.steps[0].predict->choices[2].text)));
    QCOMPARE(panel.explanationText(), QString::fromStdString(lesson.steps[0].explain));
    // Once run, the prediction stays as it was.
    session.setPrediction(2);
    QCOMPARE(session.prediction(0), std::optional<int>(1));

    // The simulation has the step's setup, paused with the cursor on stick 3 at its exact time.
    const hs::ScenarioResult setup = hs::lessonStepScenario(lesson, 0, presetDir);
    QCOMPARE(w.controller().parameters(), setup.scenario.parameters);
    QVERIFY(!w.controller().isRunning());
    QVERIFY(!w.controlBar().maxSpeedAction()->isChecked());
    QVERIFY(expected.seekTime);
    QCOMPARE(w.timeCursor().time(), *expected.seekTime);
    QVERIFY(w.timeCursor().eventIndex());
    QCOMPARE(w.controller().events().at(*w.timeCursor().eventIndex()).event.kind, hs::EventKind::Stick);
    QVERIFY(panel.seekText().contains(QStringLiteral("stick 3")));
    // The run held at the step's length, as the verification's run: the same samples.
    const double length = setup.scenario.effectiveDuration();
    QVERIFY2(w.controller().history().back().t <= length + 1e-9 * length,
             qPrintable(
                 QStringLiteral("%1 > %2").arg(w.controller().history().back().t, 0, 'g', 17).arg(length, 0, 'g', 17)));
    QVERIFY(w.controller().history().back().t >= length - setup.scenario.effectiveOutputStep());
    QCOMPARE(w.controller().history().size(), session.samples(0).size());
    QCOMPARE(w.controller().history().back().v, session.samples(0).back().v);

    // Next: step 2, not run; its check against "previous" uses step 1's run.
    panel.nextButton()->click();
    QCOMPARE(session.stepIndex(), std::size_t{1});
    QVERIFY(panel.headingText().startsWith(QStringLiteral("Step 2 of 2")));
    QVERIFY(!panel.resultsVisible());
    QVERIFY(!panel.nextButton()->isEnabled());
    panel.runButton()->click();
    QVERIFY(waitDone(session));
    const hs::StepVerification expected2 = hs::verifyLessonStep(lesson, 1, presetDir, &expected);
    QVERIFY(expected2.ok());
    QCOMPARE(session.verification(1)->checks.size(), expected2.checks.size());
    QVERIFY(expected2.checks.size() >= 2);
    for (std::size_t k = 0; k < expected2.checks.size(); ++k) {
        QCOMPARE(session.verification(1)->checks[k].value, expected2.checks[k].value);
        QCOMPARE(session.verification(1)->checks[k].than, expected2.checks[k].than);
        QVERIFY(session.verification(1)->checks[k].held);
    }
    QCOMPARE(w.timeCursor().time(), *expected2.seekTime);
    QVERIFY(panel.answerText().contains(QStringLiteral("No prediction given")));

    // Back: step 1 with its results as they were.
    panel.backButton()->click();
    QCOMPARE(session.stepIndex(), std::size_t{0});
    QVERIFY(panel.resultsVisible());
    QCOMPARE(panel.checkTexts(), lines);

    // Restart: step 1, nothing predicted or run.
    panel.restartButton()->click();
    QCOMPARE(session.stepIndex(), std::size_t{0});
    QVERIFY(!session.hasRun(0) && !session.hasRun(1));
    QVERIFY(!session.prediction(0));
    QVERIFY(!panel.resultsVisible());
    for (QAbstractButton* b : panel.choices()->buttons())
        QVERIFY(!b->isChecked() && b->isEnabled());

    // Let me explore (step 2, not run): the lesson closes, the simulation runs with step 2's setup.
    session.next();
    panel.exploreButton()->click();
    QVERIFY(!session.isOpen());
    QVERIFY(!w.lessons().reportAction()->isEnabled());
    QCOMPARE(w.controller().parameters(), hs::lessonStepScenario(lesson, 1, presetDir).scenario.parameters);
    QVERIFY(w.controller().isRunning());
    QVERIFY(!panel.runButton()->isEnabled());

    // With no lesson open the panel offers the first lesson.
    QVERIFY(panel.startButton()->isVisibleTo(&panel));
    panel.startButton()->click();
    QVERIFY(session.isOpen());
    QCOMPARE(session.name(), QStringLiteral("01-stick-slip"));
    QVERIFY(!panel.startButton()->isVisibleTo(&panel));
}

void TestLessonGui::stepWithoutItsPreviousRun()
{
    // Step 2 run first: its "previous" check is measured against step 1 verified on the side.
    StandaloneSession standalone;
    hsui::LessonSession& session = standalone.session;
    const hs::Lesson lesson = readLesson();
    QCOMPARE(session.openFile(lessonFile.toStdString()), QString());
    session.goTo(1);
    session.run();
    QVERIFY(waitDone(session));
    const hs::StepVerification first = hs::verifyLessonStep(lesson, 0, presetDir, nullptr);
    const hs::StepVerification expected = hs::verifyLessonStep(lesson, 1, presetDir, &first);
    QCOMPARE(session.verification(1)->checks[1].than, expected.checks[1].than);
    QVERIFY(session.verification(1)->ok());
    QVERIFY(!session.hasRun(0));
}

void TestLessonGui::leavingCancels()
{
    StandaloneSession standalone;
    hsui::LessonSession& session = standalone.session;
    hsui::SimController& controller = standalone.controller;
    QCOMPARE(session.openFile(lessonFile.toStdString()), QString());
    session.run();
    QCOMPARE(session.state(), hsui::LessonSession::State::Running);
    QVERIFY(standalone.maxSpeed);
    session.next();
    QCOMPARE(session.stepIndex(), std::size_t{1});
    QCOMPARE(session.state(), hsui::LessonSession::State::NotRun);
    QVERIFY(!standalone.cursor.seekPending());
    QVERIFY(!standalone.maxSpeed);
    QVERIFY(!controller.isRunning());
    // A result of the cancelled run arriving late is dropped. Leaving joined the verification's
    // thread, whose last act is to post its result: deliver every posted event, that result
    // among them (the GUI's run, paused, has nothing more to report to the session).
    QCoreApplication::sendPostedEvents();
    QVERIFY(!session.hasRun(0));
    QCOMPARE(session.state(), hsui::LessonSession::State::NotRun);
    // A reset during the run ends the step: it failed, saying why, and nothing waits on.
    session.run();
    controller.reset();
    QCOMPARE(session.state(), hsui::LessonSession::State::Failed);
    QVERIFY(session.failure().contains(QStringLiteral("reset")));
    QVERIFY(!standalone.cursor.seekPending());
    QVERIFY(!standalone.maxSpeed);
    // The failure joined the verification's thread too: its posted result, delivered, changes nothing.
    QCoreApplication::sendPostedEvents();
    QCOMPARE(session.state(), hsui::LessonSession::State::Failed);
    QVERIFY(!session.hasRun(1));
    // Closing while running leaves nothing running either.
    session.run();
    session.close();
    QVERIFY(!session.isOpen());
    QVERIFY(!standalone.cursor.seekPending());
    QVERIFY(!controller.isRunning());
}

void TestLessonGui::malformedLessonChangesNothing()
{
    hsui::MainWindow w(hstest::testOptions(false));
    hsui::LessonSession& session = w.lessons().session();
    QCOMPARE(w.lessons().open(lessonFile), QString());
    session.next();
    const hs::Parameters before = w.controller().parameters();

    // Step 2 has a key the format does not know.
    QTemporaryDir dir;
    const QString bad = dir.filePath(QStringLiteral("bad.json"));
    {
        std::ofstream out(bad.toStdString());
        out << R"({"format": "hydroservo-lesson", "version": 1, "title": "Bad", "steps": [
                  {"title": "one", "text": "fine", "run": {"cycles": 2}},
                  {"title": "two", "text": "not fine", "colour": "red"}]})";
    }
    const QString error = w.lessons().open(bad);
    QVERIFY2(error.contains(QStringLiteral("step 2")) && error.contains(QStringLiteral("colour")), qPrintable(error));
    // The lesson open before is still open at its step; the simulation is unchanged.
    QVERIFY(session.isOpen());
    QCOMPARE(session.name(), QStringLiteral("01-stick-slip"));
    QCOMPARE(session.stepIndex(), std::size_t{1});
    QCOMPARE(w.controller().parameters(), before);
    // A name that is not a lesson: the message lists the lessons there are.
    const QString missing = w.lessons().open(QStringLiteral("no-such-lesson"));
    QVERIFY2(missing.contains(QStringLiteral("01-stick-slip")), qPrintable(missing));
    QVERIFY(session.isOpen());
}

void TestLessonGui::marksReadout()
{
    hsui::MainWindow w(hstest::testOptions(false));
    w.controller().setMaxSpeed(true);
    w.controller().setRunning(true);
    QTRY_VERIFY_WITH_TIMEOUT(!w.controller().history().empty() && w.controller().history().back().t >= 60, 60000);
    w.controller().setRunning(false);
    hsui::TimeCursor& cursor = w.timeCursor();
    hsui::MarksReadout& readout = w.marksReadout();
    QVERIFY(readout.stopwatchText().contains(QStringLiteral("needs both marks")));

    const double t1 = 20.3, t2 = 47.9;
    cursor.seek(t1);
    cursor.setMark(1);
    cursor.seek(t2);
    cursor.setMark(2);
    const hsui::History& history = w.controller().history();
    const hs::Sample& s1 = history.at(history.nearest(t1));
    const hs::Sample& s2 = history.at(history.nearest(t2));
    const hsui::MarkReadings r = hsui::readMarks(history, w.controller().events(), cursor.mark(1), cursor.mark(2));
    QCOMPARE(*r.dt(), t2 - t1);
    const auto& specs = hsui::markSignals();
    QCOMPARE(specs.size(), std::size_t{6});
    for (std::size_t s = 0; s < specs.size(); ++s) {
        QCOMPARE(r.values[s][0], specs[s]->read(s1));
        QCOMPARE(r.values[s][1], specs[s]->read(s2));
        QCOMPARE(*r.difference(s), specs[s]->read(s2) - specs[s]->read(s1));
        // Shown in the dock as read (nondimensional units).
        QCOMPARE(readout.cellText(s, 0), QString::number(specs[s]->read(s1), 'g', 4));
        QCOMPARE(readout.cellText(s, 2), QString::number(specs[s]->read(s2) - specs[s]->read(s1), 'g', 4));
    }
    QCOMPARE(QString::fromLatin1(specs[0]->key.data()), QStringLiteral("v"));
    QVERIFY2(readout.stopwatchText().contains(hsui::formatDisplay(t2 - t1) + QStringLiteral(" T_c")),
             qPrintable(readout.stopwatchText()));
    QVERIFY(!readout.stopwatchText().contains(QStringLiteral(" s")));

    // A mark on an event reads the event's exact state: v = 0 at a stick; the stopwatch from a stick
    // to the next breakaway is the stick phase's dwell time.
    const hsui::EventLog& events = w.controller().events();
    const std::size_t stick = *events.nth(hs::EventKind::Stick, 3);
    std::size_t breakaway = stick;
    while (events.at(breakaway).event.kind != hs::EventKind::Breakaway)
        ++breakaway; // the breakaway that ends this stick phase
    cursor.seekEvent(stick);
    cursor.setMark(1);
    cursor.seekEvent(breakaway);
    cursor.setMark(2);
    const hsui::MarkReadings dwell = hsui::readMarks(history, events, cursor.mark(1), cursor.mark(2));
    QCOMPARE(*dwell.dt(), events.at(breakaway).event.t - events.at(stick).event.t);
    QVERIFY(*dwell.dt() > 0);
    QCOMPARE(dwell.values[0][0], events.at(stick).sample.v);
    QCOMPARE(dwell.values[0][0], 0.0);
    QCOMPARE(dwell.values[5][1], events.at(breakaway).sample.drivingForce);
    QCOMPARE(readout.cellText(0, 0), QStringLiteral("0"));

    // Physical units: the stopwatch also in seconds, the values scaled.
    w.controlBar().physicalUnitsAction()->setChecked(true);
    const double seconds = *dwell.dt() * w.units().timeFactor();
    QVERIFY2(readout.stopwatchText().contains(hsui::formatDisplay(seconds) + QStringLiteral(" s")),
             qPrintable(readout.stopwatchText()));
    QCOMPARE(readout.cellText(2, 1),
             QString::number(events.at(breakaway).sample.p1 * w.units().factor(*specs[2]), 'g', 4));
    // A reset clears the marks and the readout.
    w.controller().reset();
    QTRY_VERIFY(readout.stopwatchText().contains(QStringLiteral("needs both marks")));
    QCOMPARE(readout.cellText(0, 0), QStringLiteral("-"));
}

void TestLessonGui::studentsOwnWork()
{
    // The choices in the lesson's fixed order; after the run a verdict for every choice, the
    // student's wrong one marked; the student's name, date and explanation kept through Next,
    // Back and Restart and printed in the report; the report's figures in their own ratio.
    hsui::MainWindow w(hstest::testOptions(false));
    hsui::LessonSession& session = w.lessons().session();
    hsui::LessonPanel& panel = w.lessons().panel();
    const hs::Lesson lesson = readLesson();
    QCOMPARE(w.lessons().open(lessonFile), QString());
    const hs::LessonPredict& predict = *lesson.steps[0].predict;
    const std::vector<std::size_t> order = hs::choiceOrder(session.lesson(), 0);
    std::vector<int> expected(order.begin(), order.end());
    QCOMPARE(panel.shownChoices(), expected);
    QVERIFY(panel.verdictTexts().isEmpty()); // nothing said before the run
    QCOMPARE(panel.dateField()->text(), QDate::currentDate().toString(Qt::ISODate));

    QTest::keyClicks(panel.nameField(), QStringLiteral("Ada Student"));
    QCOMPARE(session.studentName(), QStringLiteral("Ada Student"));
    panel.explanationField()->setPlainText(QStringLiteral("The force must build up to f_s again."));
    const int wrong = predict.answer == 0 ? 1 : 0;
    panel.choices()->button(wrong)->click();
    panel.runButton()->click();
    QVERIFY(waitDone(session));
    const QStringList verdicts = panel.verdictTexts();
    QCOMPARE(verdicts.size(), qsizetype(predict.choices.size()));
    for (qsizetype k = 0; k < verdicts.size(); ++k) {
        const int index = expected[static_cast<std::size_t>(k)];
        QVERIFY(verdicts[k].contains(index == predict.answer ? QStringLiteral("Right.") : QStringLiteral("Wrong.")));
        QCOMPARE(verdicts[k].contains(QStringLiteral("Your choice.")), index == wrong);
    }
    QVERIFY(panel.answerText().contains(QStringLiteral("Wrong")));
    QVERIFY(panel.answerText().contains(QStringLiteral("The cursor is on the evidence")));

    panel.nextButton()->click();
    QVERIFY(panel.explanationField()->toPlainText().isEmpty());
    panel.explanationField()->setPlainText(QStringLiteral("Without friction nothing holds it."));
    panel.backButton()->click();
    QCOMPARE(panel.explanationField()->toPlainText(), QStringLiteral("The force must build up to f_s again."));
    panel.restartButton()->click();
    QCOMPARE(session.prediction(0), std::nullopt);
    QCOMPARE(session.explanation(1), QStringLiteral("Without friction nothing holds it."));
    QCOMPARE(panel.nameField()->text(), QStringLiteral("Ada Student"));
    panel.choices()->button(wrong)->click();
    session.run();
    QVERIFY(waitDone(session));

    const QString html = hsui::lessonReportHtml(session);
    QVERIFY(html.contains(QStringLiteral("Ada Student")));
    QVERIFY(html.contains(QDate::currentDate().toString(Qt::ISODate)));
    QVERIFY(html.contains(QStringLiteral("The force must build up to f_s again.")));
    QVERIFY(html.contains(QStringLiteral("Without friction nothing holds it.")));
    QVERIFY(html.contains(QStringLiteral("[your choice]")));
    for (const hs::LessonChoice& c : predict.choices)
        QVERIFY(html.contains(QString::fromStdString(c.text).toHtmlEscaped()));
    // Every figure of the document is shown in the ratio it is drawn in (no stretched image).
    const hsui::ReportSnapshot snapshot = hsui::reportSnapshot(session);
    QCOMPARE(snapshot.figures.size(), std::size_t{1});
    QTextDocument document;
    document.setHtml(snapshot.html);
    int images = 0;
    for (QTextBlock b = document.begin(); b != document.end(); b = b.next())
        for (auto it = b.begin(); !it.atEnd(); ++it)
            if (const QTextImageFormat f = it.fragment().charFormat().toImageFormat(); f.isValid()) {
                ++images;
                QVERIFY(f.width() > 0 && f.height() > 0);
                QCOMPARE(f.width() / f.height(), 1000.0 / 700.0);
            }
    QCOMPARE(images, 1);
}

void TestLessonGui::report()
{
    hsui::MainWindow w(hstest::testOptions(false));
    hsui::LessonSession& session = w.lessons().session();
    const hs::Lesson lesson = readLesson();
    QTemporaryDir dir;
    // Nothing open: nothing written.
    QVERIFY(!w.lessons().exportReport(dir.filePath(QStringLiteral("none.html"))).ok);
    QVERIFY(!QFile::exists(dir.filePath(QStringLiteral("none.html"))));

    QCOMPARE(w.lessons().open(lessonFile), QString());
    session.setPrediction(2);
    session.run();
    QVERIFY(waitDone(session));
    session.next();
    session.setPrediction(0);
    session.run();
    QVERIFY(waitDone(session));

    const QString htmlPath = dir.filePath(QStringLiteral("report.html"));
    const hsui::ExportResult html = w.lessons().exportReport(htmlPath);
    QVERIFY2(html.ok, qPrintable(html.message));
    QFile htmlFile(htmlPath);
    QVERIFY(htmlFile.open(QIODevice::ReadOnly));
    const QString text = QString::fromUtf8(htmlFile.readAll());
    for (std::size_t i = 0; i < lesson.steps.size(); ++i) {
        const hs::LessonStep& step = lesson.steps[i];
        QVERIFY(text.contains(QString::fromStdString(step.text).toHtmlEscaped()));
        QVERIFY(text.contains(QString::fromStdString(step.explain).toHtmlEscaped()));
        QVERIFY(text.contains(
            hsui::predictionLine(*step.predict, session.prediction(i), session.verification(i)->seekTime.has_value())
                .toHtmlEscaped()));
        for (const hs::CheckOutcome& c : session.verification(i)->checks)
            QVERIFY(text.contains(hsui::checkLine(c).toHtmlEscaped()));
    }
    QVERIFY(text.contains(QStringLiteral("You predicted: Twice per period")));
    QVERIFY(text.contains(QStringLiteral("measured 20")));
    QCOMPARE(text.count(QStringLiteral("<img src=\"data:image/png;base64,")), 2);

    const QString pdfPath = dir.filePath(QStringLiteral("report.pdf"));
    const hsui::ExportResult pdf = w.lessons().exportReport(pdfPath);
    QVERIFY2(pdf.ok, qPrintable(pdf.message));
    QFile pdfFile(pdfPath);
    QVERIFY(pdfFile.open(QIODevice::ReadOnly));
    const QByteArray bytes = pdfFile.readAll();
    QVERIFY(bytes.size() > 10000); // two figures
    QVERIFY(bytes.startsWith("%PDF"));

    // As the menu does it: on a thread of its own; the same document.
    const QString backgroundPath = dir.filePath(QStringLiteral("background.html"));
    QSignalSpy finished(&w.lessons(), &hsui::LessonUi::reportFinished);
    QVERIFY(w.lessons().exportReportInBackground(backgroundPath));
    QVERIFY(w.lessons().reportBusy());
    QVERIFY(!w.lessons().exportReportInBackground(backgroundPath)); // one at a time
    QTRY_COMPARE_WITH_TIMEOUT(finished.count(), 1, 60000);
    QVERIFY(!w.lessons().reportBusy());
    QFile backgroundFile(backgroundPath);
    QVERIFY(backgroundFile.open(QIODevice::ReadOnly));
    const QString again = QString::fromUtf8(backgroundFile.readAll());
    QCOMPARE(again.count(QStringLiteral("<img src=\"data:image/png;base64,")), 2);
    for (std::size_t i = 0; i < lesson.steps.size(); ++i)
        QVERIFY(again.contains(QString::fromStdString(lesson.steps[i].text).toHtmlEscaped()));

    // A path that cannot be a file: refused, with the reason.
    const hsui::ExportResult folder = w.lessons().exportReport(dir.path());
    QVERIFY(!folder.ok);
    QVERIFY(!folder.message.isEmpty());
}

void TestLessonGui::commandLineRefusesBadLesson_data()
{
    QTest::addColumn<QStringList>("arguments");
    QTest::addColumn<QString>("message");
    QTest::newRow("step without lesson") << QStringList{QStringLiteral("--lesson-step"), QStringLiteral("2")}
                                         << QStringLiteral("need --lesson NAME|FILE");
    QTest::newRow("step 0") << QStringList{QStringLiteral("--lesson"), QStringLiteral("01-stick-slip"),
                                           QStringLiteral("--lesson-step"), QStringLiteral("0")}
                            << QStringLiteral("--lesson-step 0: expected a number from 1");
    QTest::newRow("with a seek") << QStringList{QStringLiteral("--lesson"), QStringLiteral("01-stick-slip"),
                                                QStringLiteral("--seek"), QStringLiteral("5")}
                                 << QStringLiteral("leave out --seek");
    QTest::newRow("no such lesson") << QStringList{QStringLiteral("--lesson"), QStringLiteral("nope")}
                                    << QStringLiteral("01-stick-slip");
    QTest::newRow("step past the end") << QStringList{QStringLiteral("--lesson"), QStringLiteral("01-stick-slip"),
                                                      QStringLiteral("--lesson-step"), QStringLiteral("3")}
                                       << QStringLiteral("the lesson has 2 steps");
}

void TestLessonGui::commandLineRefusesBadLesson()
{
    // Exit status 2 and what is valid (the last two once the window exists, offscreen).
    QFETCH(QStringList, arguments);
    QFETCH(QString, message);
    QProcess gui;
    QProcessEnvironment env = QProcessEnvironment::systemEnvironment();
    QTemporaryDir home;
    env.insert(QStringLiteral("HOME"), home.path());
    env.insert(QStringLiteral("XDG_CONFIG_HOME"), home.path());
    gui.setProcessEnvironment(env);
    gui.start(QStringLiteral(HS_GUI_PATH), arguments);
    QVERIFY(gui.waitForFinished(30000));
    QCOMPARE(gui.exitStatus(), QProcess::NormalExit);
    QCOMPARE(gui.exitCode(), 2);
    const QString err = QString::fromUtf8(gui.readAllStandardError());
    QVERIFY2(err.contains(message), qPrintable(err));
}

QTEST_MAIN(TestLessonGui)
#include "tst_lesson_gui.moc"
