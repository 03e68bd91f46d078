#pragma once
// The DEM subsystem of a case, created once per run by whichever DEM effect is built first: settings from
// the config, the initial parcels from [particles] fill/count, and what it publishes for output and the
// summary (parcel fields for parcels_*.vtp, counters and health for summary.json).
#include "engine/dem/DemSystem.hpp"
#include "engine/graph/SimulationState.hpp"

namespace cgdem::dem {

// Parcels a [particles] section asks for: count itself (count_of = "parcels") or count / l^3 rounded
// (count_of = "particles": each parcel stands for l^3 primary particles).
std::size_t parcelCount(const ParticleParams& particles, double scaleFactor);

// Inserts the initial parcels: fill = "box [x0,y0,z0] [x1,y1,z1]" or "below <z>" (the mesh below the height
// z). Centres are kept only inside the mesh with the parcel's surface clear of the boundary (checked at 14
// points of its sphere), so curved columns fill too.
void fillFromParams(DemSystem& dem, const CaseParams& params, const mesh::Mesh& mesh);

// The case's DEM subsystem in `state`, created, filled and published on the first call.
DemSystem& demSystemOf(const CaseParams& params, graph::SimulationState& state);

} // namespace cgdem::dem
