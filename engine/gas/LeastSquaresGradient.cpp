#include "engine/gas/LeastSquaresGradient.hpp"

#include <Eigen/Dense>

#include "engine/gas/DeterministicSum.hpp"

namespace cgdem::gas {

LeastSquaresGradient::LeastSquaresGradient(const mesh::Mesh& mesh, const FaceDeltas& deltas,
                                           const std::vector<char>& useBoundaryFace)
    : mesh_(mesh), deltas_(deltas), useBoundaryFace_(useBoundaryFace), inverse_(mesh.nCells()) {
    parallelFor(mesh.nCells(), [&](std::int64_t c) {
        Eigen::Matrix3d moments = Eigen::Matrix3d::Zero();
        for (mesh::Index k = mesh.cellFaceOffsets[c]; k < mesh.cellFaceOffsets[c + 1]; ++k) {
            const mesh::Index f = mesh.cellFaces[k];
            if (!mesh.isInternal(f) && !useBoundaryFace_[f - mesh.nInternalFaces]) continue;
            const Vec3& d = deltas.delta[f];
            moments += d * d.transpose() / d.squaredNorm();
        }
        Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eigen(moments, Eigen::EigenvaluesOnly);
        if (eigen.eigenvalues()(0) < 1e-6 * eigen.eigenvalues()(2)) {
            // Too few neighbours to fix all three components: add the zero normal gradient of the
            // left-out boundary faces as constraints.
            for (mesh::Index k = mesh.cellFaceOffsets[c]; k < mesh.cellFaceOffsets[c + 1]; ++k) {
                const mesh::Index f = mesh.cellFaces[k];
                if (mesh.isInternal(f) || useBoundaryFace_[f - mesh.nInternalFaces]) continue;
                const Vec3 n = mesh.faceAreas[f].normalized();
                moments += n * n.transpose();
            }
        }
        const Eigen::Matrix3d inverse = moments.inverse();
        for (int i = 0; i < 3; ++i)
            for (int j = 0; j < 3; ++j) inverse_[c][3 * i + j] = inverse(i, j);
    });
}

void LeastSquaresGradient::compute(const double* cellValues, const double* boundaryValues, VectorField& gradient,
                                   const double* diffusivity) const {
    const mesh::Mesh& mesh = mesh_;
    gradient.resize(mesh.nCells(), 3);
    parallelFor(mesh.nCells(), [&](std::int64_t c) {
        Vec3 sum = Vec3::Zero();
        for (mesh::Index k = mesh.cellFaceOffsets[c]; k < mesh.cellFaceOffsets[c + 1]; ++k) {
            const mesh::Index f = mesh.cellFaces[k];
            double difference;
            Vec3 d = deltas_.delta[f];
            if (mesh.isInternal(f)) {
                const bool owns = mesh.owner[f] == c;
                difference = cellValues[owns ? mesh.neighbour[f] : mesh.owner[f]] - cellValues[c];
                if (!owns) d = -d;
                if (diffusivity) {
                    const double w = mesh.faceWeights[f];
                    const double ownerD = diffusivity[mesh.owner[f]], neighbourD = diffusivity[mesh.neighbour[f]];
                    const double weighted = ownerD * w / (ownerD * w + neighbourD * (1.0 - w));
                    difference *= owns ? (1.0 - weighted) / (1.0 - w) : weighted / w;
                }
            } else {
                const mesh::Index b = f - mesh.nInternalFaces;
                if (!useBoundaryFace_[b]) continue;
                difference = boundaryValues[b] - cellValues[c];
            }
            sum += d * (difference / d.squaredNorm());
        }
        const auto& m = inverse_[c];
        gradient(c, 0) = m[0] * sum[0] + m[1] * sum[1] + m[2] * sum[2];
        gradient(c, 1) = m[3] * sum[0] + m[4] * sum[1] + m[5] * sum[2];
        gradient(c, 2) = m[6] * sum[0] + m[7] * sum[1] + m[8] * sum[2];
    });
}

std::size_t LeastSquaresGradient::memoryBytes() const {
    return inverse_.size() * sizeof(inverse_[0]) + useBoundaryFace_.size();
}

} // namespace cgdem::gas
