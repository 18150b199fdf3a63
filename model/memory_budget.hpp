// The memory a run or a study will hold, estimated before it starts and refused beyond a cap
// (issue 27 item 4), for the CLI and the GUI.
//
// The estimate. What grows with a run is its output samples: sizeof(Sample) = 96 bytes each
// (kBytesPerSample), one at t = 0 and one every output step h, so a run of duration T holds
// floor(T / h) + 1 samples (runSampleCount). The samples lie on that grid only: a mode change
// adds no sample (its exact state goes to the event record, which the studies and the CLI's runs
// do not keep: RunOptions::recordEvents is off there), and everything else a run holds (its
// Simulator, the analysis, a CSV buffer) is under a megabyte. So:
//   one run held whole              samples x 96 bytes
//   a sweep holding every member    the sum over its members (each with its own duration and
//                                   step: an omega sweep in cycles changes both)
//   a sweep keeping summaries only  the largest member x the runs going at once (the workers)
//   a frequency response            per running point at most max-cycles x samples-per-cycle
//                                   samples (its vector may have doubled once past that: x 2),
//                                   the workers at once, plus the window kept of every point
// The vectors of a run are reserved to their final size, so the estimate is what is allocated;
// the GUI shows a family without copying it (the plots share the study's samples).
//
// The cap. --max-memory SIZE on the command line, else the environment variable
// HYDROSERVO_MAX_MEMORY (the CLI and the GUI), else half of the memory available when the process
// started (MemAvailable of /proc/meminfo, read once; the physical memory where that is missing,
// 4 GiB where both are): the other half is left to the rest of the machine and to what the
// estimate does not count. SIZE is a number of bytes with an optional suffix K, M, G or T
// (powers of 1024; "8G", "512M", "1.5GiB"); 0 or "none" turns the cap off.
#pragma once

#include "batch.hpp"
#include "scenario.hpp"
#include "signals.hpp"
#include "study.hpp"

#include <cstdint>
#include <span>
#include <string>
#include <string_view>

namespace hs {

inline constexpr std::uint64_t kBytesPerSample = sizeof(Sample);
inline constexpr char kMaxMemoryVariable[] = "HYDROSERVO_MAX_MEMORY";

// "8G" -> 8 GiB; an error names the text and the accepted forms.
struct ByteSize {
    std::uint64_t bytes = 0; // 0: no cap
    std::string error;
};
ByteSize parseByteSize(std::string_view text);
// "15.3 GiB", "480 MiB", "96 bytes" (3 significant digits, powers of 1024).
std::string formatBytes(double bytes);

// MemAvailable of /proc/meminfo, else the physical memory, else 0 (unknown).
std::uint64_t availableMemory();

struct MemoryCap {
    std::uint64_t bytes = 0; // 0: no cap
    std::string origin;      // "--max-memory 8G", "HYDROSERVO_MAX_MEMORY=8G", "half of the ... available at start"
    std::string error;       // a bad --max-memory or variable text (then bytes is the default's)
};
// The default: half of availableMemory() the first time it is asked for (once per process).
MemoryCap defaultMemoryCap();
// The cap in force: `optionText` (a --max-memory value; empty: none given), else the variable,
// else the default. `optionName` names the option in origin and error ("--max-memory").
MemoryCap memoryCap(std::string_view optionText = {}, std::string_view optionName = "--max-memory");

// floor(duration / outputStep) + 1, the samples of one run (0 without a duration or a step).
double runSampleCount(double duration, double outputStep);

struct MemoryEstimate {
    double bytes = 0;   // a double: an absurd request does not overflow
    std::string detail; // how it was counted: "32 runs x 4,974,184 samples x 96 bytes"
};
MemoryEstimate runMemory(const Scenario& scenario);
// The members of a sweep of `spec` over `base` (members that sweepMember refuses count nothing:
// they are refused on their own). held = 0: every member at once; else at most `held` at once,
// the largest ones (a sweep keeping summaries only, `held` = its workers).
MemoryEstimate sweepMemory(const Scenario& base, const ParamSpec& spec, std::span<const double> values,
                           std::size_t held = 0);
// What a batch (batch.hpp) will hold: with keepSamples every run's samples, else the largest run
// per worker.
MemoryEstimate batchMemory(std::span<const BatchCase> cases, bool keepSamples, unsigned workers);
MemoryEstimate frequencyResponseMemory(const FrequencyResponseOptions& fr, std::size_t workers);

// What would bring a sweep within a cap (for the message that refuses it).
struct SweepLimits {
    double outputStep = 0;      // the finest output step that fits (0: the members' steps differ)
    double duration = 0;        // the longest duration that fits (0: the members' durations differ)
    std::size_t values = 0;     // how many members fit
    MemoryEstimate summaryOnly; // the sweep keeping summaries only, `workers` runs at once
};
SweepLimits sweepLimits(const Scenario& base, const ParamSpec& spec, std::span<const double> values,
                        const MemoryCap& cap, std::size_t workers);
// x rounded to 3 significant digits, up or down (for "at least" / "at most" in a message).
double roundUp3(double x);
double roundDown3(double x);

// The workers a study runs on (StudyOptions::workers = 0: the hardware's threads).
std::size_t studyWorkers(unsigned workers = 0);

// Empty when the estimate is within the cap (or there is none); else one message:
// "<what> would hold about X in memory (detail), more than the memory cap of Y (origin); <waysOut>".
std::string checkMemory(std::string_view what, const MemoryEstimate& estimate, const MemoryCap& cap,
                        std::string_view waysOut);

// How to change the cap, for the end of a message ("--max-memory SIZE or HYDROSERVO_MAX_MEMORY=SIZE").
std::string capWaysOut(std::string_view optionName = "--max-memory");

} // namespace hs
