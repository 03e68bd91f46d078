#include "engine/gas/FluxReconstruction.hpp"

#include <stdexcept>

#include <Eigen/LU>
#include <fmt/format.h>
#include <tbb/parallel_for.h>

namespace cgdem::gas {

FluxReconstruction::FluxReconstruction(const mesh::Mesh& mesh) : mesh_(mesh), inverse_(static_cast<std::size_t>(mesh.nCells())) {
    tbb::parallel_for(mesh::Index(0), mesh.nCells(), [&](mesh::Index c) {
        Eigen::Matrix3d tensor = Eigen::Matrix3d::Zero();
        for (mesh::Index k = mesh.cellFaceOffsets[c]; k < mesh.cellFaceOffsets[c + 1]; ++k) {
            const Vec3& area = mesh.faceAreas[mesh.cellFaces[k]];
            tensor += area * area.transpose() / area.norm();
        }
        // A closed cell's face normals span space, so the tensor is positive definite.
        const double scale = tensor.trace() / 3.0;
        if (!(scale > 0.0) || !(tensor.determinant() > 1e-12 * scale * scale * scale))
            throw std::runtime_error(fmt::format("cell {}: its face normals do not span space", c));
        inverse_[static_cast<std::size_t>(c)] = tensor.inverse();
    });
}

void FluxReconstruction::reconstruct(const std::vector<double>& flux, VectorField& out) const {
    const mesh::Mesh& m = mesh_;
    out.resize(m.nCells(), 3);
    tbb::parallel_for(mesh::Index(0), m.nCells(), [&](mesh::Index c) {
        Vec3 sum = Vec3::Zero();
        for (mesh::Index k = m.cellFaceOffsets[c]; k < m.cellFaceOffsets[c + 1]; ++k) {
            const mesh::Index f = m.cellFaces[k];
            const Vec3& area = m.faceAreas[f];
            sum += area * (flux[static_cast<std::size_t>(f)] / area.norm());
        }
        out.row(c) = (inverse_[static_cast<std::size_t>(c)] * sum).transpose();
    });
}

} // namespace cgdem::gas
