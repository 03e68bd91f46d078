#pragma once
// Face and cell geometry valid for non-planar faces: each face is a fan of triangles about its point
// average (area vector = sum of the triangle areas, centre weighted by projected area: Jasak 1996, PhD
// thesis, §3.2), each cell the tetrahedra from its estimated centre to those triangles, so volumes and
// first moments are exact for the triangulated polyhedron and add up exactly over the mesh.
#include <span>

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

} // namespace cgdem::mesh
