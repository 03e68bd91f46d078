#include "engine/gas/CourantNumber.hpp"

#include <cmath>
#include <vector>

namespace cgdem::gas {

CourantMaximum maxCourantNumber(const mesh::Mesh& mesh, std::span<const double> flux, const ScalarField& voidage,
                                double dt) {
    const mesh::Index nCells = mesh.nCells();
    std::vector<double> outflowSum(static_cast<std::size_t>(nCells), 0.0);
    for (mesh::Index f = 0; f < mesh.nFaces(); ++f) {
        const double magnitude = std::abs(flux[f]);
        outflowSum[mesh.owner[f]] += magnitude;
        if (mesh.isInternal(f)) outflowSum[mesh.neighbour[f]] += magnitude;
    }
    CourantMaximum maximum;
    for (mesh::Index c = 0; c < nCells; ++c) {
        const double courant = dt * outflowSum[c] / (2.0 * voidage[c] * mesh.cellVolumes[c]);
        if (courant > maximum.value || maximum.cell < 0) maximum = {courant, c};
    }
    return maximum;
}

CourantMaximum maxInletCourantNumber(const mesh::Mesh& mesh, const GasBoundary& boundary, std::span<const double> flux,
                                     double dt) {
    const double meanCellSize = std::cbrt(mesh.totalVolume() / static_cast<double>(mesh.nCells()));
    CourantMaximum maximum;
    for (mesh::Index f = mesh.nInternalFaces; f < mesh.nFaces(); ++f) {
        const BoundaryKind kind = boundary.of(mesh, f).kind;
        if (kind != BoundaryKind::VelocityInlet && kind != BoundaryKind::MassFlowInlet) continue;
        if (!(flux[f] < 0.0)) continue;   // face area vectors point out of the domain: inflow is negative
        const double courant = dt * -flux[f] / mesh.faceAreas[f].norm() / meanCellSize;
        if (courant > maximum.value) maximum = {courant, mesh.owner[f]};
    }
    return maximum;
}

} // namespace cgdem::gas
