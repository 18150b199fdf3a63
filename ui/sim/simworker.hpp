// The model thread's worker: owns the hs::Simulator and runs it paced against wall time.
//
// Lives in its own QThread. The GUI talks to it only by queued calls (whole parameter snapshots,
// reset, single step) and by atomics (running, speed); samples go back through the SampleChannel.
// Pacing as in MuJoCo's simulate: on each tick, integrate while simulated time lags wall time
// times the speed factor, within a time budget per tick; re-anchor after a pause, after a speed
// change or when far behind, instead of trying to catch up. At "max" speed each tick integrates for
// its whole budget. A failed advance stops the run and reports the message; the samples already
// published stay valid.
#pragma once

#include "sim/samplechannel.hpp"

#include <QObject>
#include <QString>

#include <atomic>
#include <chrono>
#include <limits>
#include <memory>
#include <vector>

class QTimer;

namespace hsui {

class SimWorker : public QObject {
    Q_OBJECT
public:
    // timeScale: T_c in seconds, to turn "times real time" into simulated units per wall second.
    // options: the simulator's options (the output step is set per run by resetTo).
    SimWorker(SampleChannel& channel, double timeScale, hs::SimulatorOptions options = {});
    ~SimWorker() override;

    // Thread-safe knobs, read by the model thread at every tick.
    void setRunning(bool running) { m_running.store(running); }
    bool isRunning() const { return m_running.load(); }
    void setSpeed(double realTimeFactor) { m_speed.store(realTimeFactor); }
    void setMaxSpeed(bool on) { m_maxSpeed.store(on); }
    // The run holds at this time (the last advance ends on it); infinity: no end.
    void setStopTime(double t) { m_stopTime.store(t); }

    // The following run in the model thread (invoke them queued).
    // Build a fresh simulator at t = 0 (outputStep <= 0: the model's default).
    void resetTo(const hs::Parameters& p, double outputStep, std::uint64_t generation, std::uint64_t version);
    // Apply a parameter snapshot at the current time (between two advances: a step boundary).
    void applyParameters(const hs::Parameters& p, std::uint64_t version);
    // Advance by one output step (used while paused).
    void stepOnce();
    // Start the tick timer; call once after moving to the thread.
    void start();
    void stop();

signals:
    void failed(const QString& message);

private:
    using Clock = std::chrono::steady_clock;
    void tick();
    void advanceBy(double dt);
    void reanchor(Clock::time_point now);
    void publish();
    void takeEvents();

    SampleChannel& m_channel;
    double m_timeScale;
    std::atomic<bool> m_running{false};
    std::atomic<double> m_speed{0.02};
    std::atomic<bool> m_maxSpeed{false};
    std::atomic<double> m_stopTime{std::numeric_limits<double>::infinity()};

    hs::SimulatorOptions m_options;
    std::unique_ptr<hs::Simulator> m_sim;
    QTimer* m_timer = nullptr;
    std::vector<hs::Sample> m_batch;
    // The events of the batch with their samples, evaluated with the parameters in force.
    std::vector<RecordedEvent> m_events;
    std::unique_ptr<hs::ServoModel> m_model;
    std::uint64_t m_generation = 0;
    std::uint64_t m_parameterVersion = 0;
    bool m_failed = false;
    // The simulator's own clock: the sum of the advances (time() is that of the last sample).
    double m_clock = 0;

    // pacing
    bool m_wasRunning = false;
    double m_pacedSpeed = -1;
    bool m_pacedMax = false;
    Clock::time_point m_anchorWall;
    double m_anchorSim = 0;
    // achieved speed, measured over about half a second
    Clock::time_point m_rateWall;
    double m_rateSim = 0;
    double m_achievedSpeed = 0;
    ModelStatus::Limit m_limit = ModelStatus::Limit::None;
    bool m_heldByMachine = false;
    bool m_heldByDisplay = false;
};

} // namespace hsui
