#pragma once
// Cell gradients by weighted least squares (weights 1/|r|^2; Mavriplis 2003, AIAA 2003-3986).
//
// Linear: a plane fitted through the face neighbours. Exact for linear fields on any cell shape, and second
// order on regular hexahedra, but only first order where the stencil is lopsided (tetrahedra, prisms,
// distorted cells). Its O(h) error enters the non-orthogonal part of every face-normal gradient
// (k . grad phi with |k| ~ |S| tan(theta)), which makes the diffusion operator inconsistent there (an O(1)
// truncation error, measured on the Kuhn tetrahedra of tests/verification/test_gas_manufactured.cpp).
//
// Quadratic: a paraboloid (gradient and Hessian, 9 unknowns) fitted through every cell that shares a
// vertex with the cell and through the boundary faces that touch it (the "augmented" stencil that Diskin
// et al. 2010, AIAA J. 48, 1326, recommend for cell-centred viscous fluxes on tetrahedra). The gradient
// is second order and the Hessian lets a face evaluate the gradient at its own centre, so the face-normal
// gradient of faceCorrection() is exact for quadratic fields on any cell shape. Cells whose stencil cannot
// fix nine unknowns fall back to the linear fit.
//
// Boundary faces take part only where the field has a boundary value (`useBoundaryFace`); a zero-gradient
// face is left out, so the gradient next to it comes from the interior. A linear cell whose remaining
// stencil cannot span 3-D (a tetrahedron in a corner) gets a zero normal gradient on its left-out faces.
#include <array>
#include <vector>

#include "engine/gas/CellFields.hpp"
#include "engine/gas/FaceDeltas.hpp"
#include "mesh/Mesh.hpp"

namespace cgdem::gas {

enum class GradientOrder { Linear, Quadratic };

// Per cell: xx, yy, zz, xy, xz, yz second derivatives.
using HessianField = Eigen::Matrix<double, Eigen::Dynamic, 6, Eigen::RowMajor>;

class LeastSquaresGradient {
public:
    // useBoundaryFace has one entry per boundary face (face - nInternalFaces).
    LeastSquaresGradient(const mesh::Mesh& mesh, const FaceDeltas& deltas, const std::vector<char>& useBoundaryFace,
                         GradientOrder order = GradientOrder::Linear);
    GradientOrder order() const { return order_; }
    // gradient (nCells x 3) of cell values with the given boundary-face values (nBoundaryFaces; entries of
    // left-out faces are ignored). The Hessian (nCells x 6) is filled in quadratic order (zero for cells on
    // the linear fallback) and left untouched in linear order, where faceCorrection() does not read it.
    void compute(const double* cellValues, const double* boundaryValues, VectorField& gradient, HessianField& hessian) const;
    // The explicit part of the face-normal gradient times area,
    //   (grad phi)_f . S_f = orthogonal_f (phi_N - phi_P) + faceCorrection(f),
    // with (grad phi . S) taken at the face centre and the two-point difference matched by the gradient at
    // the midpoint of P and N (boundary: of P and the face centre). Linear order: k_f . (grad phi)_f with the
    // linearly interpolated cell gradients (the over-relaxed correction of Jasak 1996).
    double faceCorrection(mesh::Index face, const VectorField& gradient, const HessianField& hessian) const;
    std::size_t memoryBytes() const;

private:
    void buildLinear(mesh::Index cell);
    bool buildQuadratic(mesh::Index cell, const std::vector<mesh::Index>& pointCellOffsets,
                        const std::vector<mesh::Index>& pointCells, const std::vector<mesh::Index>& pointFaceOffsets,
                        const std::vector<mesh::Index>& pointFaces, std::vector<mesh::Index>& cells,
                        std::vector<mesh::Index>& faces);

    const mesh::Mesh& mesh_;
    const FaceDeltas& deltas_;
    std::vector<char> useBoundaryFace_;
    GradientOrder order_;
    std::vector<std::array<double, 9>> inverse_;   // linear: per cell (sum_f w d d^T)^-1, row-major
    // Quadratic: per cell the packed inverse normal matrix (upper triangle of 9 x 9, in units of the cell's
    // length scale), the length scale, and the stencil (cells and boundary faces) as CSR.
    std::vector<char> quadratic_;                  // per cell: 1 when the quadratic fit is used
    std::vector<std::array<double, 45>> normalInverse_;
    std::vector<double> lengthScale_;
    std::vector<mesh::Index> stencilCellOffsets_, stencilCells_, stencilFaceOffsets_, stencilFaces_;
};

} // namespace cgdem::gas
