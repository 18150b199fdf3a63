// The output signals, declared once: the CSV header, the GUI's plots and cursor read-out, and the
// analysis all loop over signalTable().
#pragma once

#include "servo_model.hpp"

#include <span>
#include <string_view>

namespace hs {

// One output sample, at a fixed output step, interpolated from the integrator's dense output.
struct Sample {
    double t = 0;
    double spool = 0; // the spool position z (the CSV's column "z"), saturated to [-1, 1]
    double y = 0, v = 0, p1 = 0, p2 = 0;
    double friction = 0;
    double drivingForce = 0;
    double qa = 0, qb = 0;
    double u = 0;
    Motion motion = Motion::Stuck;
    bool cavitating1 = false, cavitating2 = false;

    bool stuck() const { return motion == Motion::Stuck; }
    bool atStop() const { return motion == Motion::StopHigh || motion == Motion::StopLow; }
    // The state the sample shows, (p1, p2, y, v, z, x_s, w_s): the integrator's at t (its pressures
    // as shown, 0 while cavitating; v = 0 while held). LuGre's bristle z and the spool lag's x_s and
    // w_s are not held (0, exact for the hybrid laws and the ideal spool).
    StateVector state() const { return {p1, p2, y, v, 0.0, 0.0, 0.0}; }
};

// The output sample of state x in mode `mode` at time t: the equations of `model` evaluated there
// (the Simulator's samples, and the sample of a recorded event's exact state).
Sample sampleAt(const ServoModel& model, double t, const StateVector& x, const Mode& mode);

struct SignalSpec {
    std::string_view key;  // CSV column
    std::string_view name; // human name
    std::string_view unit; // nondimensional unit text
    PhysicalDim dim;       // for the physical view (Pressure, Displacement, ...)
    bool isFlag;           // 0/1 column
    double (*read)(const Sample&);
};

// Columns in CSV order: t,z,y,v,p1,p2,friction,stuck,driving_force,qa,qb,u,at_stop,cav1,cav2,mode
std::span<const SignalSpec> signalTable();
const SignalSpec* findSignal(std::string_view key);

} // namespace hs
