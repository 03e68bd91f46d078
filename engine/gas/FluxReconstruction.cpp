#include "engine/gas/FluxReconstruction.hpp"

#include <array>
#include <span>
#include <stdexcept>

#include <Eigen/LU>
#include <fmt/format.h>
#include <tbb/parallel_for.h>

#include "mesh/MeshGeometry.hpp"

namespace cgdem::gas {

FluxReconstruction::FluxReconstruction(const mesh::Mesh& mesh) : mesh_(mesh), inverse_(static_cast<std::size_t>(mesh.nCells())) {
    tbb::parallel_for(mesh::Index(0), mesh.nCells(), [&](mesh::Index c) {
        std::array<Vec3, 6> areas;   // at most six faces: tetrahedra, pyramids, prisms, hexahedra
        const auto n = static_cast<std::size_t>(mesh.cellFaceOffsets[c + 1] - mesh.cellFaceOffsets[c]);
        if (n > areas.size()) throw std::logic_error(fmt::format("{}: cell {} has {} faces", mesh.source, c, n));
        for (std::size_t k = 0; k < n; ++k) areas[k] = mesh.faceAreas[mesh.cellFaces[mesh.cellFaceOffsets[c] + static_cast<mesh::Index>(k)]];
        const Eigen::Matrix3d tensor = mesh::faceNormalTensor(std::span<const Vec3>(areas.data(), n));
        // The mesh builder refuses cells whose normals do not span space (by element, with its position);
        // reaching this means a mesh that bypassed it.
        if (!(mesh::faceNormalSpread(tensor) > mesh::kMinFaceNormalSpread))
            throw std::logic_error(fmt::format("{}: cell {}: its face normals do not span space", mesh.source, c));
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
