// Speed of the model: the default preset over 50 cycles at 200 samples per cycle (the foundation
// issue's target), the cost of output sampling, of CSV writing (to memory, and to a file through
// hs::AtomicFile with its checks and fsync), and the piston creeping to rest with a drained chamber
// (the random set that once took 112 s). Figures in docs/performance.md.
#include "atomic_file.hpp"
#include "csv.hpp"
#include "measurement.hpp"
#include "parameters.hpp"
#include "simulator.hpp"

#include <filesystem>
#include <initializer_list>
#include <utility>

#include <benchmark/benchmark.h>

#include <cmath>
#include <memory>
#include <numbers>
#include <sstream>
#include <string>

namespace {

constexpr double cycles = 50;

double period(const hs::Parameters& p)
{
    return 2 * std::numbers::pi / p.omega;
}

// The whole run; counters per cycle and per step.
void runCycles(benchmark::State& state, const hs::Parameters& p, double samplesPerCycle)
{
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
    state.counters["ns_per_step"] = benchmark::Counter(
        static_cast<double>(steps) * 1e-9, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}

void BM_Default50Cycles200PerCycle(benchmark::State& state)
{
    runCycles(state, hs::Parameters{}, 200);
}
void BM_Default50Cycles2PerCycle(benchmark::State& state)
{
    runCycles(state, hs::Parameters{}, 2);
}
void BM_Default50Cycles2000PerCycle(benchmark::State& state)
{
    runCycles(state, hs::Parameters{}, 2000);
}

// The friction ladder on one system (the stribeck preset's: A = 0.2, w = 0.2, f_c = 0.1, f_s = 0.2,
// v_s = 0.05), 50 cycles at 200 samples per cycle: 0 coulomb, 1 stribeck, 2 coulomb with seal
// friction c = 0.08, 3 stribeck with the same seal friction, 4-6 lugre at sigma0 = 100, 1000 (the
// lugre preset), 10000 with sigma1 = 2 sqrt(sigma0 M) (Rosenbrock 4). Cost per cycle = time / 50.
void BM_FrictionLaw50Cycles(benchmark::State& state)
{
    hs::Parameters p;
    p.amplitude = 0.2;
    p.coulomb = 0.1;
    p.stiction = 0.2;
    p.stribeck_velocity = 0.05;
    const auto law = state.range(0);
    p.friction_model = law % 2 ? hs::FrictionModel::Stribeck : hs::FrictionModel::Coulomb;
    p.seal_friction = law >= 2 && law < 4 ? 0.08 : 0.0;
    if (law >= 4) {
        p.friction_model = hs::FrictionModel::LuGre;
        p.lugre_stiffness = law == 4 ? 100 : law == 5 ? 1000 : 10000;
        p.lugre_damping = 2 * std::sqrt(p.lugre_stiffness * p.mass);
    }
    if (law >= 4)
        state.SetLabel("lugre, sigma0 = " + std::to_string(static_cast<int>(p.lugre_stiffness)));
    else
        state.SetLabel(std::string(law % 2 ? "stribeck" : "coulomb") + (law >= 2 ? " + seal" : ""));
    runCycles(state, p, 200);
}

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

// The same CSV to a file: temporary beside the target, every write checked, fsync, rename.
void BM_CsvToAtomicFile(benchmark::State& state)
{
    const hs::Parameters p;
    hs::Simulator sim(p);
    std::vector<hs::Sample> out;
    sim.runTo(cycles * period(p), out);
    const std::filesystem::path target = std::filesystem::temp_directory_path() / "hs_bench_atomic.csv";
    for (auto _ : state) {
        hs::AtomicFile file(target);
        if (!file.open().empty()) {
            state.SkipWithError("cannot open the temporary file");
            break;
        }
        hs::writeCsv(file.stream(), out);
        if (!file.commit().empty()) {
            state.SkipWithError("commit failed");
            break;
        }
    }
    std::error_code ec;
    state.counters["bytes"] = static_cast<double>(std::filesystem::file_size(target, ec));
    std::filesystem::remove(target, ec);
}

// A piston creeping to rest against a spring with chamber 1 drained through the return edge, at
// rtol 1e-12, atol 2e-14, to t = 50 (the set of issue 7 that took 112 s before the drained hold).
void BM_DrainedChamber50(benchmark::State& state)
{
    hs::Parameters p;
    for (const auto& [key, value] :
         std::initializer_list<std::pair<const char*, const char*>>{{"mass", "0.7816294535131123"},
                                                                    {"viscous", "14.107062213151519"},
                                                                    {"spring", "3.8092521086267634"},
                                                                    {"coulomb", "0"},
                                                                    {"stiction", "0.49807207522549124"},
                                                                    {"underlap", "0.1651114996700801"},
                                                                    {"k1", "375.0805735160672"},
                                                                    {"k2", "167.66690785308293"},
                                                                    {"stroke", "0.23041811317931363"},
                                                                    {"leak_external", "0.06308322379005447"},
                                                                    {"input", "step"},
                                                                    {"step", "-39.94592126268378"},
                                                                    {"feedback_gain", "0.8972752713185667"},
                                                                    {"dither_amplitude", "0.002853856361445666"},
                                                                    {"dither_omega", "0.016529212629810944"},
                                                                    {"p1_initial", "0.45910739759467706"},
                                                                    {"p2_initial", "0.8380859316255999"},
                                                                    {"rtol", "1.0549245580531587e-12"},
                                                                    {"atol", "1.996000110339137e-14"}})
        hs::setFromText(p, key, value);
    hs::SimulatorOptions o;
    o.outputStep = 0.05;
    std::uint64_t attempts = 0;
    for (auto _ : state) {
        hs::Simulator sim(p, o);
        std::vector<hs::Sample> out;
        sim.runTo(50, out);
        benchmark::DoNotOptimize(out.data());
        attempts = sim.counters().acceptedSteps + sim.counters().rejectedSteps;
    }
    state.counters["attempts"] = static_cast<double>(attempts);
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

// The GUI's comparison with a measurement (ui/measured): a history of 1,000,000 samples read
// through an accessor as the ring is, a record of 1,000,000 rows (y, p1, p2) at times between the
// samples; Arg(0) catches up at once, Arg(N) advances one frame's budget of N rows.
void BM_RunningComparison(benchmark::State& state)
{
    std::vector<hs::Sample> run(1'000'000);
    for (std::size_t i = 0; i < run.size(); ++i) {
        run[i].t = 0.05 * static_cast<double>(i);
        run[i].y = std::sin(run[i].t * 0.01);
        run[i].p1 = 0.5 + 0.1 * run[i].y;
        run[i].p2 = 0.5 - 0.1 * run[i].y;
    }
    const hs::Measured recorded[] = {hs::Measured::Y, hs::Measured::P1, hs::Measured::P2};
    auto m = std::make_shared<hs::Measurement>(hs::measurementFromSamples(run, recorded));
    for (double& t : m->t)
        t += 0.02;
    const auto budget = static_cast<std::size_t>(state.range(0));
    const hs::RunningComparison::SampleAt at = [&run](std::size_t i) -> const hs::Sample& { return run[i]; };
    for (auto _ : state) {
        state.PauseTiming();
        hs::RunningComparison c(m);
        state.ResumeTiming();
        c.advance(run.size(), at, budget);
        benchmark::DoNotOptimize(c.comparison().channels[0].rms);
    }
    state.counters["rows"] = static_cast<double>(budget > 0 ? budget : m->size());
}

BENCHMARK(BM_Default50Cycles200PerCycle)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Default50Cycles2PerCycle)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Default50Cycles2000PerCycle)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_FrictionLaw50Cycles)->DenseRange(0, 6)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_CsvWrite)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_CsvToAtomicFile)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_DrainedChamber50)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_StepHunting300)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_RunningComparison)->Arg(0)->Arg(100'000)->Unit(benchmark::kMillisecond);
BENCHMARK_MAIN();
