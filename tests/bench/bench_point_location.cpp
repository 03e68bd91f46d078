// Point location speed on a ~100k-cell jittered tet box: 10^5 random points from the grid alone, with
// hints (each point's cell before a small move, as for parcels between coupling steps), and in parallel.
#include <benchmark/benchmark.h>

#include <random>

#include "mesh/BoxMesh.hpp"
#include "mesh/MeshBuilder.hpp"
#include "mesh/PointLocator.hpp"

using namespace cgdem::mesh;

namespace {

struct Setup {
    Mesh mesh;
    std::vector<Vec3> points;     // random points in the box
    std::vector<Vec3> moved;      // the same points after a move of about a tenth of a cell
    std::vector<Index> cells;     // cells of points (hints for moved)
};

const Setup& setup() {
    static const Setup instance = [] {
        BoxSpec spec;
        spec.cells = {26, 26, 25};   // 6 tetrahedra each: 101,400 cells
        spec.type = CellType::Tetra;
        spec.jitter = 0.2;
        Setup s;
        s.mesh = buildMesh(makeBoxMesh(spec));
        std::mt19937 rng(2);
        std::uniform_real_distribution<double> unit(0.0, 1.0), step(-0.004, 0.004);
        s.points.resize(100000);
        for (Vec3& p : s.points) p = Vec3(unit(rng), unit(rng), unit(rng));
        s.moved = s.points;
        for (Vec3& p : s.moved) p = (p + Vec3(step(rng), step(rng), step(rng))).cwiseMax(Vec3::Zero()).cwiseMin(Vec3::Ones());
        const PointLocator locator(s.mesh);
        s.cells.resize(s.points.size());
        for (std::size_t i = 0; i < s.points.size(); ++i) s.cells[i] = locator.locate(s.points[i]);
        return s;
    }();
    return instance;
}

void BM_BuildLocator(benchmark::State& state) {
    const Mesh& mesh = setup().mesh;   // built outside the timed loop
    for (auto _ : state) {
        PointLocator locator(mesh);
        benchmark::DoNotOptimize(&locator);
    }
    const PointLocator locator(setup().mesh);
    state.counters["cells"] = setup().mesh.nCells();
    state.counters["candidates_per_bin"] = locator.meanCandidatesPerBin();
}

void BM_LocateWithoutHint(benchmark::State& state) {
    const PointLocator locator(setup().mesh);
    for (auto _ : state)
        for (const Vec3& p : setup().moved) benchmark::DoNotOptimize(locator.locate(p));
    state.SetItemsProcessed(state.iterations() * setup().moved.size());
}

void BM_LocateWithHint(benchmark::State& state) {
    const PointLocator locator(setup().mesh);
    for (auto _ : state)
        for (std::size_t i = 0; i < setup().moved.size(); ++i) benchmark::DoNotOptimize(locator.locate(setup().moved[i], setup().cells[i]));
    state.SetItemsProcessed(state.iterations() * setup().moved.size());
}

void BM_LocateAllParallelWithHints(benchmark::State& state) {
    const PointLocator locator(setup().mesh);
    std::vector<Index> cells;
    for (auto _ : state) {
        cells = setup().cells;
        locator.locateAll(setup().moved, cells);
        benchmark::DoNotOptimize(cells.data());
    }
    state.SetItemsProcessed(state.iterations() * setup().moved.size());
}

} // namespace

BENCHMARK(BM_BuildLocator)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_LocateWithoutHint)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_LocateWithHint)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_LocateAllParallelWithHints)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_MAIN();
