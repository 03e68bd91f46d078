#pragma once
// Structured box meshes generated in memory (hexahedra, or each hexahedron split into 6 Kuhn tetrahedra or
// 2 prisms), with one physical surface group per side. Used by tests and benchmarks that need a mesh
// without a file, and as a reference against gmsh-read meshes.
#include <array>
#include <string>

#include "mesh/RawMesh.hpp"

namespace cgdem::mesh {

struct BoxSpec {
    Vec3 lower = Vec3::Zero();
    Vec3 upper = Vec3::Ones();
    std::array<int, 3> cells{4, 4, 4};
    CellType type = CellType::Hexa;   // Hexa, Tetra (6 per box cell) or Prism (2 per box cell)
    // Names of the sides x-, x+, y-, y+, z-, z+; equal names merge into one group.
    std::array<std::string, 6> sideNames{"xmin", "xmax", "ymin", "ymax", "zmin", "zmax"};
    // Random displacement of interior points as a fraction of the local spacing (non-orthogonal and
    // warped cells for tests); 0 keeps the grid regular. Deterministic for a given seed.
    double jitter = 0.0;
    unsigned seed = 1;
};

RawMesh makeBoxMesh(const BoxSpec& spec);

} // namespace cgdem::mesh
