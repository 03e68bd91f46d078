#include "engine/gas/FaceDeltas.hpp"

#include "engine/gas/DeterministicSum.hpp"

namespace cgdem::gas {

FaceDeltas FaceDeltas::fromMesh(const mesh::Mesh& mesh) {
    FaceDeltas deltas;
    const mesh::Index nFaces = mesh.nFaces();
    deltas.delta.resize(nFaces);
    deltas.orthogonal.resize(nFaces);
    deltas.correction.resize(nFaces);
    parallelFor(nFaces, [&](std::int64_t f) {
        const Vec3 d = mesh.isInternal(static_cast<mesh::Index>(f))
                           ? Vec3(mesh.cellCentres[mesh.neighbour[f]] - mesh.cellCentres[mesh.owner[f]])
                           : Vec3(mesh.faceCentres[f] - mesh.cellCentres[mesh.owner[f]]);
        const Vec3& area = mesh.faceAreas[f];
        // d . S > 0 on any valid mesh (checked by the mesh quality report); the floor keeps a degenerate
        // face from dividing by zero.
        const double dDotS = std::max(d.dot(area), 1e-12 * d.norm() * area.norm());
        deltas.delta[f] = d;
        deltas.orthogonal[f] = area.squaredNorm() / dDotS;
        deltas.correction[f] = area - deltas.orthogonal[f] * d;
    });
    // A skewness below 1e-6 of the centre distance is round-off of an unskewed face.
    std::vector<Vec3> skew(static_cast<std::size_t>(mesh.nInternalFaces));
    parallelFor(mesh.nInternalFaces, [&](std::int64_t f) {
        const double w = mesh.faceWeights[f];
        skew[f] = mesh.faceCentres[f] - (w * mesh.cellCentres[mesh.owner[f]] + (1.0 - w) * mesh.cellCentres[mesh.neighbour[f]]);
    });
    for (std::size_t f = 0; f < skew.size(); ++f)
        if (skew[f].norm() > 1e-6 * deltas.delta[f].norm()) {
            deltas.skew = std::move(skew);
            break;
        }
    return deltas;
}

std::size_t FaceDeltas::memoryBytes() const {
    return (delta.size() + correction.size() + skew.size()) * sizeof(Vec3) + orthogonal.size() * sizeof(double);
}

} // namespace cgdem::gas
