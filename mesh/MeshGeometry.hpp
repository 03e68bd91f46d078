#pragma once
// Face and cell geometry valid for non-planar faces: each face is a fan of triangles about its point
// average (area vector = sum of the triangle areas, centre weighted by projected area: Jasak 1996, PhD
// thesis, §3.2), each cell the tetrahedra from its estimated centre to those triangles, so volumes and
// first moments are exact for the triangulated polyhedron and add up exactly over the mesh.
#include <span>

#include <Eigen/Core>

#include "mesh/Mesh.hpp"

namespace cgdem::mesh {

struct FaceGeometry {
    Vec3 centre;
    Vec3 area;   // area vector, right-hand normal of the point order
};

// Geometry of one polygon given its points in order.
FaceGeometry faceGeometry(std::span<const Vec3> points);

// Fills cellVolumes, cellCentres, faceAreas, faceCentres and faceWeights of a mesh whose addressing is set.
void computeGeometry(Mesh& mesh);

// |sum of the outward face area vectors| / sum of their magnitudes for one cell: 0 for a closed cell.
double cellClosureError(const Mesh& mesh, Index cell);

// The face-normal tensor T = sum S_f S_f^T / |S_f| of a cell's face area vectors, and its spread
// det(T) / (tr(T)/3)^3 (a cell determinant, as in OpenFOAM's checkMesh): 1 for a cube, 0.67 and up for
// gmsh's hexahedra of the curved psri column, 0.01 and up for gmsh's optimised tetrahedra, ~6.75/a^2 for a
// flat cell of aspect ratio a (0.006 for prisms of aspect 121), 1e-8 for a tetrahedral sliver of 0.5 degree
// dihedral angle, 0 when the normals lie in one plane. The gas's face-flux reconstruction solves with T
// (Weller's reconstruct, OpenFOAM's fvc::reconstruct), amplifying flux errors by up to 1/spread: on
// slivers of spread 1e-8 the gas diverged within five steps whatever the time step, correctors or schemes.
// The mesh builder refuses cells below kMinFaceNormalSpread by element (checkMesh warns below 1e-3).
Eigen::Matrix3d faceNormalTensor(std::span<const Vec3> areas);
double faceNormalSpread(const Eigen::Matrix3d& tensor);
inline constexpr double kMinFaceNormalSpread = 1e-6;

} // namespace cgdem::mesh
