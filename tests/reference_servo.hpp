// An independent implementation of the servo's equations (docs/model.md sections 2, 3 and 7.2),
// for the fit's tests: records made by it are data the program did not make. It shares no code
// with model/ (no Simulator, ServoModel, friction law or integrator): a fixed-step classical RK4
// on (p1, p2, y, v), and a plain stick-slip switch whose transitions (stick, reversal, breakaway)
// are located by bisecting the step that crosses them. Open-loop sine command (2.1) with an
// optional dead time (or any command function), critical or lapped centre (2.4), turbulent orifices (2.5), no leakage, no
// end stops (the records stay in mid-stroke); a chamber pressure is kept >= 0.
//
// Equations (nondimensional, docs/model.md; alpha = A_B / A_A of a single-rod cylinder, (13.1) to
// (13.3), 1 for the double-rod one, with equal chamber volumes at mid-stroke):
//   u = A sin(w (t - delay)) for t >= delay, else 0;  z = clamp(u, -1, 1)
//   a = max(Y + z, 0), b = max(Y - z, 0)
//   QA = k_Q [a sgn(1 - p1) sqrt(2 |1 - p1|) - b sqrt(2 p1)],  QB = k_Q [a sqrt(2 p2) - b sgn(1 - p2) sqrt(2 |1 - p2|)]
//   (k_Q the valve's flow gain, a plain multiplier; 1 by default)
//   dp1/dt = K1 / (K2 + y) (QA - v),  dp2/dt = K1 / (K2 - alpha y) (-QB + alpha v)   (v = 0 while stuck)
//   F_d = p1 - alpha p2 - K y;  slipping in direction s: M dv/dt = F_d - B v - s [f_c + (f_s - f_c) g(v)]
//   g = 0 (Coulomb) or exp(-(|v| / v_s)^delta) (Stribeck); stuck while |F_d| <= f_s.
#pragma once

#include "measurement.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <functional>
#include <memory>
#include <random>
#include <vector>

namespace hs::reference {

struct ServoSpec {
    double mass = 0.5, viscous = 0, spring = 0, coulomb = 0.18, stiction = 0.18;
    bool stribeck = false;
    double stribeckVelocity = 0.1, stribeckExponent = 2;
    double k1 = 95.3, k2 = 200, underlap = 0;
    double areaRatio = 1; // alpha = A_B / A_A (a product by 1 is exact: the double-rod records unchanged)
    double flowGain = 1;  // a plain multiplier of the four edge flows (1: the records unchanged)
    double amplitude = 1, omega = 0.2, delay = 0;
    // Set: the spool command u(t) instead of the sine (a rig's own command), before the delay.
    std::function<double(double)> command{};
    double p1Initial = 0.5, p2Initial = 0.5, yInitial = 0;
};

// The truth the fit suites recover: the default servo with stiction 0.24 and viscous 0.3.
inline ServoSpec truthSpec()
{
    ServoSpec s;
    s.coulomb = 0.18;
    s.stiction = 0.24;
    s.viscous = 0.3;
    return s;
}

struct Point {
    double t, p1, p2, y, v, z;
    bool stuck;
};

class ReferenceServo {
public:
    explicit ReferenceServo(const ServoSpec& s) : m_s(s) {}

    // The states at t = k * every for k = 0 .. duration / every, integrated with step dt.
    std::vector<Point> run(double duration, double every, double dt = 1e-3)
    {
        State x{m_s.p1Initial, m_s.p2Initial, m_s.yInitial, 0};
        int mode = 0; // 0 stuck, +1 / -1 slipping forward / backward
        double t = 0;
        mode = fromRest(t, x);
        std::vector<Point> out;
        const auto samples = static_cast<std::int64_t>(std::floor(duration / every + 1e-9));
        for (std::int64_t k = 0; k <= samples; ++k) {
            const double target = static_cast<double>(k) * every;
            while (t < target - 1e-13) {
                const double h = std::min(dt, target - t);
                advance(t, x, mode, h);
            }
            t = target;
            out.push_back({t, x[0], x[1], x[2], mode == 0 ? 0.0 : x[3], spool(t), mode == 0});
        }
        return out;
    }

private:
    using State = std::array<double, 4>;
    ServoSpec m_s;

    double spool(double t) const
    {
        const double td = t - m_s.delay;
        const double u = td < 0 ? 0.0 : m_s.command ? m_s.command(td) : m_s.amplitude * std::sin(m_s.omega * td);
        return std::clamp(u, -1.0, 1.0);
    }
    double drive(const State& x) const { return x[0] - m_s.areaRatio * x[1] - m_s.spring * x[2]; }
    double slidingFriction(double v) const
    {
        const double g =
            m_s.stribeck ? std::exp(-std::pow(std::abs(v) / m_s.stribeckVelocity, m_s.stribeckExponent)) : 0;
        return m_s.coulomb + (m_s.stiction - m_s.coulomb) * g;
    }
    static double orifice(double dp) { return (dp >= 0 ? 1.0 : -1.0) * std::sqrt(2 * std::abs(dp)); }

    State rate(double t, const State& x, int mode) const
    {
        const double z = spool(t);
        const double a = std::max(m_s.underlap + z, 0.0), b = std::max(m_s.underlap - z, 0.0);
        const double p1 = std::max(x[0], 0.0), p2 = std::max(x[1], 0.0);
        const double qa = m_s.flowGain * (a * orifice(1 - p1) - b * std::sqrt(2 * p1));
        const double qb = m_s.flowGain * (a * std::sqrt(2 * p2) - b * orifice(1 - p2));
        const double v = mode == 0 ? 0.0 : x[3];
        State d{};
        d[0] = m_s.k1 / (m_s.k2 + x[2]) * (qa - v);
        d[1] = m_s.k1 / (m_s.k2 - m_s.areaRatio * x[2]) * (-qb + m_s.areaRatio * v);
        if (mode != 0) {
            d[2] = v;
            d[3] = (drive(x) - m_s.viscous * v - mode * slidingFriction(v)) / m_s.mass;
        }
        return d;
    }

    State rk4(double t, const State& x, int mode, double h) const
    {
        const auto add = [](const State& a, const State& b, double f) {
            State r;
            for (std::size_t i = 0; i < 4; ++i)
                r[i] = a[i] + f * b[i];
            return r;
        };
        const State k1 = rate(t, x, mode);
        const State k2 = rate(t + h / 2, add(x, k1, h / 2), mode);
        const State k3 = rate(t + h / 2, add(x, k2, h / 2), mode);
        const State k4 = rate(t + h, add(x, k3, h), mode);
        State r;
        for (std::size_t i = 0; i < 4; ++i)
            r[i] = x[i] + h / 6 * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]);
        r[0] = std::max(r[0], 0.0);
        r[1] = std::max(r[1], 0.0);
        if (mode == 0)
            r[3] = 0;
        return r;
    }

    // The motion from rest (v = 0): (3.4).
    int fromRest(double, const State& x) const
    {
        const double f = drive(x);
        return f > m_s.stiction ? 1 : f < -m_s.stiction ? -1 : 0;
    }

    // A transition inside a step: slipping, the velocity reaches 0; stuck, |F_d| passes f_s.
    bool crosses(const State& x, int mode) const
    {
        return mode != 0 ? mode * x[3] <= 0 : std::abs(drive(x)) > m_s.stiction;
    }

    // One step of length h from t, with every transition inside it located by bisection.
    void advance(double& t, State& x, int& mode, double h)
    {
        for (int guard = 0; h > 0 && guard < 16; ++guard) {
            const State full = rk4(t, x, mode, h);
            if (!crosses(full, mode)) {
                x = full;
                t += h;
                return;
            }
            double lo = 0, hi = h;
            for (int i = 0; i < 60 && hi - lo > 1e-14; ++i) {
                const double mid = 0.5 * (lo + hi);
                (crosses(rk4(t, x, mode, mid), mode) ? hi : lo) = mid;
            }
            x = rk4(t, x, mode, hi);
            t += hi;
            h -= hi;
            x[3] = 0;
            mode = fromRest(t, x);
        }
    }
};

// The record of a reference run (nondimensional): y, p1 and p2 at every point, and the spool
// position z as the record's command when asked.
inline Measurement record(const std::vector<Point>& points, bool withCommand = false)
{
    Measurement m;
    if (withCommand) {
        auto trace = std::make_shared<CommandTrace>();
        for (const Point& p : points) {
            trace->t.push_back(p.t);
            trace->u.push_back(p.z);
        }
        m.command = trace;
        m.commandColumn = "z";
    }
    for (const Point& p : points) {
        m.t.push_back(p.t);
        m.values[static_cast<std::size_t>(Measured::Y)].push_back(p.y);
        m.values[static_cast<std::size_t>(Measured::P1)].push_back(p.p1);
        m.values[static_cast<std::size_t>(Measured::P2)].push_back(p.p2);
    }
    m.source = "reference model";
    return m;
}

// AR(1) noise e_k = phi e_{k-1} + sqrt(1 - phi^2) sigma w_k (stationary, standard deviation sigma =
// level times each signal's range), added to every signal of m.
inline void addAr1Noise(Measurement& m, double level, double phi, unsigned seed)
{
    std::mt19937 random(seed);
    std::normal_distribution<double> gauss(0.0, 1.0);
    for (std::vector<double>& values : m.values) {
        if (values.empty())
            continue;
        const auto [lo, hi] = std::minmax_element(values.begin(), values.end());
        const double sigma = level * (*hi - *lo);
        double e = sigma * gauss(random);
        for (double& v : values) {
            v += e;
            e = phi * e + std::sqrt(1 - phi * phi) * sigma * gauss(random);
        }
    }
}

// The fraction of points where the load is stuck.
inline double stuckFraction(const std::vector<Point>& points)
{
    return static_cast<double>(std::count_if(points.begin(), points.end(), [](const Point& p) { return p.stuck; })) /
           static_cast<double>(points.size());
}

} // namespace hs::reference
