#pragma once
// Cell gradient by the divergence theorem, grad phi_P = (1 / V_P) sum_f phi_f S_f, with phi_f interpolated
// linearly between the cell centres and, on skewed faces, corrected to the face centre with a given cell
// gradient: phi_f = w phi_P + (1 - w) phi_N + s_f . (w g_P + (1 - w) g_N), s_f the face skewness
// (Ferziger & Perić 2002, Computational Methods for Fluid Dynamics, ch. 8). On a boundary face phi_f is
// the boundary value.
//
// It is the gas solver's pressure force (GasPressure.cpp says why it is not the least-squares gradient).
// Exact for linear fields on any mesh when g is; each cell sums its own faces in its face order, so the
// result does not depend on the thread count.
#include "engine/gas/CellFields.hpp"
#include "engine/gas/FaceDeltas.hpp"
#include "mesh/Mesh.hpp"

namespace cgdem::gas {

// boundaryValues has one entry per boundary face; skewGradient (nCells x 3) is read only where
// deltas.skew is not empty.
void gaussGradient(const mesh::Mesh& mesh, const FaceDeltas& deltas, const double* cellValues,
                   const double* boundaryValues, const VectorField& skewGradient, VectorField& gradient);

} // namespace cgdem::gas
