#pragma once
// The mesh of a case: read (or meshed from .geo) as the [mesh] section says, addressed, and checked
// against the [boundary.*] sections: every physical surface group needs a boundary condition and every
// boundary condition must name a group of the mesh.
#include <memory>

#include "engine/graph/CaseParams.hpp"
#include "mesh/Mesh.hpp"

namespace cgdem::io {

std::shared_ptr<const mesh::Mesh> loadCaseMesh(const CaseParams& params);

// Reads a mesh file (.msh or .geo) without a case, for `cgdem mesh FILE`. elements: the [mesh] choice, or the
// gmsh reader's own name of it (mesh/GmshReader.hpp, which refuses others).
mesh::Mesh loadMeshFile(const std::filesystem::path& file, double size, MeshElements elements, bool renumber);
mesh::Mesh loadMeshFile(const std::filesystem::path& file, double size, const std::string& elements, bool renumber);

} // namespace cgdem::io
