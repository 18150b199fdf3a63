// The expected wall time of a run or a study, known from its first steps (issue 27 item 4).
//
// The run (or all the runs of a study together) is watched while it goes: the wall time since it
// started, the simulated time done and the step attempts so far (SimulatorOptions::watch, every
// 256 steps). Once the warm-up is over (kCostWarmupSeconds of wall time, with some simulated time
// and some steps done) the cost is extrapolated from what was measured:
//
//   steps per unit of simulated time   s = steps / done
//   seconds per step                   c = elapsed / steps
//   time left                          (total - done) * s * c
//
// (which is elapsed * (total - done) / done, but split so that the message can say why a run is
// slow: a stiff LuGre set takes 82,000 steps per T_c where a Coulomb one takes a few dozen). For a
// study the sums over its runs are used: with W workers the runs advance W at a time and the
// elapsed wall time per step is that of all of them together, so the same formula holds. The
// estimate assumes the rest of the run costs what its start did; a run whose start is not typical
// (a transient, then a steady cycle) is mis-estimated by that much.
//
// The CLI prints the estimate once, as a warning on stderr, when it exceeds kLongRunSeconds
// ("... will take about 12 days ...; Ctrl+C to stop"); the GUI's studies show it with their
// progress.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace hs {

// Wall time watched before the first estimate.
inline constexpr double kCostWarmupSeconds = 0.5;
// A run or study expected to take longer than this is announced (the CLI's warning).
inline constexpr double kLongRunSeconds = 60;

struct CostEstimate {
    bool ready = false;          // past the warm-up: the numbers below are set
    double elapsed = 0;          // wall seconds so far
    double done = 0, total = 0;  // simulated time done, and in all
    std::uint64_t steps = 0;     // step attempts so far
    double stepsPerTime = 0;     // s
    double secondsPerStep = 0;   // c
    double remainingSeconds = 0; // (total - done) s c
    double totalSeconds() const { return elapsed + remainingSeconds; }
};

// The estimate from one observation (see the file header); not ready before `warmup` seconds,
// or while no simulated time or no step has been done.
CostEstimate estimateCost(double elapsedSeconds, double done, double total, std::uint64_t steps,
                          double warmup = kCostWarmupSeconds);

// A wall time as a person reads it: "40 s", "12 min", "3.5 h", "12 days".
std::string formatWallTime(double seconds);

// "<what> will take about 12 days (82,000 steps per time unit over the first 0.8 s, 1.8 us a
// step, 1e+07 time units to go); Ctrl+C to stop"
std::string costWarning(std::string_view what, const CostEstimate& estimate);

// "about 3 h left" with the steps per time unit, for a progress line.
std::string costProgressText(const CostEstimate& estimate);

// Watches one run or study and says once when it will be long: observe() returns the estimate the
// first time it is ready and its total exceeds the threshold, and nothing before or after.
class CostWatch {
public:
    explicit CostWatch(double total, double threshold = kLongRunSeconds, double warmup = kCostWarmupSeconds)
        : m_total(total), m_threshold(threshold), m_warmup(warmup)
    {
    }
    std::optional<CostEstimate> observe(double elapsedSeconds, double done, std::uint64_t steps);
    bool decided() const { return m_decided; }

private:
    double m_total, m_threshold, m_warmup;
    bool m_decided = false;
};

} // namespace hs
