// The hybrid integrator: Boost.Odeint's dense-output Dormand-Prince 5(4) inside one mode (Rosenbrock 4
// for friction_model = lugre, whose bristle state is stiff: integrator.hpp), every
// mode transition (stick, breakaway, reversal, end stop, cavitation start and end) located as a
// root of an event function on the dense output with Boost.Math's TOMS 748, then a restart in the
// new mode. Output samples are taken at t_k = k * outputStep from the dense output, so the
// solver's own steps never leak into the output and the result does not depend on how the caller
// splits the run into advance() calls.
#pragma once

#include "servo_model.hpp"
#include "signals.hpp"

#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace hs {

// EventKind is declared with the mode table (servo_model.hpp).
std::string_view eventKindName(EventKind k);

struct Event {
    double t;
    EventKind kind;
    Motion from, to;
    StateVector state;                             // after the transition (the constraint of the new mode applied)
    bool cavitating1 = false, cavitating2 = false; // the chambers held after the transition

    // The whole mode after the transition: the one to evaluate `state` in (sampleAt, signals.hpp).
    Mode modeAfter() const { return {to, cavitating1, cavitating2}; }
};

struct Counters {
    std::uint64_t acceptedSteps = 0;
    std::uint64_t rejectedSteps = 0; // derived: each DOPRI5 attempt costs 6 RHS evaluations (FSAL)
    std::uint64_t rhsEvaluations = 0;
    std::uint64_t restarts = 0;
    std::uint64_t events[static_cast<int>(EventKind::Count)] = {};
    std::uint64_t chatterWarnings = 0;
    std::uint64_t samples = 0;

    std::uint64_t eventCount(EventKind k) const { return events[static_cast<int>(k)]; }
    std::uint64_t totalEvents() const;
};

struct SimulatorOptions {
    double outputStep = 0.0; // <= 0: 1/200 of the input period (sine) or 0.05 (step)
    // Optional: the output samples at t = 0 and at these times (increasing, > 0) instead of the
    // grid k * outputStep, each from the dense output (a fit's comparison at a record's own times).
    std::shared_ptr<const std::vector<double>> sampleTimes{};
    // input = measured: the spool command replayed (servo_model.hpp; none: u = 0 and a warning).
    std::shared_ptr<const CommandTrace> command{};
    // chattering guard: more than chatterEvents events within chatterSpan time units
    int chatterEvents = 200;
    double chatterSpan = 1e-6;
    // Events of the chattering kind are suppressed for this long after the guard trips.
    double chatterHold = 1e-3;
    // Work guards, counting every step attempt (accepted and rejected): a cap for one advance,
    // and a cap on the sustained cost per unit of simulated time (measured over windows of
    // costWindow attempts). Either ends the run with a message naming the likely cause.
    std::uint64_t maxAttemptsPerAdvance = 200'000'000;
    double maxAttemptsPerTime = 1e6;
    std::uint64_t costWindow = 1'000'000;
    // > 0: a cap on the step attempts of the whole run since the reset, however it is sliced (a
    // batch's or a Python run's work cap): past it the run ends Failed with what it did kept.
    std::uint64_t maxAttemptsPerRun = 0;
    bool recordEvents = true;
    // Checked between steps: when set, advance() returns Cancelled at the last emitted sample
    // (nothing lost; a later advance() goes on from there).
    const std::atomic<bool>* cancel = nullptr;
    // Optional: called between steps every 256 steps, on the thread that advances, with the
    // integrator's time and the step attempts (accepted and rejected) since the reset: the
    // progress and the cost estimate of a long run (cost_estimate.hpp). It changes no result.
    std::function<void(double t, std::uint64_t attempts)> watch{};
};

enum class AdvanceStatus { Ok, Failed, Cancelled };

struct AdvanceResult {
    AdvanceStatus status = AdvanceStatus::Ok;
    std::string message; // on failure: what, at which time, in which state
};

class Simulator {
public:
    explicit Simulator(const Parameters& p, SimulatorOptions options = {});
    ~Simulator();
    Simulator(const Simulator&) = delete;
    Simulator& operator=(const Simulator&) = delete;

    // Advance simulated time by dt, calling sink for each output sample with t in (t_now, t_now+dt]
    // (and the initial sample at t = 0 on the first call). On failure the state is left as it was
    // at the last good sample and the run can be reset.
    AdvanceResult advance(double dt, const std::function<void(const Sample&)>& sink);
    // The same, to the absolute time tEnd (no round-off of clock + dt).
    AdvanceResult advanceTo(double tEnd, const std::function<void(const Sample&)>& sink);
    // Convenience: run to absolute time tEnd collecting samples.
    AdvanceResult runTo(double tEnd, std::vector<Sample>& out);

    // Apply a whole new parameter set at the current time: state kept, integrator restarted.
    // The initial-state parameters take effect at the next reset.
    void setParameters(const Parameters& p);
    // Back to t = 0 with the initial state of the current parameters.
    void reset();

    const Parameters& parameters() const;
    const SimulatorOptions& options() const;
    double time() const;       // time of the last emitted sample / advance end
    StateVector state() const; // the integrator's state at time() (not rebuilt from the sample)
    Mode mode() const;         // mode at time()
    double outputStep() const;
    const Counters& counters() const;
    const std::vector<Event>& events() const; // every event since reset (if recordEvents)
    // The events recorded since the last call (or the reset), handed over and forgotten here: a
    // caller that runs for ever keeps the record bounded on its side (the GUI's EventLog).
    std::vector<Event> takeEvents();
    std::vector<std::string> warnings() const; // chattering, end-stop contact, ...

private:
    struct Impl;
    std::unique_ptr<Impl> m;
};

// Default output step for a parameter set: 1/200 of the input period (sine) or 0.05 (step).
double defaultOutputStep(const Parameters& p);

} // namespace hs
