// A fit problem on a record of the independent reference model (reference_servo.hpp), shared by
// the fit suites and the stick-slip bench: the record's span (157 T_c, sampled every 0.1234), the
// start's friction as given, viscous friction and the input amplitude of the record's servo, and
// the keys to fit.
#pragma once

#include "fit.hpp"
#include "reference_servo.hpp"

#include <string>
#include <vector>

namespace hs::reference {

inline constexpr double kFitDuration = 157.0;
inline constexpr double kFitEvery = 0.1234;

inline hs::FitProblem fitProblem(const ServoSpec& spec, const hs::Measurement& m, double coulomb, double stiction,
                                 std::vector<std::string> keys = {"coulomb", "stiction"})
{
    hs::FitProblem problem;
    problem.start.duration = kFitDuration;
    problem.start.parameters.coulomb = coulomb;
    problem.start.parameters.stiction = stiction;
    problem.start.parameters.viscous = spec.viscous;
    problem.start.parameters.amplitude = spec.amplitude;
    problem.keys = std::move(keys);
    problem.measurement = m;
    return problem;
}

} // namespace hs::reference
