#pragma once
// Finite-volume mesh with OpenFOAM-style face addressing: unique faces, internal faces first (ordered by
// owner, then neighbour: upper-triangular), then boundary faces grouped by patch. Owner is the lower cell
// index of an internal face; face area vectors point out of the owner. All arrays are structs of arrays.
#include <string>
#include <vector>

#include "mesh/RawMesh.hpp"

namespace cgdem::mesh {

struct Patch {
    std::string name;   // the physical surface group's name
    int tag = 0;        // its gmsh physical tag
    Index start = 0;    // first face of the patch
    Index size = 0;     // number of faces
};

struct Mesh {
    std::string source;

    // Points
    std::vector<Vec3> points;

    // Cells (shape and point list as CSR, kept for output and point-in-cell tests)
    std::vector<CellType> cellTypes;
    std::vector<Index> cellPointOffsets{0};
    std::vector<Index> cellPoints;
    // cell -> faces (CSR); faces of cell c are cellFaces[cellFaceOffsets[c] .. cellFaceOffsets[c+1])
    std::vector<Index> cellFaceOffsets{0};
    std::vector<Index> cellFaces;

    // Faces: point lists as CSR, ordered so that the right-hand normal points out of the owner
    std::vector<Index> facePointOffsets{0};
    std::vector<Index> facePoints;
    std::vector<Index> owner;       // size nFaces
    std::vector<Index> neighbour;   // size nInternalFaces
    Index nInternalFaces = 0;
    std::vector<Patch> patches;

    // Geometry (MeshGeometry.cpp)
    std::vector<double> cellVolumes;
    std::vector<Vec3> cellCentres;
    std::vector<Vec3> faceAreas;     // area vectors |S_f| n_f
    std::vector<Vec3> faceCentres;
    std::vector<double> faceWeights; // linear interpolation weight of the owner value on each face

    Index nCells() const { return static_cast<Index>(cellTypes.size()); }
    Index nFaces() const { return static_cast<Index>(owner.size()); }
    Index nPoints() const { return static_cast<Index>(points.size()); }
    Index nBoundaryFaces() const { return nFaces() - nInternalFaces; }
    bool isInternal(Index face) const { return face < nInternalFaces; }
    // Patch index of a boundary face, or -1 for an internal face.
    int patchOf(Index face) const;
    // Patch index by name, or -1.
    int findPatch(const std::string& name) const;
    double totalVolume() const;
    double patchArea(int patch) const;
    std::size_t memoryBytes() const;
};

} // namespace cgdem::mesh
