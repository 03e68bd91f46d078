// Speed of a coupled bed (issue 5, "Speed"): a square column of hexahedra (built in memory) with a
// velocity inlet, a pressure outlet and walls, glass parcels (1.52 mm, 2523 kg/m³, Jurtz Fig. 2) poured
// into its lower part and fluidized at 1.2 m/s (about 1.4 U_mf). After an untimed start the same
// simulation is timed for blocks of gas steps, alternately with the DEM and gas branches running
// concurrently (the flow graph) and one after the other (StepGraph::setSequential, a bench-only flag),
// at 1 .. --threads-max threads; each block prints ms per gas step, seconds per simulated second and the
// time of every graph node. Then a scene of the size of OpenFOAM's DPMFoam Goldschmidt tutorial (≈ 5 400
// cells, ≈ 25 000 parcels, 3 DEM sub-steps per gas step; DPMFoam: 0.42 s per gas step on this machine)
// at --threads-max threads. Speed is printed, never asserted.
//   bench_coupled_bed [--parcels N] [--cells-per-side N] [--substeps N] [--steps N] [--settle N]
//                     [--threads-max N] [--scene column|goldschmidt|both] [--gas key=value]...
// The column is n x n x 4n cells of 2.5 parcel diameters (default n = 14: 10 976 cells, 20 000 parcels);
// the reference size is --parcels 100000 --cells-per-side 23 (48 668 cells).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>
#include <vector>

#include <tbb/global_control.h>

#include "engine/graph/Simulation.hpp"
#include "io/Config.hpp"
#include "mesh/BoxMesh.hpp"
#include "mesh/MeshBuilder.hpp"

using namespace cgdem;
using Clock = std::chrono::steady_clock;

namespace {

struct SceneSpec {
    std::string name;
    long parcels = 20000;
    int cellsAcross = 14;
    int substeps = 5;      // DEM sub-steps per gas step
    std::string gasKeys;   // extra [gas] lines, from --gas key=value
};

constexpr double kDiameter = 1.52e-3, kDensity = 2523.0, kYoungs = 1e6, kPoisson = 0.3;

// Hertz Rayleigh time of the parcel, pi R sqrt(rho / G) / (0.1631 nu + 0.8766) (Thornton 2015); the DEM
// step is 0.2 of it (the "auto" choice), the gas step `substeps` DEM steps.
double demStep() {
    const double shear = kYoungs / (2.0 * (1.0 + kPoisson));
    return 0.2 * M_PI * 0.5 * kDiameter * std::sqrt(kDensity / shear) / (0.1631 * kPoisson + 0.8766);
}

std::unique_ptr<graph::Simulation> makeScene(const SceneSpec& spec, CaseParams& params) {
    const double cell = 2.5 * kDiameter, width = spec.cellsAcross * cell, height = 4 * width;
    // Poured at 30 % solids into the lower part of the column.
    const double fillHeight = std::min(0.9 * height, spec.parcels * M_PI * std::pow(kDiameter, 3) / 6.0 / (0.3 * width * width));
    const double demDt = demStep(), gasDt = spec.substeps * demDt;
    const auto folder = std::filesystem::temp_directory_path() / ("bench_coupled_bed_" + spec.name);
    std::filesystem::create_directories(folder);
    std::ofstream(folder / "case.toml")
        << "[mesh]\nfile = \"" << CGDEM_SOURCE_DIR << "/cases/demo/demo.geo\"\n"   // (the column is built in memory)
        << "[boundary.inlet]\ntype = \"velocity_inlet\"\nnormal_velocity = 1.2\n"
        << "[boundary.outlet]\ntype = \"pressure_outlet\"\n[boundary.walls]\ntype = \"wall\"\n"
        << "[gas]\ndensity = 1.2\nviscosity = 1.8e-5\ndt = " << gasDt << "\n" << spec.gasKeys
        << "[particles]\ndensity = " << kDensity << "\ndiameter = " << kDiameter << "\ncount = " << spec.parcels
        << "\ncount_of = \"parcels\"\nfill = \"box [0.0001,0.0001,0.0001] [" << width - 1e-4 << "," << width - 1e-4 << ","
        << fillHeight << "]\"\nyoungs_modulus = " << kYoungs << "\npoisson_ratio = " << kPoisson
        << "\nrestitution = 0.9\nfriction = 0.3\n"
        << "[coupling]\ndrag = \"gidaspow\"\n[time]\nend = 100\ndem_dt = " << demDt << "\n[output]\nvtk_interval = 0\n";
    params = io::loadConfig(folder / "case.toml");
    mesh::BoxSpec box;
    box.upper = mesh::Vec3(width, width, height);
    box.cells = {spec.cellsAcross, spec.cellsAcross, 4 * spec.cellsAcross};
    box.sideNames = {"walls", "walls", "walls", "walls", "inlet", "outlet"};
    return std::make_unique<graph::Simulation>(params, std::make_shared<const mesh::Mesh>(mesh::buildMesh(mesh::makeBoxMesh(box))));
}

struct Block {
    double seconds = 0.0;
    double cpuSeconds = 0.0;   // process CPU time (all threads): with the machine shared, cpu/wall shows the cores we got
    long steps = 0;
    std::map<std::string, double> nodes;   // node -> seconds
};

// Runs `steps` gas steps and adds their wall time and per-node times to `block`.
void timeSteps(graph::Simulation& sim, long steps, Block& block) {
    const auto before = sim.graph().profile();
    const auto start = Clock::now();
    const std::clock_t cpuStart = std::clock();
    sim.run((sim.state().step + steps) * sim.stepping().couplingDt);
    block.seconds += std::chrono::duration<double>(Clock::now() - start).count();
    block.cpuSeconds += static_cast<double>(std::clock() - cpuStart) / CLOCKS_PER_SEC;
    block.steps += steps;
    const auto after = sim.graph().profile();
    for (std::size_t k = 0; k < after.size(); ++k) block.nodes[after[k].name] += after[k].seconds - before[k].seconds;
}

void print(const char* label, const Block& b, double gasDt, const graph::StepGraph& graph) {
    const double perStep = b.seconds / b.steps;
    std::printf("  %-11s %8.2f ms per gas step, %8.1f s per simulated second (cpu/wall %.2f)\n", label, 1e3 * perStep,
                perStep / gasDt, b.cpuSeconds / b.seconds);
    auto line = [&](const graph::Task& task, const char* indent) {
        const double s = b.nodes.at(task.name) / b.steps;
        std::printf("      %s%-30s %8.3f ms  %5.1f %%\n", indent, task.name.c_str(), 1e3 * s, 100 * s / perStep);
    };
    for (const int t : graph.outer().order()) line(graph.outer().tasks()[t], "");
    if (graph.dem()) {
        std::printf("      inside dem.substeps (%d per gas step):\n", graph.demSubsteps());
        for (const int t : graph.dem()->order()) line(graph.dem()->tasks()[t], "  ");
    }
}

void runScene(const SceneSpec& spec, long settle, long steps, int threadsMin, int threadsMax) {
    CaseParams params;
    const auto built = Clock::now();
    auto sim = makeScene(spec, params);
    const auto& stepping = sim->stepping();
    std::printf("\n%s: %ld cells, %zu parcels, gas step %.3g s, %d DEM sub-steps of %.3g s (built in %.1f s)\n", spec.name.c_str(),
                static_cast<long>(sim->state().mesh->nCells()), static_cast<std::size_t>(spec.parcels), stepping.couplingDt,
                stepping.demSubsteps, stepping.demDt, std::chrono::duration<double>(Clock::now() - built).count());
    {
        tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threadsMax);
        const auto start = Clock::now();
        sim->run(settle * stepping.couplingDt);
        std::printf("start-up: %ld gas steps untimed (%.1f s wall)\n", settle, std::chrono::duration<double>(Clock::now() - start).count());
    }
    for (int threads = threadsMin; threads <= threadsMax; ++threads) {
        tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);
        // Alternating halves, so both modes see the same stretch of the bed's evolution.
        Block concurrent, sequential;
        const long half = std::max(1L, steps / 2);
        for (int round = 0; round < 2; ++round) {
            sim->graph().setSequential(false);
            timeSteps(*sim, half, concurrent);
            sim->graph().setSequential(true);
            timeSteps(*sim, half, sequential);
        }
        sim->graph().setSequential(false);
        std::printf("%d thread(s), %ld gas steps per mode:\n", threads, concurrent.steps);
        print("concurrent", concurrent, stepping.couplingDt, sim->graph());
        print("sequential", sequential, stepping.couplingDt, sim->graph());
        std::printf("  concurrent DEM/gas branches save %.1f %% of the sequential step time\n",
                    100 * (1.0 - concurrent.seconds / concurrent.steps / (sequential.seconds / sequential.steps)));
    }
    // Since the start of the run: what the pressure solve costs in iterations (the gas step's main work).
    const auto& values = sim->state().summaryValues;
    if (const auto found = values.find("gas.pressure_iterations_per_step"); found != values.end())
        std::printf("pressure CG iterations per gas step (all correctors): %.1f\n", found->second());
}

} // namespace

int main(int argc, char** argv) {
    SceneSpec column{"column", 20000, 14, 5, ""};
    long steps = 20, settle = 20;
    int threadsMax = 2;
    std::string scene = "both";
    std::string gasKeys;   // --gas key=value, for both scenes
    for (int a = 1; a + 1 < argc; a += 2) {
        const std::string key = argv[a];
        const char* value = argv[a + 1];
        if (key == "--parcels") column.parcels = std::atol(value);
        else if (key == "--cells-per-side") column.cellsAcross = std::atoi(value);
        else if (key == "--substeps") column.substeps = std::atoi(value);
        else if (key == "--steps") steps = std::atol(value);
        else if (key == "--settle") settle = std::atol(value);
        else if (key == "--threads-max") threadsMax = std::atoi(value);
        else if (key == "--scene") scene = value;
        else if (key == "--gas") gasKeys += std::string(value) + "\n";   // e.g. pressure_reduction=0
        else { std::fprintf(stderr, "unknown option %s\n", key.c_str()); return 1; }
    }
    if (argc % 2 == 0) { std::fprintf(stderr, "option %s needs a value\n", argv[argc - 1]); return 1; }
    // The machine may be shared: the load average says how many cores this run can hope for.
    if (std::ifstream load("/proc/loadavg"); load) {
        std::string one;
        load >> one;
        std::printf("load average (1 min) at start: %s\n", one.c_str());
    }
    column.gasKeys = gasKeys;
    try {
        if (scene == "column" || scene == "both") runScene(column, settle, steps, 1, threadsMax);
        if (scene == "goldschmidt" || scene == "both") {
            // 11 x 11 x 44 = 5 324 cells, 25 000 parcels, 3 sub-steps: the DPMFoam tutorial's size.
            const SceneSpec goldschmidt{"goldschmidt", 25000, 11, 3, gasKeys};
            runScene(goldschmidt, settle, steps, threadsMax, threadsMax);
            std::printf("(target: under 20 ms per gas step at %d threads; DPMFoam 420 ms)\n", threadsMax);
        }
    } catch (const std::exception& error) {   // a bad --gas value names the key in the scene's config
        std::fprintf(stderr, "bench_coupled_bed: %s\n", error.what());
        return 1;
    }
    return 0;
}
