// Does reverse Cuthill-McKee renumbering pay? A face-loop "matrix-vector product" (the kernel of the gas
// solver's Laplacian and its linear solvers: y_c = sum_f a_f (x_c - x_other)) over a ~200k-cell tet box
// whose cells are shuffled, versus the same mesh renumbered by RCM.
#include <benchmark/benchmark.h>

#include <numeric>
#include <random>

#include "mesh/BoxMesh.hpp"
#include "mesh/MeshBuilder.hpp"
#include "mesh/Renumbering.hpp"

using namespace cgdem::mesh;

namespace {

struct Meshes {
    Mesh shuffled;
    Mesh renumbered;
};

const Meshes& meshes() {
    static const Meshes instance = [] {
        BoxSpec spec;
        spec.cells = {32, 32, 33};   // 6 tetrahedra each: 202,752 cells
        spec.type = CellType::Tetra;
        spec.jitter = 0.2;
        const RawMesh raw = makeBoxMesh(spec);
        std::vector<Index> order(raw.nCells());
        std::iota(order.begin(), order.end(), 0);
        std::mt19937 rng(1);
        std::shuffle(order.begin(), order.end(), rng);
        const RawMesh shuffledRaw = renumberCells(raw, order);
        Meshes m;
        m.shuffled = buildMesh(shuffledRaw);
        m.renumbered = buildMesh(renumberCells(shuffledRaw, reverseCuthillMcKee(m.shuffled)));
        return m;
    }();
    return instance;
}

void faceLoopProduct(benchmark::State& state, const Mesh& mesh) {
    const Index nCells = mesh.nCells();
    std::vector<double> coefficient(mesh.nInternalFaces);
    for (Index f = 0; f < mesh.nInternalFaces; ++f)
        coefficient[f] = mesh.faceAreas[f].norm() / (mesh.cellCentres[mesh.neighbour[f]] - mesh.cellCentres[mesh.owner[f]]).norm();
    std::vector<double> x(nCells), y(nCells);
    for (Index c = 0; c < nCells; ++c) x[c] = mesh.cellCentres[c].x() + 2.0 * mesh.cellCentres[c].z();
    for (auto _ : state) {
        std::fill(y.begin(), y.end(), 0.0);
        for (Index f = 0; f < mesh.nInternalFaces; ++f) {
            const Index o = mesh.owner[f], n = mesh.neighbour[f];
            const double flux = coefficient[f] * (x[n] - x[o]);
            y[o] += flux;
            y[n] -= flux;
        }
        benchmark::DoNotOptimize(y.data());
        benchmark::ClobberMemory();
    }
    state.SetItemsProcessed(state.iterations() * mesh.nInternalFaces);
    state.counters["cells"] = nCells;
    state.counters["bandwidth"] = cellBandwidth(mesh);
}

void BM_FaceLoopShuffled(benchmark::State& state) { faceLoopProduct(state, meshes().shuffled); }
void BM_FaceLoopRcm(benchmark::State& state) { faceLoopProduct(state, meshes().renumbered); }

void BM_ReverseCuthillMcKee(benchmark::State& state) {
    const Mesh& mesh = meshes().shuffled;
    for (auto _ : state) benchmark::DoNotOptimize(reverseCuthillMcKee(mesh));
    state.counters["cells"] = meshes().shuffled.nCells();
}

} // namespace

BENCHMARK(BM_FaceLoopShuffled)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_FaceLoopRcm)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ReverseCuthillMcKee)->Unit(benchmark::kMillisecond);
BENCHMARK_MAIN();
