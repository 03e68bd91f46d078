#include "io/CaseRun.hpp"

#include <chrono>
#include <cmath>
#include <iostream>

#include <unistd.h>

#include <fmt/format.h>
#include <spdlog/sinks/basic_file_sink.h>
#include <spdlog/spdlog.h>
#include <tbb/global_control.h>
#include <tbb/info.h>

#include "engine/graph/CheckpointStream.hpp"
#include "engine/graph/Simulation.hpp"
#include "io/AtomicFile.hpp"
#include "io/CaseMesh.hpp"
#include "io/Checkpoint.hpp"
#include "io/Config.hpp"
#include "io/Probes.hpp"
#include "io/ProbesCsv.hpp"
#include "io/Progress.hpp"
#include "io/PvdSeries.hpp"
#include "io/RunReport.hpp"
#include "io/RunResults.hpp"
#include "io/RunStatistics.hpp"
#include "io/StopSignal.hpp"
#include "io/SummaryJson.hpp"
#include "io/VtkWriter.hpp"
#include "mesh/InputError.hpp"

namespace cgdem::io {

std::filesystem::path outputFolder(const CaseParams& params, const RunOptions& options) {
    return options.outDir.empty() ? std::filesystem::path("out") / params.name : options.outDir;
}

namespace {

// Writes the published cell and parcel fields of the state at one output time and lists them in the pvd.
void writeSnapshot(const graph::SimulationState& state, const std::filesystem::path& outDir, int index, double time,
                   VtkEncoding encoding, PvdSeries& pvd) {
    if (!state.cellFields.empty()) {
        const std::string name = fmt::format("gas_{:06d}.vtu", index);
        writeStateCellsVtu(outDir / name, state, encoding);
        pvd.add(time, outDir / name, "gas");
    }
    if (state.parcelPositions) {
        const std::string name = fmt::format("parcels_{:06d}.vtp", index);
        writeStateParcelsVtp(outDir / name, state, encoding);
        pvd.add(time, outDir / name, "parcels");
    }
}

// True when the step from `previous` to `now` crossed a multiple of `interval` (never for interval 0).
bool crossed(double previous, double now, double interval) {
    return interval > 0.0 && std::floor(now / interval + 1e-9) > std::floor(previous / interval + 1e-9);
}

// The run log: appended to on a restart, started afresh otherwise. spdlog reports an unopenable file with
// its own exception type; it becomes the OutputError every other unwritable output gives.
std::shared_ptr<spdlog::sinks::basic_file_sink_mt> openLog(const std::filesystem::path& path, bool truncate) {
    try {
        return std::make_shared<spdlog::sinks::basic_file_sink_mt>(path.string(), truncate);
    } catch (const spdlog::spdlog_ex& error) {
        // spdlog's message ends with the operating system's reason.
        throw OutputError(fmt::format("{}: cannot open the run log ({})", path.string(), error.what()));
    }
}

// The run loop's own counters that a restart must continue with.
struct OutputCounters {
    std::int32_t nextSnapshot = 0;
};

} // namespace

RunResult runCase(const CaseParams& caseParams, const RunOptions& options) {
    startResidentBytes();   // the memory report's baseline, if main did not take it
    const auto wallStart = std::chrono::steady_clock::now();
    CaseParams params = caseParams;
    if (options.endTime) params.time.end = *options.endTime;
    const int threads = options.threads > 0 ? options.threads : tbb::info::default_concurrency();
    tbb::global_control threadLimit(tbb::global_control::max_allowed_parallelism, static_cast<std::size_t>(threads));

    RunResult result;
    result.outDir = outputFolder(params, options);
    createOutputFolder(result.outDir);
    writeFileAtomically(result.outDir / "case.resolved.toml", resolvedToml(params));

    auto logger = std::make_shared<spdlog::logger>("cgdem", openLog(result.outDir / "log.txt", options.restartFrom.empty()));
    logger->flush_on(spdlog::level::info);
    logger->info("case {} from {}, {} threads", params.name, params.configFile.string(), threads);

    const auto mesh = loadCaseMesh(params);
    logger->info("mesh {}: {} cells, {} faces, volume {:.6g} m3", mesh->source, mesh->nCells(), mesh->nFaces(), mesh->totalVolume());
    graph::Simulation simulation(params, mesh, options.registry ? *options.registry : graph::EffectRegistry::instance());
    graph::SimulationState& state = simulation.state();
    const graph::TimeStepping& stepping = simulation.stepping();
    logger->info("coupling step {:.6g} s, DEM step {:.6g} s ({} sub-steps)", stepping.couplingDt, stepping.demDt, stepping.demSubsteps);
    for (const auto* effect : simulation.scene().effects) logger->info("effect {} ({})", effect->name, graph::phaseName(effect->phase));
    for (const auto& [name, contents] : state.outputFiles) writeFileAtomically(result.outDir / name, contents());

    // Probes and statistics; their state joins the checkpoint after the subsystems' sections.
    const ProbeSampler sampler(params, state);
    std::optional<VoidageProfile> profile;
    if (const auto* voidage = findField(state.cellFields, "voidage")) {
        (void)voidage;
        profile.emplace(*mesh, params.output.profileBins);
    }
    RunStatistics statistics(sampler.columns(), params.output.statisticsFrom, profile ? profile->z().size() : 0);
    OutputCounters counters;
    // Not checkpointed: a restart writes its first checkpoint into the other file than the one it
    // restarted from, so that good file survives a crash of the continuation.
    int nextCheckpointSlot = options.restartFrom.filename() == checkpointPath({}, 0).filename() ? 1 : 0;
    namespace ck = graph::checkpoint;
    state.checkpointSections.push_back({"io.output",
        [&](std::ostream& out) { ck::write(out, counters); }, [&](std::istream& in) { counters = ck::read<OutputCounters>(in); }});
    state.checkpointSections.push_back({"io.statistics", [&](std::ostream& out) { statistics.save(out); },
                                        [&](std::istream& in) { statistics.load(in); }});
    const std::string physics = physicsFingerprint(params);

    auto sampleProbes = [&](double time) -> std::vector<double> {
        std::vector<double> values = sampler.sample();
        std::vector<double> slices;
        if (profile && statistics.inWindow(time)) slices = profile->sample(findField(state.cellFields, "voidage")->real());
        statistics.add(time, values, slices);
        return values;
    };

    std::optional<PvdSeries> pvd;
    std::optional<ProbesCsv> csv;
    const std::filesystem::path pvdPath = result.outDir / "case.pvd", csvPath = result.outDir / "probes.csv";
    if (!options.restartFrom.empty()) {
        const CheckpointInfo info = readCheckpoint(options.restartFrom, state, physics);
        result.restartStep = info.step;
        logger->info("restarted from {} at step {} (t = {:.9g} s)", options.restartFrom.string(), info.step, info.time);
        // An end before the checkpoint would run nothing and say nothing; half a step absorbs round-off.
        if (params.time.end < info.time - 0.5 * stepping.couplingDt)
            throw InputError(fmt::format("--restart {}: the checkpoint is at t = {:.9g} s, after the run's end {:.9g} s "
                                         "(--end or time.end): nothing to run; give --end after {:.9g} s",
                                         options.restartFrom.string(), info.time, params.time.end, info.time));
        if (std::filesystem::exists(pvdPath)) {
            pvd.emplace(PvdSeries::load(pvdPath));
            pvd->dropAfter(info.time);
        } else {
            pvd.emplace(pvdPath);
        }
        csv.emplace(ProbesCsv::resume(csvPath, sampler.csvColumns(), info.time));
    } else {
        pvd.emplace(pvdPath);
        writeSnapshot(state, result.outDir, counters.nextSnapshot++, 0.0, params.output.vtkEncoding, *pvd);
        csv.emplace(csvPath, sampler.csvColumns());
        csv->append(0.0, sampleProbes(0.0));
    }

    auto checkpoint = [&]() {
        const auto path = checkpointPath(result.outDir, nextCheckpointSlot++);
        writeCheckpoint(path, state, physics);
        result.lastCheckpoint = path;
        logger->info("checkpoint {} at step {} (t = {:.9g} s)", path.string(), state.step, state.time);
    };

    // What the run itself can tell before it starts; the subsystems add theirs at the end (state.warnings).
    std::vector<std::string> warnings;
    if (params.output.statisticsFrom >= params.time.end)
        warnings.push_back(fmt::format("output.statistics_from = {:.6g} s is not before the run's end {:.6g} s (--end or "
                                       "time.end): no statistics window, so no pressure statistics, bed height or "
                                       "voidage profile; run past it or set output.statistics_from earlier",
                                       params.output.statisticsFrom, params.time.end));
    for (const auto& warning : warnings) {
        logger->warn("{}", warning);
        if (!options.quiet) std::cerr << "warning: " << warning << "\n";
    }
    const StopSignal stop;
    // Redrawn on the terminal; into a file or pipe (a batch job's stdout), plain lines on stdout at the
    // interval. log.txt gets the same plain lines whatever the terminal shows.
    std::FILE* display = ::isatty(::fileno(stdout)) ? stderr : stdout;
    Progress progress(state.time, params.time.end,
                      ProgressOptions{.quiet = options.quiet, .logInterval_s = options.progressInterval_s}, display);
    Progress logged(state.time, params.time.end, options.progressInterval_s,
                    [&](const std::string& line) { logger->info("progress {}", line); });
    const long lastStep = std::llround(params.time.end / stepping.couplingDt);
    while (state.step < lastStep) {
        const double previous = state.time;
        // One coupling step per call, so the loop can stop cleanly between steps.
        simulation.run(static_cast<double>(state.step + 1) * stepping.couplingDt);
        const double now = state.time;
        const bool last = state.step == lastStep;
        if (crossed(previous, now, params.output.vtkInterval) || last) {
            progress.clear();
            writeSnapshot(state, result.outDir, counters.nextSnapshot++, now, params.output.vtkEncoding, *pvd);
        }
        if (params.output.probeInterval == 0.0 || crossed(previous, now, params.output.probeInterval) || last)
            csv->append(now, sampleProbes(now));
        result.stopSignal = stop.received();
        if (crossed(previous, now, params.output.checkpointInterval) || last || result.stopSignal != 0) {
            progress.clear();
            checkpoint();
        }
        progress.update(now, state.step, simulation.demSteps());
        logged.update(now, state.step, simulation.demSteps());
        if (result.stopSignal != 0) {
            logger->info("stopped by signal {} after step {} (t = {:.9g} s)", result.stopSignal, state.step, now);
            break;
        }
    }
    if (state.step == lastStep && result.lastCheckpoint.empty()) checkpoint();   // restart at the end: nothing stepped
    progress.finish();
    logged.finish();
    result.steps = state.step;
    result.wallSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - wallStart).count();

    const RunReport report = makeRunReport(simulation, params, threads, result.wallSeconds);
    SummaryJson summary = makeSummary(report, simulation, params);
    statistics.writeTo(summary, sampler.pressureColumns(), profile ? profile->z() : std::vector<double>{});
    if (result.restartStep >= 0) summary.set("restart.from_step", result.restartStep);
    if (result.stopSignal != 0) summary.set("interrupted.signal", result.stopSignal);
    for (const auto& warning : state.warnings)
        if (std::string sentence = warning(); !sentence.empty()) {
            logger->warn("{}", sentence);   // the run's own were logged when it started
            warnings.push_back(std::move(sentence));
        }
    const nlohmann::json results = runResults(params, *mesh, state, summary, csvPath, warnings);
    summary.set("results", results);
    summary.set("warnings", warnings);
    summary.write(result.outDir / "summary.json");
    const std::string table = formatProfileTable(report);
    logger->info("\n{}", table);
    const std::string block = formatRunResults(results);
    logger->info("\n{}", block);
    if (!options.quiet) std::cout << table << block << std::flush;
    return result;
}

} // namespace cgdem::io
