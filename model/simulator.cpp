// The hybrid integrator (see simulator.hpp).
//
// Inside one mode the right-hand side is smooth and Boost.Odeint's dense-output Dormand-Prince
// 5(4) integrates it with error control. After every accepted step each event function g of the
// mode is compared at both ends of the step; g <= 0 at the start and g > 0 at the end is a
// crossing. Its instant is the root of g on the step's dense output (Boost.Math TOMS 748, to a
// bracket of ~1e-13 relative), and the new mode is decided at the far side of that bracket, where
// g has definitely crossed: this is what keeps a root sitting at a restart point from firing again.
//
// Event functions (each fires on an upward zero crossing; the list of each mode, the snap at its
// events and the event kinds are the mode table of servo_model.hpp, the friction terms friction.hpp):
//   slipping forward    -v (velocity reaches zero)        y - y_stop (reaches the upper stop)
//   slipping backward    v                                 -y - y_stop
//   stuck                |F_d| - f_s (breakaway)
//   at upper/lower stop -F_d / F_d (the force pulls away from the stop)
//   chamber i free      -p_i (cavitation starts);   cavitating: raw dp_i/dt (it ends)
//
// Output samples are taken at t_k = k h from the dense output. Steps are taken only when the next
// sample lies beyond the integrator's time, and samples before an event are taken from the old
// segment into a queue, so the trajectory does not depend on how the caller splits advance().
#include "simulator.hpp"

#include "friction.hpp"
#include "integrator.hpp"

#include <boost/math/tools/toms748_solve.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <deque>
#include <limits>
#include <numbers>
#include <span>
#include <sstream>
#include <utility>

namespace hs {

// eventKindName, Counters::totalEvents and defaultOutputStep: simulator_types.cpp.

namespace {

bool finite(const StateVector& x)
{
    return std::all_of(x.begin(), x.end(), [](double v) { return std::isfinite(v); });
}

std::string describeState(double t, const StateVector& x, const Mode& mode)
{
    std::ostringstream s;
    s.precision(10);
    s << "t = " << t << ", p1 = " << x[P1] << ", p2 = " << x[P2] << ", y = " << x[Y] << ", v = " << x[V] << ", "
      << motionName(mode.motion);
    return s.str();
}

} // namespace

struct Simulator::Impl {
    Parameters params;
    SimulatorOptions opt;
    ServoModel model{params};
    double h = 0.01; // output step
    double maxDt = 1.0;

    ModeIntegrator stepper;
    Mode mode;
    std::uint64_t nextIndex = 0; // index of the next sample to emit: t = gridOrigin + index h
    double gridOrigin = 0;
    double clock = 0; // end of the last advance
    Sample last;      // last emitted sample (exact state and mode at its time)
    bool haveLast = false;
    StateVector lastState{}; // the integrator's state at last.t
    // Samples taken from a segment that an event ended, with their states.
    struct Taken {
        Sample sample;
        StateVector x;
    };
    std::deque<Taken> pending;
    bool failed = false;
    std::string failure;

    Counters counters;
    std::vector<Event> events;
    std::deque<double> recentEvents;
    double suppressUntil = -1; // chattering guard: event detection off until then
    struct CostMark {
        double t = 0;
        std::uint64_t attempts = 0, restarts = 0;
    } costMark; // start of the current window of the work guard
    std::vector<std::string> warnings;
    bool stopWarned = false;

    explicit Impl(const Parameters& p, SimulatorOptions o) : params(p), opt(o) { configure(); }

    void configure()
    {
        model = ServoModel(params, opt.command);
        h = opt.outputStep > 0 ? opt.outputStep : defaultOutputStep(params);
        // The step size is limited to a fraction of the input and dither periods so that no
        // event function can cross twice unseen within one step of a slow, stuck segment.
        maxDt = params.input == InputKind::Sine                      ? 2.0 * std::numbers::pi / params.omega / 40.0
                : params.input == InputKind::Measured && opt.command ? opt.command->stepBound()
                                                                     : 1.0;
        if (params.dither_amplitude > 0)
            maxDt = std::min(maxDt, 2.0 * std::numbers::pi / params.dither_omega / 20.0);
        // LuGre is stiff (its bristles): Rosenbrock 4 for it, DOPRI5 otherwise (integrator.hpp).
        stepper.configure(params.atol, params.rtol, maxDt, params.friction_model == FrictionModel::LuGre,
                          model.spoolLagged());
    }

    void restart(double t, const StateVector& x)
    {
        stepper.initialize(x, t, std::min(maxDt, 1e-3));
        ++counters.restarts;
    }

    void resetToInitial()
    {
        configure();
        StateVector x0{params.p1_initial, params.p2_initial, params.y_initial, 0.0};
        mode = model.decideMode(0.0, x0);
        nextIndex = 0;
        gridOrigin = 0;
        clock = 0;
        haveLast = false;
        pending.clear();
        failed = false;
        failure.clear();
        counters = Counters{};
        events.clear();
        recentEvents.clear();
        suppressUntil = -1;
        costMark = {};
        warnings.clear();
        stopWarned = false;
        restart(0.0, x0);
    }

    double sampleTime(std::uint64_t k) const
    {
        if (!opt.sampleTimes)
            return gridOrigin + static_cast<double>(k) * h;
        const std::vector<double>& at = *opt.sampleTimes; // t = 0, then the given times, then none
        return k == 0 ? 0.0 : k <= at.size() ? at[k - 1] : std::numeric_limits<double>::infinity();
    }

    Sample makeSample(double t, const StateVector& x, const Mode& m) const { return sampleAt(model, t, x, m); }

    // State on the current segment; at its end (or on a segment of zero length, just after a
    // restart) the integrator's own state, since the interpolant divides by the segment length.
    StateVector stateAt(double t) const
    {
        if (t >= stepper.currentTime() || stepper.previousTime() >= stepper.currentTime())
            return stepper.currentState();
        StateVector x;
        stepper.calcState(t, x);
        return x;
    }

    // The event functions of the current mode (checked after every step: no allocation).
    std::span<const Guard> guards() const { return modeSpec(mode.motion).guards(); }

    // Event function: fires when it crosses from <= 0 to > 0. s is the direction of the mode.
    double guardValue(Guard g, double t, const StateVector& x) const
    {
        const double fd = model.drivingForce(x);
        const double yStop = model.strokeLimit();
        const bool forward = modeSpec(mode.motion).direction > 0;
        switch (g) {
        case Guard::Velocity: return forward ? -x[V] : x[V];
        case Guard::Stop: return forward ? x[Y] - yStop : -x[Y] - yStop;
        case Guard::Breakaway: return breakawayMargin(params, fd, x);
        case Guard::StopRelease: return forward ? -fd : fd;
        case Guard::Cavitation1: return cavitationGuard(P1, mode.cavitating1, t, x);
        case Guard::Cavitation2: return cavitationGuard(P2, mode.cavitating2, t, x);
        }
        return -1;
    }

    // Held chamber: its refill rate (the hold ends when it turns positive). Free chamber: the
    // pressure has fallen to p_drained and the inflow cannot lift it (both, so min of the two).
    double cavitationGuard(StateIndex chamber, bool held, double t, const StateVector& x) const
    {
        // A free chamber above p_drained: the first term is negative and decides the sign, so the
        // refill rate (one more evaluation of the model, with its sine) is not needed. The value
        // then differs from the min only while both are negative, so no crossing moves.
        if (!held && x[chamber] > kDrainedPressure)
            return kDrainedPressure - x[chamber];
        const double refill = model.refillRate(chamber, mode, t, x);
        return held ? refill : std::min(kDrainedPressure - x[chamber], -refill);
    }

    // Earliest crossing in (t0, t1]: the time just past the root, or t1 + 1 if none.
    double locate(Guard g, double t0, const StateVector& x0, double t1, const StateVector& x1) const
    {
        const double g0 = guardValue(g, t0, x0);
        const double g1 = guardValue(g, t1, x1);
        if (!(g0 <= 0 && g1 > 0))
            return t1 + 1;
        auto f = [&](double t) { return guardValue(g, t, stateAt(t)); };
        auto tol = [](double a, double b) { return std::abs(b - a) <= 1e-13 * std::max(1.0, std::abs(b)); };
        if (g0 < 0) {
            std::uintmax_t iterations = 200;
            auto [a, b] = boost::math::tools::toms748_solve(f, t0, t1, g0, g1, tol, iterations);
            // The far side of the bracket is the first point known to be past the crossing.
            if (f(b) > 0)
                return b;
            double lo = a, hi = t1;
            for (int i = 0; i < 200 && !tol(lo, hi); ++i) {
                const double mid = 0.5 * (lo + hi);
                (f(mid) > 0 ? hi : lo) = mid;
            }
            return hi;
        }
        // g0 == 0 exactly: the root sits at the start; find the first point where g > 0.
        double lo = t0, hi = t1;
        for (int i = 0; i < 200 && !tol(lo, hi); ++i) {
            const double mid = 0.5 * (lo + hi);
            (f(mid) > 0 ? hi : lo) = mid;
        }
        return hi;
    }

    void recordTransition(double t, const StateVector& x, const Mode& from, const Mode& to)
    {
        auto add = [&](EventKind k) {
            ++counters.events[static_cast<int>(k)];
            if (opt.recordEvents)
                events.push_back({t, k, from.motion, to.motion, x, to.cavitating1, to.cavitating2});
        };
        if (from.motion != to.motion)
            add(transitionKind(from.motion, to.motion));
        if (!from.cavitating1 && to.cavitating1)
            add(EventKind::CavitationStart);
        if (!from.cavitating2 && to.cavitating2)
            add(EventKind::CavitationStart);
        if (from.cavitating1 && !to.cavitating1)
            add(EventKind::CavitationEnd);
        if (from.cavitating2 && !to.cavitating2)
            add(EventKind::CavitationEnd);
        const ModeSpec& entered = modeSpec(to.motion);
        if (entered.friction == FrictionBranch::None && !stopWarned) {
            stopWarned = true;
            warnings.push_back(
                "end stop reached at t = " + formatReadable(t) +
                " (y = " + formatReadable(entered.direction > 0 ? model.strokeLimit() : -model.strokeLimit()) + ")");
        }
    }

    // Chattering guard: too many events in a tiny span suppresses event detection for a while.
    void checkChatter(double t)
    {
        recentEvents.push_back(t);
        while (!recentEvents.empty() && recentEvents.front() < t - opt.chatterSpan)
            recentEvents.pop_front();
        if (static_cast<int>(recentEvents.size()) > opt.chatterEvents) {
            ++counters.chatterWarnings;
            suppressUntil = t + opt.chatterHold;
            recentEvents.clear();
            if (counters.chatterWarnings <= 10)
                warnings.push_back("chattering: more than " + std::to_string(opt.chatterEvents) +
                                   " mode changes within " + formatReadable(opt.chatterSpan) +
                                   " at t = " + formatReadable(t) + "; events held off for " +
                                   formatReadable(opt.chatterHold) + " (" + std::string(motionName(mode.motion)) + ")");
        }
    }

    // Queue every sample of the current segment up to and including time t.
    void queueSamplesUpTo(double t)
    {
        for (std::uint64_t k = nextIndex + pending.size();; ++k) {
            const double ts = sampleTime(k);
            if (ts > t)
                break;
            const StateVector x = stateAt(ts);
            pending.push_back({makeSample(ts, x, mode), x});
        }
    }

    // One accepted step, with event location and restart. Returns false on failure.
    bool step()
    {
        const double t0 = stepper.currentTime();
        const StateVector x0 = stepper.currentState();
        const std::uint64_t tries = stepper.doStep(model, mode, &counters.rhsEvaluations);
        ++counters.acceptedSteps;
        if (stepper.stiff()) {
            // Rosenbrock 4 reports its attempts (one Jacobian each).
            counters.rejectedSteps += tries - 1;
        } else {
            // Each Dormand-Prince attempt costs 6 evaluations (FSAL), each restart one.
            const std::uint64_t attempts = (counters.rhsEvaluations - counters.restarts) / 6;
            counters.rejectedSteps = attempts > counters.acceptedSteps ? attempts - counters.acceptedSteps : 0;
        }
        const double t1 = stepper.currentTime();
        const StateVector x1 = stepper.currentState();
        if (!finite(x1) || !(t1 > t0)) {
            failed = true;
            failure = "integration failed (non-finite state or no progress) after " + describeState(t0, x0, mode);
            return false;
        }
        const bool suppressed = t0 < suppressUntil;
        if (suppressed && t1 >= suppressUntil) {
            // The hold of the chattering guard ends inside this step: decide the mode afresh there.
            transitionAt(suppressUntil);
            return true;
        }
        if (suppressed)
            return true;
        // The crossings of this step in time order; the first that changes the mode is taken.
        std::array<double, kMaxGuards> crossings{};
        std::size_t count = 0;
        for (Guard g : guards()) {
            const double tc = locate(g, t0, x0, t1, x1);
            if (tc > t1)
                continue;
            // Insertion into the sorted list (at most kMaxGuards entries).
            std::size_t k = count++;
            for (; k > 0 && crossings[k - 1] > tc; --k)
                crossings[k] = crossings[k - 1];
            crossings[k] = tc;
        }
        for (std::size_t i = 0; i < count; ++i)
            if (transitionAt(crossings[i]))
                break;
        return true;
    }

    // The state at time t on the current segment, snapped onto the constraints of the mode that
    // an event there starts, and that mode.
    std::pair<StateVector, Mode> stateAfterEvent(double t) const
    {
        StateVector x = stateAt(t);
        const double yStop = model.strokeLimit();
        const ModeSpec& leaving = modeSpec(mode.motion);
        switch (leaving.snap) {
        case LeaveSnap::RestAndStops:
            // Velocity reached zero: from rest, decideMode sticks or reverses by the force.
            if (leaving.direction > 0 ? x[V] <= 0 : x[V] >= 0)
                x[V] = 0.0;
            if (x[Y] >= yStop || x[Y] <= -yStop) {
                x[Y] = std::clamp(x[Y], -yStop, yStop);
                x[V] = 0.0; // the stop is inelastic
            }
            break;
        case LeaveSnap::Rest: x[V] = 0.0; break;
        }
        const Mode next = model.decideMode(t, x);
        snapPressures(x, next);
        return {x, next};
    }

    // A held chamber sits at exactly zero; a free one never below it.
    static void snapPressures(StateVector& x, const Mode& m)
    {
        x[P1] = m.cavitating1 ? 0.0 : std::max(x[P1], 0.0);
        x[P2] = m.cavitating2 ? 0.0 : std::max(x[P2], 0.0);
    }

    // Switch mode at time t on the current segment and restart the integrator there. A crossing
    // after which the mode is the same (a root within round-off of the constraint) is no
    // transition: the segment goes on without a restart, and false is returned.
    bool transitionAt(double t)
    {
        const auto [x, next] = stateAfterEvent(t);
        if (next == mode)
            return false;
        queueSamplesUpTo(t);
        const Mode from = mode;
        mode = next;
        recordTransition(t, x, from, mode);
        checkChatter(t);
        restart(t, x);
        return true;
    }

    std::uint64_t attempts() const { return counters.acceptedSteps + counters.rejectedSteps; }

    // The work guards (SimulatorOptions): false, with the failure set, when one is exceeded.
    bool withinWorkBudget(std::uint64_t startAttempts)
    {
        const std::uint64_t done = attempts();
        const double t = stepper.currentTime();
        if (done - startAttempts > opt.maxAttemptsPerAdvance) {
            failed = true;
            failure = "more than " + std::to_string(opt.maxAttemptsPerAdvance) + " step attempts for one advance; " +
                      costDiagnosis(done - costMark.attempts, t - costMark.t);
            return false;
        }
        if (opt.maxAttemptsPerRun > 0 && done > opt.maxAttemptsPerRun) {
            failed = true;
            failure = "more than " + std::to_string(opt.maxAttemptsPerRun) +
                      " step attempts for the run (its work cap); " +
                      costDiagnosis(done - costMark.attempts, t - costMark.t);
            return false;
        }
        if (done - costMark.attempts < opt.costWindow)
            return true;
        const double span = t - costMark.t;
        const double spent = static_cast<double>(done - costMark.attempts);
        if (spent > opt.maxAttemptsPerTime * span) {
            failed = true;
            failure = "the run needs " + formatNumber(std::round(spent / std::max(span, 1e-300))) +
                      " step attempts per unit of simulated time (more than the limit of " +
                      formatNumber(opt.maxAttemptsPerTime) + "); " + costDiagnosis(done - costMark.attempts, span);
            return false;
        }
        costMark = {t, done, counters.restarts};
        return true;
    }

    // Why steps are small: mode changes in the window, or the fastest local rate of the state.
    std::string costDiagnosis(std::uint64_t spent, double span) const
    {
        const double t = stepper.currentTime();
        const StateVector x = stepper.currentState();
        std::string text = "over the last " + formatNumber(span) + " time units before " + describeState(t, x, mode) +
                           " the steps averaged " +
                           formatNumber(span / std::max<double>(1.0, static_cast<double>(spent)));
        const std::uint64_t restarts = counters.restarts - costMark.restarts;
        if (restarts * 20 > spent)
            return text + ", with " + std::to_string(restarts) + " mode changes: the mode chatters";
        // The diagonal of the Jacobian by differences: the rate at which each state relaxes.
        StateVector f0{}, f1{};
        model.derivatives(mode, t, x, f0);
        const char* names[] = {"chamber 1 pressure p1", "chamber 2 pressure p2"};
        double fastest = 0;
        int which = -1;
        for (int i : {P1, P2}) {
            StateVector xp = x;
            const double dx = std::max(1e-8 * std::abs(x[i]), 1e-14);
            xp[i] += dx;
            model.derivatives(mode, t, xp, f1);
            const double rate = std::abs((f1[i] - f0[i]) / dx);
            if (rate > fastest) {
                fastest = rate;
                which = i;
            }
        }
        if (which >= 0)
            text += "; the " + std::string(names[which]) + " relaxes at a rate of " + formatNumber(fastest) +
                    " (the equations are stiff there)";
        return text + "; raise atol (" + formatNumber(params.atol) + ") or rtol (" + formatNumber(params.rtol) +
               "), or change the parameters";
    }

    void emit(const Sample& s, const StateVector& x, const std::function<void(const Sample&)>& sink)
    {
        last = s;
        lastState = x;
        haveLast = true;
        ++nextIndex;
        ++counters.samples;
        if (sink)
            sink(s);
    }

    AdvanceResult advanceTo(double tEnd, const std::function<void(const Sample&)>& sink)
    {
        if (failed)
            return {AdvanceStatus::Failed, failure};
        const std::uint64_t startAttempts = attempts();
        unsigned stepsSinceCheck = 0;
        for (;;) {
            const double ts = sampleTime(nextIndex);
            if (ts > tEnd + 1e-12 * std::max(1.0, std::abs(tEnd)))
                break;
            if (!pending.empty()) {
                emit(pending.front().sample, pending.front().x, sink);
                pending.pop_front();
                continue;
            }
            if (ts <= stepper.currentTime()) {
                const StateVector x = stateAt(ts);
                emit(makeSample(ts, x, mode), x, sink);
                continue;
            }
            if ((opt.cancel || opt.watch) && (++stepsSinceCheck & 255u) == 0) {
                if (opt.cancel && opt.cancel->load(std::memory_order_relaxed))
                    return {AdvanceStatus::Cancelled, "cancelled at t = " + formatNumber(last.t)};
                if (opt.watch)
                    opt.watch(stepper.currentTime(), attempts());
            }
            if (!step())
                return {AdvanceStatus::Failed, failure};
            if (!withinWorkBudget(startAttempts))
                return {AdvanceStatus::Failed, failure};
        }
        clock = tEnd;
        return {};
    }

    void setParameters(const Parameters& p)
    {
        StateVector x = currentState();
        const double t = haveLast ? last.t : 0.0;
        // Restart from the real state on the constraints of its mode: a held load at v = 0, a
        // held chamber at 0 and a free one never below it (a cavitation root's bracket may leave
        // it a rounding error under it).
        if (haveLast) {
            const Mode m = lastMode();
            if (isHeld(m.motion))
                x[V] = 0.0;
            snapPressures(x, m);
        }
        const double oldStep = h;
        const bool wasLagged = model.spoolLagged();
        params = p;
        configure();
        carrySpoolState(params, haveLast ? last.spool : 0.0, wasLagged, x); // a lag switched on starts at z
        const double yStop = model.strokeLimit();
        if (std::abs(x[Y]) > yStop) {
            x[Y] = std::clamp(x[Y], -yStop, yStop);
            x[V] = 0.0;
        }
        pending.clear();
        failed = false;
        failure.clear();
        suppressUntil = -1;
        costMark = {t, attempts(), counters.restarts};
        recentEvents.clear();
        mode = model.decideMode(t, x);
        restart(t, x);
        if (haveLast) {
            clock = last.t;
            // Samples go on from the restart time, on the new output step.
            if (h != oldStep && !opt.sampleTimes) {
                gridOrigin = last.t;
                nextIndex = 1;
            }
        }
    }

    StateVector currentState() const
    {
        if (!haveLast)
            return {params.p1_initial, params.p2_initial, params.y_initial, 0.0};
        return lastState;
    }

    Mode lastMode() const { return Mode{last.motion, last.cavitating1, last.cavitating2}; }
};

Simulator::Simulator(const Parameters& p, SimulatorOptions options) : m(std::make_unique<Impl>(p, options))
{
    m->resetToInitial();
}

Simulator::~Simulator() = default;

AdvanceResult Simulator::advance(double dt, const std::function<void(const Sample&)>& sink)
{
    return m->advanceTo(m->clock + dt, sink);
}

AdvanceResult Simulator::advanceTo(double tEnd, const std::function<void(const Sample&)>& sink)
{
    return m->advanceTo(tEnd, sink);
}

AdvanceResult Simulator::runTo(double tEnd, std::vector<Sample>& out)
{
    return m->advanceTo(tEnd, [&](const Sample& s) { out.push_back(s); });
}

void Simulator::setParameters(const Parameters& p)
{
    m->setParameters(p);
}
void Simulator::reset()
{
    m->resetToInitial();
}
const Parameters& Simulator::parameters() const
{
    return m->params;
}
const SimulatorOptions& Simulator::options() const
{
    return m->opt;
}
double Simulator::time() const
{
    return m->haveLast ? m->last.t : 0.0;
}
StateVector Simulator::state() const
{
    return m->currentState();
}
Mode Simulator::mode() const
{
    return m->haveLast ? m->lastMode() : m->mode;
}
double Simulator::outputStep() const
{
    return m->h;
}
const Counters& Simulator::counters() const
{
    return m->counters;
}
const std::vector<Event>& Simulator::events() const
{
    return m->events;
}
std::vector<Event> Simulator::takeEvents()
{
    return std::exchange(m->events, {});
}
std::vector<std::string> Simulator::warnings() const
{
    return m->warnings;
}

} // namespace hs
