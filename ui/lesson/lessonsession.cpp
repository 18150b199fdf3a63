// The lesson being walked (see lessonsession.hpp).
#include "lesson/lessonsession.hpp"

#include "qtext.hpp"
#include "sim/simcontroller.hpp"
#include "timeline/timecursor.hpp"

#include <QDate>

#include <utility>

namespace hsui {

LessonSession::LessonSession(SimController& controller, TimeCursor& cursor, LessonHost host,
                             std::filesystem::path presetDir, QObject* parent)
    : QObject(parent), m_controller(controller), m_cursor(cursor), m_host(std::move(host)),
      m_presetDir(std::move(presetDir))
{
    connect(&m_cursor, &TimeCursor::seekDone, this, &LessonSession::onRunReached);
    // A reset or a preset while the step runs ends the step's run: it is not the step's any more.
    connect(&m_controller, &SimController::historyCleared, this, [this] {
        if (m_state == State::Running && m_controller.generation() != m_generation)
            fail(tr("The simulation was reset while the step ran; run the step again."));
    });
}

LessonSession::~LessonSession()
{
    cancelJob();
}

void LessonSession::open(hs::Lesson lesson, const QString& name)
{
    if (isOpen())
        close();
    m_lesson = std::make_shared<const hs::Lesson>(std::move(lesson));
    m_name = name;
    m_records.assign(m_lesson->steps.size(), {});
    m_studentDate = QDate::currentDate().toString(Qt::ISODate);
    m_step = 0;
    m_state = State::NotRun;
    m_failure.clear();
    emit opened();
    emit stepChanged();
}

QString LessonSession::openFile(const std::filesystem::path& file)
{
    hs::LessonResult read = hs::loadLessonFile(file);
    if (!read.error.empty())
        return qs(read.error);
    if (read.lesson.steps.empty())
        return tr("%1: the lesson has no steps").arg(QString::fromStdString(file.string()));
    open(std::move(read.lesson), QString::fromStdString(file.stem().string()));
    return {};
}

void LessonSession::close()
{
    if (!isOpen())
        return;
    leaveStep();
    m_lesson.reset();
    m_records.clear();
    m_shownStep.reset();
    m_name.clear();
    m_step = 0;
    emit closed();
}

void LessonSession::setPrediction(int choice)
{
    if (!isOpen() || !step().predict || hasRun(m_step) || m_state == State::Running)
        return;
    if (choice < 0 || choice >= static_cast<int>(step().predict->choices.size()))
        return;
    m_records[m_step].prediction = choice;
    emit predictionChanged();
}

std::optional<int> LessonSession::prediction(std::size_t i) const
{
    return i < m_records.size() ? m_records[i].prediction : std::nullopt;
}

void LessonSession::setExplanation(std::size_t i, const QString& text)
{
    if (i < m_records.size())
        m_records[i].explanation = text;
}

QString LessonSession::explanation(std::size_t i) const
{
    return i < m_records.size() ? m_records[i].explanation : QString();
}

bool LessonSession::hasRun(std::size_t i) const
{
    return i < m_records.size() && m_records[i].verification.has_value();
}

const hs::StepVerification* LessonSession::verification(std::size_t i) const
{
    return hasRun(i) ? &*m_records[i].verification : nullptr;
}

const std::vector<hs::Sample>& LessonSession::samples(std::size_t i) const
{
    static const std::vector<hs::Sample> none;
    return i < m_records.size() ? m_records[i].samples : none;
}

void LessonSession::cancelJob()
{
    // The run notices the flag within one integration chunk, so this wait is short.
    m_verify.stop();
}

void LessonSession::leaveStep()
{
    const bool wasRunning = m_state == State::Running;
    cancelJob();
    if (wasRunning) {
        // The GUI's run stops where it is; the next step (or the explorer) starts its own.
        m_cursor.cancelPendingSeek();
        m_host.setMaxSpeed(false);
        m_controller.setRunning(false);
    }
    m_awaitingRun = false;
    m_pendingVerification.reset();
    m_pendingSamples.clear();
    m_failure.clear();
    if (isOpen())
        m_state = hasRun(m_step) ? State::Done : State::NotRun;
    if (wasRunning)
        emit stateChanged();
}

void LessonSession::run()
{
    if (!isOpen())
        return;
    leaveStep();
    const std::size_t i = m_step;
    m_records[i].verification.reset();
    m_records[i].samples.clear();
    const hs::ScenarioResult setup = hs::lessonStepScenario(*m_lesson, i, m_presetDir);
    if (!setup.error.empty()) {
        fail(qs(setup.error));
        return;
    }

    // The GUI's run: from t = 0 at max speed to the step's length, then to its seek (onRunReached).
    m_host.setUp(setup.scenario);
    m_generation = m_controller.generation();
    m_shownStep = i;
    m_state = State::Running;
    m_host.setMaxSpeed(true);
    m_awaitingRun = true;
    // The run holds at the step's length, as the verification's run ends there; the seek waits for
    // the last sample (within half an output step of the end).
    const double length = setup.scenario.effectiveDuration();
    m_controller.setStopTime(length);
    m_cursor.seekWhenReached(length - 0.5 * setup.scenario.effectiveOutputStep());
    m_controller.setRunning(true);

    // The verification, on its own thread: this step, after the step before when a check needs it.
    std::optional<hs::StepVerification> previous;
    if (i > 0 && m_records[i - 1].verification)
        previous = *m_records[i - 1].verification;
    bool needsPrevious = false;
    for (const hs::LessonCheck& check : step().checks)
        needsPrevious = needsPrevious || check.thanPrevious;
    m_verify.restart(
        [lesson = m_lesson, i, dir = m_presetDir, previous = std::move(previous),
         needsPrevious](const BackgroundJob::Control& job) mutable {
            if (needsPrevious && !previous && i > 0)
                previous = hs::verifyLessonStep(*lesson, i - 1, dir, nullptr, job.cancelFlag());
            Verified v;
            v.verification =
                hs::verifyLessonStep(*lesson, i, dir, previous ? &*previous : nullptr, job.cancelFlag(), &v.samples);
            return v;
        },
        [this](JobOutcome<Verified> outcome) { onVerified(std::move(outcome)); });
    emit stateChanged();
}

void LessonSession::onRunReached()
{
    if (!m_awaitingRun)
        return;
    m_awaitingRun = false;
    m_host.setMaxSpeed(false);
    // The step's seek in the GUI's own record: the event's exact time, as the verification found it.
    if (const std::optional<hs::LessonSeek>& seek = step().seek) {
        if (!seek->byEvent) {
            m_cursor.seek(seek->time);
        } else if (const auto index = m_controller.events().nth(seek->kind, static_cast<std::size_t>(seek->number))) {
            m_cursor.seekEvent(*index);
        } else {
            fail(tr("The run has no %1 event number %2 to show.")
                     .arg(qs(hs::eventKindName(seek->kind)))
                     .arg(seek->number));
            return;
        }
    }
    finishIfComplete();
}

void LessonSession::onVerified(JobOutcome<Verified> outcome)
{
    if (m_state != State::Running)
        return;
    if (!outcome.ok()) {
        fail(outcome.error);
        return;
    }
    if (outcome.value->verification.cancelled)
        return;
    m_pendingVerification = std::move(outcome.value->verification);
    m_pendingSamples = std::move(outcome.value->samples);
    finishIfComplete();
}

void LessonSession::finishIfComplete()
{
    if (m_awaitingRun || !m_pendingVerification)
        return;
    StepRecord& record = m_records[m_step];
    record.verification = std::move(m_pendingVerification);
    record.samples = std::move(m_pendingSamples);
    m_pendingVerification.reset();
    m_pendingSamples.clear();
    m_state = State::Done;
    m_failure = qs(record.verification->error);
    emit stateChanged();
}

void LessonSession::fail(const QString& message)
{
    cancelJob();
    m_cursor.cancelPendingSeek();
    m_host.setMaxSpeed(false);
    m_awaitingRun = false;
    m_pendingVerification.reset();
    m_pendingSamples.clear();
    m_state = State::Failed;
    m_failure = message;
    emit stateChanged();
}

void LessonSession::goTo(std::size_t i)
{
    if (!isOpen() || i >= stepCount() || i == m_step)
        return;
    leaveStep();
    m_step = i;
    m_state = hasRun(i) ? State::Done : State::NotRun;
    emit stepChanged();
}

void LessonSession::next()
{
    goTo(m_step + 1);
}

void LessonSession::back()
{
    if (m_step > 0)
        goTo(m_step - 1);
}

void LessonSession::restart()
{
    if (!isOpen())
        return;
    leaveStep();
    // Predictions and results go; the student's explanations stay.
    std::vector<QString> explanations;
    for (const StepRecord& r : m_records)
        explanations.push_back(r.explanation);
    m_records.assign(m_lesson->steps.size(), {});
    for (std::size_t i = 0; i < m_records.size() && i < explanations.size(); ++i)
        m_records[i].explanation = explanations[i];
    m_step = 0;
    m_state = State::NotRun;
    emit stepChanged();
}

void LessonSession::explore()
{
    if (!isOpen())
        return;
    // The step's run on show stays as it is (the cursor where the step put it); else the setup of
    // the step on show starts live.
    const bool keep = m_shownStep == m_step && hasRun(m_step);
    const hs::ScenarioResult setup = hs::lessonStepScenario(*m_lesson, m_step, m_presetDir);
    close();
    if (!keep && setup.error.empty()) {
        m_host.setUp(setup.scenario);
        m_controller.setRunning(true);
    }
}

} // namespace hsui
