#pragma once
// Reads a gmsh mesh (.msh 2.2 / 4.1, ASCII or binary) or meshes a gmsh geometry (.geo) into a RawMesh.
//
// .geo files are meshed in 3-D at read time. Two ONELAB parameters are the contract between cgdem and the
// case geometries (see cases/*/ *.geo):
//   Parameters/size       target cell edge [m]; GmshOptions::size > 0 sets it. A .geo that does not
//                         declare it gets Mesh.MeshSizeMax = size instead (caps the size at every point;
//                         transfinite or layered curves keep their own counts).
//   Parameters/hexahedra  1 structured / hex-dominant, 0 tetrahedra; elements = "hex" / "tet" set it. A
//                         .geo that does not declare it gets, for "hex", Mesh.RecombineAll and
//                         Mesh.Recombine3DAll (gmsh 4.8's name of its 3-D recombination), and for "tet" its
//                         transfinite and recombine constraints removed (a layered extrusion still makes
//                         prisms or hexahedra: that is refused). gmsh 4.8's 3-D recombination turns an
//                         unstructured box into tetrahedra only; a "hex" request that yields no hexahedron
//                         is refused rather than silently returning tetrahedra.
// size and elements apply to .geo files only; a .msh file is read as it is.
//
// The RawMesh holds the linear volume cells (4-node tetrahedra, 8-node hexahedra, 6-node prisms, 5-node
// pyramids) and, for every physical surface group, its 3-node triangles and 4-node quadrangles. Points
// used by no volume cell are dropped and the rest renumbered 0..n-1 in gmsh's node order (pointTags keeps
// the gmsh tags). Anything else — other element types, unknown node tags, non-finite coordinates, a mesh
// without volume cells, a gmsh error — is an InputError whose message starts with the file.
//
// gmsh runs in a child process (ChildProcess.hpp), in its own gmsh::initialize / gmsh::finalize session:
// a crash or a runaway allocation inside gmsh on a corrupt file becomes an InputError naming the file,
// and gmsh's global state (not thread-safe, and left "busy" by a failed read in 4.8) never outlives one
// read.
#include <filesystem>
#include <string>

#include "mesh/RawMesh.hpp"

namespace cgdem::mesh {

struct GmshOptions {
    double size = 0.0;              // target cell size [m] for .geo files; 0 = as the .geo says
    std::string elements = "auto";  // "auto" (as the .geo says) | "tet" | "hex"
    int threads = 0;                // gmsh meshing threads (General.NumThreads); 0 = gmsh's default
};

RawMesh readGmsh(const std::filesystem::path& file, const GmshOptions& options = {});

} // namespace cgdem::mesh
