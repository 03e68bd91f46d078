#pragma once
// Clusters of face-connected cells for the cell-cluster voidage smoothing of Jurtz et al. (2020,
// "Advancing the CFD-DEM approach for coarse-grained particles", Powder Technology): parcel volume is
// averaged over a cluster of cells of edge length about L, so the voidage stays meaningful when parcels
// are as large as the cells. The clusters are a METIS k-way partition of the cell graph (Karypis & Kumar
// 1998), checked for connectivity and split where METIS left a cluster in pieces.
#include <variant>
#include <vector>

#include "mesh/Mesh.hpp"

namespace cgdem::mesh {

// Cluster edge length L [m]: target cells per cluster = L^3 / mean cell volume (at least 1).
struct ClusterEdgeLength {
    double metres = 0.0;
};
// Target number of cells per cluster (at least 1).
struct ClusterCellCount {
    double cells = 0.0;
};
using ClusterTarget = std::variant<ClusterEdgeLength, ClusterCellCount>;

struct CellClusters {
    std::vector<Index> clusterOfCell;        // size nCells, ids 0..clusterCount-1
    Index clusterCount = 0;
    std::vector<double> clusterVolumes;      // [m^3], sum of member cell volumes
    std::vector<Index> memberOffsets{0};     // CSR: members of cluster k are
    std::vector<Index> members;              //   members[memberOffsets[k] .. memberOffsets[k+1]), ascending
};

// Target cells per cluster for a mesh (L^3 / mean cell volume, or the count itself), at least 1.
// A non-positive or non-finite target is an InputError naming the target.
double cellsPerCluster(const Mesh& mesh, const ClusterTarget& target);

// Partition into clusters. Deterministic: the same mesh and target give the same ids (METIS runs with a
// fixed seed; ids are numbered by the lowest cell index of each cluster). Every cluster is face-connected.
// A METIS failure throws std::runtime_error with the METIS return code.
CellClusters makeCellClusters(const Mesh& mesh, const ClusterTarget& target);

} // namespace cgdem::mesh
