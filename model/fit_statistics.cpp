// The fit's statistics (fit.hpp): the least-squares covariance, the misfit diagnostics per
// signal (the noise level estimated from the record itself, the residuals' autocorrelation, the
// effective sample size), and the names of the NLopt stages.
//
// Noise from the record alone. The second differences at lag k, x_{i-k} - 2 x_i + x_{i+k}, of AR(1)
// noise of deviation sigma and coefficient phi have the variance sigma^2 (6 - 8 phi^k + 2 phi^2k)
// (white noise: 6 sigma^2 at every lag), and the signal adds about c k^4 (its curvature). The
// robust variances (median absolute deviation times 1.4826: blind to the few kinks of a
// stick-slip record) at lags 1 to 8 are fitted with sigma, phi and c, so that correlated sensor
// noise is not taken for a misfit. A floor of 1e-6 of the signal's range stands for the noise of
// a noiseless record (the integrator's tolerance).
//
// Correlated residuals. With residuals of lag-1 autocorrelation rho > 0 (an AR(1) reading), n
// residuals carry about n (1 - rho) / (1 + rho) independent ones (the effective sample size; the
// variance of a mean grows by (1 + rho) / (1 - rho), SignalDiagnostics::inflation). The corrected
// standard errors take the AR(1) covariance of each signal's residuals into the least-squares
// covariance itself (correlatedCovariance, a sandwich A^-1 B A^-1), since for regressors that
// vary slowly themselves the plain inflation factor overstates the errors.
#include "fit.hpp"
#include "fit_plan.hpp"

#include "text.hpp"

#include <Eigen/Dense>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace hs {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

struct NamedGlobal {
    FitGlobal value;
    std::string_view name;
};
struct NamedLocal {
    FitLocal value;
    std::string_view name;
};
#define HS_FIT_ROW_G(name, text) NamedGlobal{FitGlobal::name, text},
#define HS_FIT_ROW_L(name, text) NamedLocal{FitLocal::name, text},
constexpr NamedGlobal kGlobals[] = {HS_FIT_GLOBALS(HS_FIT_ROW_G)};
constexpr NamedLocal kLocals[] = {HS_FIT_LOCALS(HS_FIT_ROW_L)};
#undef HS_FIT_ROW_G
#undef HS_FIT_ROW_L

double median(std::vector<double> v)
{
    if (v.empty())
        return kNaN;
    const auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
    std::nth_element(v.begin(), mid, v.end());
    return *mid;
}

} // namespace

NoiseEstimate estimateNoise(std::span<const double> values)
{
    // v_k: the robust variance of the second differences at lag k (x_{i-k} - 2 x_i + x_{i+k}).
    constexpr int kLags = 4;
    std::array<double, kLags> v{};
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    for (double x : values)
        if (std::isfinite(x)) {
            lo = std::min(lo, x);
            hi = std::max(hi, x);
        }
    for (int k = 1; k <= kLags; ++k) {
        std::vector<double> d;
        d.reserve(values.size());
        const auto uk = static_cast<std::size_t>(k);
        for (std::size_t i = uk; i + uk < values.size(); ++i) {
            const double x = values[i - uk] - 2 * values[i] + values[i + uk];
            if (std::isfinite(x))
                d.push_back(x);
        }
        const double m = median(d);
        for (double& x : d)
            x = std::abs(x - m);
        const double s = 1.4826 * median(d);
        v[static_cast<std::size_t>(k - 1)] = std::isfinite(s) ? s * s : 0;
    }
    // v_k = sigma^2 (6 - 8 phi^k + 2 phi^2k) + c k^4 (AR(1) noise plus the signal's curvature), fitted
    // in relative terms for phi on a grid, sigma^2 and c >= 0 by least squares.
    NoiseEstimate best;
    double bestMisfit = std::numeric_limits<double>::infinity();
    for (int g = 0; g < 50; ++g) {
        const double phi = 0.02 * g;
        double sgg = 0, sgc = 0, scc = 0, sgv = 0, scv = 0;
        for (int k = 1; k <= kLags; ++k) {
            const double w = v[static_cast<std::size_t>(k - 1)] > 0 ? 1 / v[static_cast<std::size_t>(k - 1)] : 0;
            const double gk = (6 - 8 * std::pow(phi, k) + 2 * std::pow(phi, 2 * k)) * w, ck = std::pow(k, 4.0) * w;
            const double vk = v[static_cast<std::size_t>(k - 1)] * w;
            sgg += gk * gk, sgc += gk * ck, scc += ck * ck, sgv += gk * vk, scv += ck * vk;
        }
        const double det = sgg * scc - sgc * sgc;
        double a = det > 0 ? (sgv * scc - scv * sgc) / det : 0, c = det > 0 ? (scv * sgg - sgv * sgc) / det : 0;
        if (c < 0 || a < 0) { // one of the two alone
            c = 0;
            a = sgg > 0 ? std::max(sgv / sgg, 0.0) : 0;
        }
        double misfit = 0;
        for (int k = 1; k <= kLags; ++k) {
            const double vk = v[static_cast<std::size_t>(k - 1)];
            const double model = a * (6 - 8 * std::pow(phi, k) + 2 * std::pow(phi, 2 * k)) + c * std::pow(k, 4.0);
            misfit += vk > 0 ? (model / vk - 1) * (model / vk - 1) : 0;
        }
        if (misfit < bestMisfit) {
            bestMisfit = misfit;
            best = {std::sqrt(a), phi};
        }
    }
    // A floor for noiseless records: the integrator's tolerance relative to the signal's range.
    if (hi > lo)
        best.sigma = std::max(best.sigma, 1e-6 * (hi - lo));
    return best;
}

double recordNoise(std::span<const double> values)
{
    return estimateNoise(values).sigma;
}

double lag1Autocorrelation(std::span<const double> r)
{
    double mean = 0;
    std::size_t n = 0;
    for (double v : r)
        if (std::isfinite(v)) {
            mean += v;
            ++n;
        }
    if (n < 3)
        return 0;
    mean /= static_cast<double>(n);
    double num = 0, den = 0;
    for (std::size_t i = 0; i < r.size(); ++i) {
        if (!std::isfinite(r[i]))
            continue;
        den += (r[i] - mean) * (r[i] - mean);
        if (i + 1 < r.size() && std::isfinite(r[i + 1]))
            num += (r[i] - mean) * (r[i + 1] - mean);
    }
    return den > 0 ? num / den : 0;
}

std::vector<SignalDiagnostics> fitDiagnostics(const Measurement& m, const MeasurementComparison& c,
                                              const std::array<double, measuredCount>& weights)
{
    std::vector<SignalDiagnostics> out;
    for (std::size_t k = 0; k < measuredCount; ++k) {
        if (weights[k] <= 0 || !c.channels[k].present || c.channels[k].points < 3)
            continue;
        SignalDiagnostics d;
        d.signal = static_cast<Measured>(k);
        const NoiseEstimate noise = estimateNoise(m.values[k]);
        d.noise = noise.sigma;
        d.noisePhi = noise.phi;
        d.residualRms = c.channels[k].rms;
        d.ratio = d.noise > 0 ? d.residualRms / d.noise : std::numeric_limits<double>::infinity();
        d.lag1 = lag1Autocorrelation(c.residual[k]);
        const double rho = std::clamp(d.lag1, 0.0, 0.99);
        d.inflation = (1 + rho) / (1 - rho);
        out.push_back(d);
    }
    return out;
}

std::string_view fitGlobalName(FitGlobal g)
{
    for (const auto& row : kGlobals)
        if (row.value == g)
            return row.name;
    return "?";
}

std::string_view fitLocalName(FitLocal l)
{
    for (const auto& row : kLocals)
        if (row.value == l)
            return row.name;
    return "?";
}

std::optional<FitGlobal> findFitGlobal(std::string_view name)
{
    for (const auto& row : kGlobals)
        if (row.name == name)
            return row.value;
    return std::nullopt;
}

std::optional<FitLocal> findFitLocal(std::string_view name)
{
    for (const auto& row : kLocals)
        if (row.name == name)
            return row.value;
    return std::nullopt;
}

namespace {

// The default stage first, then the others in the table's order, "none" last.
template <class Rows, class Stage> std::vector<std::string_view> stageNames(const Rows& rows, Stage standard)
{
    std::vector<std::string_view> names;
    for (const auto& row : rows)
        if (row.value == standard)
            names.push_back(row.name);
    for (const auto& row : rows)
        if (row.value != standard && row.value != Stage::None)
            names.push_back(row.name);
    for (const auto& row : rows)
        if (row.value == Stage::None && standard != Stage::None)
            names.push_back(row.name);
    return names;
}

} // namespace

std::vector<std::string_view> fitGlobalNames()
{
    return stageNames(kGlobals, FitOptions{}.global);
}

std::vector<std::string_view> fitLocalNames()
{
    return stageNames(kLocals, FitOptions{}.local);
}

LeastSquaresStatistics leastSquaresStatistics(std::span<const double> jacobian, std::size_t p,
                                              std::span<const double> residuals)
{
    LeastSquaresStatistics out;
    const std::size_t n = residuals.size();
    out.covariance.assign(p, std::vector<double>(p, kNaN));
    out.correlation.assign(p, std::vector<double>(p, kNaN));
    out.stdErrors.assign(p, kNaN);
    if (p == 0 || n <= p || jacobian.size() != n * p) {
        out.singular = true;
        return out;
    }
    const Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>> J(
        jacobian.data(), static_cast<Eigen::Index>(n), static_cast<Eigen::Index>(p));
    const Eigen::Map<const Eigen::VectorXd> r(residuals.data(), static_cast<Eigen::Index>(n));
    const Eigen::MatrixXd JtJ = J.transpose() * J;
    // Scaled to a unit diagonal, so that the singularity test does not depend on the units.
    const Eigen::VectorXd d = JtJ.diagonal().cwiseSqrt();
    if ((d.array() <= 0).any() || !d.allFinite()) {
        out.singular = true;
        return out;
    }
    const Eigen::MatrixXd A = d.cwiseInverse().asDiagonal() * JtJ * d.cwiseInverse().asDiagonal();
    const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(A);
    if (eig.info() != Eigen::Success || eig.eigenvalues().minCoeff() <= 1e-12 * eig.eigenvalues().maxCoeff()) {
        out.singular = true;
        return out;
    }
    const double s2 = r.squaredNorm() / static_cast<double>(n - p);
    const Eigen::MatrixXd Ainv =
        eig.eigenvectors() * eig.eigenvalues().cwiseInverse().asDiagonal() * eig.eigenvectors().transpose();
    const Eigen::MatrixXd cov = s2 * d.cwiseInverse().asDiagonal() * Ainv * d.cwiseInverse().asDiagonal();
    for (std::size_t i = 0; i < p; ++i)
        out.stdErrors[i] = std::sqrt(cov(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(i)));
    for (std::size_t i = 0; i < p; ++i)
        for (std::size_t j = 0; j < p; ++j) {
            const double c = cov(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j));
            out.covariance[i][j] = c;
            out.correlation[i][j] = c / (out.stdErrors[i] * out.stdErrors[j]);
        }
    return out;
}

std::vector<std::vector<double>> correlatedCovariance(std::span<const double> jacobian, std::size_t p,
                                                      std::span<const double> residuals,
                                                      std::span<const std::size_t> blocks)
{
    const std::size_t n = residuals.size();
    if (p == 0 || n <= p || jacobian.size() != n * p)
        return {};
    using RowMajor = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
    const Eigen::Map<const RowMajor> J(jacobian.data(), static_cast<Eigen::Index>(n), static_cast<Eigen::Index>(p));
    const Eigen::MatrixXd A = J.transpose() * J;
    const Eigen::FullPivLU<Eigen::MatrixXd> lu(A);
    if (!lu.isInvertible())
        return {};
    Eigen::MatrixXd B = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(p), static_cast<Eigen::Index>(p));
    std::size_t first = 0;
    for (const std::size_t size : blocks) {
        if (size < 3 || first + size > n) {
            first += size;
            continue;
        }
        const std::span<const double> r = residuals.subspan(first, size);
        const double rho = std::clamp(lag1Autocorrelation(r), 0.0, 0.99);
        double s2 = 0;
        for (double v : r)
            s2 += v * v;
        s2 /= static_cast<double>(size);
        const auto rows = J.middleRows(static_cast<Eigen::Index>(first), static_cast<Eigen::Index>(size));
        double weight = 1;
        for (std::size_t lag = 0; lag < size && weight > 1e-4; ++lag, weight *= rho) {
            const auto len = static_cast<Eigen::Index>(size - lag);
            const Eigen::MatrixXd S = rows.topRows(len).transpose() * rows.bottomRows(len);
            B += s2 * weight * (lag == 0 ? S : Eigen::MatrixXd(S + S.transpose()));
            if (rho == 0)
                break;
        }
        first += size;
    }
    const Eigen::MatrixXd Ai = lu.inverse();
    const Eigen::MatrixXd C = Ai * B * Ai;
    std::vector<std::vector<double>> out(p, std::vector<double>(p));
    for (std::size_t i = 0; i < p; ++i)
        for (std::size_t j = 0; j < p; ++j)
            out[i][j] = C(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j));
    return out;
}

namespace fit_detail {

void addSignalWarnings(const std::vector<SignalDiagnostics>& diagnostics, const std::string& where,
                       std::vector<FitWarning>& warnings)
{
    for (const SignalDiagnostics& d : diagnostics) {
        const std::string name(measuredKey(d.signal));
        if (d.ratio > kMisfitRatio)
            warnings.push_back(
                {"misfit",
                 where + "the residuals of " + name + " (RMS " + formatReadable(d.residualRms) + ") are " +
                     formatReadable(d.ratio) + " times the noise the record shows by itself (" +
                     formatReadable(d.noise) +
                     "): the model does not explain the data (a wrong friction law, a delay, "
                     "missing dynamics), or the noise is strongly correlated (see the residuals' autocorrelation)",
                 {{"rms", d.residualRms}, {"noise", d.noise}, {"ratio", d.ratio}, {"lag1", d.lag1}}});
        if (d.lag1 > kCorrelatedResiduals)
            warnings.push_back(
                {"residuals_correlated",
                 where + "the residuals of " + name + " are correlated (lag-1 autocorrelation " +
                     formatReadable(d.lag1) +
                     "): correlated sensor noise, or a structure the model misses; read std_error_corrected (the "
                     "errors for AR(1) residuals) rather than std_error",
                 {{"lag1", d.lag1}, {"inflation", d.inflation}}});
    }
}

void addMisfitWarnings(const Measurement& m, FitResult& r, const std::string& where)
{
    r.diagnostics = fitDiagnostics(m, r.comparison, r.weights);
    addSignalWarnings(r.diagnostics, where, r.warnings);
    // The local starts: a better end than the first one's, or ends of about the same cost apart.
    if (r.starts.size() < 2)
        return;
    std::size_t bestStart = 0;
    for (std::size_t i = 1; i < r.starts.size(); ++i)
        if (r.starts[i].cost < r.starts[bestStart].cost)
            bestStart = i;
    if (bestStart != 0 && r.starts[0].cost > 1.01 * r.starts[bestStart].cost)
        r.warnings.push_back({"local_minimum",
                              "the first local stage ended at a cost of " + formatReadable(r.starts[0].cost) +
                                  ", local start " + std::to_string(bestStart + 1) +
                                  " (from another of the global "
                                  "stage's points, or the stick-slip start: see the message) at " +
                                  formatReadable(r.starts[bestStart].cost) +
                                  " (kept): the cost has several minima; more starts or a wider global stage may find "
                                  "a better one",
                              {{"first_cost", r.starts[0].cost}, {"best_cost", r.starts[bestStart].cost}}});
    const FitResult::Start& top = r.starts[bestStart];
    for (std::size_t i = 0; i < r.starts.size(); ++i) {
        const FitResult::Start& other = r.starts[i];
        if (i == bestStart || !(other.cost <= kStartsCostFactor * top.cost) ||
            other.values.size() != r.parameters.size())
            continue;
        for (std::size_t j = 0; j < r.parameters.size(); ++j) {
            const double se = std::isfinite(r.parameters[j].stdErrorCorrected) ? r.parameters[j].stdErrorCorrected : 0;
            const double tolerance = std::max(kStartsApart * se, 0.01 * std::abs(top.values[j]));
            if (std::abs(other.values[j] - top.values[j]) > tolerance) {
                r.warnings.push_back({"starts_disagree",
                                      "local starts " + std::to_string(bestStart + 1) + " and " +
                                          std::to_string(i + 1) + " end at about the same cost (" +
                                          formatReadable(top.cost) + ", " + formatReadable(other.cost) + ") but with " +
                                          r.parameters[j].key + " = " + formatReadable(top.values[j]) + " and " +
                                          formatReadable(other.values[j]) + ": the record does not decide between them",
                                      {{"cost_a", top.cost},
                                       {"cost_b", other.cost},
                                       {"value_a", top.values[j]},
                                       {"value_b", other.values[j]}}});
                break;
            }
        }
    }
}

} // namespace fit_detail

} // namespace hs
