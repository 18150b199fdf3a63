// The model thread's worker: paced integration of the hs::Simulator (see simworker.hpp).
#include "sim/simworker.hpp"

#include <QTimer>

#ifdef __linux__
#include <sys/resource.h>
#include <unistd.h>
#endif

#include <algorithm>
#include <exception>

namespace hsui {

namespace {
// Longest a tick may integrate before returning to the event loop (queued parameter snapshots,
// stop): short, so that a slider move reaches the model within a few milliseconds even at max speed.
constexpr auto tickBudget = std::chrono::milliseconds(5);
// Tick period while paced or paused; at max speed the timer fires as soon as the loop is idle.
constexpr int pacedIntervalMs = 4;
// Re-anchor when simulated time lags the wall clock by more than this much wall time.
constexpr double farBehindSeconds = 0.25;
// Largest single advance, in output steps, so a tick can check its budget often.
constexpr double chunkSteps = 64;

double seconds(std::chrono::steady_clock::duration d)
{
    return std::chrono::duration<double>(d).count();
}
} // namespace

SimWorker::SimWorker(SampleChannel& channel, double timeScale, hs::SimulatorOptions options)
    : m_channel(channel), m_timeScale(timeScale), m_options(options)
{
    // The events go to the GUI (the time cursor steps to them); takeEvents() keeps the
    // simulator's own record empty.
    m_options.recordEvents = true;
}

SimWorker::~SimWorker() = default;

void SimWorker::start()
{
    // (decision) The model thread yields to the GUI thread when both want a core: at max speed
    // it would otherwise take the time the frames need (on this 2-vCPU machine two busy threads
    // get about 0.7 of a core each), and the plots would fall below 60 frames/s. Nice 5 gives
    // the GUI thread about three times the model's share under contention and costs nothing
    // when a core is free (docs/performance.md).
#ifdef __linux__
    setpriority(PRIO_PROCESS, static_cast<id_t>(::gettid()), 5);
#endif
    m_timer = new QTimer(this);
    m_timer->setTimerType(Qt::PreciseTimer);
    m_timer->setInterval(pacedIntervalMs);
    connect(m_timer, &QTimer::timeout, this, &SimWorker::tick);
    m_timer->start();
}

void SimWorker::stop()
{
    if (m_timer)
        m_timer->stop();
}

void SimWorker::resetTo(const hs::Parameters& p, double outputStep, std::uint64_t generation, std::uint64_t version)
{
    m_generation = generation;
    m_parameterVersion = version;
    m_channel.restart(generation);
    m_failed = false;
    m_clock = 0;
    try {
        hs::SimulatorOptions options = m_options;
        options.outputStep = outputStep;
        m_sim = std::make_unique<hs::Simulator>(p, options);
        m_model = std::make_unique<hs::ServoModel>(m_sim->parameters());
        m_events.clear();
        // The initial sample at t = 0 comes with the first advance.
        advanceBy(0.0);
    } catch (const std::exception& e) {
        m_sim.reset();
        m_running.store(false);
        emit failed(QString::fromStdString(e.what()));
    }
    m_wasRunning = false;
    publish();
}

void SimWorker::applyParameters(const hs::Parameters& p, std::uint64_t version)
{
    m_parameterVersion = version;
    if (!m_sim)
        return;
    try {
        // The simulator continues from its last good sample, so a failed run can go on with the
        // new parameters.
        m_sim->setParameters(p);
        m_model = std::make_unique<hs::ServoModel>(m_sim->parameters());
        m_clock = m_sim->time();
        m_failed = false;
    } catch (const std::exception& e) {
        m_running.store(false);
        emit failed(QString::fromStdString(e.what()));
    }
    publish();
}

void SimWorker::stepOnce()
{
    if (!m_sim || m_failed)
        return;
    // Exactly one new sample: the next one lies one output step after the last.
    advanceBy(m_sim->time() + 1.5 * m_sim->outputStep() - m_clock);
    publish();
}

void SimWorker::reanchor(Clock::time_point now)
{
    m_anchorWall = now;
    m_anchorSim = m_clock;
}

void SimWorker::advanceBy(double dt)
{
    hs::AdvanceResult result;
    m_clock += dt;
    try {
        result = m_sim->advance(dt, [this](const hs::Sample& s) { m_batch.push_back(s); });
    } catch (const std::exception& e) {
        result.status = hs::AdvanceStatus::Failed;
        result.message = e.what();
    }
    takeEvents();
    if (result.status == hs::AdvanceStatus::Failed) {
        m_failed = true;
        m_running.store(false);
        emit failed(QString::fromStdString(result.message));
    }
}

void SimWorker::tick()
{
    const Clock::time_point start = Clock::now();
    // Run pressed after a failure: say why nothing moves.
    if (m_failed && m_running.exchange(false))
        emit failed(QStringLiteral("The run stopped at a failure; change a parameter or reset to go on."));
    const bool running = m_running.load() && m_sim && !m_failed;
    const bool maxSpeed = m_maxSpeed.load();
    const double speed = m_speed.load();

    // Re-anchor after a pause or a change of speed.
    const bool wasRunning = m_wasRunning;
    if (running && (!wasRunning || speed != m_pacedSpeed || maxSpeed != m_pacedMax)) {
        reanchor(start);
        m_rateWall = start;
        m_rateSim = m_clock;
    }
    m_wasRunning = running;
    m_pacedSpeed = speed;
    m_pacedMax = maxSpeed;
    m_timer->setInterval(running && maxSpeed ? 0 : pacedIntervalMs);
    if (!running) {
        // Tell the GUI once that the model thread has stopped.
        m_achievedSpeed = 0;
        m_limit = ModelStatus::Limit::None;
        m_heldByDisplay = m_heldByMachine = false;
        if (wasRunning)
            publish();
        return;
    }

    // Simulated units per wall second; the target time is where the wall clock says we should be.
    const double unitsPerSecond = speed / m_timeScale;
    const double step = m_sim->outputStep();
    double target = m_anchorSim + seconds(start - m_anchorWall) * unitsPerSecond;
    if (!maxSpeed && target - m_clock > farBehindSeconds * unitsPerSecond) {
        reanchor(start - std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(farBehindSeconds)));
        target = m_clock + farBehindSeconds * unitsPerSecond;
    }

    // Integrate in chunks until on time, out of budget, out of channel space, at the stop time, or failed.
    const double stopTime = m_stopTime.load();
    while (!m_failed && (maxSpeed || m_clock < target) && m_clock < stopTime && Clock::now() - start < tickBudget) {
        const double room = static_cast<double>(m_channel.freeSpace()) - static_cast<double>(m_batch.size());
        if (room < 1) {
            // The GUI is not draining: hold, and start afresh when it catches up.
            reanchor(Clock::now());
            m_heldByDisplay = true;
            break;
        }
        double dt = std::min(chunkSteps, room) * step;
        if (!maxSpeed)
            dt = std::min(dt, target - m_clock);
        advanceBy(std::min(dt, stopTime - m_clock));
    }

    // Out of this tick's budget while still behind the wall clock: the machine is the limit.
    const Clock::time_point end = Clock::now();
    if (!m_failed && (maxSpeed || m_clock < target) && end - start >= tickBudget)
        m_heldByMachine = true;

    // Achieved speed in physical seconds per wall second, over about half a second, and what
    // held it back over the same half second.

    const double wall = seconds(end - m_rateWall);
    if (wall >= 0.5) {
        m_achievedSpeed = (m_clock - m_rateSim) * m_timeScale / wall;
        m_rateWall = end;
        m_rateSim = m_clock;
        m_limit = m_heldByDisplay   ? ModelStatus::Limit::Display
                  : m_heldByMachine ? ModelStatus::Limit::Machine
                                    : ModelStatus::Limit::None;
        m_heldByDisplay = m_heldByMachine = false;
    }
    publish();
}

void SimWorker::takeEvents()
{
    // Each event's exact state as an output sample, with the parameters it happened under (an
    // advance runs with one parameter set).
    for (const hs::Event& e : m_sim->takeEvents())
        m_events.push_back({e, hs::sampleAt(*m_model, e.t, e.state, e.modeAfter())});
}

void SimWorker::publish()
{
    ModelStatus status;
    status.running = m_running.load() && !m_failed;
    status.achievedSpeed = m_achievedSpeed;
    status.targetSpeed = m_maxSpeed.load() ? 0.0 : m_speed.load();
    status.limit = m_limit;
    status.parameterVersion = m_parameterVersion;
    if (m_sim) {
        status.time = m_sim->time();
        status.outputStep = m_sim->outputStep();
        status.counters = m_sim->counters();
        status.warnings = m_sim->warnings();
        status.parameters = m_sim->parameters();
    }
    m_channel.publish(m_batch, m_events, status, m_generation);
}

} // namespace hsui
