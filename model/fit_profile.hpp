// Profile-likelihood intervals of a fit (issue 24, item 3): for each fitted parameter, the
// parameter held at values on either side of its optimum while the others are fitted again (a
// local stage from the neighbouring point's optimum: continuation), until the profile statistic
//     D(v) = (n - p) (n_eff / n) (C(v) / C_min - 1)
// rises above the chi-square quantile of the level with one degree of freedom (3.841 at 95 %).
// C is the fit's cost (the mean weighted square residual), C_min the fit's own, n the residuals,
// p the fitted parameters, and n_eff = sum over the matched signals of n_b (1 - rho_b) / (1 + rho_b)
// the effective sample size of residuals correlated as AR(1) (rho_b: the signal's lag-1
// autocorrelation at the optimum, FitResult::diagnostics). So D is the drop in log-likelihood
// with the noise variance estimated from the fit itself, each correlated residual counted as the
// fraction of an independent one that it is worth. For a model linear in its parameters and
// independent noise, D(v) = ((v - v_hat) / se)^2 exactly and the interval is v_hat +- 1.960 se.
//
// The walk of one side: steps of h = se sqrt(n / n_eff) (or a tenth of the value without a
// standard error) at 1, 2, 3, then 1.5 times further each step, clipped to the parameter's bounds;
// once D crosses the threshold, the crossing is found by interpolating sqrt(D) (linear in v for a
// quadratic profile) and refined by two more points. A side whose D stays below the threshold up
// to the bound is "unbounded". The 2p sides run in parallel (runInParallel, run.hpp), each its
// points in order; every point is fitToMeasurement() of the problem without that parameter, on
// one thread, so coulomb / stiction keep stiction >= coulomb exactly as in the fit.
//
// Evidence: a point whose cost lies below the fit's own by more than a tenth of the threshold
// (D < -0.1 threshold) means the fit did not end at the optimum: the warning "profile_lower_cost"
// names the point. A side that could not be completed (a refused or failed point, the time or the
// point limit) warns "profile_incomplete".
#pragma once

#include "fit.hpp"

#include <functional>
#include <limits>
#include <string>
#include <utility>
#include <vector>

namespace hs {

struct ProfileOptions {
    double level = 0.95;           // of the intervals, in (0, 1)
    int maxSteps = 14;             // points per side before the crossing, at most
    int evaluationsPerPoint = 400; // of each point's local stage
    unsigned threads = 0;          // sides at once; 0: std::thread::hardware_concurrency()
    double maxSeconds = 300;       // wall time of all the profiles
};

// Points done out of the most there can be (about); called on the calling thread. Return false to cancel.
using ProfileProgress = std::function<bool(int done, int total)>;

struct ProfileOutcome {
    std::string error; // refused: what is wrong (no statistics, bad options)
    bool cancelled = false;
    bool timedOut = false;
    int evaluations = 0; // runs of all the points' fits
    // The lowest cost any profile point found below the fit's own, and every parameter's value
    // there (in the order of FitResult::parameters, nondimensional); empty when none was lower. A
    // start for fitting again (the fit ended in a local minimum).
    double lowestCost = std::numeric_limits<double>::infinity();
    std::vector<double> lowestValues;
    double seconds = 0;
    bool ok() const { return error.empty(); }
};

// The chi-square quantile with one degree of freedom (Boost.Math): 3.841 for 0.95.
double profileThreshold(double level);

// D of a cost (see the file header); `inflation` = n / n_eff.
double profileStatistic(double cost, double bestCost, std::size_t residuals, std::size_t parameters, double inflation);

// n / n_eff of the fit's residuals: the matched signals' inflation factors weighted by their points.
double profileInflation(const FitResult& result);

// One side of a profile: from v0 (D = 0) towards `limit` (a bound, above or below v0) in steps of
// |step| as the file header says. `statistic(v)` returns D at v, or NaN when v cannot be
// evaluated (the walk stops there, incomplete).
struct ProfileSide {
    double end = std::numeric_limits<double>::quiet_NaN(); // where D crosses the threshold
    bool unbounded = false;                                // D below the threshold up to the limit
    bool complete = false;                                 // end found or unbounded
    std::string why;                                       // when not complete
    std::vector<std::pair<double, double>> points;         // (v, D) in the order evaluated
};
ProfileSide walkProfileSide(const std::function<double(double)>& statistic, double v0, double step, double limit,
                            double threshold, int maxSteps);

// The profiles of every parameter of a finished fit of `problem` (result = fitToMeasurement(problem)),
// written into result.parameters[i].profile; the warnings above appended to result.warnings.
ProfileOutcome profileFit(const FitProblem& problem, FitResult& result, const ProfileOptions& options = {},
                          const ProfileProgress& progress = {});

} // namespace hs
