#pragma once
// Cell-cluster voidage smoothing (Jurtz et al. 2020, Sec. 2.3): cells are aggregated into
// face-connected METIS clusters (mesh/CellClusters.hpp) of a target edge length or cell count; the
// solids of a cluster are the sum over its cells (the parcels in it), its voidage 1 − S_c / V_c is mapped
// back to every member cell. The drag then uses this cluster voidage with each cell's own slip velocity.
// Σ_k (1 − ε_k) V_k = Σ_c S_c / V_c · V_c = Σ_c S_c: volume is conserved by construction.
#include <vector>

#include "mesh/CellClusters.hpp"

namespace cgdem::coupling {

// Solids per cell replaced by the cluster-averaged solids S_c V_k / V_c.
void smoothOverClusters(const mesh::CellClusters& clusters, const std::vector<double>& cellVolumes,
                        std::vector<double>& solids);

} // namespace cgdem::coupling
