// The per-frame cost of exact stuck shading (issue 20): a live plot's frame digests its window
// (render/decimate.hpp digest: every signal to two points per pixel column, each flag to its
// runs) and then snaps the stuck runs to the events (stuckEdges + snapRuns). Side by side in one
// run: the digest alone, the digest with the snapping, and the snapping alone, on windows of the
// default preset's run (1,000 to 100,000 samples into 800 columns). And one frame of the animated
// servo (servopainter.hpp), whose labels with subscripts are laid out as rich text: the whole
// picture, stuck and slipping, into a 600x650 image. Figures in docs/performance.md.
#include "decimate.hpp"
#include "servopainter.hpp"
#include "servoscene.hpp"

#include <QGuiApplication>
#include <QImage>
#include <QPainter>

#include "parameters.hpp"
#include "simulator.hpp"

#include <benchmark/benchmark.h>

#include <algorithm>
#include <span>
#include <vector>

namespace {

struct Run {
    std::vector<hs::Sample> samples;
    std::vector<hs::Event> events;
};

// The default preset at an output step that gives `samples` samples over 100 T_c (the default
// window): about six stick phases, as a live plot shows them.
const Run& defaultRun(std::size_t samples)
{
    static std::vector<std::pair<std::size_t, Run>> cache;
    for (const auto& [n, run] : cache)
        if (n == samples)
            return run;
    hs::SimulatorOptions o;
    o.outputStep = 100.0 / static_cast<double>(samples);
    o.recordEvents = true;
    hs::Simulator sim(hs::Parameters{}, o);
    Run run;
    sim.runTo(100.0, run.samples);
    run.events = sim.events();
    cache.emplace_back(samples, std::move(run));
    return cache.back().second;
}

hsui::DigestRequest request()
{
    hsui::DigestRequest r;
    r.t0 = 0;
    r.t1 = 100;
    r.columns = 800;
    r.values = {[](const hs::Sample& s) { return s.v; }};
    r.yFactors = {1.0};
    r.flags = {[](const hs::Sample& s) { return s.stuck(); }};
    return r;
}

void BM_Digest(benchmark::State& state, bool snap)
{
    const Run& run = defaultRun(static_cast<std::size_t>(state.range(0)));
    const std::span<const hs::Sample> piece(run.samples);
    const std::span<const std::span<const hs::Sample>> pieces(&piece, 1);
    const hsui::DigestRequest r = request();
    hsui::Digest out;
    for (auto _ : state) {
        hsui::digest(pieces, r, out);
        if (snap)
            hsui::snapRuns(out.shadings[0], hsui::stuckEdges(run.events), r.t0, r.t1);
        benchmark::DoNotOptimize(out.shadings[0].intervals.data());
    }
    state.counters["samples"] = static_cast<double>(run.samples.size());
    state.counters["events"] = static_cast<double>(run.events.size());
    state.counters["runs"] = static_cast<double>(out.shadings[0].intervals.size());
}

void BM_DigestOnly(benchmark::State& state)
{
    BM_Digest(state, false);
}
void BM_DigestAndSnap(benchmark::State& state)
{
    BM_Digest(state, true);
}

// The snapping alone, on the digest's shading of the window (copied back each time).
void BM_SnapOnly(benchmark::State& state)
{
    const Run& run = defaultRun(static_cast<std::size_t>(state.range(0)));
    const std::span<const hs::Sample> piece(run.samples);
    const hsui::DigestRequest r = request();
    hsui::Digest out;
    hsui::digest(std::span<const std::span<const hs::Sample>>(&piece, 1), r, out);
    const hsui::Shading unsnapped = out.shadings[0];
    for (auto _ : state) {
        hsui::Shading shading = unsnapped;
        hsui::snapRuns(shading, hsui::stuckEdges(run.events), r.t0, r.t1);
        benchmark::DoNotOptimize(shading.intervals.data());
    }
}

// One frame of the servo at an instant of the default run (the lock and its labels while stuck).
void BM_ServoFrame(benchmark::State& state)
{
    const Run& run = defaultRun(10'000);
    const hs::Parameters p;
    const auto stuck =
        std::find_if(run.samples.begin(), run.samples.end(), [](const hs::Sample& s) { return s.stuck(); });
    const hs::Sample& sample =
        state.range(0) == 1 && stuck != run.samples.end() ? *stuck : run.samples[run.samples.size() / 2];
    const hsui::servo::ServoScene scene =
        hsui::servo::buildScene(hsui::servo::servoStateOf(sample, p), hsui::servo::servoGeometryOf(p), 0.54);
    QImage image(600, 650, QImage::Format_ARGB32_Premultiplied);
    for (auto _ : state) {
        image.fill(Qt::white);
        QPainter painter(&image);
        hsui::paintServo(painter, scene, hsui::FigureUnits{}, QRectF(image.rect()));
        painter.end();
        benchmark::DoNotOptimize(image.constBits());
    }
}

} // namespace

BENCHMARK(BM_ServoFrame)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_DigestOnly)->Arg(1'000)->Arg(10'000)->Arg(100'000)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_DigestAndSnap)->Arg(1'000)->Arg(10'000)->Arg(100'000)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_SnapOnly)->Arg(1'000)->Arg(10'000)->Arg(100'000)->Unit(benchmark::kMicrosecond);

int main(int argc, char** argv)
{
    // Text layout needs a QGuiApplication (offscreen is enough: nothing is shown).
    qputenv("QT_QPA_PLATFORM",
            qgetenv("QT_QPA_PLATFORM").isEmpty() ? QByteArray("offscreen") : qgetenv("QT_QPA_PLATFORM"));
    QGuiApplication app(argc, argv);
    benchmark::Initialize(&argc, argv);
    benchmark::RunSpecifiedBenchmarks();
    benchmark::Shutdown();
    return 0;
}
