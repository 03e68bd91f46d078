#pragma once
// The voidage rate of the gas's continuity equation from the parcels' volume flux:
//   ∂ε/∂t = −∂φ_s/∂t = ∇·(φ_s v_s),   (φ_s v_s)_k = Σ_{i in k} V_i v_i / V_k,
// with the solids flux of each cell interpolated linearly to its faces (zero on boundary faces, which
// parcels reach only through walls and outlets) and its divergence taken per cell.
//
// Why: with parcels a sizeable fraction of a cell (a 12.8 mm parcel is 4 % of a 30 mm cell), the voidage
// from positions jumps by V_i / V_k in the one step in which a parcel's centre crosses a face, and the
// difference of time levels turns each jump into a displacement flow V_i / (V_k Δt) for one step — metres
// per second at the faces of a fluidized bed. The gas then pushes the neighbours' parcels with drag for
// a displacement that the crossing parcel never pays for, and a bed without smoothing gains kinetic energy
// no boundary supplied (cases/psri_semicircular/README.md). The solids flux displaces the gas at the rate
// the parcels move, V_i v_i, spread over the cell's neighbours, as the continuum equation does.
// Over a closed domain Σ_k V_k ∂ε_k/∂t = 0 exactly, as for the positions.
#include <vector>

#include "engine/dem/ParcelArrays.hpp"
#include "mesh/Mesh.hpp"

namespace cgdem::coupling {

// Per cell: the parcels' volume flux Σ V_i v_i over the parcels whose cell is k [m⁴/s], summed in
// parcel order (independent of the thread count).
std::vector<mesh::Vec3> cellSolidsFlux(std::size_t cellCount, const dem::ParcelArrays& parcels);

// Per cell: V_k ∂ε_k/∂t = Σ_f (φ_s v_s)_f · S_f over the faces of k (outward) [m³/s], from the
// cell volume flux above.
std::vector<double> voidageVolumeRate(const mesh::Mesh& mesh, const std::vector<mesh::Vec3>& solidsFlux);

} // namespace cgdem::coupling
