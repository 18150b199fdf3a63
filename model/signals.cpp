// The output signal table: one row per CSV column, in CSV order.
#include "signals.hpp"

#include <vector>

namespace hs {

namespace {

double flag(bool b) { return b ? 1.0 : 0.0; }

const std::vector<SignalSpec>& table()
{
    using D = PhysicalDim;
    static const std::vector<SignalSpec> specs = {
        {"t", "time", "T_c", D::Time, false, [](const Sample& s) { return s.t; }},
        {"z", "spool position", "Z_max", D::SpoolLength, false, [](const Sample& s) { return s.z; }},
        {"y", "piston displacement", "Z_max", D::Displacement, false, [](const Sample& s) { return s.y; }},
        {"v", "piston velocity", "Z_max/T_c", D::Velocity, false, [](const Sample& s) { return s.v; }},
        {"p1", "chamber pressure P1", "P_s", D::Pressure, false, [](const Sample& s) { return s.p1; }},
        {"p2", "chamber pressure P2", "P_s", D::Pressure, false, [](const Sample& s) { return s.p2; }},
        {"friction", "friction force", "P_s A_p", D::Force, false, [](const Sample& s) { return s.friction; }},
        {"stuck", "stuck", "0/1", D::None, true, [](const Sample& s) { return flag(s.stuck()); }},
        {"driving_force", "driving force p1-p2-Ky", "P_s A_p", D::Force, false, [](const Sample& s) { return s.drivingForce; }},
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

std::span<const SignalSpec> signalTable() { return table(); }

const SignalSpec* findSignal(std::string_view key)
{
    for (const auto& s : table())
        if (s.key == key)
            return &s;
    return nullptr;
}

} // namespace hs
