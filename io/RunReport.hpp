#pragma once
// What every run reports at its end: wall time per graph node and per phase, throughput (parcel-steps and
// cell-steps per second) and memory per subsystem — printed as a table and written into summary.json.
#include <filesystem>
#include <string>
#include <vector>

#include "engine/graph/Simulation.hpp"
#include "io/SummaryJson.hpp"

namespace cgdem::io {

struct RunReport {
    std::string caseName;
    int threads = 0;
    double wallSeconds = 0.0;
    std::vector<graph::TaskTime> tasks;
    std::vector<std::pair<std::string, double>> phaseSeconds;
    std::vector<std::pair<std::string, std::size_t>> memoryBytes;
    std::size_t peakResidentBytes = 0;
    std::size_t startResidentBytes = 0;   // the process's resident size before the case was built
    std::size_t accountedBytes = 0;       // the sum of memoryBytes: the fields and the named structures
    double parcels = 0.0;
    double parcelStepsPerSecond = 0.0;
    double cellStepsPerSecond = 0.0;
};

RunReport makeRunReport(const graph::Simulation& simulation, const CaseParams& params, int threads, double wallSeconds);
std::string formatProfileTable(const RunReport& report);
// The summary document of a run (callers add the probe statistics before writing it).
SummaryJson makeSummary(const RunReport& report, const graph::Simulation& simulation, const CaseParams& params);
void writeSummary(const RunReport& report, const graph::Simulation& simulation, const CaseParams& params,
                  const std::filesystem::path& path);
// Peak resident set size of this process (Linux getrusage), bytes.
std::size_t peakResidentBytes();
// The resident size at this function's first call (main and runCase call it before anything is built), bytes.
std::size_t startResidentBytes();

} // namespace cgdem::io
