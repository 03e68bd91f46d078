#pragma once
// A RawMesh as a flat byte string and back, for handing a mesh read in a child process (ChildProcess.hpp)
// to the solver. Both ends are the same executable on the same machine, so values travel in native
// layout; the decoder still checks every length against the bytes it was given, and throws
// std::runtime_error on a mismatch instead of reading past the end.
#include <string>
#include <string_view>

#include "mesh/RawMesh.hpp"

namespace cgdem::mesh {

std::string encodeRawMesh(const RawMesh& mesh);
RawMesh decodeRawMesh(std::string_view bytes);

} // namespace cgdem::mesh
