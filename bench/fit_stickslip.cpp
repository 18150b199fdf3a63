// The stick-slip regime of the fit (issue 24, item 7): why a heavily stuck record is fitted far
// off. A record of tests/reference_servo.hpp (the independent model) with 1 % white noise; the
// cost scanned along coulomb, stiction and viscous about the truth (the others at the truth), the
// cost split into the record's stuck and slipping samples, and the fit from 30 % off.
//
//   hs_fit_stickslip [--amplitude A] [--stiction FS] [--viscous B] [--seed N] [--scan 0|1] [--fit 0|1]
//                    [--global 0|1] [--start-stiction FS] (the fit's start stiction; default 1.3 x the truth)
//                    [--evals N]
#include "fit.hpp"
#include "../tests/fit_reference.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

using namespace hs;

namespace {

constexpr double kDuration = reference::kFitDuration;
constexpr double kEvery = reference::kFitEvery;

FitProblem problemOf(const reference::ServoSpec& spec, const Measurement& m)
{
    return reference::fitProblem(spec, m, spec.coulomb, spec.stiction, {"coulomb", "stiction", "viscous"});
}

// The cost at the start of `problem` (no search), and its parts over the stuck and slipping samples.
struct Cost {
    double all = 0, stuck = 0, slipping = 0;
};
Cost costAt(FitProblem problem, const std::vector<reference::Point>& points)
{
    problem.keys = {"viscous"};
    problem.options.global = FitGlobal::None;
    problem.options.local = FitLocal::None;
    problem.options.maxEvaluations = 1;
    const FitResult r = fitToMeasurement(problem);
    Cost c;
    c.all = r.initialCost;
    double ss = 0, sl = 0;
    std::size_t n = 0;
    for (std::size_t k = 0; k < measuredCount; ++k) {
        if (r.weights[k] <= 0)
            continue;
        const auto& res = r.comparison.residual[k];
        for (std::size_t i = 0; i < res.size() && i < points.size(); ++i) {
            if (!std::isfinite(res[i]))
                continue;
            const double w = r.weights[k] * res[i];
            (points[i].stuck ? ss : sl) += w * w;
            ++n;
        }
    }
    c.stuck = ss / static_cast<double>(n);
    c.slipping = sl / static_cast<double>(n);
    return c;
}

} // namespace

int main(int argc, char** argv)
{
    reference::ServoSpec spec = reference::truthSpec();
    spec.stiction = 0.3;
    spec.viscous = 0.1;
    spec.amplitude = 0.1;
    unsigned seed = 21;
    bool scan = true, fit = true;
    bool global = true;
    double startStiction = 0; // the fit's start stiction (0: 30 % above the truth)
    int evals = 1500;
    for (int i = 1; i + 1 < argc; i += 2) {
        const std::string option = argv[i];
        const double value = std::atof(argv[i + 1]);
        if (option == "--amplitude")
            spec.amplitude = value;
        else if (option == "--stiction")
            spec.stiction = value;
        else if (option == "--viscous")
            spec.viscous = value;
        else if (option == "--seed")
            seed = static_cast<unsigned>(value);
        else if (option == "--scan")
            scan = value != 0;
        else if (option == "--fit")
            fit = value != 0;
        else if (option == "--global")
            global = value != 0;
        else if (option == "--start-stiction")
            startStiction = value;
        else if (option == "--evals")
            evals = static_cast<int>(value);
    }
    const std::vector<reference::Point> points = reference::ReferenceServo(spec).run(kDuration, kEvery);
    Measurement m = reference::record(points);
    reference::addAr1Noise(m, 0.01, 0.0, seed);
    std::printf("record: amplitude %g, coulomb %g, stiction %g, viscous %g: %.1f %% stuck, %zu rows\n", spec.amplitude,
                spec.coulomb, spec.stiction, spec.viscous, 100 * reference::stuckFraction(points), m.size());
    const FitProblem truth = problemOf(spec, m);
    {
        std::vector<double> f;
        for (std::size_t i = 0; i < m.size(); ++i)
            f.push_back(std::abs(m.of(Measured::P1)[i] - m.of(Measured::P2)[i]));
        std::sort(f.begin(), f.end());
        std::printf("measured |p1 - p2|: max %.4g, 99.5 %% %.4g, 99 %% %.4g, 98 %% %.4g\n", f.back(),
                    f[f.size() * 995 / 1000], f[f.size() * 99 / 100], f[f.size() * 98 / 100]);
    }
    if (scan) {
        std::printf("| parameter | factor of the truth | cost | stuck samples' part | slipping samples' part |\n");
        for (const char* key : {"coulomb", "stiction", "viscous"}) {
            for (double f = 0.5; f <= 1.5001; f += 0.05) {
                FitProblem p = truth;
                Parameters& q = p.start.parameters;
                if (std::string(key) == "coulomb")
                    q.coulomb = std::min(spec.coulomb * f, q.stiction);
                else if (std::string(key) == "stiction")
                    q.stiction = std::max(spec.stiction * f, q.coulomb);
                else
                    q.viscous = spec.viscous * f;
                const Cost c = costAt(p, points);
                std::printf("| %s | %.2f | %.4g | %.4g | %.4g |\n", key, f, c.all, c.stuck, c.slipping);
            }
        }
    }
    if (fit) {
        FitProblem p = truth;
        p.start.parameters.coulomb = spec.coulomb * 0.7;
        p.start.parameters.stiction = startStiction > 0 ? startStiction : spec.stiction * 1.3;
        p.start.parameters.viscous = spec.viscous * 0.7;
        p.options.maxEvaluations = evals;
        if (!global)
            p.options.global = FitGlobal::None;
        const auto t0 = std::chrono::steady_clock::now();
        const FitResult r = fitToMeasurement(p);
        const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        const double tr[] = {spec.coulomb, spec.stiction, spec.viscous};
        for (std::size_t j = 0; j < r.parameters.size(); ++j)
            std::printf("fit %s = %.5g (truth %g, %+.2f %%)\n", r.parameters[j].key.c_str(), r.parameters[j].value,
                        tr[j], 100 * (r.parameters[j].value / tr[j] - 1));
        std::printf("fit cost %.4g (truth %.4g), %d evaluations, %.1f s: %s\n", r.cost, costAt(truth, points).all,
                    r.evaluations, s, r.message.c_str());
        for (const FitResult::Start& st : r.starts) {
            std::printf("start end cost %.4g:", st.cost);
            for (double v : st.values)
                std::printf(" %.5g", v);
            std::printf("\n");
        }
        for (const FitWarning& w : r.warnings)
            std::printf("warning [%s] %s\n", w.kind.c_str(), w.message.c_str());
    }
    return 0;
}
