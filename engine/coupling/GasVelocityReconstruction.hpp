#pragma once
// The gas velocity a parcel sees, reconstructed from its cell (coupling.gas_velocity_at_parcel =
// "gradient"): u_p = u_c + (∇u)_c · (x_p − x_c), with the weighted least-squares cell gradient
// (LeastSquaresGradient, linear fit through the face neighbours; Mavriplis 2003), then clipped per
// component to the range of the cell values over the cell and every cell sharing a vertex with it. The
// clip is Barth & Jespersen's (1989, AIAA 89-0366) bound applied at the parcel position: the reconstruction
// creates no new extremum, so a parcel next to a wall never sees a gas faster (or slower) than any cell
// around it, however steep the profile.
//
// Exactness: a linear field is reproduced exactly wherever its gradient is exact (every cell whose face
// neighbours span 3-D) and the cell lies inside the hull of the centres of its vertex neighbours (every
// cell none of whose vertices is on the boundary, for hexahedra and for the usual tetrahedra). In a cell
// at a wall the hull is one-sided and the clip can cut the extrapolation: that is the bound, not an error.
// Boundary faces take no part in the gradient: the fit comes from the interior cells only, so the
// coupling needs no boundary conditions of the gas.
#include <vector>

#include "engine/gas/CellFields.hpp"
#include "engine/gas/FaceDeltas.hpp"
#include "engine/gas/LeastSquaresGradient.hpp"
#include "mesh/Mesh.hpp"

namespace cgdem::coupling {

class GasVelocityReconstruction {
public:
    explicit GasVelocityReconstruction(const mesh::Mesh& mesh);
    // The operators refer to the object's own face geometry: construct in place, never move.
    GasVelocityReconstruction(const GasVelocityReconstruction&) = delete;
    GasVelocityReconstruction& operator=(const GasVelocityReconstruction&) = delete;

    // Gradients and clip bounds of the current cell velocity (nCells x 3) [m/s].
    void update(const gas::VectorField& cellVelocity);
    // The reconstructed, clipped velocity at x in `cell` (after update) [m/s].
    mesh::Vec3 at(mesh::Index cell, const mesh::Vec3& x) const;
    // The unclipped linear reconstruction (tests, diagnostics).
    mesh::Vec3 unclipped(mesh::Index cell, const mesh::Vec3& x) const;
    // Per cell the lower and upper clip bound, per component [m/s].
    const gas::VectorField& lower() const { return lower_; }
    const gas::VectorField& upper() const { return upper_; }
    // The cells sharing a vertex with `cell` (itself included).
    std::vector<mesh::Index> vertexNeighbours(mesh::Index cell) const;
    std::size_t memoryBytes() const;

private:
    const mesh::Mesh& mesh_;
    gas::FaceDeltas deltas_;
    gas::LeastSquaresGradient gradient_;
    std::vector<mesh::Index> stencilOffsets_, stencil_;   // vertex neighbours per cell (CSR, sorted)
    gas::VectorField velocity_, lower_, upper_;
    gas::VectorField gradients_[3];                        // row c: ∇u_i of cell c
    gas::HessianField unusedHessian_;
};

} // namespace cgdem::coupling
