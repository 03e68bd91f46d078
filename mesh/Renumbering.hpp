#pragma once
// Cell renumbering for memory locality: reverse Cuthill-McKee (Cuthill & McKee 1969; George & Liu 1981,
// "Computer Solution of Large Sparse Positive Definite Systems", with their pseudo-peripheral start node)
// on the cell graph, so that the two cells of a face are close in memory and the face loops of the gas
// solver stream through the cell arrays. Applied to the element soup before addressing: permute the
// RawMesh cells, then buildMesh again, which re-derives faces, owners and patches in the new order.
#include <vector>

#include "mesh/Mesh.hpp"

namespace cgdem::mesh {

// order[newIndex] = oldIndex: a permutation of the cells.
std::vector<Index> reverseCuthillMcKee(const Mesh& mesh);

// The same element soup with cell k of the result being cell order[k] of raw (types, points and element
// tags move together; points and surface groups are unchanged). Throws std::invalid_argument if order
// is not a permutation of raw's cells.
RawMesh renumberCells(const RawMesh& raw, const std::vector<Index>& order);

// Matrix bandwidth of the cell graph: the largest |owner - neighbour| over the internal faces.
Index cellBandwidth(const Mesh& mesh);

} // namespace cgdem::mesh
