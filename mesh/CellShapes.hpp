#pragma once
// Local faces of each cell shape in gmsh node order, listed so that the right-hand normal points out of
// the cell (gmsh reference manual, "Node ordering"; the same orientation rule OpenFOAM's cellModels use).
#include <array>
#include <span>

#include "mesh/RawMesh.hpp"

namespace cgdem::mesh {

struct LocalFace {
    int nPoints;
    std::array<int, 4> points;
};

inline std::span<const LocalFace> localFaces(CellType type) {
    static constexpr std::array<LocalFace, 4> tet{{{3, {0, 2, 1, -1}}, {3, {0, 1, 3, -1}},
                                                   {3, {0, 3, 2, -1}}, {3, {1, 2, 3, -1}}}};
    static constexpr std::array<LocalFace, 6> hex{{{4, {0, 3, 2, 1}}, {4, {4, 5, 6, 7}}, {4, {0, 1, 5, 4}},
                                                   {4, {1, 2, 6, 5}}, {4, {2, 3, 7, 6}}, {4, {0, 4, 7, 3}}}};
    static constexpr std::array<LocalFace, 5> prism{{{3, {0, 2, 1, -1}}, {3, {3, 4, 5, -1}}, {4, {0, 1, 4, 3}},
                                                     {4, {1, 2, 5, 4}}, {4, {0, 3, 5, 2}}}};
    static constexpr std::array<LocalFace, 5> pyramid{{{4, {0, 3, 2, 1}}, {3, {0, 1, 4, -1}}, {3, {1, 2, 4, -1}},
                                                       {3, {2, 3, 4, -1}}, {3, {3, 0, 4, -1}}}};
    switch (type) {
    case CellType::Tetra: return tet;
    case CellType::Hexa: return hex;
    case CellType::Prism: return prism;
    case CellType::Pyramid: return pyramid;
    }
    return {};
}

} // namespace cgdem::mesh
