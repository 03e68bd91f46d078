#pragma once
// The DEM checkpoint section "dem" (io/Checkpoint.hpp): the DemSystem's whole carried state and, when the
// scene has walls, the wall-contact candidates and history slots. Restoring it into a freshly built state
// of the same case gives a bitwise-identical continuation: nothing is rebuilt or recomputed on load, so
// the neighbour list is rebuilt, the parcels sorted and the history carried at exactly the sub-steps
// where the uninterrupted run does these things.
#include "engine/dem/DemSystem.hpp"
#include "engine/graph/SimulationState.hpp"

namespace cgdem::dem {

// Registers the section for `dem` in `state`. The wall subsystem is looked up when the section is written
// or read, so it may be created after this call (the DEM effect builds it after the DemSystem).
void registerDemCheckpoint(graph::SimulationState& state, DemSystem& dem);

} // namespace cgdem::dem
