// The linearised servo (see linear.hpp): central-difference Jacobian of ServoModel, eigenvalues
// with Eigen, natural frequency, damping ratio and the linear frequency response.
#include "linear.hpp"

#include "friction.hpp"

#include <Eigen/Dense>
#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace hs {

namespace {

constexpr double relativeStep = 1e-6;
constexpr double spoolStep = 1e-6;

using StateMatrix = Eigen::Matrix<double, kLinearStates, kLinearStates>;
using ComplexStateMatrix = Eigen::Matrix<std::complex<double>, kLinearStates, kLinearStates>;
using ComplexStateVector = Eigen::Matrix<std::complex<double>, kLinearStates, 1>;

// The model with the spool held at z (ServoModel::evaluateAtSpool) and friction set aside.
struct HeldSpool {
    ServoModel model;
    double z;

    HeldSpool(const Parameters& p, double spool) : model(withoutFriction(p)), z(spool) {}

    static Parameters withoutFriction(Parameters p)
    {
        p.coulomb = 0.0;
        p.stiction = 0.0;
        p.seal_friction = 0.0;
        p.friction_model = FrictionModel::Coulomb;
        return p;
    }

    StateVector f(const StateVector& x) const
    {
        return model.evaluateAtSpool(Mode{Motion::SlipForward, false, false}, z, x).dxdt;
    }
};

// Why an operating point cannot be linearised, or empty.
std::string checkPoint(const Parameters& p, const OperatingPoint& op)
{
    for (double v : op.x)
        if (!std::isfinite(v))
            return "the operating point must be finite";
    if (!std::isfinite(op.spool) || std::abs(op.spool) + spoolStep >= 1.0)
        return "the operating spool position z must be inside (-1, 1), got " + formatNumber(op.spool);
    const double yStop = p.stroke * p.k2;
    if (std::abs(op.x[Y]) > yStop)
        return "the operating position y must be inside the end stops [" + formatNumber(-yStop) + ", " +
               formatNumber(yStop) + "], got " + formatNumber(op.x[Y]);
    // An open edge whose pressure difference sits at zero has an infinite slope dQ/dp.
    const double a = std::max(p.underlap + op.spool, 0.0);
    const double b = std::max(p.underlap - op.spool, 0.0);
    const double h = relativeStep;
    const auto near = [h](double dp) { return std::abs(dp) <= h; };
    if ((a > 0 && (near(1.0 - op.x[P1]) || near(op.x[P2]))) || (b > 0 && (near(op.x[P1]) || near(1.0 - op.x[P2]))))
        return "the valve flows have a square-root singularity at this operating point (an open edge with "
               "p = 0 or p = 1: p1 = " +
               formatNumber(op.x[P1]) + ", p2 = " + formatNumber(op.x[P2]) + ")";
    return {};
}

// Why the friction law makes the linear model meaningless at x, or empty.
std::string frictionNote(const Parameters& p, const StateVector& x)
{
    std::string note;
    const double limit = stictionLimit(p, x);
    if (p.friction_model == FrictionModel::LuGre)
        note = "LuGre's bristle state z is not in the linear model (its friction enters as the slope of the "
               "steady-state curve g(v) sgn(v)); presliding motion and hysteresis are outside it.";
    else if (x[V] == 0.0 && limit > 0.0)
        note = "at v = 0 the load sticks while |F_d| <= f_s = " + formatReadable(limit) +
               ": the linear model holds for a load that keeps slipping, not for stick phases (small amplitudes, "
               "low frequencies), where only the measured response means something.";
    if (p.friction_model == FrictionModel::Coulomb || p.stiction == p.coulomb)
        return note;
    // The steepest point of the falling Stribeck branch: |v| = v_s ((delta - 1) / delta)^(1/delta)
    // for delta > 1 (where d2F_f/dv2 = 0), v = 0 for delta <= 1.
    const double delta = p.friction_model == FrictionModel::LuGre ? 2.0 : p.stribeck_exponent;
    StateVector steepest = x;
    steepest[V] = delta > 1.0 ? p.stribeck_velocity * std::pow((delta - 1.0) / delta, 1.0 / delta) : 0.0;
    const double damping = p.viscous + slidingFrictionSlope(p, steepest)[V];
    if (damping < 0.0)
        note += std::string(note.empty() ? "" : " ") +
                "The Stribeck branch falls faster than the viscous term rises: " + "B + dF_f/dv = " +
                formatReadable(damping) + " at |v| = " + formatReadable(steepest[V]) +
                ", a negative damping that drives stick-slip at low speed, which no linear model describes.";
    return note;
}

} // namespace

SpoolLag spoolLag(const Parameters& p)
{
    return {p.valve_dynamics, p.valve_time_constant, p.valve_frequency, p.valve_damping};
}

std::complex<double> SpoolLag::at(double omega) const
{
    const std::complex<double> s(0.0, omega);
    switch (kind) {
    case ValveDynamics::Ideal: return 1.0;
    case ValveDynamics::FirstOrder: return 1.0 / (1.0 + s * timeConstant);
    case ValveDynamics::SecondOrder:
        return frequency * frequency / (s * s + 2.0 * damping * frequency * s + frequency * frequency);
    }
    return 1.0;
}

std::vector<std::complex<double>> SpoolLag::poles() const
{
    switch (kind) {
    case ValveDynamics::Ideal: return {};
    case ValveDynamics::FirstOrder: return {-1.0 / timeConstant};
    case ValveDynamics::SecondOrder: {
        // s = w_v (-zeta_v +- sqrt(zeta_v^2 - 1)), complex below critical damping.
        const std::complex<double> root = std::sqrt(std::complex<double>(damping * damping - 1.0, 0.0));
        return {frequency * (-damping - root), frequency * (-damping + root)};
    }
    }
    return {};
}

OperatingPoint defaultOperatingPoint(const Parameters& p)
{
    OperatingPoint op;
    // The chambers balance at no load, p1 = alpha p2, with p1 + p2 = 1: (alpha, 1) / (1 + alpha)
    // (0.5 and 0.5 exactly for the double-rod cylinder).
    const double alpha = p.area_ratio;
    op.x = {alpha / (1.0 + alpha), 1.0 / (1.0 + alpha), p.y_initial, 0.0};
    op.spool = 0.0;
    return op;
}

Linearisation linearise(const Parameters& p)
{
    return linearise(p, defaultOperatingPoint(p));
}

Linearisation linearise(const Parameters& p, const OperatingPoint& point)
{
    Linearisation lin;
    lin.point = point;
    lin.spool = spoolLag(p);
    lin.spoolPoles = lin.spool.poles();
    if (const auto problems = validate(p); !problems.empty()) {
        lin.error = problems.front();
        return lin;
    }
    if (lin.error = checkPoint(p, point); !lin.error.empty())
        return lin;

    // A: column j from f(x + h e_j) - f(x - h e_j) over 2 h.
    const HeldSpool at(p, point.spool);
    lin.f0 = at.f(point.x);
    // f0 is f itself, friction included: a load slipping at v != 0 feels the sliding force of its
    // branch (at v = 0 the friction is whatever holds it, and f0 stays without it).
    if (point.x[V] != 0.0 && p.friction_model != FrictionModel::LuGre)
        lin.f0[V] -= friction_detail::slidingFriction(p, point.x[V] > 0 ? +1 : -1, point.x) / p.mass;
    for (int j = 0; j < kLinearStates; ++j) {
        const double h = relativeStep * std::max(1.0, std::abs(point.x[j]));
        StateVector up = point.x, down = point.x;
        up[j] += h;
        down[j] -= h;
        const StateVector fu = at.f(up), fd = at.f(down);
        const double span = up[j] - down[j]; // the step actually represented in double
        for (int i = 0; i < kLinearStates; ++i)
            lin.a[i][j] = (fu[i] - fd[i]) / span;
    }

    // The friction law's slope (set aside above): -(dF_f/dx) / M in dv/dt.
    const StateVector slope = slidingFrictionSlope(p, point.x);
    for (int j = 0; j < kLinearStates; ++j)
        if (slope[j] != 0.0)
            lin.a[V][j] -= slope[j] / p.mass;
    lin.frictionNote = frictionNote(p, point.x);

    // B: the same in the spool position.
    const HeldSpool open(p, point.spool + spoolStep), closed(p, point.spool - spoolStep);
    const StateVector fu = open.f(point.x), fd = closed.f(point.x);
    const double span = (point.spool + spoolStep) - (point.spool - spoolStep);
    for (int i = 0; i < kLinearStates; ++i)
        lin.b[i] = (fu[i] - fd[i]) / span;

    // Eigenvalues, sorted for a stable read-out.
    StateMatrix a;
    for (int i = 0; i < kLinearStates; ++i)
        for (int j = 0; j < kLinearStates; ++j)
            a(i, j) = lin.a[i][j];
    Eigen::EigenSolver<StateMatrix> solver(a, false);
    if (solver.info() != Eigen::Success) {
        lin.error = "the eigenvalue solver did not converge at this operating point";
        return lin;
    }
    for (int i = 0; i < kLinearStates; ++i)
        lin.eigenvalues[i] = solver.eigenvalues()(i);
    std::sort(lin.eigenvalues.begin(), lin.eigenvalues.end(), [](std::complex<double> l, std::complex<double> r) {
        return std::abs(l) != std::abs(r) ? std::abs(l) < std::abs(r) : l.imag() < r.imag();
    });

    // The oscillatory pair: the eigenvalue with the largest imaginary part, if it is not round-off.
    double largest = 0;
    for (auto l : lin.eigenvalues)
        largest = std::max(largest, std::abs(l));
    const auto pair =
        std::max_element(lin.eigenvalues.begin(), lin.eigenvalues.end(),
                         [](std::complex<double> l, std::complex<double> r) { return l.imag() < r.imag(); });
    if (pair->imag() > 1e-8 * std::max(1.0, largest)) {
        lin.oscillatory = true;
        lin.naturalFrequency = std::abs(*pair);
        lin.dampingRatio = -pair->real() / std::abs(*pair);
    }
    return lin;
}

std::array<std::complex<double>, kLinearStates> transferAt(const Linearisation& lin, double omega)
{
    // Solve (jw I - A) X = B: X is H(jw) with C = I.
    ComplexStateMatrix m;
    ComplexStateVector rhs;
    for (int i = 0; i < kLinearStates; ++i) {
        for (int j = 0; j < kLinearStates; ++j)
            m(i, j) = -lin.a[i][j];
        m(i, i) += std::complex<double>(0.0, omega);
        rhs(i) = lin.b[i];
    }
    std::array<std::complex<double>, kLinearStates> h;
    const Eigen::FullPivLU<ComplexStateMatrix> lu(m);
    if (!lu.isInvertible()) {
        h.fill(std::numeric_limits<double>::infinity());
        return h;
    }
    const ComplexStateVector x = lu.solve(rhs);
    // The spool's lag in front (exactly 1 for the ideal spool: the product changes nothing).
    const std::complex<double> lag = lin.spool.at(omega);
    for (int i = 0; i < kLinearStates; ++i)
        h[i] = lin.spool.kind == ValveDynamics::Ideal ? x(i) : x(i) * lag;
    return h;
}

std::vector<ResponsePoint> linearResponse(const Linearisation& lin, std::span<const double> omegas)
{
    std::vector<ResponsePoint> out;
    out.reserve(omegas.size());
    const auto gain = [](std::complex<double> h) { return Gain{std::abs(h), std::arg(h)}; };
    for (double w : omegas) {
        const auto h = transferAt(lin, w);
        out.push_back({w, gain(h[V]), gain(h[Y]), gain(h[P1]), gain(h[P2])});
    }
    unwrapPhases(out);
    return out;
}

std::vector<double> frequencyGrid(double from, double to, int n, bool logarithmic)
{
    std::vector<double> w;
    if (n <= 0)
        return w;
    if (n == 1)
        return {from};
    w.reserve(static_cast<size_t>(n));
    for (int i = 0; i < n; ++i) {
        const double s = static_cast<double>(i) / (n - 1);
        w.push_back(logarithmic ? from * std::pow(to / from, s) : from + s * (to - from));
    }
    w.back() = to;
    return w;
}

void unwrapPhases(std::vector<ResponsePoint>& points)
{
    constexpr double twoPi = 2.0 * std::numbers::pi;
    for (Gain ResponsePoint::*member : {&ResponsePoint::velocity, &ResponsePoint::displacement,
                                        &ResponsePoint::pressure1, &ResponsePoint::pressure2}) {
        for (size_t i = 1; i < points.size(); ++i) {
            const double previous = (points[i - 1].*member).phase;
            double& phase = (points[i].*member).phase;
            // The step brought into (-3 pi / 2, pi / 2]: a rise of more than a quarter turn is a pole
            // passed (a lag), as at an undamped pole where the step is +-pi and its sign is noise.
            if (std::isfinite(phase) && std::isfinite(previous))
                phase -= twoPi * std::ceil((phase - previous - std::numbers::pi / 2) / twoPi);
        }
    }
}

} // namespace hs
