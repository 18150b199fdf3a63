// A guided lesson being walked in the GUI, without any widget: the lesson, the step on show, the
// student's predictions, and for every step that has run its verification (hs::verifyLessonStep,
// the CLI's single truth for the checks) and the samples of that run (the report's figure).
//
// Running a step (run()):
//   1. the step's scenario (hs::lessonStepScenario) goes to the host's setUp, the same path a preset
//      takes (parameter panel, undo and study panel stay consistent), which loads it from t = 0;
//   2. the live run goes at max speed until the step's length (TimeCursor::seekWhenReached), then
//      the cursor goes to the step's seek: the N-th event of its kind in the GUI's own event record
//      (its exact time) or the time, and max speed goes off;
//   3. meanwhile verifyLessonStep runs the same scenario on a BackgroundJob: the same deterministic
//      simulator, so the checks measure the run the plots show. Its result comes back as a queued
//      call. A step whose checks compare with "previous" and whose step before has not run here gets
//      the step before verified first on the same thread (only its measures are used).
// The step is done when both have ended. Leaving the step (back, next, restart, explore, close)
// cancels both: the job is stopped (cancelled, joined, its result dropped) and the pending seek
// forgotten. A reset or another preset during the run fails the step (run it again). Destroying
// the session stops the job.
#pragma once

#include "lesson.hpp"
#include "signals.hpp"
#include "sim/backgroundjob.hpp"

#include <QObject>
#include <QString>

#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <vector>

namespace hsui {

class SimController;
class TimeCursor;

// What the session needs of the main window.
struct LessonHost {
    std::function<void(const hs::Scenario&)> setUp; // load a scenario as a preset is loaded (not running)
    std::function<void(bool)> setMaxSpeed;          // the control bar's max-speed action
};

class LessonSession : public QObject {
    Q_OBJECT
public:
    enum class State { NotRun, Running, Done, Failed };

    LessonSession(SimController& controller, TimeCursor& cursor, LessonHost host, std::filesystem::path presetDir,
                  QObject* parent = nullptr);
    ~LessonSession() override;

    // Open a lesson at its first step (any lesson open before is closed). `name` is what the panel
    // and the report call it (the file's stem).
    void open(hs::Lesson lesson, const QString& name);
    // Read a lesson file and open it; the reader's message ("FILE: step N: key: reason") when it does
    // not read, and then the open lesson, if any, stays as it was.
    QString openFile(const std::filesystem::path& file);
    // Close the lesson (its runs are cancelled); the simulation keeps the last setup.
    void close();
    bool isOpen() const { return m_lesson != nullptr; }

    const hs::Lesson& lesson() const { return *m_lesson; }
    QString name() const { return m_name; }
    std::size_t stepCount() const { return m_lesson ? m_lesson->steps.size() : 0; }
    std::size_t stepIndex() const { return m_step; }
    const hs::LessonStep& step() const { return m_lesson->steps[m_step]; }
    State state() const { return m_state; }
    // Why the step failed (setup, run, or the seek's event missing in the GUI's run).
    QString failure() const { return m_failure; }

    // The student's choice for the step on show (ignored once the step has run: the answer is out).
    void setPrediction(int choice);
    std::optional<int> prediction(std::size_t step) const;
    // The student's own words for the report: a name, a date (today's, ISO, when the lesson opens)
    // and an explanation per step. Kept when the student restarts the lesson (they are the
    // student's work); cleared when another lesson opens.
    void setStudentName(const QString& name) { m_studentName = name; }
    QString studentName() const { return m_studentName; }
    void setStudentDate(const QString& date) { m_studentDate = date; }
    QString studentDate() const { return m_studentDate; }
    void setExplanation(std::size_t step, const QString& text);
    QString explanation(std::size_t step) const;
    // True once step i has run here: its verification and its samples exist.
    bool hasRun(std::size_t step) const;
    const hs::StepVerification* verification(std::size_t step) const;
    const std::vector<hs::Sample>& samples(std::size_t step) const;

    // Set the step on show up and run it (again, if it has run: its result is replaced).
    void run();
    void next();
    void back();
    void goTo(std::size_t step);
    // Back to the first step, every prediction and result cleared.
    void restart();
    // Leave the lesson with the setup of the step on show, running live from there.
    void explore();

signals:
    void opened();
    void stepChanged();  // another step on show (or the same one cleared)
    void stateChanged(); // running, done, failed
    void predictionChanged();
    void closed();

private:
    struct StepRecord {
        std::optional<int> prediction;
        QString explanation;
        std::optional<hs::StepVerification> verification;
        std::vector<hs::Sample> samples;
    };
    void leaveStep();
    void cancelJob();
    void onRunReached();
    struct Verified {
        hs::StepVerification verification;
        std::vector<hs::Sample> samples;
    };
    void onVerified(JobOutcome<Verified> outcome);
    void finishIfComplete();
    void fail(const QString& message);

    SimController& m_controller;
    TimeCursor& m_cursor;
    LessonHost m_host;
    std::filesystem::path m_presetDir;
    // Shared with the verification thread (CheckOutcome::check points into it).
    std::shared_ptr<const hs::Lesson> m_lesson;
    QString m_name;
    QString m_studentName, m_studentDate;
    std::size_t m_step = 0;
    std::optional<std::size_t> m_shownStep; // the step whose setup the simulation has
    std::vector<StepRecord> m_records;
    State m_state = State::NotRun;
    QString m_failure;

    // The run in progress: whether the GUI's run has reached its seek, and the verification when
    // it has come back first.
    std::uint64_t m_generation = 0; // the controller's run of the step
    bool m_awaitingRun = false;
    std::optional<hs::StepVerification> m_pendingVerification;
    std::vector<hs::Sample> m_pendingSamples;
    BackgroundJob m_verify;
};

} // namespace hsui
