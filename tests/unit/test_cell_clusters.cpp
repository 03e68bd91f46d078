// METIS cell clusters for voidage smoothing: a partition of the cells into face-connected clusters of the
// requested size, identical on every rebuild.
#include <gtest/gtest.h>

#include <set>

#include "mesh/BoxMesh.hpp"
#include "mesh/CellClusters.hpp"
#include "mesh/InputError.hpp"
#include "mesh/MeshBuilder.hpp"

using namespace cgdem;
using namespace cgdem::mesh;

namespace {

Mesh boxMesh(CellType type, int n, double jitter = 0.0) {
    BoxSpec spec;
    spec.upper = Vec3(0.16, 0.16, 0.16);
    spec.cells = {n, n, n};
    spec.type = type;
    spec.jitter = jitter;
    return buildMesh(makeBoxMesh(spec));
}

// Every cell in exactly one cluster, members CSR consistent, volumes add up, every cluster connected.
void expectValidClusters(const Mesh& mesh, const CellClusters& clusters) {
    ASSERT_EQ(clusters.clusterOfCell.size(), static_cast<std::size_t>(mesh.nCells()));
    ASSERT_EQ(clusters.memberOffsets.size(), static_cast<std::size_t>(clusters.clusterCount + 1));
    ASSERT_EQ(clusters.members.size(), static_cast<std::size_t>(mesh.nCells()));
    std::vector<int> seen(mesh.nCells(), 0);
    double volumeSum = 0.0;
    for (Index k = 0; k < clusters.clusterCount; ++k) {
        const Index begin = clusters.memberOffsets[k], end = clusters.memberOffsets[k + 1];
        ASSERT_LT(begin, end) << "empty cluster " << k;
        double volume = 0.0;
        std::set<Index> memberSet;
        for (Index m = begin; m < end; ++m) {
            const Index c = clusters.members[m];
            if (m > begin) { ASSERT_LT(clusters.members[m - 1], c); }
            ASSERT_EQ(clusters.clusterOfCell[c], k);
            ++seen[c];
            volume += mesh.cellVolumes[c];
            memberSet.insert(c);
        }
        EXPECT_NEAR(clusters.clusterVolumes[k], volume, 1e-12 * volume);
        volumeSum += clusters.clusterVolumes[k];
        // Connected: a flood fill from the first member through internal faces inside the cluster reaches all.
        std::set<Index> reached{clusters.members[begin]};
        std::vector<Index> stack{clusters.members[begin]};
        while (!stack.empty()) {
            const Index c = stack.back();
            stack.pop_back();
            for (Index q = mesh.cellFaceOffsets[c]; q < mesh.cellFaceOffsets[c + 1]; ++q) {
                const Index f = mesh.cellFaces[q];
                if (!mesh.isInternal(f)) continue;
                const Index other = mesh.owner[f] == c ? mesh.neighbour[f] : mesh.owner[f];
                if (memberSet.count(other) && reached.insert(other).second) stack.push_back(other);
            }
        }
        EXPECT_EQ(reached.size(), memberSet.size()) << "cluster " << k << " is not connected";
    }
    for (Index c = 0; c < mesh.nCells(); ++c) ASSERT_EQ(seen[c], 1) << "cell " << c;
    EXPECT_NEAR(volumeSum, mesh.totalVolume(), 1e-12 * mesh.totalVolume());
}

double meanClusterCells(const Mesh& mesh, const CellClusters& clusters) {
    return static_cast<double>(mesh.nCells()) / clusters.clusterCount;
}

} // namespace

class ClustersOnBox : public ::testing::TestWithParam<CellType> {};

TEST_P(ClustersOnBox, CellCountTarget) {
    const Mesh mesh = boxMesh(GetParam(), 12, 0.2);
    const CellClusters clusters = makeCellClusters(mesh, ClusterCellCount{8});
    expectValidClusters(mesh, clusters);
    EXPECT_NEAR(meanClusterCells(mesh, clusters), 8.0, 0.8);
}

TEST_P(ClustersOnBox, EdgeLengthTarget) {
    const int n = 16;
    const Mesh mesh = boxMesh(GetParam(), n);
    const double spacing = 0.16 / n;
    // A cube of 4 x 4 x 4 box cells: 64 hexahedra or 384 Kuhn tetrahedra.
    const double expectedCells = 64.0 * static_cast<double>(mesh.nCells()) / (n * n * n);
    EXPECT_NEAR(cellsPerCluster(mesh, ClusterEdgeLength{4 * spacing}), expectedCells, 1e-9 * expectedCells);
    const CellClusters clusters = makeCellClusters(mesh, ClusterEdgeLength{4 * spacing});
    expectValidClusters(mesh, clusters);
    EXPECT_NEAR(meanClusterCells(mesh, clusters), expectedCells, 0.1 * expectedCells);
}

TEST_P(ClustersOnBox, DeterministicOnRebuild) {
    const CellClusters first = makeCellClusters(boxMesh(GetParam(), 10, 0.2), ClusterCellCount{8});
    const CellClusters second = makeCellClusters(boxMesh(GetParam(), 10, 0.2), ClusterCellCount{8});
    EXPECT_EQ(first.clusterCount, second.clusterCount);
    EXPECT_EQ(first.clusterOfCell, second.clusterOfCell);
    EXPECT_EQ(first.members, second.members);
}

INSTANTIATE_TEST_SUITE_P(Shapes, ClustersOnBox, ::testing::Values(CellType::Hexa, CellType::Tetra),
                         [](const auto& info) { return std::string(cellTypeName(info.param)); });

TEST(CellClusters, OneClusterAndOneCellPerCluster) {
    const Mesh mesh = boxMesh(CellType::Hexa, 4);
    const CellClusters whole = makeCellClusters(mesh, ClusterEdgeLength{10.0});
    EXPECT_EQ(whole.clusterCount, 1);
    expectValidClusters(mesh, whole);
    const CellClusters single = makeCellClusters(mesh, ClusterCellCount{1});
    EXPECT_EQ(single.clusterCount, mesh.nCells());
    expectValidClusters(mesh, single);
    // Smaller than a cell: still one cell per cluster.
    EXPECT_EQ(makeCellClusters(mesh, ClusterEdgeLength{1e-6}).clusterCount, mesh.nCells());
}

TEST(CellClusters, RefusesNonPositiveTargets) {
    const Mesh mesh = boxMesh(CellType::Hexa, 2);
    EXPECT_THROW(makeCellClusters(mesh, ClusterEdgeLength{0.0}), InputError);
    EXPECT_THROW(makeCellClusters(mesh, ClusterCellCount{-3}), InputError);
}
