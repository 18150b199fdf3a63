// Fitting model parameters to a measured record (issue 12 section 3): find the values of a few
// numeric parameters of the table that bring a simulated run closest to a measurement, with
// their standard errors and correlations.
//
// Residuals. A candidate parameter set is run from t = 0 to the measurement's last time (the
// start scenario's other parameters, its output step or the measurement's median spacing if that
// is finer) and compared with compareToMeasurement() (measurement.hpp): per matched signal k the
// residuals r_i = w_k (model - measured) at every measured time, w_k = 1 / (range of signal k) by
// default or the user's weight. The cost is the mean square of all weighted residuals,
// C = SSR / n; a run that fails or is refused scores kFailedCost. With several records
// (FitProblem::moreMeasurements) each is run to its own end with its own command and weights, and
// C is the mean square of all their residuals stacked; nuisance keys (time_offset, y_offset, the
// initial state) are per record (parseFitKey; fit_records.cpp).
//
// Coordinates. Each fitted parameter is mapped to x in [0, 1] of its bounds: linearly, or
// logarithmically when both bounds are positive and span at least a factor kLogSpan (mass and K1
// over the table's ranges). When coulomb and stiction are both fitted, the second coordinate is
// the excess e = stiction - coulomb in [0, HI_s - LO_c] (stiction = coulomb + e, kept inside its
// own bounds), so stiction >= coulomb holds for every candidate by construction; when one of them
// is fitted alone, its bounds are narrowed by the other's fixed value.
//
// Search (NLopt). A global derivative-free stage (CRS2 with local mutation, or DIRECT-L) over the
// whole box, on a share of the evaluation budget, then a local stage (Sbplx or BOBYQA) from the
// best point found. Both see the cost through one objective that clamps x into [0, 1] (BOBYQA may
// step a rounding error outside a bound) and keeps the best point itself, so the result is the
// best evaluated point whatever NLopt returns or throws (roundoff_limited, forced_stop). Each run
// ends in bounded time: a cap on evaluations, a wall-time limit, and the progress callback, which
// can cancel. The wall-time limit holds for the whole fit: a watchdog thread sets a flag at the
// deadline that every run checks between its steps (SimulatorOptions::cancel), so the run going on
// then stops within a few milliseconds; the search stages, the run at the best point and the
// Jacobian each check it before they start a run, and a fit out of time reports the best point the
// search evaluated (its own run of it), without standard errors.
//
// Statistics at the optimum. The Jacobian J (n x p) of the weighted residual vector with respect
// to the fitted parameters in their own units is taken by central differences in x (one-sided at
// a bound), its 2p runs on worker threads. With s^2 = SSR / (n - p), Cov = s^2 (J^T J)^-1; the
// standard errors are sqrt(diag Cov) and the correlations Cov_ij / (se_i se_j). For the excess
// coordinate the covariance is carried to stiction (Cov_s = T Cov T^T, stiction = coulomb + e).
// Warnings: a pair with |correlation| > kIdentifiableCorrelation, a value on a bound, a singular
// J^T J (a parameter the signals do not see), the budget or the time running out.
#pragma once

#include "measurement.hpp"
#include "memory_budget.hpp"
#include "scenario.hpp"
#include "signals.hpp"
#include "units.hpp"

#include <array>
#include <cstddef>
#include <functional>
#include <limits>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace hs {

inline constexpr double kFailedCost = 1e6; // the cost of a run that fails or is refused
inline constexpr double kLogSpan = 100.0;  // bounds hi / lo >= this: log scale
inline constexpr double kIdentifiableCorrelation = 0.95;
inline constexpr int kMaxFitParameters = 12;
inline constexpr int kMaxFitEvaluations = 100'000;
// Misfit: the residual RMS of a signal above this many times the noise estimated from the record.
inline constexpr double kMisfitRatio = 3.0;
// Correlated residuals: a lag-1 autocorrelation above this.
inline constexpr double kCorrelatedResiduals = 0.5;
// Two local starts disagree: costs within this factor of each other, values apart by more than
// kStartsApart times the larger standard error (or 1 % of the value without one).
inline constexpr double kStartsCostFactor = 1.5;
inline constexpr double kStartsApart = 3.0;

#define HS_FIT_GLOBALS(X) \
    X(None, "none")       \
    X(Crs2, "crs2")       \
    X(DirectL, "direct-l")
#define HS_FIT_LOCALS(X) \
    X(None, "none")      \
    X(Sbplx, "sbplx")    \
    X(Bobyqa, "bobyqa")
#define HS_FIT_ENUM(name, text) name,
enum class FitGlobal { HS_FIT_GLOBALS(HS_FIT_ENUM) };
enum class FitLocal { HS_FIT_LOCALS(HS_FIT_ENUM) };
#undef HS_FIT_ENUM
std::string_view fitGlobalName(FitGlobal g);
std::string_view fitLocalName(FitLocal l);
std::optional<FitGlobal> findFitGlobal(std::string_view name);
std::optional<FitLocal> findFitLocal(std::string_view name);
// The names a stage takes (hydroservo-cli fit --global / --local, the GUI's fit dialog): the
// default of FitOptions first, "none" last.
std::vector<std::string_view> fitGlobalNames();
std::vector<std::string_view> fitLocalNames();

struct FitBounds {
    double lo = 0, hi = 0;
};

struct FitOptions {
    FitGlobal global = FitGlobal::Crs2;
    FitLocal local = FitLocal::Bobyqa;
    int maxEvaluations = 1500;    // both stages together (the Jacobian's 2p runs come on top)
    double globalShare = 0.3;     // of maxEvaluations for the global stage
    double maxSeconds = 300;      // wall time of the whole fit: every stage stops at it (FitResult::timedOut)
    double xTolerance = 1e-7;     // absolute, in the scaled coordinates x in [0, 1]
    double costTolerance = 1e-10; // relative change of the cost
    double jacobianStep = 1e-4;   // finite-difference step in x
    unsigned threads = 0;         // Jacobian workers; 0: std::thread::hardware_concurrency()
    unsigned seed = 1;            // NLopt's random stages (CRS2)
    // Local stages in all: the first from the global stage's best point, the others from its next
    // best points that lie apart (at least 0.05 in some coordinate x), each on the budget left.
    int localStarts = 3;
};

struct FitProblem {
    Scenario start;                // the start values and everything not fitted
    std::vector<std::string> keys; // the parameters to fit (numeric keys of the table)
    // Bounds per key (absent: defaultFitBounds), in the key's nondimensional value.
    std::vector<std::pair<std::string, FitBounds>> bounds;
    // Per signal (y, v, p1, p2): absent = matched with 1 / range when the measurement has it;
    // 0 = not matched; > 0 = matched with this weight (the signal must be in the measurement).
    std::array<std::optional<double>, measuredCount> weights;
    Measurement measurement;
    FitOptions options;
    // Several records at once (issue 24, item 1): records 2, 3, ... fitted with the same
    // parameters as `measurement` (record 1), each with its own command (input = measured), its
    // own weights (1 / its own ranges) and its own nuisance parameters (see parseFitKey).
    std::vector<Measurement> moreMeasurements{};
};

// Nuisance parameters per record (issue 24, item 1), fitted with the physical ones when named in
// the keys: time_offset (tau: the record's y, v, p1, p2 at time t are compared with the model at
// t - tau; the command, built-in or measured, is not shifted, so tau > 0 is a record lagging its
// command; before the run's start the model holds its initial state), y_offset (a sensor offset:
// the model's y + y_offset is compared with the measured y), and the initial state (the table's
// y_initial, p1_initial, p2_initial). Each is per record: KEY alone fits one per record (named KEY
// with one record, KEY@1, KEY@2, ... with several), KEY@N the one of record N only (from 1).
// Default bounds: time_offset +-10 % of the record's span, y_offset +-10 % of its y range (or of
// the stroke), the initial state as defaultFitBounds.
inline constexpr std::string_view kTimeOffsetKey = "time_offset";
inline constexpr std::string_view kYOffsetKey = "y_offset";
// The valve's rated flow (docs/model.md (13.17)): another name of the table's flow_gain k_Q, which
// a physical base shows as the rated flow k_Q Q_N in l/min (the base and its scales fixed), so a
// fit of rated_flow reports, bounds and saves the same parameter as one of flow_gain.
inline constexpr std::string_view kRatedFlowKey = "rated_flow";
// A key of the fit or of its bounds: a numeric key of the table, rated_flow or a nuisance key, with
// an optional "@N". `spec` is null (and `error` says why) for an unknown key or a bad record number.
struct FitKeyName {
    const ParamSpec* spec = nullptr;
    std::string base; // without "@N"
    int record = 0;   // N, from 1; 0: not given
    std::string error;
};
FitKeyName parseFitKey(std::string_view key);
// The spec of a reported key (a FitParameter's key: table keys, nuisance keys, "KEY@N").
const ParamSpec& fitKeySpec(std::string_view key);
// The table's row of a key fitted for all the records (a table key or rated_flow, no "@N"); null
// for a nuisance key, "KEY@N" or an unknown key.
const ParamSpec* fitTableSpec(std::string_view key);
// time_offset, y_offset and the table's Initial state group: one per record.
bool isPerRecordKey(const ParamSpec& spec);

// One evaluation reported as it happens: the count so far and the best cost. Return false to
// cancel (the fit ends with the best point so far and converged = false).
using FitProgress = std::function<bool(int evaluations, double bestCost)>;

// A warning, keyed: what kind ("misfit", "residuals_correlated", "starts_disagree",
// "local_minimum", "not_identifiable", "on_bound", "stiction_on_coulomb", "singular", "budget",
// "time_limit", "run_failed", "nlopt", "start_outside_bounds"), the sentence, and the figures
// behind it by name.
struct FitWarning {
    std::string kind;
    std::string message;
    std::vector<std::pair<std::string, double>> figures{};
};

// The evidence of a misfit for one matched signal at the optimum (fit_statistics.cpp).
struct SignalDiagnostics {
    Measured signal = Measured::Y;
    double noise = 0;       // the record's noise deviation, from its second differences
    double noisePhi = 0;    // and its AR(1) coefficient
    double residualRms = 0; // model - measured
    double ratio = 0;       // residualRms / noise
    double lag1 = 0;        // the residuals' lag-1 autocorrelation
    double inflation = 1;   // (1 + rho) / (1 - rho), rho = max(lag1, 0): the variance factor
};
// The noise of a record's signal from itself (NaN values skipped): its deviation and AR(1) coefficient.
struct NoiseEstimate {
    double sigma = 0;
    double phi = 0;
};
NoiseEstimate estimateNoise(std::span<const double> values);
double recordNoise(std::span<const double> values);
double lag1Autocorrelation(std::span<const double> residuals);
std::vector<SignalDiagnostics> fitDiagnostics(const Measurement& m, const MeasurementComparison& c,
                                              const std::array<double, measuredCount>& weights);

// A profile-likelihood interval of one parameter (fit_profile.hpp): the parameter held at values
// on either side of the optimum, the others fitted again, until the statistic
// (n - p) (n_eff / n) (C / C_min - 1) rises above the chi-square threshold. Empty (done = false) unless
// profileFit() ran.
struct FitProfile {
    bool done = false;
    double lower = std::numeric_limits<double>::quiet_NaN(); // the interval; NaN on an unbounded side
    double upper = std::numeric_limits<double>::quiet_NaN();
    bool lowerUnbounded = false; // the statistic stays below the threshold down to the bound
    bool upperUnbounded = false;
    double level = 0;     // of the interval (0.95)
    double threshold = 0; // the chi-square quantile (1 dof) of the level
    // (value, statistic) at every point of the profile, ascending in value, the optimum's (v, 0) among them.
    std::vector<std::pair<double, double>> points;
};

struct FitParameter {
    std::string key;
    double initial = 0;
    double value = 0;
    double stdError = 0; // NaN when J^T J is singular
    // The standard error for residuals correlated in time (correlatedCovariance: each signal's
    // residuals as AR(1)); NaN without a Jacobian.
    double stdErrorCorrected = std::numeric_limits<double>::quiet_NaN();
    FitBounds bounds; // as searched (after the coulomb / stiction narrowing)
    bool logScale = false;
    bool atBound = false;
    FitProfile profile{}; // profileFit() (fit_profile.hpp)
};

struct FitResult {
    std::string error;                            // refused before any run: what is wrong and what is right
    std::vector<FitParameter> parameters;         // in the order of the keys
    std::vector<std::vector<double>> correlation; // p x p
    std::array<double, measuredCount> weights{};  // used (0: not matched)
    std::size_t residuals = 0;                    // n
    double initialCost = 0, cost = 0;
    std::vector<double> history; // best cost after each evaluation
    int evaluations = 0;         // both stages and the Jacobian
    int globalEvaluations = 0;
    bool converged = false; // the local stage met its tolerance
    bool cancelled = false;
    // Stopped at the time limit (maxSeconds): the message ends "stopped at the time limit of S s",
    // and what was not done is in the warnings (the Jacobian: no standard errors). No run starts
    // after the deadline (runsStartedLate = 0), and a run going on then is stopped (runsStopped).
    bool timedOut = false;
    int runsStartedLate = 0;
    int runsStopped = 0;
    std::string message; // how the search ended
    std::vector<FitWarning> warnings;
    std::vector<SignalDiagnostics> diagnostics; // per matched signal, at the optimum
    // Where each local start ended: its cost and the parameters' values (the first: the main one).
    struct Start {
        double cost = 0;
        std::vector<double> values;
    };
    std::vector<Start> starts;
    double seconds = 0;
    // Per record (record 1 first; one entry with one record): how the fitted runs compare.
    struct Record {
        std::string source;
        std::size_t rows = 0;
        std::array<double, measuredCount> weights{}; // used (0: not matched)
        MeasurementComparison comparison;
        std::vector<SignalDiagnostics> diagnostics;
    };
    std::vector<Record> records;
    Scenario fitted;                  // the start with the fitted values (record 1's initial state)
    std::vector<Sample> run;          // its run over the measurement's span (record 1's; in the
                                      // record's time and with its y offset when those are fitted)
    MeasurementComparison comparison; // against the measurement (record 1)
    bool ok() const { return error.empty(); }
};

// The bounds of a key the problem gives none for: a factor 10 either side of a positive start,
// clipped to the table's range (searched on a log scale), or the table's range for a start at 0
// or a parameter that may be negative.
FitBounds defaultFitBounds(const ParamSpec& spec, double start);

// The checks of a problem (keys, bounds, signals, measurement, options): empty when it can run,
// else one message naming what is wrong and what is right.
std::string checkFitProblem(const FitProblem& problem);

// What a fit holds at most (memory_budget.hpp): the runs going at once (one per Jacobian worker,
// and the search's best kept beside its current one), each over the measurement's span at the
// plan's output step, and the residual vectors of the Jacobian. Zero bytes for a refused problem.
MemoryEstimate fitMemory(const FitProblem& problem);

// Run the fit (see the file header). The progress callback is called on the calling thread.
FitResult fitToMeasurement(const FitProblem& problem, const FitProgress& progress = {});

// The statistics of a least-squares fit from the Jacobian (n rows of p, row-major) of the residual
// vector at the optimum and the residuals: Cov = s^2 (J^T J)^-1, s^2 = SSR / (n - p).
struct LeastSquaresStatistics {
    std::vector<std::vector<double>> covariance; // p x p; NaN when J^T J is singular
    std::vector<double> stdErrors;
    std::vector<std::vector<double>> correlation;
    bool singular = false;
};
LeastSquaresStatistics leastSquaresStatistics(std::span<const double> jacobian, std::size_t parameters,
                                              std::span<const double> residuals);

// The covariance for residuals correlated within each block (a matched signal), as AR(1) with the
// block's own lag-1 autocorrelation rho_b >= 0 and variance s_b^2 (a sandwich):
// Cov = A^-1 B A^-1, A = J^T J, B = sum_b sum_i,j in b s_b^2 rho_b^|i-j| J_i J_j^T (lags while
// rho^k > 1e-4). `blocks`: the rows of each block, in order. Empty when A is singular.
std::vector<std::vector<double>> correlatedCovariance(std::span<const double> jacobian, std::size_t parameters,
                                                      std::span<const double> residuals,
                                                      std::span<const std::size_t> blocks);

// "KEY=LO:HI" (the CLI's --bounds): the key and the bounds, or the error.
struct BoundsText {
    std::string key;
    FitBounds bounds;
    std::string error;
};
BoundsText parseBoundsText(std::string_view text);

} // namespace hs
