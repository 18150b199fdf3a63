// The background study runner (see studyrunner.hpp).
#include "study/studyrunner.hpp"

#include "cost_estimate.hpp"
#include "qtext.hpp"

#include <QMetaObject>

#include <chrono>
#include <utility>

namespace hsui {

StudyRunner::StudyRunner(QObject* parent) : QObject(parent) {}

StudyRunner::~StudyRunner()
{
    m_cancel = true;
    join();
}

void StudyRunner::join()
{
    if (m_thread.joinable())
        m_thread.join();
}

bool StudyRunner::launch(Kind kind)
{
    if (m_busy)
        return false;
    // The previous thread has posted its result already; joining it returns at once.
    join();
    m_cancel = false;
    m_busy = true;
    m_kind = kind;
    return true;
}

hs::StudyOptions StudyRunner::options()
{
    // Progress is called on the study thread: forward it to the GUI thread as a queued call.
    hs::StudyOptions o;
    o.cancel = &m_cancel;
    o.progress = [this](std::size_t done, std::size_t total) {
        QMetaObject::invokeMethod(
            this, [this, done, total] { emit progress(static_cast<int>(done), static_cast<int>(total)); },
            Qt::QueuedConnection);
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
    if (!launch(Kind::Sweep))
        return false;
    m_sweep.reset();
    hs::StudyOptions o = options();
    // The cost estimate, worked out on the study thread from the sums of its runs.
    const auto started = std::chrono::steady_clock::now();
    o.tick = [this, started](const hs::StudyMeter& m) {
        const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
        const hs::CostEstimate e = hs::estimateCost(elapsed, m.done, m.total, m.steps);
        if (!e.ready)
            return;
        const QString text = qs(hs::costProgressText(e));
        QMetaObject::invokeMethod(this, [this, text] { emit estimate(text); }, Qt::QueuedConnection);
    };
    m_thread = std::thread([this, base, key, values = std::move(values), o = std::move(o), shell = std::move(shell)]() mutable {
        shell.sweep = hs::runSweep(base, key, values, o);
        auto family = std::make_shared<const Family>(std::move(shell));
        QMetaObject::invokeMethod(
            this,
            [this, family = std::move(family)]() mutable {
                m_sweep = std::move(family);
                m_busy = false;
                emit finished();
            },
            Qt::QueuedConnection);
    });
    return true;
}

bool StudyRunner::startFamily(const hs::Scenario& scenario, Family shell)
{
    if (scenario.family.empty())
        return false;
    return startSweep(scenario, scenario.family.parameter, scenario.family.values, std::move(shell));
}

bool StudyRunner::startFrequencyResponse(const hs::Parameters& base, const hs::FrequencyResponseOptions& fr)
{
    if (!launch(Kind::FrequencyResponse))
        return false;
    m_thread = std::thread([this, base, fr, o = options()] {
        hs::FrequencyResponse result = hs::frequencyResponse(base, fr, o);
        QMetaObject::invokeMethod(
            this,
            [this, r = std::move(result)]() mutable {
                m_frequency = std::move(r);
                m_busy = false;
                emit finished();
            },
            Qt::QueuedConnection);
    });
    return true;
}

void StudyRunner::cancel()
{
    if (m_busy)
        m_cancel = true;
}

} // namespace hsui
