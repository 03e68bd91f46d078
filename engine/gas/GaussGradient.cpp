#include "engine/gas/GaussGradient.hpp"

#include "engine/gas/DeterministicSum.hpp"

namespace cgdem::gas {

void gaussGradient(const mesh::Mesh& mesh, const FaceDeltas& deltas, const double* cellValues,
                   const double* boundaryValues, const VectorField& skewGradient, VectorField& gradient) {
    gradient.resize(mesh.nCells(), 3);
    const bool skewed = !deltas.skew.empty();
    parallelFor(mesh.nCells(), [&](std::int64_t c) {
        Vec3 sum = Vec3::Zero();
        for (mesh::Index k = mesh.cellFaceOffsets[c]; k < mesh.cellFaceOffsets[c + 1]; ++k) {
            const mesh::Index f = mesh.cellFaces[k];
            const Vec3& area = mesh.faceAreas[f];
            if (!mesh.isInternal(f)) {
                sum += boundaryValues[f - mesh.nInternalFaces] * area;
                continue;
            }
            const mesh::Index owner = mesh.owner[f], neighbour = mesh.neighbour[f];
            const double w = mesh.faceWeights[f];
            double value = w * cellValues[owner] + (1.0 - w) * cellValues[neighbour];
            if (skewed)
                value += deltas.skew[f].dot(w * skewGradient.row(owner).transpose() + (1.0 - w) * skewGradient.row(neighbour).transpose());
            sum += (owner == c ? value : -value) * area;
        }
        gradient.row(c) = (sum / mesh.cellVolumes[c]).transpose();
    });
}

} // namespace cgdem::gas
