// The output signal table: one row per CSV column, in CSV order.
#include "signals.hpp"

#include <algorithm>
#include <vector>

namespace hs {

namespace {

double flag(bool b)
{
    return b ? 1.0 : 0.0;
}

const std::vector<SignalSpec>& table()
{
    using D = PhysicalDim;
    static const std::vector<SignalSpec> specs = {
        {"t", "time", "T_c", D::Time, false, [](const Sample& s) { return s.t; }},
        {"z", "spool position", "Z_max", D::SpoolLength, false, [](const Sample& s) { return s.spool; }},
        {"y", "piston displacement", "Z_max", D::Displacement, false, [](const Sample& s) { return s.y; }},
        {"v", "piston velocity", "Z_max/T_c", D::Velocity, false, [](const Sample& s) { return s.v; }},
        {"p1", "chamber pressure P1", "P_s", D::Pressure, false, [](const Sample& s) { return s.p1; }},
        {"p2", "chamber pressure P2", "P_s", D::Pressure, false, [](const Sample& s) { return s.p2; }},
        {"friction", "friction force", "P_s A_p", D::Force, false, [](const Sample& s) { return s.friction; }},
        {"stuck", "stuck", "0/1", D::None, true, [](const Sample& s) { return flag(s.stuck()); }},
        {"driving_force", "driving force p1-p2-Ky", "P_s A_p", D::Force, false,
         [](const Sample& s) { return s.drivingForce; }},
        {"qa", "flow into chamber 1", "Q_max", D::Flow, false, [](const Sample& s) { return s.qa; }},
        {"qb", "flow out of chamber 2", "Q_max", D::Flow, false, [](const Sample& s) { return s.qb; }},
        {"u", "spool command", "Z_max", D::SpoolLength, false, [](const Sample& s) { return s.u; }},
        {"at_stop", "at an end stop", "0/1", D::None, true, [](const Sample& s) { return flag(s.atStop()); }},
        {"cav1", "chamber 1 cavitating", "0/1", D::None, true, [](const Sample& s) { return flag(s.cavitating1); }},
        {"cav2", "chamber 2 cavitating", "0/1", D::None, true, [](const Sample& s) { return flag(s.cavitating2); }},
        {"mode", "motion mode (0 slip+, 1 slip-, 2 stuck, 3 stop+, 4 stop-)", "-", D::None, false,
         [](const Sample& s) { return static_cast<double>(static_cast<int>(s.motion)); }},
    };
    return specs;
}

} // namespace

std::span<const SignalSpec> signalTable()
{
    return table();
}

const SignalSpec* findSignal(std::string_view key)
{
    for (const auto& s : table())
        if (s.key == key)
            return &s;
    return nullptr;
}

Sample sampleAt(const ServoModel& model, double t, const StateVector& x, const Mode& mode)
{
    const Evaluation e = model.evaluate(mode, t, x);
    Sample s;
    s.t = t;
    s.spool = e.spool;
    s.u = e.u;
    s.y = x[Y];
    s.v = isHeld(mode.motion) ? 0.0 : x[V];
    // Within the root bracket (~1e-13) of a cavitation event a pressure may dip below zero.
    s.p1 = mode.cavitating1 ? 0.0 : std::max(x[P1], 0.0);
    s.p2 = mode.cavitating2 ? 0.0 : std::max(x[P2], 0.0);
    s.friction = e.friction;
    s.drivingForce = e.drivingForce;
    s.qa = e.qa;
    s.qb = e.qb;
    s.motion = mode.motion;
    s.cavitating1 = mode.cavitating1;
    s.cavitating2 = mode.cavitating2;
    return s;
}

} // namespace hs
