// The fit's accuracy table and timings (docs/performance.md): the synthetic record of
// tests/fit_case.hpp (default system, 5 cycles), noiseless and with 1 % noise from given seeds,
// fitted from a start 30 % off; one Markdown row per parameter and case, then the time.
//
//   hs_fit_accuracy [--keys K1,K2,...] [--seeds 0,1,2,3] [--global crs2|direct-l|none]
//                   [--local sbplx|bobyqa|none] [--evals N] [--share S]
#include "../tests/fit_case.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <string>
#include <vector>

namespace {

std::vector<std::string> split(const std::string& text)
{
    std::vector<std::string> out;
    std::stringstream in(text);
    for (std::string item; std::getline(in, item, ',');)
        out.push_back(item);
    return out;
}

} // namespace

int main(int argc, char** argv)
{
    std::vector<std::string> keys{"coulomb", "stiction", "viscous", "mass", "k1"};
    std::vector<std::string> seeds{"0", "1", "2", "3"};
    hs::FitOptions options;
    for (int i = 1; i + 1 < argc; i += 2) {
        const std::string option = argv[i], value = argv[i + 1];
        if (option == "--keys")
            keys = split(value);
        else if (option == "--seeds")
            seeds = split(value);
        else if (option == "--global" && hs::findFitGlobal(value))
            options.global = *hs::findFitGlobal(value);
        else if (option == "--local" && hs::findFitLocal(value))
            options.local = *hs::findFitLocal(value);
        else if (option == "--evals")
            options.maxEvaluations = std::atoi(value.c_str());
        else if (option == "--share")
            options.globalShare = std::atof(value.c_str());
        else {
            std::fprintf(stderr, "hs_fit_accuracy: bad option %s %s\n", option.c_str(), value.c_str());
            return 2;
        }
    }
    const hs::Scenario truth = hs::fitcase::truth();
    std::printf("| case | parameter | true | start | fitted | error %% | std error |\n|---|---|---|---|---|---|---|\n");
    for (const std::string& seedText : seeds) {
        const auto seed = static_cast<unsigned>(std::atoi(seedText.c_str()));
        hs::FitProblem problem;
        problem.start = hs::fitcase::start(truth, keys);
        problem.keys = keys;
        problem.measurement = hs::fitcase::record(truth, seed);
        problem.options = options;
        const hs::FitResult r = hs::fitToMeasurement(problem);
        if (!r.ok()) {
            std::fprintf(stderr, "hs_fit_accuracy: %s\n", r.error.c_str());
            return 2;
        }
        const std::string name = seed == 0 ? "noiseless" : "noise seed " + seedText;
        for (const hs::FitParameter& fp : r.parameters) {
            const double t = hs::getValue(truth.parameters, *hs::findParameter(fp.key));
            std::printf("| %s | %s | %.6g | %.6g | %.6g | %+.3f | %.3g |\n", name.c_str(), fp.key.c_str(), t,
                        fp.initial, fp.value, 100 * (fp.value - t) / t, fp.stdError);
        }
        std::printf("| %s | cost %.4g (start %.4g) | %d evaluations (%d global) | %.2f s | %s | %s | |\n", name.c_str(),
                    r.cost, r.initialCost, r.evaluations, r.globalEvaluations, r.seconds,
                    r.converged ? "converged" : "not converged", r.message.c_str());
        for (const hs::FitWarning& w : r.warnings)
            std::printf("<!-- warning (%s): %s -->\n", w.kind.c_str(), w.message.c_str());
        std::fflush(stdout);
    }
    return 0;
}
