// Speed of the model: the default preset over 50 cycles at 200 samples per cycle (the foundation
// issue's target), the cost of output sampling, and of CSV writing. Figures in docs/performance.md.
#include "csv.hpp"
#include "simulator.hpp"

#include <benchmark/benchmark.h>

#include <numbers>
#include <sstream>

namespace {

constexpr double cycles = 50;

double period(const hs::Parameters& p) { return 2 * std::numbers::pi / p.omega; }

// The whole run; counters per cycle and per step.
void runDefault(benchmark::State& state, double samplesPerCycle)
{
    const hs::Parameters p;
    hs::SimulatorOptions o;
    o.outputStep = period(p) / samplesPerCycle;
    std::uint64_t steps = 0, rhs = 0, events = 0, samples = 0;
    for (auto _ : state) {
        hs::Simulator sim(p, o);
        std::vector<hs::Sample> out;
        out.reserve(static_cast<size_t>(cycles * samplesPerCycle) + 2);
        sim.runTo(cycles * period(p), out);
        benchmark::DoNotOptimize(out.data());
        steps = sim.counters().acceptedSteps;
        rhs = sim.counters().rhsEvaluations;
        events = sim.counters().totalEvents();
        samples = out.size();
    }
    state.counters["steps_per_cycle"] = static_cast<double>(steps) / cycles;
    state.counters["rhs_per_cycle"] = static_cast<double>(rhs) / cycles;
    state.counters["events_per_cycle"] = static_cast<double>(events) / cycles;
    state.counters["samples"] = static_cast<double>(samples);
    state.counters["ns_per_step"] = benchmark::Counter(static_cast<double>(steps) * 1e-9,
                                                        benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}

void BM_Default50Cycles200PerCycle(benchmark::State& state) { runDefault(state, 200); }
void BM_Default50Cycles2PerCycle(benchmark::State& state) { runDefault(state, 2); }
void BM_Default50Cycles2000PerCycle(benchmark::State& state) { runDefault(state, 2000); }

// CSV of the 50-cycle run: 10,001 rows.
void BM_CsvWrite(benchmark::State& state)
{
    const hs::Parameters p;
    hs::Simulator sim(p);
    std::vector<hs::Sample> out;
    sim.runTo(cycles * period(p), out);
    std::size_t bytes = 0;
    for (auto _ : state) {
        std::ostringstream s;
        hs::writeCsv(s, out);
        bytes = s.str().size();
        benchmark::DoNotOptimize(bytes);
    }
    state.counters["rows"] = static_cast<double>(out.size());
    state.counters["bytes"] = static_cast<double>(bytes);
    state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * bytes));
}

// Step input with feedback (the step-hunting preset's system), 300 time units.
void BM_StepHunting300(benchmark::State& state)
{
    hs::Parameters p;
    p.input = hs::InputKind::Step;
    for (auto _ : state) {
        hs::Simulator sim(p);
        std::vector<hs::Sample> out;
        sim.runTo(300, out);
        benchmark::DoNotOptimize(out.data());
    }
}

} // namespace

BENCHMARK(BM_Default50Cycles200PerCycle)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Default50Cycles2PerCycle)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Default50Cycles2000PerCycle)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_CsvWrite)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_StepHunting300)->Unit(benchmark::kMillisecond);
BENCHMARK_MAIN();
