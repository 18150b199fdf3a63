// Profile-likelihood intervals (see fit_profile.hpp).
#include "fit_profile.hpp"

#include "parameters.hpp"
#include "run.hpp"

#include <boost/math/distributions/chi_squared.hpp>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <limits>
#include <mutex>

namespace hs {

namespace {

using Clock = std::chrono::steady_clock;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// One side of one parameter: its walk and the fits of its points.
struct SideJob {
    std::size_t parameter = 0;
    int direction = 1; // +1 up, -1 down
    ProfileSide side;
    double lowestCost = std::numeric_limits<double>::infinity();
    double lowestAt = kNaN;
    std::vector<double> lowestValues; // every parameter's value there
    std::string failure;              // the last point's refusal or failure
};

} // namespace

double profileThreshold(double level)
{
    return boost::math::quantile(boost::math::chi_squared(1.0), level);
}

double profileStatistic(double cost, double bestCost, std::size_t residuals, std::size_t parameters, double inflation)
{
    if (!std::isfinite(cost) || !(bestCost > 0) || residuals <= parameters || !(inflation >= 1))
        return kNaN;
    return static_cast<double>(residuals - parameters) / inflation * (cost / bestCost - 1);
}

double profileInflation(const FitResult& result)
{
    double n = 0, effective = 0;
    for (const SignalDiagnostics& d : result.diagnostics) {
        const auto points = static_cast<double>(result.comparison.channels[static_cast<std::size_t>(d.signal)].points);
        n += points;
        effective += points / std::max(1.0, d.inflation);
    }
    return n > 0 && effective > 0 ? n / effective : 1.0;
}

ProfileSide walkProfileSide(const std::function<double(double)>& statistic, double v0, double step, double limit,
                            double threshold, int maxSteps)
{
    ProfileSide out;
    const double h = std::abs(step);
    const double dir = limit >= v0 ? 1.0 : -1.0;
    if (!(h > 0) || !std::isfinite(h)) {
        out.why = "no step";
        return out;
    }
    if (std::abs(limit - v0) <= 1e-12 * std::max(1.0, std::abs(v0))) {
        out.unbounded = out.complete = true; // on the bound already
        return out;
    }
    double va = v0, da = 0, reach = 0;
    for (int k = 1; k <= maxSteps; ++k) {
        reach = k <= 3 ? k : reach * 1.5;
        const bool atLimit = reach * h >= std::abs(limit - v0);
        const double v = atLimit ? limit : v0 + dir * reach * h;
        const double d = statistic(v);
        out.points.emplace_back(v, d);
        if (!std::isfinite(d)) {
            out.why = "the point at " + formatNumber(v) + " could not be fitted";
            return out;
        }
        if (d >= threshold) {
            // The crossing between (va, da) and (v, d): sqrt(D) is linear in v for a quadratic profile.
            double lo = va, dlo = std::max(da, 0.0), hi = v, dhi = d;
            const double root = std::sqrt(threshold);
            const auto interpolate = [&] {
                const double a = std::sqrt(dlo), b = std::sqrt(dhi);
                return b > a ? lo + (hi - lo) * std::clamp((root - a) / (b - a), 0.0, 1.0) : 0.5 * (lo + hi);
            };
            for (int refine = 0; refine < 2; ++refine) {
                const double vm = interpolate();
                if (std::abs(vm - lo) <= 1e-9 * std::abs(hi - lo) || std::abs(vm - hi) <= 1e-9 * std::abs(hi - lo))
                    break;
                const double dm = statistic(vm);
                out.points.emplace_back(vm, dm);
                if (!std::isfinite(dm))
                    break; // keep the bracket as it is
                if (dm >= threshold) {
                    hi = vm;
                    dhi = dm;
                } else {
                    lo = vm;
                    dlo = std::max(dm, 0.0);
                }
                if (std::abs(dm - threshold) <= 1e-3 * threshold)
                    break;
            }
            out.end = interpolate();
            out.complete = true;
            return out;
        }
        if (atLimit) {
            out.unbounded = out.complete = true;
            return out;
        }
        va = v;
        da = d;
    }
    out.why = "no crossing within " + std::to_string(maxSteps) + " points";
    return out;
}

ProfileOutcome profileFit(const FitProblem& problem, FitResult& result, const ProfileOptions& options,
                          const ProfileProgress& progress)
{
    const Clock::time_point started = Clock::now();
    ProfileOutcome outcome;
    const std::size_t p = result.parameters.size();
    if (!result.ok() || p == 0 || result.run.empty())
        return outcome.error = "profiles need a finished fit (this one " +
                               std::string(result.ok() ? "has no run at its best point" : "was refused") + ")",
               outcome;
    if (!(options.level > 0 && options.level < 1))
        return outcome.error = "profile level " + formatNumber(options.level) + ": must be in (0, 1)", outcome;
    if (options.maxSteps < 1 || options.evaluationsPerPoint < 1 || !(options.maxSeconds > 0))
        return outcome.error = "profile options: maxSteps and evaluationsPerPoint must be >= 1, maxSeconds > 0",
               outcome;
    const std::size_t n = result.residuals > 0 ? result.residuals : result.comparison.channels[0].points;
    if (n <= p || !(result.cost > 0) || !std::isfinite(result.cost))
        return outcome.error = "profiles need more residuals than parameters and a cost > 0 (cost " +
                               formatNumber(result.cost) + ", " + std::to_string(n) + " residuals)",
               outcome;
    // The profiles hold and restart parameters of the table; the nuisance keys of several records
    // (time_offset, y_offset, KEY@N) live per record, outside it.
    for (const FitParameter& fp : result.parameters)
        if (!fitTableSpec(fp.key) || !problem.moreMeasurements.empty())
            return outcome.error = "profiles are computed for parameters of the table fitted to one record (not for '" +
                                   fp.key + "'" +
                                   (problem.moreMeasurements.empty() ? std::string() : " with several records") +
                                   "): fit without the nuisance keys, or use the corrected standard errors",
                   outcome;
    // A profile run again replaces the warnings of the last one.
    std::erase_if(result.warnings, [](const FitWarning& w) { return w.kind.rfind("profile_", 0) == 0; });
    const double threshold = profileThreshold(options.level);
    const double inflation = profileInflation(result);
    const double bestCost = result.cost;
    const Clock::time_point deadline =
        started + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(options.maxSeconds));
    std::atomic<bool> cancel{false};
    std::atomic<int> pointsDone{0}, evaluations{0};
    std::atomic<bool> timeUp{false};

    // The fit of the problem with parameter j held at v, the others from `from` (their values).
    const auto costAt = [&](std::size_t j, double v, std::vector<double>& from, std::string& failure) -> double {
        if (cancel.load() || Clock::now() >= deadline) {
            timeUp = timeUp.load() || Clock::now() >= deadline;
            failure = cancel.load() ? "cancelled" : "the time limit ran out";
            return kNaN;
        }
        FitProblem sub = problem;
        sub.keys.clear();
        sub.bounds.clear();
        sub.start.parameters = result.fitted.parameters;
        const ParamSpec& held = *fitTableSpec(result.parameters[j].key);
        setValue(sub.start.parameters, held, v);
        for (std::size_t i = 0; i < p; ++i)
            if (i != j || p == 1) {
                const FitParameter& fp = result.parameters[i];
                sub.keys.push_back(fp.key);
                sub.bounds.emplace_back(fp.key, fp.bounds);
                if (i != j)
                    setValue(sub.start.parameters, *fitTableSpec(fp.key), from[i]);
            }
        // stiction >= coulomb for the start, whichever of them is held.
        Parameters& sp = sub.start.parameters;
        if (held.member == &Parameters::stiction)
            sp.coulomb = std::min(sp.coulomb, v);
        else if (held.member == &Parameters::coulomb)
            sp.stiction = std::max(sp.stiction, v);
        sub.options.global = FitGlobal::None;
        sub.options.local = p == 1
                                ? FitLocal::None
                                : (problem.options.local == FitLocal::None ? FitLocal::Bobyqa : problem.options.local);
        sub.options.localStarts = 1;
        sub.options.maxEvaluations = options.evaluationsPerPoint;
        sub.options.threads = 1;
        sub.options.maxSeconds = std::max(1e-3, std::chrono::duration<double>(deadline - Clock::now()).count());
        const FitResult r = fitToMeasurement(sub, [&](int, double) { return !cancel.load(); });
        evaluations += r.evaluations;
        ++pointsDone;
        if (!r.ok() || r.run.empty() || r.cancelled) {
            failure = !r.ok() ? r.error : r.cancelled ? "cancelled" : "its run failed";
            return kNaN;
        }
        if (r.timedOut) {
            timeUp = true;
            failure = "the time limit ran out";
            return kNaN;
        }
        for (std::size_t i = 0, k = 0; i < p; ++i)
            if (i != j || p == 1)
                from[i] = r.parameters[k++].value;
        return r.cost;
    };

    std::vector<SideJob> jobs;
    for (std::size_t j = 0; j < p; ++j)
        for (int dir : {-1, 1})
            jobs.push_back({j, dir, {}, std::numeric_limits<double>::infinity(), kNaN, {}, {}});
    const int most = static_cast<int>(jobs.size()) * (options.maxSteps + 2);
    StudyOptions study;
    study.workers = options.threads;
    study.cancel = &cancel;
    study.tickSeconds = 0.1;
    std::string failure;
    runInParallel(
        jobs.size(), study,
        [&](std::size_t index) {
            SideJob& job = jobs[index];
            const FitParameter& fp = result.parameters[job.parameter];
            std::vector<double> from;
            for (const FitParameter& q : result.parameters)
                from.push_back(q.value);
            double se = fp.stdError * std::sqrt(inflation);
            if (!std::isfinite(se) || !(se > 0))
                se = fp.value != 0 ? 0.1 * std::abs(fp.value) : 0.01 * (fp.bounds.hi - fp.bounds.lo);
            const double limit = job.direction > 0 ? fp.bounds.hi : fp.bounds.lo;
            job.side = walkProfileSide(
                [&](double v) {
                    const double cost = costAt(job.parameter, v, from, job.failure);
                    if (std::isfinite(cost) && cost < job.lowestCost) {
                        job.lowestCost = cost;
                        job.lowestAt = v;
                        job.lowestValues = from;
                        job.lowestValues[job.parameter] = v;
                    }
                    return profileStatistic(cost, bestCost, n, p, inflation);
                },
                fp.value, se, limit, threshold, options.maxSteps);
            return !cancel.load();
        },
        failure,
        [&] {
            if (progress && !progress(pointsDone.load(), most))
                cancel = true;
        });

    for (FitParameter& fp : result.parameters) {
        fp.profile = {};
        fp.profile.level = options.level;
        fp.profile.threshold = threshold;
        fp.profile.points.emplace_back(fp.value, 0.0);
    }
    for (const SideJob& job : jobs) {
        FitParameter& fp = result.parameters[job.parameter];
        FitProfile& pr = fp.profile;
        for (const auto& point : job.side.points)
            if (std::isfinite(point.second))
                pr.points.push_back(point);
        (job.direction < 0 ? pr.lowerUnbounded : pr.upperUnbounded) = job.side.unbounded;
        (job.direction < 0 ? pr.lower : pr.upper) = job.side.end;
        if (!job.side.complete && !cancel.load())
            result.warnings.push_back({"profile_incomplete",
                                       "the profile of " + fp.key + (job.direction < 0 ? " below " : " above ") +
                                           "its value is incomplete: " + job.side.why +
                                           (job.failure.empty() ? "" : " (" + job.failure + ")"),
                                       {}});
        if (job.lowestCost < std::min(bestCost, outcome.lowestCost)) {
            outcome.lowestCost = job.lowestCost;
            outcome.lowestValues = job.lowestValues;
        }
        const double d = profileStatistic(job.lowestCost, bestCost, n, p, inflation);
        if (std::isfinite(d) && d < -0.1 * threshold)
            result.warnings.push_back({"profile_lower_cost",
                                       "the profile of " + fp.key + " found a cost " + formatNumber(job.lowestCost) +
                                           " below the fit's " + formatNumber(bestCost) + " at " + fp.key + " = " +
                                           formatNumber(job.lowestAt) +
                                           ": the fit did not end at the optimum (fit again from there)",
                                       {{"cost", job.lowestCost}, {"at", job.lowestAt}, {"statistic", d}}});
    }
    for (FitParameter& fp : result.parameters) {
        std::sort(fp.profile.points.begin(), fp.profile.points.end());
        fp.profile.done = !cancel.load();
    }
    outcome.cancelled = cancel.load();
    outcome.timedOut = timeUp.load();
    outcome.evaluations = evaluations.load();
    outcome.seconds = std::chrono::duration<double>(Clock::now() - started).count();
    return outcome;
}

} // namespace hs
