// Timed run: seconds per gas time step (PISO, 2 correctors, 1 non-orthogonal corrector) and pressure
// iterations per step on the rect_bed column (150 x 150 x 700 mm) as in-memory hexahedra at 12 and 6 mm
// (3 mm ≈ 583 k cells with --fine), air at 0.2 m/s through the bottom, pressure outlet on top, at the
// thread count given. Run once per thread count:
//   build/bench/bench_gas_step --threads 1   and   --threads 2   [--fine] [--steps N] [--preconditioner auto|jacobi|dic|two_level]
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>

#include <tbb/global_control.h>

#include "engine/gas/GasSolver.hpp"
#include "mesh/BoxMesh.hpp"
#include "mesh/MeshBuilder.hpp"

using namespace cgdem;

int main(int argc, char** argv) {
    int threads = 2, steps = 10;
    bool fine = false;
    gas::PressurePreconditioner preconditioner = gas::PressurePreconditioner::Auto;
    for (int i = 1; i < argc; ++i) {
        const std::string key = argv[i];
        if (key == "--threads" && i + 1 < argc) threads = std::atoi(argv[++i]);
        else if (key == "--steps" && i + 1 < argc) steps = std::atoi(argv[++i]);
        else if (key == "--fine") fine = true;
        else if (key == "--preconditioner" && i + 1 < argc) {
            const std::string name = argv[++i];
            if (name == "auto") preconditioner = gas::PressurePreconditioner::Auto;
            else if (name == "jacobi") preconditioner = gas::PressurePreconditioner::Jacobi;
            else if (name == "dic") preconditioner = gas::PressurePreconditioner::BlockIncompleteCholesky;
            else if (name == "two_level") preconditioner = gas::PressurePreconditioner::TwoLevelAggregation;
            else { std::fprintf(stderr, "--preconditioner %s: unknown; valid: auto, jacobi, dic, two_level\n", name.c_str()); return 1; }
        }
        else { std::fprintf(stderr, "unknown option %s\n", key.c_str()); return 1; }
    }
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);
    std::vector<double> sizes{0.012, 0.006};
    if (fine) sizes.push_back(0.003);
    std::printf("%8s %9s %8s %12s %12s %12s\n", "size_mm", "cells", "threads", "s_per_step", "p_iter/step", "bytes/cell");
    for (double size : sizes) {
        mesh::BoxSpec spec;
        spec.upper = mesh::Vec3(0.15, 0.15, 0.7);
        spec.cells = {static_cast<int>(std::lround(0.15 / size)), static_cast<int>(std::lround(0.15 / size)),
                      static_cast<int>(std::lround(0.7 / size))};
        spec.sideNames = {"walls", "walls", "walls", "walls", "inlet", "outlet"};
        auto mesh = std::make_shared<const mesh::Mesh>(mesh::buildMesh(mesh::makeBoxMesh(spec)));
        gas::GasSettings settings;
        settings.pressureSolver.tolerance = 1e-8;
        settings.pressurePreconditioner = preconditioner;
        BoundaryParams inlet, outlet, walls;
        inlet.name = "inlet"; inlet.type = BoundaryType::VelocityInlet; inlet.normalVelocity = 0.2;
        outlet.name = "outlet"; outlet.type = BoundaryType::PressureOutlet;
        walls.name = "walls"; walls.type = BoundaryType::Wall;
        gas::GasSolver solver(mesh, settings, gas::GasBoundary::fromParams(*mesh, {inlet, outlet, walls}, settings.density, "bench"));
        solver.advance(1e-3);   // warm-up: first step from rest
        long iterations = 0;
        const auto start = std::chrono::steady_clock::now();
        for (int s = 0; s < steps; ++s) iterations += solver.advance(1e-3).pressureIterations;
        const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        std::printf("%8.0f %9d %8d %12.4f %12.1f %12.0f\n", size * 1e3, mesh->nCells(), threads, seconds / steps,
                    static_cast<double>(iterations) / steps, static_cast<double>(solver.memoryBytes()) / mesh->nCells());
    }
    return 0;
}
