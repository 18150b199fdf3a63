// A run compared with a record at the record's own times (issue 24, item 1). The simulator takes
// its output samples at the record's times from its dense output (SimulatorOptions::sampleTimes),
// so the comparison has no interpolation error between output samples: a perfect model scores
// R^2 = 1 up to the integrator's tolerance, whatever the scenario's output step. A record that
// does not overlap the run is refused, naming both time ranges; rows outside it are counted.
#pragma once

#include "measurement.hpp"
#include "run.hpp"
#include "scenario.hpp"

#include <cstddef>
#include <memory>
#include <string>
#include <vector>

namespace hs {

// How a record's times lie against a run over [0, runEnd].
struct RecordSpan {
    std::size_t inside = 0; // rows with 0 <= t <= runEnd
    std::size_t before = 0; // rows with t < 0
    std::size_t after = 0;  // rows with t > runEnd
    std::string error;      // no row inside: both ranges named (nondimensional and in s)
    std::string notice;     // some rows outside: how many, and both ranges
};
RecordSpan recordSpan(const Measurement& m, double runEnd, const Scales& scales);

// The record's times inside (0, runEnd], for SimulatorOptions::sampleTimes (t = 0 is always a sample).
std::shared_ptr<const std::vector<double>> recordSampleTimes(const Measurement& m, double runEnd);

// The scenario run up to its effective duration with its samples at the record's times inside it
// (options.sampleTimes is set here; with input = measured, options.command is the record's command
// unless given), then compared with the record.
struct RecordRun {
    RunOutcome outcome;
    MeasurementComparison comparison;
};
RecordRun runAtRecordTimes(const Scenario& scenario, const Measurement& m, RunOptions options = {});

} // namespace hs
