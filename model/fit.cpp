// Fitting parameters to a measurement (see fit.hpp for the residuals, the coordinates, the two
// NLopt stages and the statistics at the optimum).
#include "fit.hpp"
#include "fit_plan.hpp"
#include "fit_records.hpp"

#include "parameters.hpp"
#include "study.hpp"

#include <Eigen/Dense>
#include <nlopt.hpp>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cmath>
#include <limits>
#include <mutex>
#include <thread>

namespace hs {

using fit_detail::boundsText;
using fit_detail::Coordinate;
using fit_detail::DeadlineTally;
using fit_detail::evaluate;
using fit_detail::initialSteps;
using fit_detail::makePlan;
using fit_detail::parametersAt;
using fit_detail::Plan;
using fit_detail::Trial;
using fit_detail::valuesAt;

namespace {

using Clock = std::chrono::steady_clock;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
// A value this close to 0 or 1 in x is on its bound.
constexpr double kOnBound = 1e-6;

// The state of one search: the best point, the history, the stop conditions.
struct Search {
    const Plan* plan = nullptr;
    const Measurement* measurement = nullptr;
    const FitProgress* progress = nullptr;
    Clock::time_point deadline;
    std::atomic<bool> stop{false};
    std::atomic<bool> timeUp{false}; // set by the watchdog at the deadline (or between evaluations)
    bool cancelled = false;
    nlopt::opt* opt = nullptr;
    std::vector<double> bestX;
    double best = std::numeric_limits<double>::infinity();
    Trial bestTrial; // the run at bestX, kept for a fit that runs out of time
    DeadlineTally tally;
    bool global = false; // the global stage is on: its best points are kept as seeds
    std::vector<std::pair<double, std::vector<double>>> seeds; // (cost, x) of every global evaluation, best first
    std::vector<FitResult::Start> starts;
    std::vector<double> history;
    int evaluations = 0;
};

double objective(unsigned n, const double* xIn, double* /*grad: derivative-free*/, void* data)
{
    Search& s = *static_cast<Search*>(data);
    if (s.stop.load()) {
        s.opt->force_stop();
        return s.best;
    }
    // BOBYQA may step a rounding error outside the box: evaluate the nearest point inside.
    std::vector<double> x(xIn, xIn + n);
    for (double& v : x)
        v = std::isfinite(v) ? std::clamp(v, 0.0, 1.0) : 0.5;
    Trial e = evaluate(*s.plan, x, &s.stop, true, &s.tally);
    if (e.cancelled) {
        s.opt->force_stop();
        return s.best;
    }
    ++s.evaluations;
    const double cost = e.cost;
    if (s.global && e.ok) {
        const auto at = std::lower_bound(s.seeds.begin(), s.seeds.end(), cost,
                                         [](const auto& seed, double c) { return seed.first < c; });
        s.seeds.insert(at, {cost, x});
    }
    if (cost < s.best) {
        s.best = cost;
        s.bestX = x;
        s.bestTrial = std::move(e);
    }
    s.history.push_back(s.best);
    if (s.progress && *s.progress && !(*s.progress)(s.evaluations, s.best)) {
        s.cancelled = true;
        s.stop = true;
    }
    if (Clock::now() >= s.deadline) {
        s.timeUp = true;
        s.stop = true;
    }
    if (s.stop.load())
        s.opt->force_stop();
    return cost;
}

std::string resultName(nlopt::result r)
{
    switch (r) {
    case nlopt::SUCCESS: return "success";
    case nlopt::STOPVAL_REACHED: return "cost target reached";
    case nlopt::FTOL_REACHED: return "cost tolerance reached";
    case nlopt::XTOL_REACHED: return "x tolerance reached";
    case nlopt::MAXEVAL_REACHED: return "evaluation budget used";
    case nlopt::MAXTIME_REACHED: return "time limit reached";
    case nlopt::ROUNDOFF_LIMITED: return "roundoff-limited (the best point is kept)";
    case nlopt::FORCED_STOP: return "stopped";
    default: return "failed";
    }
}

// Whether a local stage ended on its own criteria (not out of evaluations, time or stopped).
bool reachedTolerance(nlopt::result r)
{
    return r == nlopt::SUCCESS || r == nlopt::FTOL_REACHED || r == nlopt::XTOL_REACHED || r == nlopt::STOPVAL_REACHED ||
           r == nlopt::ROUNDOFF_LIMITED;
}

// The best point so far, put aside while one more local stage runs from elsewhere (the stiction
// restart, the further local starts): settle() keeps the better of the two, and the evaluation
// history never rises above the kept cost. True when the new stage was better.
struct KeptBest {
    std::vector<double> x;
    double cost;
    Trial trial;
    int before;
    explicit KeptBest(Search& s) : x(s.bestX), cost(s.best), trial(std::move(s.bestTrial)), before(s.evaluations) {}
    bool settle(Search& s)
    {
        const bool better = s.best < cost;
        if (!better) {
            s.bestX = x;
            s.best = cost;
            s.bestTrial = std::move(trial);
        }
        for (std::size_t i = static_cast<std::size_t>(before); i < s.history.size(); ++i)
            s.history[i] = std::min(s.history[i], cost);
        return better;
    }
};

// One NLopt stage from s.bestX (or x0) with `budget` evaluations. Returns how it ended.
nlopt::result runStage(Search& s, nlopt::algorithm algorithm, int budget, const FitOptions& o,
                       const std::vector<double>& initialStep, std::string& failure)
{
    const auto n = static_cast<unsigned>(s.bestX.size());
    nlopt::opt opt(algorithm, n);
    s.opt = &opt;
    opt.set_lower_bounds(std::vector<double>(n, 0.0));
    opt.set_upper_bounds(std::vector<double>(n, 1.0));
    opt.set_min_objective(objective, &s);
    opt.set_maxeval(std::max(1, budget));
    const double left = std::chrono::duration<double>(s.deadline - Clock::now()).count();
    opt.set_maxtime(std::max(left, 1e-3));
    opt.set_xtol_abs(o.xTolerance);
    opt.set_ftol_rel(o.costTolerance);
    if (!initialStep.empty())
        opt.set_initial_step(initialStep);
    std::vector<double> x = s.bestX;
    double f = 0;
    nlopt::result r = nlopt::FAILURE;
    try {
        r = opt.optimize(x, f);
    } catch (const nlopt::roundoff_limited&) {
        r = nlopt::ROUNDOFF_LIMITED;
    } catch (const nlopt::forced_stop&) {
        r = nlopt::FORCED_STOP;
    } catch (const std::exception& e) {
        failure = e.what();
        r = nlopt::FAILURE;
    }
    s.opt = nullptr;
    return r;
}

// The Jacobian of the weighted residuals with respect to u (the coordinates' own units), by
// central differences in x (one-sided at a bound), the 2p runs in parallel. Rows where a residual
// is not finite are dropped; returns false when a run failed.
bool jacobianAt(const Plan& plan, const std::vector<double>& x, const Trial& at, const FitOptions& o,
                std::vector<double>& jacobian, std::vector<double>& residuals, int& evaluations, DeadlineTally& tally,
                std::vector<std::size_t>& blocks)
{
    const std::vector<double>& r0 = at.residuals;
    std::vector<std::size_t> blockOf; // the (record, signal) block of each row
    for (std::size_t b = 0; b < at.blocks.size(); ++b)
        blockOf.insert(blockOf.end(), at.blocks[b], b);
    if (blockOf.size() != r0.size())
        return false;
    blocks.assign(at.blocks.size(), 0); // the rows kept per block
    const std::size_t p = x.size();
    std::vector<Trial> runs(2 * p);
    std::vector<std::array<double, 2>> xs(p);
    for (std::size_t j = 0; j < p; ++j) {
        const double h = o.jacobianStep;
        xs[j] = {std::min(1.0, x[j] + h), std::max(0.0, x[j] - h)};
        if (xs[j][0] - xs[j][1] < h) // pinned at a bound on both sides: cannot happen for h < 0.5
            return false;
    }
    // The deadline stops the runs in progress and the ones not started yet.
    StudyOptions study;
    study.workers = o.threads;
    study.cancel = tally.timeUp;
    std::string failure;
    const std::size_t finished = runInParallel(
        2 * p, study,
        [&](std::size_t i) {
            std::vector<double> xi = x;
            xi[i / 2] = xs[i / 2][i % 2];
            runs[i] = evaluate(plan, xi, tally.timeUp, false, &tally);
            return !runs[i].cancelled;
        },
        failure);
    evaluations += static_cast<int>(finished);
    for (const Trial& e : runs)
        if (!e.ok || e.residuals.size() != r0.size())
            return false;
    jacobian.clear();
    residuals.clear();
    for (std::size_t i = 0; i < r0.size(); ++i) {
        bool finite = std::isfinite(r0[i]);
        for (const Trial& e : runs)
            finite = finite && std::isfinite(e.residuals[i]);
        if (!finite)
            continue;
        residuals.push_back(r0[i]);
        ++blocks[blockOf[i]];
        for (std::size_t j = 0; j < p; ++j) {
            const Coordinate& c = plan.coords[j];
            const double du = c.toU(xs[j][0]) - c.toU(xs[j][1]);
            jacobian.push_back((runs[2 * j].residuals[i] - runs[2 * j + 1].residuals[i]) / du);
        }
    }
    return !residuals.empty();
}

} // namespace

std::string checkFitProblem(const FitProblem& problem)
{
    return makePlan(problem).error;
}

FitResult fitToMeasurement(const FitProblem& problem, const FitProgress& progress)
{
    const Clock::time_point started = Clock::now();
    FitResult result;
    Plan plan = makePlan(problem);
    if (!plan.error.empty()) {
        result.error = plan.error;
        return result;
    }
    const FitOptions& o = problem.options;
    const Measurement& m = problem.measurement;
    const std::size_t p = plan.coords.size();
    result.weights = plan.weights;
    for (const std::string& w : plan.warnings)
        result.warnings.push_back({"start_outside_bounds", w});

    // The start point.
    Search s;
    s.plan = &plan;
    s.measurement = &m;
    s.progress = &progress;
    s.deadline = started + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(o.maxSeconds));
    std::vector<double> x0;
    for (const Coordinate& c : plan.coords)
        x0.push_back(c.x0);
    s.bestX = x0;
    // The watchdog: at the deadline it stops the run in progress (SimulatorOptions::cancel).
    std::mutex watchMutex;
    std::condition_variable watchWake;
    bool searchDone = false;
    std::jthread watchdog([&] {
        std::unique_lock lock(watchMutex);
        if (!watchWake.wait_until(lock, s.deadline, [&] { return searchDone; })) {
            s.timeUp = true;
            s.stop = true;
        }
    });
    s.tally.timeUp = &s.timeUp;
    {
        Trial e0 = evaluate(plan, x0, &s.stop, true, &s.tally);
        ++s.evaluations;
        s.best = e0.cost;
        s.history.push_back(s.best);
        result.initialCost = e0.cost;
        s.bestTrial = std::move(e0);
        if (progress && !progress(s.evaluations, s.best))
            s.cancelled = true;
    }

    // The global stage, then the local one from the best point found.
    nlopt::srand(o.seed);
    std::string failure;
    std::string message;
    const int globalBudget = static_cast<int>(std::lround(o.globalShare * o.maxEvaluations));
    if (o.global != FitGlobal::None && globalBudget > 0 && !s.cancelled) {
        const nlopt::algorithm a = o.global == FitGlobal::Crs2 ? nlopt::GN_CRS2_LM : nlopt::GN_DIRECT_L;
        s.global = true;
        const nlopt::result r = runStage(s, a, globalBudget, o, {}, failure);
        s.global = false;
        result.globalEvaluations = s.evaluations - 1;
        message = "global stage (" + std::string(fitGlobalName(o.global)) + "): " + resultName(r) + " after " +
                  std::to_string(result.globalEvaluations) + " evaluations";
    }
    bool converged = false;
    const int localBudget = o.maxEvaluations - s.evaluations;
    if (o.local != FitLocal::None && !s.stop.load() && !s.cancelled && localBudget > 0 && failure.empty()) {
        const nlopt::algorithm a = o.local == FitLocal::Sbplx ? nlopt::LN_SBPLX : nlopt::LN_BOBYQA;
        const int before = s.evaluations;
        // The first step relative to the values (fit_plan.hpp): a tenth of each after the global
        // stage, a quarter from the start alone.
        const std::vector<double> step = initialSteps(plan, s.bestX, o.global != FitGlobal::None ? 0.1 : 0.25);
        const nlopt::result r = runStage(s, a, localBudget, o, step, failure);
        converged = reachedTolerance(r);
        message += (message.empty() ? "" : "; ") + std::string("local stage (") + std::string(fitLocalName(o.local)) +
                   "): " + resultName(r) + " after " + std::to_string(s.evaluations - before) + " evaluations";
    }
    // f_s = f_c is a kink of the model (no stiction peak at all), and a local minimum the search
    // can settle in (the default preset starts there): when the excess ends within 1 % of the
    // coulomb value, one more local stage from an excess of 10 % of it; the better is kept.
    for (std::size_t j = 0; j < p; ++j) {
        const int left = o.maxEvaluations - s.evaluations;
        const double coulomb = parametersAt(plan, s.bestX).coulomb;
        const double scale = coulomb > 0 ? coulomb : plan.coords[j].hi;
        if (!plan.coords[j].excess || plan.coords[j].toU(s.bestX[j]) > 0.01 * scale || o.local == FitLocal::None ||
            s.stop.load() || s.cancelled || left <= 0 || !failure.empty())
            continue;
        KeptBest kept(s);
        s.bestX[j] = plan.coords[j].toX(0.1 * scale);
        s.best = std::numeric_limits<double>::infinity();
        const nlopt::algorithm a = o.local == FitLocal::Sbplx ? nlopt::LN_SBPLX : nlopt::LN_BOBYQA;
        const nlopt::result r = runStage(s, a, left, o, initialSteps(plan, s.bestX, 0.1), failure);
        const bool better = kept.settle(s);
        if (better)
            converged = reachedTolerance(r);
        message += "; restart with stiction above coulomb: " + resultName(r) + " after " +
                   std::to_string(s.evaluations - kept.before) + " evaluations, " + (better ? "better" : "no better");
    }
    // Further local starts from the global stage's next best points that lie apart from the ones
    // started from (FitOptions::localStarts), each on a share of the budget left; the best end is
    // kept, every end reported (FitResult::starts) and compared (addMisfitWarnings).
    s.starts.push_back({s.best, valuesAt(plan, s.bestX)});
    std::vector<std::vector<double>> startedFrom{s.seeds.empty() ? s.bestX : s.seeds.front().second};
    for (int k = 1; k < o.localStarts && o.local != FitLocal::None; ++k) {
        const int left = o.maxEvaluations - s.evaluations;
        if (s.stop.load() || s.cancelled || left <= 0 || !failure.empty())
            break;
        const std::vector<double>* next = nullptr;
        for (const auto& seed : s.seeds) {
            bool apart = true;
            for (const std::vector<double>& x : startedFrom) {
                double d = 0;
                for (std::size_t j = 0; j < p; ++j)
                    d = std::max(d, std::abs(seed.second[j] - x[j]));
                apart = apart && d > 0.05;
            }
            if (apart) {
                next = &seed.second;
                break;
            }
        }
        if (!next)
            break;
        startedFrom.push_back(*next);
        KeptBest kept(s);
        s.bestX = *next;
        s.best = std::numeric_limits<double>::infinity();
        const nlopt::algorithm a = o.local == FitLocal::Sbplx ? nlopt::LN_SBPLX : nlopt::LN_BOBYQA;
        const nlopt::result r =
            runStage(s, a, std::max(1, left / (o.localStarts - k)), o, initialSteps(plan, s.bestX, 0.1), failure);
        s.starts.push_back({s.best, valuesAt(plan, s.bestX)});
        const bool better = kept.settle(s);
        if (better)
            converged = reachedTolerance(r);
        message += "; local start " + std::to_string(k + 1) + ": " + resultName(r) + " after " +
                   std::to_string(s.evaluations - kept.before) + " evaluations, " + (better ? "better" : "no better");
    }
    // A stick-slip record: when the best end is a misfit, one more local stage from the stiction
    // the record's driving force shows (fit_stickslip.cpp); the better end is kept.
    if (o.local != FitLocal::None && !s.stop.load() && !s.cancelled && failure.empty() &&
        o.maxEvaluations > s.evaluations)
        if (const auto from = fit_detail::stickSlipStart(plan, x0, s.best)) {
            KeptBest kept(s);
            s.bestX = *from;
            s.best = std::numeric_limits<double>::infinity();
            const nlopt::algorithm a = o.local == FitLocal::Sbplx ? nlopt::LN_SBPLX : nlopt::LN_BOBYQA;
            const nlopt::result r =
                runStage(s, a, o.maxEvaluations - s.evaluations, o, initialSteps(plan, s.bestX, 0.1), failure);
            s.starts.push_back({s.best, valuesAt(plan, s.bestX)});
            const bool better = kept.settle(s);
            if (better)
                converged = reachedTolerance(r);
            message += "; stick-slip start (stiction from the record's driving force): " + resultName(r) + " after " +
                       std::to_string(s.evaluations - kept.before) + " evaluations, " +
                       (better ? "better" : "no better");
        }
    result.starts = s.starts;
    if (!failure.empty())
        result.warnings.push_back({"nlopt", "NLopt failed: " + failure + " (the best point so far is reported)"});
    const bool searchTimedOut = s.timeUp.load() && !s.cancelled;
    if (s.cancelled)
        message += (message.empty() ? "" : "; ") + std::string("cancelled");
    else if (searchTimedOut)
        result.warnings.push_back({"time_limit", "the time limit of " + formatReadable(o.maxSeconds) +
                                                     " s ran out before the search converged"});
    else if (!converged && s.evaluations >= o.maxEvaluations)
        result.warnings.push_back({"budget", "the budget of " + std::to_string(o.maxEvaluations) +
                                                 " evaluations ran out before the search converged"});
    result.converged = converged && !s.cancelled && !searchTimedOut;
    result.cancelled = s.cancelled;
    result.message = message;
    result.history = std::move(s.history);

    // The best point: its run, the Jacobian there and the statistics, within the time limit too.
    // The run is taken again while there is time (the same bits as the search's); once the time
    // is up the search's own run of that point is reported.
    // `cut`: a stage was cut short or skipped by the time limit.
    bool cut = searchTimedOut;
    Trial best;
    if (!s.timeUp.load()) {
        best = evaluate(plan, s.bestX, &s.timeUp, true, &s.tally);
        if (!best.cancelled)
            ++s.evaluations;
    }
    if (best.cancelled || (!best.ok && s.timeUp.load())) {
        cut = true;
        best = std::move(s.bestTrial);
    }
    result.cost = best.cost;
    result.fitted = problem.start;
    result.fitted.parameters = parametersAt(plan, s.bestX);
    result.run = std::move(best.run);
    result.comparison = best.comparison;
    const std::vector<double> values = valuesAt(plan, s.bestX);
    // Without a Jacobian (cancelled, or a failed run): no standard errors.
    LeastSquaresStatistics stats = leastSquaresStatistics({}, p, {});
    std::vector<double> jacobian, residuals;
    std::vector<std::size_t> blocks;
    std::vector<std::vector<double>> correlated; // the AR(1) sandwich covariance (fit_statistics.cpp)
    std::vector<double> corrected(p, std::numeric_limits<double>::quiet_NaN());
    int evaluations = s.evaluations;
    bool jacobianCut = best.ok && !s.cancelled && s.timeUp.load();
    if (best.ok && !s.cancelled && !jacobianCut) {
        if (jacobianAt(plan, s.bestX, best, o, jacobian, residuals, evaluations, s.tally, blocks)) {
            stats = leastSquaresStatistics(jacobian, p, residuals);
            correlated = correlatedCovariance(jacobian, p, residuals, blocks);
            result.residuals = residuals.size();
        } else if (s.timeUp.load()) {
            jacobianCut = true;
        } else {
            result.warnings.push_back({"run_failed", "a run of the Jacobian failed: no standard errors"});
        }
    }
    {
        const std::lock_guard lock(watchMutex);
        searchDone = true;
    }
    watchWake.notify_all();
    watchdog.join(); // every stage is over
    const std::string limit = "the time limit of " + formatReadable(o.maxSeconds) + " s ran out ";
    if (jacobianCut)
        result.warnings.push_back({"time_limit", limit + "before the Jacobian at the best point: no standard errors"});
    if (best.cancelled) // the search's only run, stopped
        result.warnings.push_back(
            {"time_limit", limit + "during the first run, before any evaluation finished: no fit (a run takes "
                                   "longer than the limit; raise it)"});
    else if (!best.ok)
        result.warnings.push_back({"run_failed", "the run at the best point failed: no fit"});
    result.evaluations = evaluations;
    result.timedOut = (cut || jacobianCut) && !s.cancelled;
    result.runsStartedLate = s.tally.startedLate.load();
    result.runsStopped = s.tally.stopped.load();
    if (result.timedOut)
        result.message += (result.message.empty() ? "" : "; ") + std::string("stopped at the time limit of ") +
                          formatReadable(o.maxSeconds) + " s";

    // Carry the covariance from the excess coordinate to stiction: stiction = coulomb + e.
    if (!stats.singular) {
        Eigen::MatrixXd T = Eigen::MatrixXd::Identity(static_cast<Eigen::Index>(p), static_cast<Eigen::Index>(p));
        Eigen::MatrixXd C(static_cast<Eigen::Index>(p), static_cast<Eigen::Index>(p));
        for (std::size_t i = 0; i < p; ++i)
            for (std::size_t j = 0; j < p; ++j)
                C(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) = stats.covariance[i][j];
        for (std::size_t j = 0; j < p; ++j)
            if (plan.coords[j].excess)
                for (std::size_t i = 0; i < p; ++i)
                    if (plan.coords[i].spec->member == &Parameters::coulomb)
                        T(static_cast<Eigen::Index>(j), static_cast<Eigen::Index>(i)) = 1;
        const Eigen::MatrixXd Cv = T * C * T.transpose();
        if (correlated.size() == p) {
            for (std::size_t i = 0; i < p; ++i)
                for (std::size_t j = 0; j < p; ++j)
                    C(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) = correlated[i][j];
            const Eigen::MatrixXd Cc = T * C * T.transpose();
            for (std::size_t i = 0; i < p; ++i)
                corrected[i] = std::sqrt(Cc(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(i)));
        }
        for (std::size_t i = 0; i < p; ++i)
            stats.stdErrors[i] = std::sqrt(Cv(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(i)));
        for (std::size_t i = 0; i < p; ++i)
            for (std::size_t j = 0; j < p; ++j)
                stats.correlation[i][j] = Cv(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) /
                                          (stats.stdErrors[i] * stats.stdErrors[j]);
    } else if (best.ok && !s.cancelled && result.residuals > 0) {
        result.warnings.push_back(
            {"singular", "J^T J is singular at the optimum: some fitted parameter does not change the matched "
                         "signals (no standard errors)"});
    }
    result.correlation = stats.correlation;

    // The report per parameter and the warnings.
    for (std::size_t j = 0; j < p; ++j) {
        const Coordinate& c = plan.coords[j];
        FitParameter fp;
        fp.key = c.name;
        fp.initial = c.initial;
        fp.value = values[j];
        fp.stdError = stats.stdErrors[j];
        fp.stdErrorCorrected = corrected[j];
        fp.bounds = c.shown;
        fp.logScale = c.logScale;
        fp.atBound = s.bestX[j] <= kOnBound || s.bestX[j] >= 1 - kOnBound;
        if (fp.atBound && c.excess && s.bestX[j] <= kOnBound)
            result.warnings.push_back(
                {"stiction_on_coulomb", "stiction sits on coulomb (its excess over coulomb is at the bound 0)"});
        else if (fp.atBound)
            result.warnings.push_back({"on_bound",
                                       fp.key + " = " + formatNumber(fp.value) + " sits on a bound of " +
                                           boundsText(c.shown) + ": widen the bounds or question the model",
                                       {{"value", fp.value}, {"lo", c.shown.lo}, {"hi", c.shown.hi}}});
        result.parameters.push_back(fp);
    }
    for (std::size_t i = 0; i < p; ++i)
        for (std::size_t j = i + 1; j < p; ++j)
            if (std::abs(stats.correlation[i][j]) > kIdentifiableCorrelation)
                result.warnings.push_back({"not_identifiable",
                                           result.parameters[i].key + " and " + result.parameters[j].key +
                                               " are not separately identifiable from these signals (correlation " +
                                               formatReadable(stats.correlation[i][j]) + ")",
                                           {{"correlation", stats.correlation[i][j]}}});
    if (best.ok) {
        const bool several = plan.records.size() > 1;
        fit_detail::addMisfitWarnings(m, result, several ? "record 1 (" + m.source + "): " : std::string());
        fit_detail::addRecordReports(plan, best, result);
    }
    result.seconds = std::chrono::duration<double>(Clock::now() - started).count();
    return result;
}

} // namespace hs
