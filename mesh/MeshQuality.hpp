#pragma once
// Mesh quality measures as OpenFOAM's checkMesh defines them (non-orthogonality, skewness, aspect ratio),
// per face or cell for output and as statistics for the log.
#include <vector>

#include "mesh/Mesh.hpp"

namespace cgdem::mesh {

struct MeshQuality {
    std::vector<double> faceNonOrthogonality;  // [deg] angle between the owner->neighbour vector and S_f
    std::vector<double> faceSkewness;          // |x_f - x_intersect| / |d|, 0 for an ideal face
    std::vector<double> cellAspectRatio;       // (1/6) sum|S_f| / V^(2/3), 1 for a cube
    std::vector<double> cellNonOrthogonality;  // worst face angle of each cell [deg]
    double maxNonOrthogonality = 0.0, meanNonOrthogonality = 0.0;
    double maxSkewness = 0.0, maxAspectRatio = 0.0;
    double minVolume = 0.0, maxVolume = 0.0;
};

MeshQuality computeQuality(const Mesh& mesh);

} // namespace cgdem::mesh
