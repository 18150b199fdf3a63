// The stick-slip-aware start of a fit (fit_records.hpp stickSlipStart; docs/fitting.md, "The
// stick-slip regime").
//
// Why it is needed (measured with bench/fit_stickslip.cpp on a 64 %-stuck reference record): the
// cost is a narrow valley in stiction between two plateaus. Above the largest driving force the
// record shows, the model's piston never breaks away, and the cost is flat (0.035 to 0.049 from
// 1.1 to 1.5 times the true stiction, 370 times the optimum); well below it the piston slips all
// the time, flat again (0.0106 from 0.5 to 0.65 times). A start 30 % above the truth lies on the
// upper plateau, where a local stage sees no slope, and most of the default box (start / 10 to
// start x 10, log scale) is plateau, so the global stage's best points lie in a false valley
// (viscous friction on its bound standing in for the missing breakaways). From a stiction at or
// below the truth (0.9 to 1.0 times) BOBYQA finds all three within 1 %; from 1.03 times, not.
//
// The record itself bounds stiction: the piston breaks away when |F_d| = |p1 - alpha p2 - K y|
// reaches f_s, so the largest driving force measured is f_s plus noise. The start: stiction at
// 0.9 times the 99th percentile of |F_d| (below the peak, inside the valley, robust to the noise's
// tail), the other parameters at the user's start (coulomb below that stiction). It is tried
// only when the best end of the search costs more than kStickSlipCostFactor times the record's own
// noise level (a residual RMS 1.22 times the noise; the right model scores 0.96 to 0.98), so that
// fits that already reach the noise are unchanged.
#include "fit_records.hpp"

#include "parameters.hpp"

#include <algorithm>
#include <cmath>

namespace hs::fit_detail {

double noiseCost(const Plan& plan)
{
    double sum = 0, n = 0;
    for (const RecordPlan& r : plan.records)
        for (std::size_t k = 0; k < measuredCount; ++k) {
            if (r.weights[k] <= 0 || !r.measurement->has(static_cast<Measured>(k)))
                continue;
            const std::vector<double>& v = r.measurement->of(static_cast<Measured>(k));
            const double sigma = estimateNoise(v).sigma;
            const double count =
                static_cast<double>(std::count_if(v.begin(), v.end(), [](double x) { return std::isfinite(x); }));
            sum += r.weights[k] * r.weights[k] * sigma * sigma * count;
            n += count;
        }
    return n > 0 ? sum / n : 0;
}

std::optional<std::vector<double>> stickSlipStart(const Plan& plan, std::span<const double> x0, double bestCost)
{
    std::ptrdiff_t js = -1, jc = -1;
    for (std::size_t j = 0; j < plan.coords.size(); ++j) {
        if (plan.coords[j].spec->member == &Parameters::stiction)
            js = static_cast<std::ptrdiff_t>(j);
        if (plan.coords[j].spec->member == &Parameters::coulomb)
            jc = static_cast<std::ptrdiff_t>(j);
    }
    if (js < 0 || plan.records.empty())
        return std::nullopt;
    const Measurement& m = *plan.records.front().measurement;
    if (!m.has(Measured::P1) || !m.has(Measured::P2))
        return std::nullopt;
    if (!(bestCost > kStickSlipCostFactor * noiseCost(plan)))
        return std::nullopt;
    const Parameters p = parametersAt(plan, x0);
    std::vector<double> force;
    for (std::size_t i = 0; i < m.size(); ++i) {
        const double y = m.has(Measured::Y) ? m.of(Measured::Y)[i] : 0.0;
        const double f =
            m.of(Measured::P1)[i] - p.area_ratio * m.of(Measured::P2)[i] - p.spring * (std::isfinite(y) ? y : 0.0);
        if (std::isfinite(f))
            force.push_back(std::abs(f));
    }
    if (force.size() < 10)
        return std::nullopt;
    const auto at = force.begin() + static_cast<std::ptrdiff_t>(force.size() * 99 / 100);
    std::nth_element(force.begin(), at, force.end());
    const double stiction = 0.9 * *at;
    if (!(stiction > 0))
        return std::nullopt;
    std::vector<double> x(x0.begin(), x0.end());
    double coulomb = p.coulomb;
    if (jc >= 0 && coulomb >= stiction) {
        coulomb = 0.9 * stiction;
        x[static_cast<std::size_t>(jc)] = plan.coords[static_cast<std::size_t>(jc)].toX(coulomb);
        coulomb = parametersAt(plan, x).coulomb;
    }
    const Coordinate& s = plan.coords[static_cast<std::size_t>(js)];
    x[static_cast<std::size_t>(js)] = s.toX(s.excess ? std::max(stiction - coulomb, 0.0) : stiction);
    return x;
}

} // namespace hs::fit_detail
