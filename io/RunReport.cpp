#include "io/RunReport.hpp"

#include <sys/resource.h>
#include <unistd.h>

#include <cstdio>

#include <algorithm>
#include <map>

#include <fmt/format.h>

#include "io/SummaryJson.hpp"

namespace cgdem::io {

std::size_t peakResidentBytes() {
    rusage usage{};
    getrusage(RUSAGE_SELF, &usage);
    return static_cast<std::size_t>(usage.ru_maxrss) * 1024;   // Linux reports kilobytes
}

std::size_t startResidentBytes() {
    static const std::size_t start = [] {
        long pages = 0, resident = 0;
        if (std::FILE* statm = std::fopen("/proc/self/statm", "r")) {
            if (std::fscanf(statm, "%ld %ld", &pages, &resident) != 2) resident = 0;
            std::fclose(statm);
        }
        return static_cast<std::size_t>(resident) * static_cast<std::size_t>(sysconf(_SC_PAGESIZE));
    }();
    return start;
}

RunReport makeRunReport(const graph::Simulation& simulation, const CaseParams& params, int threads, double wallSeconds) {
    RunReport r;
    r.caseName = params.name;
    r.threads = threads;
    r.wallSeconds = wallSeconds;
    r.tasks = simulation.graph().profile();
    // Phase totals from the outer graph's nodes only: the DEM composite node already contains its inner
    // nodes' time.
    std::map<std::string, double> phases;
    const std::size_t outerCount = simulation.graph().outer().tasks().size();
    for (std::size_t i = 0; i < outerCount && i < r.tasks.size(); ++i) phases[r.tasks[i].phase] += r.tasks[i].seconds;
    r.phaseSeconds.assign(phases.begin(), phases.end());
    const auto& state = simulation.state();
    for (const auto& m : state.memory) r.memoryBytes.emplace_back(m.name, m.bytes());
    r.peakResidentBytes = peakResidentBytes();
    r.startResidentBytes = startResidentBytes();
    for (const auto& [name, bytes] : r.memoryBytes) r.accountedBytes += bytes;
    if (auto it = state.summaryCounts.find("parcels"); it != state.summaryCounts.end()) r.parcels = static_cast<double>(it->second());
    if (wallSeconds > 0.0) {
        r.parcelStepsPerSecond = r.parcels * static_cast<double>(simulation.demSteps()) / wallSeconds;
        if (params.gas) r.cellStepsPerSecond = static_cast<double>(state.mesh->nCells()) * state.step / wallSeconds;
    }
    return r;
}

std::string formatProfileTable(const RunReport& r) {
    std::string out = fmt::format("\nwall time {:.3f} s on {} threads\n", r.wallSeconds, r.threads);
    out += fmt::format("  {:<28} {:>12} {:>10} {:>8} {:>7}\n", "node", "phase", "time [s]", "runs", "share");
    for (const auto& t : r.tasks)
        out += fmt::format("  {:<28} {:>12} {:>10.4f} {:>8} {:>6.1f}%\n", t.name, t.phase, t.seconds, t.runs,
                           r.wallSeconds > 0 ? 100.0 * t.seconds / r.wallSeconds : 0.0);
    out += "  per phase:";
    for (const auto& [phase, seconds] : r.phaseSeconds) out += fmt::format(" {} {:.4f} s;", phase, seconds);
    out += "\n";
    if (r.parcelStepsPerSecond > 0) out += fmt::format("  parcel-steps per second {:.4g}\n", r.parcelStepsPerSecond);
    if (r.cellStepsPerSecond > 0) out += fmt::format("  cell-steps per second {:.4g}\n", r.cellStepsPerSecond);
    out += "  memory:";
    for (const auto& [name, bytes] : r.memoryBytes) out += fmt::format(" {} {:.1f} MB;", name, bytes / 1e6);
    out += fmt::format(" peak resident {:.1f} MB ({:.1f} MB above the start; the fields and structures above {:.1f} MB)\n",
                       r.peakResidentBytes / 1e6, (r.peakResidentBytes - std::min(r.peakResidentBytes, r.startResidentBytes)) / 1e6,
                       r.accountedBytes / 1e6);
    return out;
}

void writeSummary(const RunReport& report, const graph::Simulation& simulation, const CaseParams& params,
                  const std::filesystem::path& path) {
    makeSummary(report, simulation, params).write(path);
}

SummaryJson makeSummary(const RunReport& r, const graph::Simulation& simulation, const CaseParams& params) {
    SummaryJson s;
    const auto& state = simulation.state();
    const auto& stepping = simulation.stepping();
    s.set("case", params.name);
    s.set("threads", r.threads);
    s.set("wall_time_s", r.wallSeconds);
    s.set("mesh.cells", state.mesh->nCells());
    s.set("mesh.faces", state.mesh->nFaces());
    s.set("mesh.volume_m3", state.mesh->totalVolume());
    s.set("time.end_s", state.time);
    s.set("time.steps_gas", params.gas ? state.step : 0L);
    s.set("time.steps_dem", simulation.demSteps());
    s.set("time.dt_gas_s", params.gas ? stepping.couplingDt : 0.0);
    s.set("time.dt_dem_s", stepping.demDt);
    s.set("task_time_s", nlohmann::json::object());
    for (const auto& t : r.tasks) s.set({"task_time_s", t.name}, t.seconds);
    for (const auto& [phase, seconds] : r.phaseSeconds) s.set({"phase_time_s", phase}, seconds);
    for (const auto& [name, bytes] : r.memoryBytes) s.set({"memory_bytes", name}, bytes);
    s.set("memory_bytes.peak_resident", r.peakResidentBytes);
    s.set("memory_bytes.start_resident", r.startResidentBytes);
    s.set("memory_bytes.accounted", r.accountedBytes);
    if (r.parcelStepsPerSecond > 0) s.set("throughput.parcel_steps_per_s", r.parcelStepsPerSecond);
    if (r.cellStepsPerSecond > 0) s.set("throughput.cell_steps_per_s", r.cellStepsPerSecond);
    s.set("effects", nlohmann::json::array());
    nlohmann::json effects = nlohmann::json::array();
    for (const auto* e : simulation.scene().effects) effects.push_back(e->name);
    s.set("effects", effects);
    for (const auto& [key, value] : state.summaryValues) s.set(key, value());
    for (const auto& [key, value] : state.summaryCounts) s.set(key, value());
    return s;
}

} // namespace cgdem::io
