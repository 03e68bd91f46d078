// Speed and memory of the DEM on the reference bed (issue 3, "Speed and memory"): a box of walls
// from a box mesh, monodisperse glass, Hertz–Mindlin + CDT rolling resistance, settled, then timed steps
// at 1 and 2 threads with the share of each phase. Small defaults; the reference figures need
//   bench_dem_bed --parcels 100000 --height 0.30 --settle 0.5 --steps 2000
// Options: --parcels N --width W --height H --settle SECONDS --steps N --dt SECONDS --threads-max N
//          --fill random|lattice [--solids PHI]: random sequential addition over the whole box (default), or a
//          jittered fcc lattice of solids fraction PHI (default 0.4) from the floor up, which starts closer to
//          the settled bed (the reference bed settles in about 0.25 s from a lattice instead of 0.5 s).
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include <tbb/global_control.h>

#include "engine/dem/DemSystem.hpp"
#include "engine/dem/Filling.hpp"
#include "engine/dem/WallContacts.hpp"
#include "mesh/BoxMesh.hpp"
#include "mesh/MeshBuilder.hpp"
#include "mesh/WallSurface.hpp"

using namespace cgdem;
using namespace cgdem::dem;
using Clock = std::chrono::steady_clock;

int main(int argc, char** argv) {
    std::size_t parcels = 5000, steps = 200;
    double width = 0.05, height = 0.05, settle = 0.1, dt = 1e-5;
    int threadsMax = 2;
    std::string fill = "random";
    double solids = 0.4;
    for (int a = 1; a + 1 < argc; a += 2) {
        const std::string key = argv[a];
        const char* value = argv[a + 1];
        if (key == "--parcels") parcels = std::strtoull(value, nullptr, 10);
        else if (key == "--steps") steps = std::strtoull(value, nullptr, 10);
        else if (key == "--width") width = std::atof(value);
        else if (key == "--height") height = std::atof(value);
        else if (key == "--settle") settle = std::atof(value);
        else if (key == "--dt") dt = std::atof(value);
        else if (key == "--threads-max") threadsMax = std::atoi(value);
        else if (key == "--fill") fill = value;
        else if (key == "--solids") solids = std::atof(value);
        else { std::fprintf(stderr, "unknown option %s\n", key.c_str()); return 1; }
    }
    mesh::BoxSpec spec;
    spec.lower = Vec3::Zero();
    spec.upper = Vec3(width, width, height);
    spec.cells = {4, 4, std::max(4, static_cast<int>(height / width * 4))};
    const mesh::Mesh box = mesh::buildMesh(mesh::makeBoxMesh(spec));
    auto surface = std::make_shared<const mesh::WallSurface>(
        box, std::vector<std::string>{"xmin", "xmax", "ymin", "ymax", "zmin", "zmax"});

    DemSettings s;
    s.density = 2523;
    s.youngsModulus = 1e7;
    s.poissonRatio = 0.3;
    s.coarseGraining.restitution = 0.97;
    s.friction = 0.15;
    s.rollingFriction = 0.001;
    s.rollingModel = "cdt";
    DemSystem dem(s);
    WallContacts walls(dem, surface);
    const double d = 1.52e-3;
    if (fill == "lattice") fillLattice(dem, {Vec3::Zero(), Vec3(width, width, height)}, parcels, d, solids, 1);
    else if (fill == "random") fillBox(dem, {Vec3::Zero(), Vec3(width, width, height)}, parcels, d, 1);
    else { std::fprintf(stderr, "--fill %s: expected random or lattice\n", fill.c_str()); return 1; }
    std::printf("filled %zu parcels (%s); settling %.3g s at dt %.3g s\n", dem.parcels.size(), fill.c_str(), settle, dt);
    for (long k = 0; k * dt < settle; ++k) dem.step(dt, k);
    const double contacts = [&] {
        std::size_t n = 0;
        for (std::size_t p = 0; p < dem.neighbours.pairCount(); ++p) n += dem.pairs.force[p] != Vec3::Zero();
        for (std::size_t i = 0; i < dem.parcels.size(); ++i) n += walls.contactsOf(i);
        return 2.0 * static_cast<double>(n) / static_cast<double>(dem.parcels.size());
    }();
    std::printf("settled: KE %.3g J, %.2f contacts per parcel, %zu Verlet pairs, %zu bytes per parcel\n",
                dem.kineticEnergy(), contacts, dem.neighbours.pairCount(),
                (dem.memoryBytes() + walls.memoryBytes()) / dem.parcels.size());
    for (int threads = 1; threads <= threadsMax; ++threads) {
        tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);
        double phase[6] = {0, 0, 0, 0, 0, 0};
        const long rebuilds0 = dem.neighbours.builds;
        const auto start = Clock::now();
        for (std::size_t k = 0; k < steps; ++k) {
            auto t0 = Clock::now();
            dem.drift(dt);
            auto t1 = Clock::now();
            dem.updateNeighbours();
            auto t2 = Clock::now();
            dem.computePairContacts(dt);
            auto t3 = Clock::now();
            walls.compute(dt);
            auto t4 = Clock::now();
            dem.computeRolling(dt);
            auto t5 = Clock::now();
            dem.gather();
            dem.finish(dt, static_cast<long>(k));
            auto t6 = Clock::now();
            const std::chrono::duration<double> a = t1 - t0, b = t2 - t1, c = t3 - t2, e = t4 - t3, f = t5 - t4, g = t6 - t5;
            phase[0] += a.count() + g.count();
            phase[1] += b.count();
            phase[2] += c.count();
            phase[3] += e.count();
            phase[4] += f.count();
        }
        const double total = std::chrono::duration<double>(Clock::now() - start).count();
        std::printf("%d thread(s): %.3g parcel-steps/s; integration+gather %.0f%%, neighbours %.0f%% (%ld rebuilds), "
                    "pairs %.0f%%, walls %.0f%%, rolling %.0f%%\n",
                    threads, static_cast<double>(steps * dem.parcels.size()) / total, 100 * phase[0] / total,
                    100 * phase[1] / total, dem.neighbours.builds - rebuilds0, 100 * phase[2] / total,
                    100 * phase[3] / total, 100 * phase[4] / total);
    }
    return 0;
}
