#pragma once
// The coupling subsystem of a case, created by whichever coupling effect is built first. The gas is reached
// through its fields (GasLink.hpp), not through the solver.
#include "engine/coupling/CouplingSystem.hpp"
#include "engine/coupling/GasLink.hpp"
#include "engine/dem/DemSystem.hpp"
#include "engine/graph/SimulationState.hpp"

namespace cgdem::coupling {

// Created (with its cell and parcel output fields and summary entries) on the first call.
CouplingSystem& couplingSystemOf(const CaseParams& params, graph::SimulationState& state);

// True when the scene couples gas and parcels.
inline bool coupled(const CaseParams& p) { return p.gas.has_value() && p.particles.has_value(); }

} // namespace cgdem::coupling
