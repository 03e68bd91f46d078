#pragma once
// A cell vector from face fluxes (the reconstruction of Weller's OpenFOAM `fvc::reconstruct`):
//   R(Φ)_c = [Σ_f S_f S_fᵀ / |S_f|]⁻¹ Σ_f S_f Φ_f / |S_f|,
// exact for the fluxes Φ_f = v · S_f of a uniform vector v on any cell. The gas solver uses it for the
// pressure part of the cell velocity, u = HbyA + R(δ) with δ_f the face velocity's pressure term
// (GasPressure.cpp), where the momentum diagonal jumps by orders of magnitude between neighbouring cells
// (the drag coefficient K of a dense bed next to a parcel-free cell): the cell-centred −(ε/a_P) ∇p_c of a
// cell with a weak diagonal then carries the steep pressure gradient of its dense neighbour and gives it a
// spurious jet, while each face's term carries that face's own coefficient (the approach of the CFD-DEM and
// MP-PIC solvers built on OpenFOAM, e.g. DPMFoam).
// Not the whole flux, u = R(F)/ε_c, as until 2026-12: where the voidage jumps between cells the face
// voidage ε_f is not the cell's, so gas that moves with its parcels is reconstructed faster or slower than
// them by ε_f/ε_c (1.3 times in a cell of ε = 0.48 between faces of 0.74 and 0.52), and that slip drags
// the parcels on. In the unsmoothed psri bed (cases/psri_semicircular/README.md) the parcels' kinetic
// energy grew from 0.27 J to 8.7 J in 0.6 s with it and stays at 0.25–0.42 J with HbyA + R(δ).
// On skewed cells it is first order for non-uniform fields, so pure-gas runs keep the cell-gradient form
// (GasSettings).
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
