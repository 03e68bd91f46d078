#pragma once
// Cell gradients by weighted least squares over the face neighbours (weights 1/|d|^2; Mavriplis 2003,
// AIAA 2003-3986), exact for linear fields on any cell shape. Boundary faces take part only where the
// field has a boundary value (`useBoundaryFace`); a zero-gradient face is left out, so the gradient next to
// it comes from the interior. A cell whose remaining stencil cannot span 3-D (a tetrahedron in a corner)
// gets a zero normal gradient on its left-out faces instead.
#include <array>
#include <vector>

#include "engine/gas/CellFields.hpp"
#include "engine/gas/FaceDeltas.hpp"
#include "mesh/Mesh.hpp"

namespace cgdem::gas {

class LeastSquaresGradient {
public:
    // useBoundaryFace has one entry per boundary face (face - nInternalFaces).
    LeastSquaresGradient(const mesh::Mesh& mesh, const FaceDeltas& deltas, const std::vector<char>& useBoundaryFace);
    // gradient (nCells x 3) of cell values with the given boundary-face values (nBoundaryFaces; entries of
    // left-out faces are ignored).
    //
    // With `diffusivity` (per cell, e.g. the pressure diffusivity pc rA), each face slope is taken to the
    // face value of the diffusivity-weighted (harmonic-type, Patankar 1980 §4.2) interpolation instead of
    // to the linear one: where the diffusivity jumps (edge of a porous zone, where the pressure has a
    // kink), each cell then sees the slope of its own side; for a smooth diffusivity the change is
    // O(h) per face and cancels to O(h^2) between opposite faces.
    void compute(const double* cellValues, const double* boundaryValues, VectorField& gradient,
                 const double* diffusivity = nullptr) const;
    std::size_t memoryBytes() const;

private:
    const mesh::Mesh& mesh_;
    const FaceDeltas& deltas_;
    std::vector<char> useBoundaryFace_;
    std::vector<std::array<double, 9>> inverse_;   // per cell (sum_f w d d^T)^-1, row-major
};

} // namespace cgdem::gas
