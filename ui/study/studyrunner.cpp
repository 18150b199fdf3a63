// The background study runner (see studyrunner.hpp).
#include "study/studyrunner.hpp"

#include "cost_estimate.hpp"
#include "qtext.hpp"

#include <chrono>
#include <utility>

namespace hsui {

StudyRunner::StudyRunner(QObject* parent) : QObject(parent) {}

hs::StudyOptions StudyRunner::options(const BackgroundJob::Control& job)
{
    // Progress is called on the study thread: forward it to the GUI thread.
    hs::StudyOptions o;
    o.cancel = job.cancelFlag();
    o.progress = [this, &job](std::size_t done, std::size_t total) {
        job.post([this, done, total] { emit progress(static_cast<int>(done), static_cast<int>(total)); });
    };
    return o;
}

const hs::SweepResult& StudyRunner::sweepResult() const
{
    static const hs::SweepResult none;
    return m_sweep ? m_sweep->sweep : none;
}

bool StudyRunner::startSweep(const hs::Scenario& base, const std::string& key, std::vector<double> values, Family shell)
{
    if (busy())
        return false;
    m_kind = Kind::Sweep;
    m_sweep.reset();
    const auto started = std::chrono::steady_clock::now();
    // A sweep that threw comes back as its shell with the message as its error.
    Family failed = shell;
    return m_job.start(
        [this, base, key, values = std::move(values), shell = std::move(shell),
         started](const BackgroundJob::Control& job) mutable {
            hs::StudyOptions o = options(job);
            // The cost estimate, worked out on the study thread from the sums of its runs.
            o.tick = [this, &job, started](const hs::StudyMeter& m) {
                const double elapsed =
                    std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
                const hs::CostEstimate e = hs::estimateCost(elapsed, m.done, m.total, m.steps);
                if (!e.ready)
                    return;
                job.post([this, text = qs(hs::costProgressText(e))] { emit estimate(text); });
            };
            shell.sweep = hs::runSweep(base, key, values, o);
            return std::make_shared<const Family>(std::move(shell));
        },
        [this, failed = std::move(failed)](JobOutcome<std::shared_ptr<const Family>> outcome) mutable {
            if (!outcome.ok()) {
                failed.sweep.error = stdString(outcome.error);
                outcome.value = std::make_shared<const Family>(std::move(failed));
            }
            m_sweep = std::move(*outcome.value);
            emit finished();
        });
}

bool StudyRunner::startFamily(const hs::Scenario& scenario, Family shell)
{
    if (scenario.family.empty())
        return false;
    return startSweep(scenario, scenario.family.parameter, scenario.family.values, std::move(shell));
}

bool StudyRunner::startFrequencyResponse(const hs::Parameters& base, const hs::FrequencyResponseOptions& fr)
{
    if (busy())
        return false;
    m_kind = Kind::FrequencyResponse;
    return m_job.start(
        [this, base, fr](const BackgroundJob::Control& job) { return hs::frequencyResponse(base, fr, options(job)); },
        [this](JobOutcome<hs::FrequencyResponse> outcome) {
            m_frequency = outcome.ok() ? std::move(*outcome.value) : hs::FrequencyResponse{};
            if (!outcome.ok())
                m_frequency.error = stdString(outcome.error);
            emit finished();
        });
}

void StudyRunner::cancel()
{
    if (busy())
        m_job.cancel();
}

} // namespace hsui
