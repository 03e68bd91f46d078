#pragma once
// The element soup a mesh reader produces before finite-volume addressing: nodes, volume cells and the
// surface elements of each physical surface group. Kept apart from Mesh so readers (gmsh, generated
// boxes in tests) and the addressing builder do not depend on each other.
#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace cgdem::mesh {

using Index = std::int32_t;   // cells, faces and points of one mesh fit comfortably in 31 bits
using Vec3 = Eigen::Vector3d;

// Volume cell shapes with gmsh's node ordering (gmsh reference manual, "Node ordering").
enum class CellType : std::uint8_t { Tetra = 0, Hexa = 1, Prism = 2, Pyramid = 3 };

constexpr int nodesPerCell(CellType type) {
    switch (type) {
    case CellType::Tetra: return 4;
    case CellType::Hexa: return 8;
    case CellType::Prism: return 6;
    case CellType::Pyramid: return 5;
    }
    return 0;
}
const char* cellTypeName(CellType type);

struct SurfaceGroup {
    std::string name;               // physical group name (or "group<tag>" if unnamed)
    int tag = 0;                    // gmsh physical tag
    // Surface elements as CSR: facePointOffsets has size nFaces+1, points are indices into RawMesh::points.
    std::vector<Index> facePointOffsets{0};
    std::vector<Index> facePoints;
    std::vector<std::int64_t> elementTags;   // gmsh element tag of each face, for error messages
};

struct RawMesh {
    std::string source;                      // file the mesh came from, for messages
    std::vector<Vec3> points;
    std::vector<std::int64_t> pointTags;     // gmsh node tag of each point, for messages
    std::vector<CellType> cellTypes;
    std::vector<Index> cellPointOffsets{0};  // CSR into cellPoints, size nCells+1
    std::vector<Index> cellPoints;
    std::vector<std::int64_t> cellTags;      // gmsh element tag of each cell, for messages
    std::vector<SurfaceGroup> surfaceGroups;

    Index nCells() const { return static_cast<Index>(cellTypes.size()); }
    void addCell(CellType type, const Index* nodes, std::int64_t tag);
};

} // namespace cgdem::mesh
