#pragma once
// A cell vector from face fluxes (the reconstruction of Weller's OpenFOAM `fvc::reconstruct`):
//   R(Φ)_c = [Σ_f S_f S_fᵀ / |S_f|]⁻¹ Σ_f S_f Φ_f / |S_f|,
// exact for the fluxes Φ_f = v · S_f of a uniform vector v on any cell. The gas solver uses it for the
// pressure part of the cell velocity where the momentum diagonal jumps by orders of magnitude between
// neighbouring cells (the drag coefficient K of a dense bed next to a parcel-free cell): the cell-centred
// −(ε/a_P) ∇p_c of a cell with a weak diagonal then carries the steep pressure gradient of its dense
// neighbour and gives it a spurious jet, while the reconstruction only sees the conservative face fluxes
// (the approach of the CFD-DEM/MP-PIC solvers built on OpenFOAM, e.g. DPMFoam). On skewed cells it is
// first order for non-uniform fields, so pure-gas runs keep the cell-gradient form (GasSettings).
#include <vector>

#include <Eigen/Core>

#include "engine/gas/CellFields.hpp"
#include "mesh/Mesh.hpp"

namespace cgdem::gas {

class FluxReconstruction {
public:
    explicit FluxReconstruction(const mesh::Mesh& mesh);
    // out.row(c) = R(Φ)_c for the face fluxes `flux` (one per face, owner → neighbour orientation).
    void reconstruct(const std::vector<double>& flux, VectorField& out) const;

private:
    const mesh::Mesh& mesh_;
    std::vector<Eigen::Matrix3d> inverse_;   // [Σ_f S_f S_fᵀ / |S_f|]⁻¹ per cell
};

} // namespace cgdem::gas
