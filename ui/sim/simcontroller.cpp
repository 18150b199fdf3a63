// GUI-side controller of the model thread (see simcontroller.hpp).
#include "sim/simcontroller.hpp"

#include "sim/simworker.hpp"
#include "units.hpp"

#include <QMetaObject>

#include <cmath>
#include <limits>

namespace hsui {

SimController::SimController(std::size_t historyCapacity, hs::SimulatorOptions options, QObject* parent)
    : QObject(parent), m_channel(channelCapacity), m_history(historyCapacity),
      m_timeScale(hs::computeScales(hs::PhysicalBase{}).tc)
{
    m_worker = new SimWorker(m_channel, m_timeScale, options);
    m_worker->moveToThread(&m_thread);
    connect(&m_thread, &QThread::finished, m_worker, &QObject::deleteLater);
    connect(
        m_worker, &SimWorker::failed, this,
        [this](const QString& message) {
            m_running = false;
            emit runningChanged(false);
            emit failed(message);
        },
        Qt::QueuedConnection);
    m_thread.setObjectName(QStringLiteral("model"));
    m_thread.start();
    QMetaObject::invokeMethod(
        m_worker, [w = m_worker] { w->start(); }, Qt::QueuedConnection);
    m_worker->setSpeed(m_speed);

    m_frameTimer.setTimerType(Qt::PreciseTimer);
    m_frameTimer.setInterval(1000 / 60);
    connect(&m_frameTimer, &QTimer::timeout, this, &SimController::drain);
    m_frameTimer.start();

    m_scenario.parameters = m_parameters;
    restart(m_parameters, 0.0);
}

SimController::~SimController()
{
    m_worker->setRunning(false);
    QMetaObject::invokeMethod(
        m_worker, [w = m_worker] { w->stop(); }, Qt::BlockingQueuedConnection);
    m_thread.quit();
    m_thread.wait();
}

void SimController::restart(const hs::Parameters& p, double outputStep)
{
    {
        const std::lock_guard lock(m_historyCopy);
        ++m_generation;
        m_history.clear();
    }
    m_events.clear();
    m_eventsLost = 0;
    m_changesSinceReset = 0;
    m_lastChangeTime = 0;
    m_status = ModelStatus{};
    m_worker->setStopTime(std::numeric_limits<double>::infinity());
    emit historyCleared();
    QMetaObject::invokeMethod(
        m_worker,
        [w = m_worker, p, outputStep, g = m_generation, v = m_parameterVersion] { w->resetTo(p, outputStep, g, v); },
        Qt::QueuedConnection);
}

void SimController::loadScenario(const hs::Scenario& scenario)
{
    m_scenario = scenario;
    m_parameters = scenario.parameters;
    ++m_parameterVersion;
    restart(m_parameters, scenario.outputStep);
    emit parametersChanged(m_parameters);
    emit baseChanged(physicalBase());
}

hs::PhysicalBase SimController::physicalBase() const
{
    hs::Scenario s = m_scenario;
    s.parameters = m_parameters;
    return s.base();
}

void SimController::setPhysical(const hs::PhysicalBase& base, const hs::Parameters& p)
{
    m_scenario.physical = base;
    setParameters(p);
    emit baseChanged(physicalBase());
}

void SimController::setParameters(const hs::Parameters& p)
{
    if (p == m_parameters)
        return;
    m_parameters = p;
    ++m_parameterVersion;
    ++m_changesSinceReset;
    m_lastChangeTime = m_history.empty() ? 0.0 : m_history.back().t;
    QMetaObject::invokeMethod(
        m_worker, [w = m_worker, p, v = m_parameterVersion] { w->applyParameters(p, v); }, Qt::QueuedConnection);
    emit parametersChanged(m_parameters);
}

void SimController::setStopTime(double t)
{
    m_worker->setStopTime(t);
}

void SimController::reset()
{
    restart(m_parameters, m_scenario.outputStep);
}

void SimController::setRunning(bool running)
{
    if (running == m_running)
        return;
    m_running = running;
    m_worker->setRunning(running);
    emit runningChanged(running);
}

void SimController::step()
{
    setRunning(false);
    QMetaObject::invokeMethod(
        m_worker, [w = m_worker] { w->stepOnce(); }, Qt::QueuedConnection);
}

void SimController::setSpeed(double realTimeFactor)
{
    m_speed = realTimeFactor;
    m_worker->setSpeed(realTimeFactor);
}

void SimController::setMaxSpeed(bool on)
{
    m_maxSpeed = on;
    m_worker->setMaxSpeed(on);
}

void SimController::drain()
{
    // The history is being copied for an export: these samples wait in the channel.
    const std::unique_lock lock(m_historyCopy, std::try_to_lock);
    if (!lock.owns_lock())
        return;
    m_drained.samples.clear();
    m_drained.events.clear();
    m_channel.drain(m_drained, samplesPerFrame);
    // Samples of a run that has since been reset are stale.
    if (m_drained.generation != m_generation)
        return;
    if (m_drained.samples.empty() && !m_drained.hasStatus && m_drained.events.empty())
        return;
    m_history.append(m_drained.samples);
    // The event record goes as far back as the samples.
    m_events.append(m_drained.events);
    if (m_history.dropped() > 0)
        m_events.dropBefore(m_history.at(0).t);
    m_eventsLost = m_drained.eventsDropped;
    m_samplesReceived += m_drained.samples.size();
    if (m_drained.hasStatus)
        m_status = std::move(m_drained.status);
    emit frameReady();
}

std::optional<std::vector<hs::Sample>> SimController::copyHistory(std::uint64_t generation, double until) const
{
    const std::lock_guard lock(m_historyCopy);
    if (generation != m_generation)
        return std::nullopt;
    const std::size_t last = m_history.lowerBound(std::nextafter(until, HUGE_VAL));
    std::vector<hs::Sample> copy;
    copy.reserve(last);
    for (const std::span<const hs::Sample> piece : m_history.segments(0, last))
        copy.insert(copy.end(), piece.begin(), piece.end());
    return copy;
}

hs::Scenario SimController::recordedScenario() const
{
    hs::Scenario s = m_scenario;
    s.parameters = m_parameters;
    s.duration = m_history.empty() ? 0.0 : m_history.back().t;
    s.cycles = 0;
    s.outputStep = m_status.outputStep > 0 ? m_status.outputStep : m_scenario.outputStep;
    return s;
}

hs::Scenario SimController::studyScenario() const
{
    hs::Scenario s = m_scenario;
    s.parameters = m_parameters;
    s.outputStep = m_status.outputStep > 0 ? m_status.outputStep : m_scenario.outputStep;
    return s;
}

bool SimController::historyReproducible() const
{
    return m_changesSinceReset == 0 && m_history.dropped() == 0 && !m_history.empty() && m_history.at(0).t == 0.0;
}

} // namespace hsui
