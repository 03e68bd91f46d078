#include "engine/dem/BedVoidage.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace cgdem::dem {

double meshVolumeBelow(const mesh::Mesh& mesh, double height) {
    double volume = 0.0;
    for (mesh::Index c = 0; c < mesh.nCells(); ++c) {
        double low = std::numeric_limits<double>::infinity(), high = -low;
        for (mesh::Index k = mesh.cellPointOffsets[c]; k < mesh.cellPointOffsets[c + 1]; ++k) {
            const double z = mesh.points[mesh.cellPoints[k]].z();
            low = std::min(low, z);
            high = std::max(high, z);
        }
        const double fraction = high > low ? std::clamp((height - low) / (high - low), 0.0, 1.0) : (height >= low ? 1.0 : 0.0);
        volume += fraction * mesh.cellVolumes[c];
    }
    return volume;
}

BedMeasures measureBed(const ParcelArrays& parcels, const mesh::Mesh& mesh) {
    BedMeasures bed;
    if (parcels.empty() || mesh.points.empty()) return bed;
    double bottom = std::numeric_limits<double>::infinity();
    for (const auto& p : mesh.points) bottom = std::min(bottom, p.z());
    // Serial sums in parcel order: the same value for any thread count.
    double weighted = 0.0;
    for (std::size_t i = 0; i < parcels.size(); ++i) {
        const double r = parcels.radius[i];
        const double v = (4.0 / 3.0) * std::numbers::pi * r * r * r;
        bed.solidVolume += v;
        weighted += v * (parcels.position[i].z() - bottom);
    }
    bed.meanHeight = 2.0 * weighted / bed.solidVolume;
    bed.bedVolume = meshVolumeBelow(mesh, bottom + bed.meanHeight);
    bed.voidage = bed.bedVolume > 0.0 ? 1.0 - bed.solidVolume / bed.bedVolume : 1.0;
    return bed;
}

} // namespace cgdem::dem
