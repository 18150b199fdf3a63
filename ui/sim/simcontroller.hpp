// The GUI thread's handle on the simulation: starts the model thread with its SimWorker, sends it
// parameter snapshots and commands, and drains its samples into the History on a frame timer.
// This is also the small testable API the GUI tests drive (no sleeps needed: every state change
// is visible through the accessors and signals below).
#pragma once

#include "sim/eventlog.hpp"
#include "sim/history.hpp"
#include "sim/samplechannel.hpp"
#include "scenario.hpp"

#include <QObject>
#include <QString>
#include <QThread>
#include <QTimer>

#include <cstdint>
#include <mutex>
#include <optional>
#include <vector>

namespace hsui {

class SimWorker;

class SimController : public QObject {
    Q_OBJECT
public:
    // Samples in flight between the threads: several frames' worth at full speed (about 6 MiB).
    static constexpr std::size_t channelCapacity = 65'536;
    // Samples the GUI takes into the history per frame at most (3 MiB): the bound of a frame's
    // work on new samples. At 60 frames/s that is 1.9 million samples/s, above what the model
    // thread makes at max speed in the stiffest preset-range case.
    static constexpr std::size_t samplesPerFrame = 32'768;

    // options: the simulator's options for every run (the tests use them to provoke a failure).
    explicit SimController(std::size_t historyCapacity = History::defaultCapacity, hs::SimulatorOptions options = {},
                           QObject* parent = nullptr);
    ~SimController() override;

    // Start the run of a scenario from t = 0 (its parameters and output step).
    void loadScenario(const hs::Scenario& scenario);
    // Send a whole parameter snapshot; the model thread applies it at its next step boundary.
    void setParameters(const hs::Parameters& p);
    // Back to t = 0 with the current parameters.
    void reset();
    void setRunning(bool running);
    void step();
    void setSpeed(double realTimeFactor);
    void setMaxSpeed(bool on);
    // Hold the run at time t (a lesson step's length): the model thread stops advancing there. A
    // reset or a new scenario clears it.
    void setStopTime(double t);

    bool isRunning() const { return m_running; }
    double speed() const { return m_speed; }
    bool maxSpeed() const { return m_maxSpeed; }
    const hs::Parameters& parameters() const { return m_parameters; }
    std::uint64_t parameterVersion() const { return m_parameterVersion; }
    const History& history() const { return m_history; }
    // The model's events since the reset, as far back as the history goes (cleared with it).
    const EventLog& events() const { return m_events; }
    // Events the channel had to drop (a chattering burst), since the reset.
    std::uint64_t eventsLost() const { return m_eventsLost; }
    // The latest status from the model thread (parameters as applied there, counters, time).
    const ModelStatus& modelStatus() const { return m_status; }
    std::uint64_t samplesReceived() const { return m_samplesReceived; }
    double timeScale() const { return m_timeScale; } // T_c [s]

    // The physical base of the loaded scenario (its "physical" section, else the default base;
    // bulkModulus = K1 P_s of the current parameters): the one base of the GUI's physical units,
    // of an imported measurement's units and of a fit. A base edit (the parameter panel's
    // Physical base group) sets it with the parameters it rescales; basesChanged() follows.
    hs::PhysicalBase physicalBase() const;
    void setPhysical(const hs::PhysicalBase& base, const hs::Parameters& p);

    // The loaded scenario with the current parameters: its own duration (or number of input
    // cycles), the base of a sweep.
    hs::Scenario studyScenario() const;
    // The scenario that reproduces the recorded history from t = 0 with the CLI, and whether it
    // does: false after a parameter change since the reset, or when the cap dropped the start.
    hs::Scenario recordedScenario() const;
    bool historyReproducible() const;
    double lastParameterChangeTime() const { return m_lastChangeTime; }
    // Contiguous samples in time order, for export.
    std::span<const hs::Sample> historySamples()
    {
        const std::lock_guard lock(m_historyCopy);
        return m_history.linearized();
    }
    // A copy of the history in time order, for an export: callable from any thread. It is meant
    // for the export's own thread, since a full history (1,000,000 samples, 92 MiB) takes 0.1 to
    // 0.5 s to copy. Meanwhile the history holds still: a frame that finds it being copied leaves
    // the new samples in the channel (the model thread waits when that is full, then goes on),
    // and a reset waits for the copy to end. The copy holds the samples up to `until` of the run
    // `generation`; none (nullopt) when that run has since been reset.
    std::optional<std::vector<hs::Sample>> copyHistory(std::uint64_t generation, double until) const;
    std::uint64_t generation() const { return m_generation; }

signals:
    void parametersChanged(const hs::Parameters& p); // GUI-side parameters, after any change
    void runningChanged(bool running);
    void historyCleared();
    void frameReady(); // new samples or status arrived this frame
    void failed(const QString& message);
    void baseChanged(const hs::PhysicalBase& base);

private:
    void drain();
    void restart(const hs::Parameters& p, double outputStep);

    QThread m_thread;
    SampleChannel m_channel;
    SimWorker* m_worker = nullptr;
    QTimer m_frameTimer;
    History m_history;
    EventLog m_events;
    std::uint64_t m_eventsLost = 0;
    // Held by copyHistory(); the GUI thread takes it to change m_history (see copyHistory).
    mutable std::mutex m_historyCopy;
    SampleChannel::Drained m_drained;
    ModelStatus m_status;
    hs::Parameters m_parameters;
    hs::Scenario m_scenario;
    double m_timeScale;
    bool m_running = false;
    double m_speed = 0.02;
    bool m_maxSpeed = false;
    std::uint64_t m_generation = 0;
    std::uint64_t m_parameterVersion = 0;
    std::uint64_t m_samplesReceived = 0;
    int m_changesSinceReset = 0;
    double m_lastChangeTime = 0;
};

} // namespace hsui
