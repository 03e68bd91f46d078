#pragma once
// From an element soup (RawMesh) to finite-volume addressing and geometry, with the topology checks a
// solver needs before it can trust a mesh. Every failure is an InputError naming the mesh file and the
// offending element tag(s) and coordinates.
#include "mesh/Mesh.hpp"

namespace cgdem::mesh {

struct BuildOptions {
    // Physical surface elements lying on internal faces (baffles) are refused unless this is set, in which
    // case they are ignored.
    bool ignoreInternalSurfaceElements = false;
};

Mesh buildMesh(const RawMesh& raw, const BuildOptions& options = {});

} // namespace cgdem::mesh
