#include "mesh/CellClusters.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <type_traits>

#include <fmt/format.h>
#include <metis.h>
#include <tbb/parallel_for.h>

#include "mesh/InputError.hpp"

namespace cgdem::mesh {
namespace {

static_assert(sizeof(idx_t) == sizeof(Index), "METIS must be built with 32-bit idx_t (IDXTYPEWIDTH 32)");

// Any fixed value: METIS is deterministic for a given seed and input graph.
constexpr idx_t kMetisSeed = 20200401;

struct CellGraph {
    std::vector<idx_t> xadj;
    std::vector<idx_t> adjncy;
};

// Cells joined through internal faces, neighbours listed in each cell's face order.
CellGraph cellGraph(const Mesh& mesh) {
    const Index nCells = mesh.nCells();
    CellGraph graph;
    graph.xadj.assign(nCells + 1, 0);
    tbb::parallel_for(Index(0), nCells, [&](Index c) {
        idx_t count = 0;
        for (Index k = mesh.cellFaceOffsets[c]; k < mesh.cellFaceOffsets[c + 1]; ++k) count += mesh.isInternal(mesh.cellFaces[k]);
        graph.xadj[c + 1] = count;
    });
    for (Index c = 0; c < nCells; ++c) graph.xadj[c + 1] += graph.xadj[c];
    graph.adjncy.resize(graph.xadj[nCells]);
    tbb::parallel_for(Index(0), nCells, [&](Index c) {
        idx_t slot = graph.xadj[c];
        for (Index k = mesh.cellFaceOffsets[c]; k < mesh.cellFaceOffsets[c + 1]; ++k) {
            const Index f = mesh.cellFaces[k];
            if (!mesh.isInternal(f)) continue;
            graph.adjncy[slot++] = mesh.owner[f] == c ? mesh.neighbour[f] : mesh.owner[f];
        }
    });
    return graph;
}

std::vector<idx_t> metisPartition(const Mesh& mesh, idx_t nParts) {
    CellGraph graph = cellGraph(mesh);
    idx_t nVertices = mesh.nCells();
    idx_t nConstraints = 1;
    idx_t options[METIS_NOPTIONS];
    METIS_SetDefaultOptions(options);
    options[METIS_OPTION_OBJTYPE] = METIS_OBJTYPE_CUT;
    options[METIS_OPTION_CONTIG] = 1;
    options[METIS_OPTION_SEED] = kMetisSeed;
    idx_t edgeCut = 0;
    std::vector<idx_t> part(nVertices, 0);
    const int status = METIS_PartGraphKway(&nVertices, &nConstraints, graph.xadj.data(), graph.adjncy.data(), nullptr,
                                           nullptr, nullptr, &nParts, nullptr, nullptr, options, &edgeCut, part.data());
    if (status != METIS_OK)
        throw std::runtime_error(fmt::format("{}: METIS_PartGraphKway failed with code {} ({} cells into {} clusters)",
                                             mesh.source, status, nVertices, nParts));
    return part;
}

} // namespace

double cellsPerCluster(const Mesh& mesh, const ClusterTarget& target) {
    const double meanVolume = mesh.totalVolume() / std::max<Index>(mesh.nCells(), 1);
    const double cells = std::visit(
        [&](const auto& t) -> double {
            using T = std::decay_t<decltype(t)>;
            if constexpr (std::is_same_v<T, ClusterEdgeLength>) {
                if (!(t.metres > 0.0) || !std::isfinite(t.metres))
                    throw InputError(fmt::format("cluster size: expected a positive edge length in metres, got {}", t.metres));
                return t.metres * t.metres * t.metres / meanVolume;
            } else {
                if (!(t.cells > 0.0) || !std::isfinite(t.cells))
                    throw InputError(fmt::format("cluster cells: expected a positive cell count per cluster, got {}", t.cells));
                return t.cells;
            }
        },
        target);
    return std::max(cells, 1.0);
}

CellClusters makeCellClusters(const Mesh& mesh, const ClusterTarget& target) {
    const Index nCells = mesh.nCells();
    const double perCluster = cellsPerCluster(mesh, target);
    const double wanted = std::round(static_cast<double>(nCells) / perCluster);
    const Index nParts = static_cast<Index>(std::clamp(wanted, 1.0, static_cast<double>(std::max<Index>(nCells, 1))));

    // METIS needs at least two parts; one part, or one cell per part, needs no partitioner.
    std::vector<idx_t> part;
    if (nParts == 1) part.assign(nCells, 0);
    else if (nParts == nCells) { part.resize(nCells); for (Index c = 0; c < nCells; ++c) part[c] = c; }
    else part = metisPartition(mesh, nParts);

    // Connected components of each part (a breadth-first search that only crosses faces between cells of
    // the same part) become the clusters; seeding in ascending cell order numbers them by their lowest
    // cell, which splits disconnected parts, drops empty ones and makes ids independent of METIS's labels.
    CellClusters clusters;
    clusters.clusterOfCell.assign(nCells, -1);
    std::vector<Index> queue;
    queue.reserve(static_cast<std::size_t>(perCluster) * 4 + 16);
    for (Index seed = 0; seed < nCells; ++seed) {
        if (clusters.clusterOfCell[seed] >= 0) continue;
        const Index id = clusters.clusterCount++;
        clusters.clusterOfCell[seed] = id;
        queue.assign(1, seed);
        for (std::size_t head = 0; head < queue.size(); ++head) {
            const Index c = queue[head];
            for (Index k = mesh.cellFaceOffsets[c]; k < mesh.cellFaceOffsets[c + 1]; ++k) {
                const Index f = mesh.cellFaces[k];
                if (!mesh.isInternal(f)) continue;
                const Index other = mesh.owner[f] == c ? mesh.neighbour[f] : mesh.owner[f];
                if (part[other] == part[c] && clusters.clusterOfCell[other] < 0) {
                    clusters.clusterOfCell[other] = id;
                    queue.push_back(other);
                }
            }
        }
    }

    // Members as CSR (cells ascending by construction of the counting sort) and volumes summed in that
    // fixed order.
    const Index nClusters = clusters.clusterCount;
    clusters.memberOffsets.assign(nClusters + 1, 0);
    for (Index c = 0; c < nCells; ++c) ++clusters.memberOffsets[clusters.clusterOfCell[c] + 1];
    for (Index k = 0; k < nClusters; ++k) clusters.memberOffsets[k + 1] += clusters.memberOffsets[k];
    clusters.members.resize(nCells);
    std::vector<Index> fill(clusters.memberOffsets.begin(), clusters.memberOffsets.end() - 1);
    for (Index c = 0; c < nCells; ++c) clusters.members[fill[clusters.clusterOfCell[c]]++] = c;
    clusters.clusterVolumes.assign(nClusters, 0.0);
    tbb::parallel_for(Index(0), nClusters, [&](Index k) {
        double volume = 0.0;
        for (Index m = clusters.memberOffsets[k]; m < clusters.memberOffsets[k + 1]; ++m) volume += mesh.cellVolumes[clusters.members[m]];
        clusters.clusterVolumes[k] = volume;
    });
    return clusters;
}

} // namespace cgdem::mesh
