#include "engine/coupling/ClusterSmoothing.hpp"

namespace cgdem::coupling {

void smoothOverClusters(const mesh::CellClusters& clusters, const std::vector<double>& cellVolumes,
                        std::vector<double>& solids) {
    for (mesh::Index k = 0; k < clusters.clusterCount; ++k) {
        double sum = 0.0;
        for (mesh::Index m = clusters.memberOffsets[k]; m < clusters.memberOffsets[k + 1]; ++m) sum += solids[clusters.members[m]];
        const double fraction = sum / clusters.clusterVolumes[k];
        for (mesh::Index m = clusters.memberOffsets[k]; m < clusters.memberOffsets[k + 1]; ++m) {
            const mesh::Index c = clusters.members[m];
            solids[c] = fraction * cellVolumes[c];
        }
    }
}

} // namespace cgdem::coupling
