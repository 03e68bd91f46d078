#pragma once
// The surface the DEM collides with: the boundary faces of the chosen patches as triangles, with the
// unique edges and vertices a sphere-triangle contact needs (face, edge or vertex contact; Kremmer &
// Favier 2001 style) and a uniform grid to find the triangles near a parcel.
//
// Triangulation: a triangular face is kept as it is; a quadrilateral becomes the four triangles fanned
// about the average of its points, which is the fan MeshGeometry uses, so the triangles' area vectors sum
// exactly to the finite-volume face area vector (and, for a planar face, their areas to |S_f|).
// Orientation: the stored normal is the unit normal pointing INTO the fluid domain (opposite to the face
// area vector, which points out of the domain), and triangle vertices are ordered so that their
// right-hand normal is that inward normal.
#include <array>
#include <string>
#include <vector>

#include "mesh/Mesh.hpp"

namespace cgdem::mesh {

enum class EdgeKind : std::uint8_t {
    Flat,      // the two triangles are coplanar (angle between normals <= kCreaseAngle), e.g. a quad's fan edges
    Convex,    // a ridge pointing into the domain: only the edge itself can touch a parcel on both sides
    Concave,   // a valley as seen from the domain (e.g. the inside corner of a box)
    Open,      // one triangle only: the rim of the selected patches
};

class WallSurface {
public:
    static constexpr double kCreaseAngle = 1e-6;   // [rad]

    // Every name must be a patch of the mesh (InputError naming the patch and the ones that exist), and
    // at least one must be given.
    WallSurface(const Mesh& mesh, const std::vector<std::string>& patchNames);

    Index nTriangles() const { return static_cast<Index>(triangleVertices.size()); }
    Index nEdges() const { return static_cast<Index>(edgeVertices.size()); }
    Index nVertices() const { return static_cast<Index>(vertices.size()); }

    // Triangles whose bounding box overlaps the box [centre - radius, centre + radius], ascending, unique.
    void query(const Vec3& centre, double radius, std::vector<Index>& triangles) const;

    // Vertices: the mesh points of the selected faces, then the centres of their quadrilaterals.
    std::vector<Vec3> vertices;
    std::vector<Index> vertexMeshPoint;          // mesh point of each vertex, -1 for a quad centre
    std::vector<Index> vertexTriangleOffsets{0}; // CSR: triangles touching each vertex, ascending
    std::vector<Index> vertexTriangles;

    // Triangles
    std::vector<std::array<Index, 3>> triangleVertices;   // right-hand normal points into the domain
    std::vector<Vec3> triangleNormals;                    // unit, into the domain
    std::vector<double> triangleAreas;                    // [m^2]
    std::vector<int> trianglePatch;                       // index into patchNames
    std::vector<Index> triangleFace;                      // mesh face the triangle comes from

    // Edges: vertex pairs (lower index first), their one or two triangles (second -1 if open), kind.
    std::vector<std::array<Index, 2>> edgeVertices;
    std::vector<std::array<Index, 2>> edgeTriangles;
    std::vector<EdgeKind> edgeKinds;
    bool isCrease(Index edge) const { return edgeKinds[edge] == EdgeKind::Convex || edgeKinds[edge] == EdgeKind::Concave; }

    std::vector<std::string> patchNames;   // as given
    std::vector<int> meshPatches;          // mesh patch index of each name

private:
    void buildGrid();
    Vec3 gridLower_ = Vec3::Zero();
    Vec3 inverseBinSize_ = Vec3::Ones();
    std::array<int, 3> bins_{1, 1, 1};
    std::vector<Index> binOffsets_;
    std::vector<Index> binTriangles_;
    std::vector<Vec3> triangleLower_, triangleUpper_;
    std::array<int, 3> binOf(const Vec3& x) const;
};

} // namespace cgdem::mesh
