#include "engine/coupling/GasVelocityReconstruction.hpp"

#include <algorithm>

#include "engine/gas/DeterministicSum.hpp"

namespace cgdem::coupling {

using mesh::Index;
using mesh::Vec3;

GasVelocityReconstruction::GasVelocityReconstruction(const mesh::Mesh& mesh)
    : mesh_(mesh), deltas_(gas::FaceDeltas::fromMesh(mesh)),
      gradient_(mesh, deltas_, std::vector<char>(static_cast<std::size_t>(mesh.nBoundaryFaces()), 0), gas::GradientOrder::Linear) {
    // point -> cells (CSR), then per cell the union of the cells of its points.
    const Index nPoints = mesh.nPoints(), nCells = mesh.nCells();
    std::vector<Index> pointOffsets(static_cast<std::size_t>(nPoints) + 1, 0);
    for (Index k : mesh.cellPoints) ++pointOffsets[static_cast<std::size_t>(k) + 1];
    for (Index p = 0; p < nPoints; ++p) pointOffsets[p + 1] += pointOffsets[p];
    std::vector<Index> pointCells(mesh.cellPoints.size()), fill(pointOffsets.begin(), pointOffsets.end() - 1);
    for (Index c = 0; c < nCells; ++c)
        for (Index k = mesh.cellPointOffsets[c]; k < mesh.cellPointOffsets[c + 1]; ++k) pointCells[fill[mesh.cellPoints[k]]++] = c;
    stencilOffsets_.assign(static_cast<std::size_t>(nCells) + 1, 0);
    std::vector<Index> cells;
    for (Index c = 0; c < nCells; ++c) {
        cells.clear();
        for (Index k = mesh.cellPointOffsets[c]; k < mesh.cellPointOffsets[c + 1]; ++k) {
            const Index p = mesh.cellPoints[k];
            cells.insert(cells.end(), pointCells.begin() + pointOffsets[p], pointCells.begin() + pointOffsets[p + 1]);
        }
        std::sort(cells.begin(), cells.end());
        cells.erase(std::unique(cells.begin(), cells.end()), cells.end());
        stencil_.insert(stencil_.end(), cells.begin(), cells.end());
        stencilOffsets_[c + 1] = static_cast<Index>(stencil_.size());
    }
}

void GasVelocityReconstruction::update(const gas::VectorField& cellVelocity) {
    const Index nCells = mesh_.nCells();
    velocity_ = cellVelocity;
    const std::vector<double> noBoundaryValues(static_cast<std::size_t>(mesh_.nBoundaryFaces()), 0.0);
    for (int i = 0; i < 3; ++i) gradient_.compute(velocity_.col(i).data(), noBoundaryValues.data(), gradients_[i], unusedHessian_);
    lower_.resize(nCells, 3);
    upper_.resize(nCells, 3);
    gas::parallelFor(nCells, [&](std::int64_t c) {
        for (int i = 0; i < 3; ++i) {
            double lo = velocity_(c, i), hi = lo;
            for (Index k = stencilOffsets_[c]; k < stencilOffsets_[c + 1]; ++k) {
                const double v = velocity_(stencil_[k], i);
                lo = std::min(lo, v);
                hi = std::max(hi, v);
            }
            lower_(c, i) = lo;
            upper_(c, i) = hi;
        }
    });
}

Vec3 GasVelocityReconstruction::unclipped(Index cell, const Vec3& x) const {
    const Vec3 r = x - mesh_.cellCentres[cell];
    Vec3 u;
    for (int i = 0; i < 3; ++i) u[i] = velocity_(cell, i) + gradients_[i].row(cell).dot(r.transpose());
    return u;
}

Vec3 GasVelocityReconstruction::at(Index cell, const Vec3& x) const {
    Vec3 u = unclipped(cell, x);
    for (int i = 0; i < 3; ++i) u[i] = std::clamp(u[i], lower_(cell, i), upper_(cell, i));
    return u;
}

std::vector<Index> GasVelocityReconstruction::vertexNeighbours(Index cell) const {
    return {stencil_.begin() + stencilOffsets_[cell], stencil_.begin() + stencilOffsets_[cell + 1]};
}

std::size_t GasVelocityReconstruction::memoryBytes() const {
    return deltas_.memoryBytes() + gradient_.memoryBytes() + (stencilOffsets_.size() + stencil_.size()) * sizeof(Index) +
           static_cast<std::size_t>(velocity_.size() + lower_.size() + upper_.size() + 3 * gradients_[0].size()) * sizeof(double);
}

} // namespace cgdem::coupling
