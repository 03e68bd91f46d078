#pragma once
// The coupling subsystem of a case, created by whichever coupling effect is built first, and the gas
// solver it talks to. The coupling effects are built before the gas effect (effects are built in name
// order), so the solver is looked up when the tasks first run, not when they are made.
#include "engine/coupling/CouplingSystem.hpp"
#include "engine/dem/DemSystem.hpp"
#include "engine/gas/GasSolver.hpp"
#include "engine/graph/SimulationState.hpp"

namespace cgdem::coupling {

// Created (with its cell and parcel output fields and summary entries) on the first call.
CouplingSystem& couplingSystemOf(const CaseParams& params, graph::SimulationState& state);

// The run's gas solver (published by gas.piso), or a std::logic_error when the scene has none.
gas::GasSolver& gasSolverOf(const graph::SimulationState& state);

// The gas fields the coupling reads, from the solver.
GasFields gasFieldsOf(const gas::GasSolver& solver);

} // namespace cgdem::coupling

namespace cgdem::coupling {
// Hands ε to the gas for its next step. On the first coupling step the earlier time levels are set to the
// same field: the gas took step 0 before any voidage existed, and ∂ε/∂t must not see the parcels appear.
void giveVoidageToGas(const CouplingSystem& coupling, gas::GasSolver& solver, bool firstStep);
// True when the scene couples gas and parcels.
inline bool coupled(const CaseParams& p) { return p.gas.has_value() && p.particles.has_value(); }
} // namespace cgdem::coupling
