// Reverse Cuthill-McKee cell renumbering: a permutation that keeps the mesh the same and brings the
// bandwidth of a shuffled mesh back down to the order of a structured numbering.
#include <gtest/gtest.h>

#include <algorithm>
#include <iostream>
#include <numeric>
#include <random>

#include "mesh/BoxMesh.hpp"
#include "mesh/MeshBuilder.hpp"
#include "mesh/Renumbering.hpp"

using namespace cgdem::mesh;

namespace {

RawMesh boxRaw(CellType type, int n) {
    BoxSpec spec;
    spec.cells = {n, n + 1, n + 2};
    spec.type = type;
    spec.jitter = 0.2;
    return makeBoxMesh(spec);
}

std::vector<Index> shuffledOrder(Index n, unsigned seed) {
    std::vector<Index> order(n);
    std::iota(order.begin(), order.end(), 0);
    std::mt19937 rng(seed);
    std::shuffle(order.begin(), order.end(), rng);
    return order;
}

} // namespace

class RcmOnBox : public ::testing::TestWithParam<CellType> {};

TEST_P(RcmOnBox, ReducesBandwidthOfShuffledMesh) {
    const RawMesh natural = boxRaw(GetParam(), GetParam() == CellType::Tetra ? 7 : 12);
    const RawMesh shuffledRaw = renumberCells(natural, shuffledOrder(natural.nCells(), 3));
    const Mesh shuffled = buildMesh(shuffledRaw);
    const std::vector<Index> order = reverseCuthillMcKee(shuffled);

    // A permutation of the cells.
    std::vector<Index> sorted = order;
    std::sort(sorted.begin(), sorted.end());
    std::vector<Index> identity(shuffled.nCells());
    std::iota(identity.begin(), identity.end(), 0);
    ASSERT_EQ(sorted, identity);

    const Mesh renumbered = buildMesh(renumberCells(shuffledRaw, order));
    // The same mesh: cells moved with their volumes, same faces and patches.
    ASSERT_EQ(renumbered.nCells(), shuffled.nCells());
    EXPECT_EQ(renumbered.nFaces(), shuffled.nFaces());
    EXPECT_EQ(renumbered.nInternalFaces, shuffled.nInternalFaces);
    // (Up to rounding: a face whose owner changes has its points reversed, so its fan is summed in another order.)
    for (Index k = 0; k < renumbered.nCells(); ++k)
        ASSERT_NEAR(renumbered.cellVolumes[k], shuffled.cellVolumes[order[k]], 1e-12 * shuffled.cellVolumes[order[k]]);
    for (std::size_t p = 0; p < shuffled.patches.size(); ++p)
        EXPECT_NEAR(renumbered.patchArea(static_cast<int>(p)), shuffled.patchArea(static_cast<int>(p)), 1e-12);

    const Index before = cellBandwidth(shuffled);
    const Index after = cellBandwidth(renumbered);
    const Index structured = cellBandwidth(buildMesh(natural));
    std::cout << cellTypeName(GetParam()) << " box, " << shuffled.nCells() << " cells: bandwidth shuffled " << before
              << ", RCM " << after << ", structured " << structured << "\n";
    EXPECT_LE(after, before);
    EXPECT_LT(after, before / 10);          // a substantial reduction
    EXPECT_LE(after, 2 * structured);        // comparable to the lexicographic numbering of the box
    // RCM of the already structured mesh does not make it worse than the shuffle either.
    EXPECT_LE(cellBandwidth(buildMesh(renumberCells(natural, reverseCuthillMcKee(buildMesh(natural))))), 2 * structured);
}

TEST_P(RcmOnBox, Deterministic) {
    const Mesh mesh = buildMesh(renumberCells(boxRaw(GetParam(), 5), shuffledOrder(boxRaw(GetParam(), 5).nCells(), 8)));
    EXPECT_EQ(reverseCuthillMcKee(mesh), reverseCuthillMcKee(mesh));
}

INSTANTIATE_TEST_SUITE_P(Boxes, RcmOnBox, ::testing::Values(CellType::Hexa, CellType::Tetra),
                         [](const auto& info) { return std::string(cellTypeName(info.param)); });

TEST(Renumbering, RefusesNonPermutation) {
    const RawMesh raw = boxRaw(CellType::Hexa, 2);
    std::vector<Index> order(raw.nCells(), 0);
    EXPECT_THROW(renumberCells(raw, order), std::invalid_argument);
    EXPECT_THROW(renumberCells(raw, std::vector<Index>(3, 0)), std::invalid_argument);
}
