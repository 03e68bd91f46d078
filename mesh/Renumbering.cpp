#include "mesh/Renumbering.hpp"

#include <algorithm>
#include <cstdlib>
#include <stdexcept>

#include <fmt/format.h>

namespace cgdem::mesh {
namespace {

struct Graph {
    std::vector<Index> offsets;
    std::vector<Index> adjacent;
    Index degree(Index c) const { return offsets[c + 1] - offsets[c]; }
};

Graph cellGraph(const Mesh& mesh) {
    const Index nCells = mesh.nCells();
    Graph graph;
    graph.offsets.assign(nCells + 1, 0);
    for (Index f = 0; f < mesh.nInternalFaces; ++f) {
        ++graph.offsets[mesh.owner[f] + 1];
        ++graph.offsets[mesh.neighbour[f] + 1];
    }
    for (Index c = 0; c < nCells; ++c) graph.offsets[c + 1] += graph.offsets[c];
    graph.adjacent.resize(graph.offsets[nCells]);
    std::vector<Index> fill(graph.offsets.begin(), graph.offsets.end() - 1);
    for (Index f = 0; f < mesh.nInternalFaces; ++f) {
        graph.adjacent[fill[mesh.owner[f]]++] = mesh.neighbour[f];
        graph.adjacent[fill[mesh.neighbour[f]]++] = mesh.owner[f];
    }
    return graph;
}

// Breadth-first level structure from root; returns the depth and leaves the last level in lastLevel.
// mark holds the BFS stamp of visited cells (stamp distinguishes the runs without clearing the array).
int levelStructure(const Graph& graph, Index root, std::vector<Index>& mark, Index stamp, std::vector<Index>& lastLevel) {
    std::vector<Index> level{root}, next;
    mark[root] = stamp;
    int depth = 0;
    while (true) {
        next.clear();
        for (Index c : level)
            for (Index k = graph.offsets[c]; k < graph.offsets[c + 1]; ++k) {
                const Index other = graph.adjacent[k];
                if (mark[other] != stamp) { mark[other] = stamp; next.push_back(other); }
            }
        if (next.empty()) break;
        level.swap(next);
        ++depth;
    }
    lastLevel = level;
    return depth;
}

} // namespace

std::vector<Index> reverseCuthillMcKee(const Mesh& mesh) {
    const Index nCells = mesh.nCells();
    const Graph graph = cellGraph(mesh);
    std::vector<Index> order;
    order.reserve(nCells);
    std::vector<std::uint8_t> placed(nCells, 0);
    std::vector<Index> mark(nCells, -1);
    Index stamp = 0;
    std::vector<Index> lastLevel, neighbours;
    for (Index seed = 0; seed < nCells; ++seed) {
        if (placed[seed]) continue;
        // Pseudo-peripheral start (George & Liu): hop to a least-degree cell of the deepest level while the
        // depth grows. Only the seed's component is visited, as placed cells belong to other components.
        Index root = seed;
        int depth = levelStructure(graph, root, mark, stamp++, lastLevel);
        for (int hop = 0; hop < 16; ++hop) {
            const Index candidate = *std::min_element(lastLevel.begin(), lastLevel.end(), [&](Index a, Index b) {
                return graph.degree(a) != graph.degree(b) ? graph.degree(a) < graph.degree(b) : a < b;
            });
            std::vector<Index> candidateLast;
            const int candidateDepth = levelStructure(graph, candidate, mark, stamp++, candidateLast);
            if (candidateDepth <= depth) break;
            root = candidate;
            depth = candidateDepth;
            lastLevel.swap(candidateLast);
        }
        // Cuthill-McKee: breadth first, unplaced neighbours by increasing degree (then index).
        std::size_t head = order.size();
        order.push_back(root);
        placed[root] = 1;
        for (; head < order.size(); ++head) {
            const Index c = order[head];
            neighbours.clear();
            for (Index k = graph.offsets[c]; k < graph.offsets[c + 1]; ++k)
                if (!placed[graph.adjacent[k]]) { placed[graph.adjacent[k]] = 1; neighbours.push_back(graph.adjacent[k]); }
            std::sort(neighbours.begin(), neighbours.end(), [&](Index a, Index b) {
                return graph.degree(a) != graph.degree(b) ? graph.degree(a) < graph.degree(b) : a < b;
            });
            order.insert(order.end(), neighbours.begin(), neighbours.end());
        }
    }
    std::reverse(order.begin(), order.end());
    return order;
}

RawMesh renumberCells(const RawMesh& raw, const std::vector<Index>& order) {
    const Index nCells = raw.nCells();
    if (static_cast<Index>(order.size()) != nCells)
        throw std::invalid_argument(fmt::format("{}: cell order has {} entries for {} cells", raw.source, order.size(), nCells));
    std::vector<std::uint8_t> seen(nCells, 0);
    for (Index old : order) {
        if (old < 0 || old >= nCells || seen[old])
            throw std::invalid_argument(fmt::format("{}: cell order is not a permutation (entry {})", raw.source, old));
        seen[old] = 1;
    }
    RawMesh result;
    result.source = raw.source;
    result.points = raw.points;
    result.pointTags = raw.pointTags;
    result.surfaceGroups = raw.surfaceGroups;
    result.cellTypes.reserve(nCells);
    result.cellPoints.reserve(raw.cellPoints.size());
    result.cellTags.reserve(nCells);
    for (Index old : order)
        result.addCell(raw.cellTypes[old], raw.cellPoints.data() + raw.cellPointOffsets[old], raw.cellTags[old]);
    return result;
}

Index cellBandwidth(const Mesh& mesh) {
    Index bandwidth = 0;
    for (Index f = 0; f < mesh.nInternalFaces; ++f) bandwidth = std::max(bandwidth, std::abs(mesh.neighbour[f] - mesh.owner[f]));
    return bandwidth;
}

} // namespace cgdem::mesh
