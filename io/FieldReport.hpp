#pragma once
// `cgdem graph --fields`: every field the scene's effects declared (owner, location, type, entries, bytes,
// flags) and the memory of the structures that are not fields (mesh, matrices, neighbour lists), so that
// "only the effects a scene calls for" can be read off in memory too.
#include <string>

#include "engine/graph/SimulationState.hpp"

namespace cgdem::io {

std::string describeFields(const graph::SimulationState& state);

} // namespace cgdem::io
