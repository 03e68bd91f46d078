#include "mesh/RawMesh.hpp"

namespace cgdem::mesh {

const char* cellTypeName(CellType type) {
    switch (type) {
    case CellType::Tetra: return "tetrahedron";
    case CellType::Hexa: return "hexahedron";
    case CellType::Prism: return "prism";
    case CellType::Pyramid: return "pyramid";
    }
    return "unknown";
}

void RawMesh::addCell(CellType type, const Index* nodes, std::int64_t tag) {
    cellTypes.push_back(type);
    cellPoints.insert(cellPoints.end(), nodes, nodes + nodesPerCell(type));
    cellPointOffsets.push_back(static_cast<Index>(cellPoints.size()));
    cellTags.push_back(tag);
}

} // namespace cgdem::mesh
