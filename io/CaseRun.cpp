#include "io/CaseRun.hpp"

#include <chrono>
#include <cmath>
#include <iostream>

#include <fmt/format.h>
#include <spdlog/sinks/basic_file_sink.h>
#include <spdlog/spdlog.h>
#include <tbb/global_control.h>
#include <tbb/info.h>

#include "engine/graph/Simulation.hpp"
#include "io/AtomicFile.hpp"
#include "io/CaseMesh.hpp"
#include "io/Config.hpp"
#include "io/Progress.hpp"
#include "io/PvdSeries.hpp"
#include "io/RunReport.hpp"
#include "io/SummaryJson.hpp"
#include "io/VtkWriter.hpp"

namespace cgdem::io {

std::filesystem::path outputFolder(const CaseParams& params, const RunOptions& options) {
    return options.outDir.empty() ? std::filesystem::path("out") / params.name : options.outDir;
}

namespace {

// Writes the published cell and parcel fields of the state at one output time and lists them in the pvd.
void writeSnapshot(const graph::SimulationState& state, const std::filesystem::path& outDir, int index, double time,
                   PvdSeries& pvd) {
    auto views = [](const std::vector<graph::SimulationState::OutputField>& fields) {
        std::vector<FieldView> out;
        for (const auto& f : fields) {
            if (f.real) out.push_back({f.name, f.components, f.real().data()});
            else if (f.integer) out.push_back({f.name, f.components, f.integer().data()});
        }
        return out;
    };
    if (!state.cellFields.empty()) {
        const std::string name = fmt::format("gas_{:06d}.vtu", index);
        writeCellsVtu(outDir / name, *state.mesh, views(state.cellFields));
        pvd.add(time, outDir / name, "gas");
    }
    if (state.parcelPositions) {
        const auto flat = state.parcelPositions();
        std::vector<mesh::Vec3> positions(flat.size() / 3);
        for (std::size_t i = 0; i < positions.size(); ++i) positions[i] = mesh::Vec3(flat[3 * i], flat[3 * i + 1], flat[3 * i + 2]);
        const std::string name = fmt::format("parcels_{:06d}.vtp", index);
        writeParcelsVtp(outDir / name, positions, views(state.parcelFields));
        pvd.add(time, outDir / name, "parcels");
    }
}

} // namespace

RunResult runCase(const CaseParams& caseParams, const RunOptions& options) {
    const auto wallStart = std::chrono::steady_clock::now();
    CaseParams params = caseParams;
    if (options.endTime) params.time.end = *options.endTime;
    const int threads = options.threads > 0 ? options.threads : tbb::info::default_concurrency();
    tbb::global_control threadLimit(tbb::global_control::max_allowed_parallelism, static_cast<std::size_t>(threads));

    RunResult result;
    result.outDir = outputFolder(params, options);
    std::error_code ec;
    std::filesystem::create_directories(result.outDir, ec);
    if (ec) throw OutputError(fmt::format("{}: cannot create the output folder: {}", result.outDir.string(), ec.message()));
    writeFileAtomically(result.outDir / "case.resolved.toml", resolvedToml(params));

    auto logger = std::make_shared<spdlog::logger>(
        "cgdem", std::make_shared<spdlog::sinks::basic_file_sink_mt>((result.outDir / "log.txt").string(), true));
    logger->flush_on(spdlog::level::info);
    logger->info("case {} from {}, {} threads", params.name, params.configFile.string(), threads);

    const auto mesh = loadCaseMesh(params);
    logger->info("mesh {}: {} cells, {} faces, volume {:.6g} m3", mesh->source, mesh->nCells(), mesh->nFaces(), mesh->totalVolume());
    graph::Simulation simulation(params, mesh);
    const graph::TimeStepping& stepping = simulation.stepping();
    logger->info("coupling step {:.6g} s, DEM step {:.6g} s ({} sub-steps)", stepping.couplingDt, stepping.demDt, stepping.demSubsteps);
    for (const auto* effect : simulation.scene().effects) logger->info("effect {} ({})", effect->name, graph::phaseName(effect->phase));

    PvdSeries pvd(result.outDir / "case.pvd");
    int outputIndex = 0;
    writeSnapshot(simulation.state(), result.outDir, outputIndex++, 0.0, pvd);
    const double interval = params.output.vtkInterval;
    Progress progress(0.0, params.time.end, ProgressOptions{options.quiet});
    const long lastStep = std::llround(params.time.end / stepping.couplingDt);
    simulation.run(params.time.end, [&](const graph::StepContext& context) {
        const auto& state = simulation.state();
        // Output when this step crossed a multiple of the interval (or at the end when the interval is 0).
        const double previous = context.time, now = state.time;
        const bool crossed = interval > 0.0 && std::floor(now / interval + 1e-9) > std::floor(previous / interval + 1e-9);
        if (crossed || state.step == lastStep) {
            progress.clear();
            writeSnapshot(state, result.outDir, outputIndex++, now, pvd);
        }
        progress.update(now, state.step, simulation.demSteps());
    });
    progress.finish();
    result.steps = simulation.state().step;
    result.wallSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - wallStart).count();

    const RunReport report = makeRunReport(simulation, params, threads, result.wallSeconds);
    writeSummary(report, simulation, params, result.outDir / "summary.json");
    const std::string table = formatProfileTable(report);
    logger->info("\n{}", table);
    if (!options.quiet) std::cout << table << std::flush;
    return result;
}

} // namespace cgdem::io
