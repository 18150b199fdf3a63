// A run at a record's own times (record_run.hpp).
#include "record_run.hpp"

#include "text.hpp"

#include <algorithm>

namespace hs {

namespace {

std::string rangeOf(double lo, double hi, double tc)
{
    return "t = " + formatReadable(lo) + " to " + formatReadable(hi) + " (" + formatReadable(lo * tc) + " s to " +
           formatReadable(hi * tc) + " s)";
}

} // namespace

RecordSpan recordSpan(const Measurement& m, double runEnd, const Scales& scales)
{
    RecordSpan span;
    const double slack = 1e-12 * std::max(1.0, runEnd);
    for (double t : m.t) {
        if (t < 0)
            ++span.before;
        else if (t > runEnd + slack)
            ++span.after;
        else
            ++span.inside;
    }
    if (m.t.empty())
        return span;
    const std::string record =
        "the record " + printableText(m.source) + " spans " + rangeOf(m.t.front(), m.t.back(), scales.tc);
    const std::string run = "the run spans " + rangeOf(0, runEnd, scales.tc);
    if (span.inside == 0)
        span.error = record + ", outside the run: " + run +
                     " (give a --duration that reaches the record's times, or a record whose times start at 0)";
    else if (span.before + span.after > 0)
        span.notice = std::to_string(span.before + span.after) + " of the record's " + std::to_string(m.size()) +
                      " rows lie outside the run and are not compared (" + std::to_string(span.before) +
                      " before it, " + std::to_string(span.after) + " after it): " + record + "; " + run;
    return span;
}

std::shared_ptr<const std::vector<double>> recordSampleTimes(const Measurement& m, double runEnd)
{
    auto times = std::make_shared<std::vector<double>>();
    times->reserve(m.size());
    const double slack = 1e-12 * std::max(1.0, runEnd);
    for (double t : m.t)
        if (t > 0 && t <= runEnd + slack)
            times->push_back(std::min(t, runEnd));
    return times;
}

RecordRun runAtRecordTimes(const Scenario& scenario, const Measurement& m, RunOptions options)
{
    RecordRun r;
    options.sampleTimes = recordSampleTimes(m, scenario.effectiveDuration());
    if (scenario.parameters.input == InputKind::Measured && !options.command)
        options.command = m.command;
    r.outcome = runScenario(scenario, options);
    if (r.outcome.ok())
        r.comparison = compareToMeasurement(r.outcome.samples, m);
    return r;
}

} // namespace hs
