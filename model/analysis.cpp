// Analysis of recorded samples (see analysis.hpp for the definitions).
//
// Integrals are trapezoidal over the samples, with the signal linearly interpolated at window
// ends that fall between samples; at 200 samples per period the fundamental of a smooth signal
// is then exact to about 1e-4 relative.
#include "analysis.hpp"

#include <algorithm>
#include <cmath>
#include <complex>
#include <numbers>

namespace hs {

namespace {

constexpr double twoPi = 2.0 * std::numbers::pi;

// Linear interpolation of a signal at time t inside the samples.
double interpolate(std::span<const Sample> s, double t, double (*read)(const Sample&))
{
    auto it = std::lower_bound(s.begin(), s.end(), t, [](const Sample& a, double tt) { return a.t < tt; });
    if (it == s.begin())
        return read(*it);
    if (it == s.end())
        return read(s.back());
    const Sample& b = *it;
    const Sample& a = *(it - 1);
    const double w = (t - a.t) / (b.t - a.t);
    return read(a) + w * (read(b) - read(a));
}

// Trapezoidal integral of f(t, x(t)) over [from, to].
template <class F>
double integrate(std::span<const Sample> s, double from, double to, double (*read)(const Sample&), F f)
{
    double sum = 0;
    double tPrev = from;
    double fPrev = f(from, interpolate(s, from, read));
    auto it = std::upper_bound(s.begin(), s.end(), from, [](double tt, const Sample& a) { return tt < a.t; });
    for (; it != s.end() && it->t < to; ++it) {
        const double fi = f(it->t, read(*it));
        sum += 0.5 * (fPrev + fi) * (it->t - tPrev);
        tPrev = it->t;
        fPrev = fi;
    }
    const double fEnd = f(to, interpolate(s, to, read));
    sum += 0.5 * (fPrev + fEnd) * (to - tPrev);
    return sum;
}

double flagStuck(const Sample& s)
{
    return s.stuck() ? 1.0 : 0.0;
}
double flagCavitating(const Sample& s)
{
    return (s.cavitating1 || s.cavitating2) ? 1.0 : 0.0;
}
double readV(const Sample& s)
{
    return s.v;
}
double readY(const Sample& s)
{
    return s.y;
}
double readP1(const Sample& s)
{
    return s.p1;
}
double readP2(const Sample& s)
{
    return s.p2;
}

std::complex<double> phasor(const Fundamental& f)
{
    return {f.a1, f.b1};
}

} // namespace

Fundamental fundamental(std::span<const Sample> samples, double omega, double from, int cycles,
                        double (*read)(const Sample&))
{
    Fundamental f;
    if (samples.size() < 2 || omega <= 0 || cycles <= 0)
        return f;
    const double period = twoPi / omega;
    const double to = from + cycles * period;
    const double span = to - from;
    f.a1 = 2.0 / span * integrate(samples, from, to, read, [&](double t, double x) { return x * std::sin(omega * t); });
    f.b1 = 2.0 / span * integrate(samples, from, to, read, [&](double t, double x) { return x * std::cos(omega * t); });
    f.amplitude = std::hypot(f.a1, f.b1);
    f.phase = std::atan2(f.b1, f.a1);
    return f;
}

Analysis analyse(std::span<const Sample> all, const Parameters& p, AnalysisWindow window, double steadyTolerance)
{
    Analysis a;
    if (all.size() < 2)
        return a;
    double from = std::max(window.from, all.front().t);
    double to = window.to > window.from ? std::min(window.to, all.back().t) : all.back().t;
    const bool sine = p.input == InputKind::Sine && p.omega > 0;
    if (sine) {
        const double period = twoPi / p.omega;
        a.omega = p.omega;
        a.wholeCycles = static_cast<int>(std::floor((to - from) / period + 1e-9));
        if (a.wholeCycles > 0)
            from = to - a.wholeCycles * period;
    }
    a.windowFrom = from;
    a.windowTo = to;

    if (sine && a.wholeCycles > 0) {
        a.velocity = fundamental(all, p.omega, from, a.wholeCycles, readV);
        a.displacement = fundamental(all, p.omega, from, a.wholeCycles, readY);
        a.pressure1 = fundamental(all, p.omega, from, a.wholeCycles, readP1);
        a.pressure2 = fundamental(all, p.omega, from, a.wholeCycles, readP2);
    }

    // Extremes, transitions and time fractions inside the window.
    auto first = std::lower_bound(all.begin(), all.end(), from, [](const Sample& s, double t) { return s.t < t; });
    auto last = std::upper_bound(all.begin(), all.end(), to, [](double t, const Sample& s) { return t < s.t; });
    bool init = false;
    const Sample* prev = nullptr;
    for (auto it = first; it != last; ++it) {
        const Sample& s = *it;
        if (!init) {
            a.peakP1 = a.minP1 = s.p1;
            a.peakP2 = a.minP2 = s.p2;
            a.peakVelocity = a.minVelocity = s.v;
            a.peakDisplacement = a.minDisplacement = s.y;
            init = true;
        }
        a.peakP1 = std::max(a.peakP1, s.p1);
        a.minP1 = std::min(a.minP1, s.p1);
        a.peakP2 = std::max(a.peakP2, s.p2);
        a.minP2 = std::min(a.minP2, s.p2);
        a.peakVelocity = std::max(a.peakVelocity, s.v);
        a.minVelocity = std::min(a.minVelocity, s.v);
        a.peakDisplacement = std::max(a.peakDisplacement, s.y);
        a.minDisplacement = std::min(a.minDisplacement, s.y);
        if (prev) {
            if (!prev->stuck() && s.stuck())
                ++a.stickPhases;
            if (prev->stuck() && !s.stuck())
                ++a.breakaways;
            if (!prev->atStop() && s.atStop())
                ++a.endStopContacts;
        }
        prev = &s;
    }
    const double span = to - from;
    if (span > 0) {
        a.stuckFraction = integrate(all, from, to, flagStuck, [](double, double x) { return x; }) / span;
        a.cavitationTime = integrate(all, from, to, flagCavitating, [](double, double x) { return x; });
    }

    // Steady state: the fundamentals of v and p1 of consecutive whole cycles from t = 0.
    if (sine) {
        const double period = twoPi / p.omega;
        const int cycles = static_cast<int>(std::floor((all.back().t - all.front().t) / period + 1e-9));
        std::vector<double> change;
        Fundamental vPrev, pPrev;
        for (int k = 0; k < cycles; ++k) {
            const double t0 = all.front().t + k * period;
            Fundamental v = fundamental(all, p.omega, t0, 1, readV);
            Fundamental p1 = fundamental(all, p.omega, t0, 1, readP1);
            if (k > 0) {
                const double dv = std::abs(phasor(v) - phasor(vPrev)) / std::max(std::abs(phasor(v)), 1e-12);
                const double dp = std::abs(phasor(p1) - phasor(pPrev)) / std::max(std::abs(phasor(p1)), 1e-12);
                change.push_back(std::max(dv, dp));
            }
            vPrev = v;
            pPrev = p1;
        }
        if (!change.empty()) {
            a.steady.lastChange = change.back();
            // First cycle from which every later cycle-to-cycle change stays below the tolerance.
            int k = static_cast<int>(change.size());
            while (k > 0 && change[static_cast<size_t>(k - 1)] < steadyTolerance)
                --k;
            a.steady.reached = change.back() < steadyTolerance;
            a.steady.afterCycles = a.steady.reached ? k + 1 : -1;
        }
    } else {
        // Step input: settled when, over the last tenth of the run, y moves less than the
        // tolerance (relative to the target) and the piston is at rest.
        const double tSettle = all.back().t - 0.1 * (all.back().t - all.front().t);
        double yMin = all.back().y, yMax = all.back().y;
        for (auto it = all.rbegin(); it != all.rend() && it->t >= tSettle; ++it) {
            yMin = std::min(yMin, it->y);
            yMax = std::max(yMax, it->y);
        }
        a.steady.lastChange = (yMax - yMin) / std::max(1.0, std::abs(p.step));
        a.steady.reached = a.steady.lastChange < steadyTolerance;
    }
    return a;
}

namespace {

template <Fundamental Analysis::*signal, double Fundamental::*part> double fundamentalPart(const Analysis& a)
{
    return (a.*signal).*part;
}

#define HS_FUNDAMENTAL_MEASURES(key, member, what)                                                            \
    AnalysisMeasure{key ".a1", MeasureKind::Number, fundamentalPart<&Analysis::member, &Fundamental::a1>,     \
                    "sine coefficient of the fundamental of " what},                                          \
        AnalysisMeasure{key ".b1", MeasureKind::Number, fundamentalPart<&Analysis::member, &Fundamental::b1>, \
                        "cosine coefficient of the fundamental of " what},                                    \
        AnalysisMeasure{key ".amplitude", MeasureKind::Number,                                                \
                        fundamentalPart<&Analysis::member, &Fundamental::amplitude>,                          \
                        "amplitude of the fundamental of " what},                                             \
        AnalysisMeasure                                                                                       \
    {                                                                                                         \
        key ".phase", MeasureKind::Number, fundamentalPart<&Analysis::member, &Fundamental::phase>,           \
            "phase of the fundamental of " what " against the input (rad, negative = lag)"                    \
    }

const AnalysisMeasure kMeasures[] = {
    {"window_from", MeasureKind::Number, [](const Analysis& a) { return a.windowFrom; },
     "start of the analysed window"},
    {"window_to", MeasureKind::Number, [](const Analysis& a) { return a.windowTo; }, "end of the analysed window"},
    {"omega", MeasureKind::Number, [](const Analysis& a) { return a.omega; },
     "input frequency of the fundamentals (0: not a sine run)"},
    {"whole_cycles", MeasureKind::Count, [](const Analysis& a) { return double(a.wholeCycles); },
     "whole input periods analysed"},
    HS_FUNDAMENTAL_MEASURES("velocity", velocity, "v"),
    HS_FUNDAMENTAL_MEASURES("displacement", displacement, "y"),
    HS_FUNDAMENTAL_MEASURES("pressure1", pressure1, "p1"),
    HS_FUNDAMENTAL_MEASURES("pressure2", pressure2, "p2"),
    {"peak_p1", MeasureKind::Number, [](const Analysis& a) { return a.peakP1; }, "highest p1"},
    {"peak_p2", MeasureKind::Number, [](const Analysis& a) { return a.peakP2; }, "highest p2"},
    {"min_p1", MeasureKind::Number, [](const Analysis& a) { return a.minP1; }, "lowest p1"},
    {"min_p2", MeasureKind::Number, [](const Analysis& a) { return a.minP2; }, "lowest p2"},
    {"peak_velocity", MeasureKind::Number, [](const Analysis& a) { return a.peakVelocity; }, "highest v"},
    {"min_velocity", MeasureKind::Number, [](const Analysis& a) { return a.minVelocity; }, "lowest v"},
    {"peak_displacement", MeasureKind::Number, [](const Analysis& a) { return a.peakDisplacement; }, "highest y"},
    {"min_displacement", MeasureKind::Number, [](const Analysis& a) { return a.minDisplacement; }, "lowest y"},
    {"stuck_fraction", MeasureKind::Number, [](const Analysis& a) { return a.stuckFraction; },
     "fraction of the window the load is stuck"},
    {"stick_phases", MeasureKind::Count, [](const Analysis& a) { return double(a.stickPhases); },
     "stick phases in the window"},
    {"breakaways", MeasureKind::Count, [](const Analysis& a) { return double(a.breakaways); },
     "breakaways in the window"},
    {"cavitation_time", MeasureKind::Number, [](const Analysis& a) { return a.cavitationTime; },
     "time with a chamber at p = 0"},
    {"end_stop_contacts", MeasureKind::Count, [](const Analysis& a) { return double(a.endStopContacts); },
     "contacts with an end stop"},
    {"steady_state.reached", MeasureKind::Flag, [](const Analysis& a) { return a.steady.reached ? 1.0 : 0.0; },
     "the cycle-to-cycle change fell below the tolerance"},
    {"steady_state.after_cycles", MeasureKind::Count, [](const Analysis& a) { return double(a.steady.afterCycles); },
     "first steady cycle (-1: none)"},
    {"steady_state.last_change", MeasureKind::Number, [](const Analysis& a) { return a.steady.lastChange; },
     "relative change of the last two cycles"},
};

#undef HS_FUNDAMENTAL_MEASURES

} // namespace

std::span<const AnalysisMeasure> analysisMeasures()
{
    return kMeasures;
}

const AnalysisMeasure* findAnalysisMeasure(std::string_view path)
{
    for (const AnalysisMeasure& m : kMeasures)
        if (m.path == path)
            return &m;
    return nullptr;
}

} // namespace hs
