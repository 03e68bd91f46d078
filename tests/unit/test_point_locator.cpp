// Point location: every point of the domain in exactly one cell (also exactly on faces, edges and
// vertices), the walk from any hint giving the grid's answer, and points outside the mesh in none.
#include <gtest/gtest.h>

#include <random>
#include <set>

#include "mesh/BoxMesh.hpp"
#include "mesh/MeshBuilder.hpp"
#include "mesh/PointLocator.hpp"

using namespace cgdem::mesh;

namespace {

Mesh boxMesh(CellType type, std::array<int, 3> cells, double jitter, Vec3 lower = Vec3::Zero(), Vec3 upper = Vec3::Ones()) {
    BoxSpec spec;
    spec.lower = lower;
    spec.upper = upper;
    spec.cells = cells;
    spec.type = type;
    spec.jitter = jitter;
    spec.seed = 7;
    return buildMesh(makeBoxMesh(spec));
}

std::vector<Index> bruteForce(const PointLocator& locator, const Mesh& mesh, const Vec3& x) {
    std::vector<Index> found;
    for (Index c = 0; c < mesh.nCells(); ++c)
        if (locator.contains(c, x)) found.push_back(c);
    return found;
}

// Random points in the box enlarged by 10 % on each side.
std::vector<Vec3> randomPoints(const Vec3& lower, const Vec3& upper, int count, unsigned seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> unit(-0.1, 1.1);
    std::vector<Vec3> points(count);
    for (Vec3& p : points) p = lower + Vec3(unit(rng), unit(rng), unit(rng)).cwiseProduct(upper - lower);
    return points;
}

bool insideBox(const Vec3& x, const Vec3& lower, const Vec3& upper) {
    return (x.array() >= lower.array()).all() && (x.array() <= upper.array()).all();
}

// Vertices, edge midpoints and points on every face (the face centre of a quadrilateral; the point with
// barycentric weights (1/4, 1/4, 1/2) of a triangle): exact in binary on a box with power-of-two spacing.
std::vector<Vec3> pointsOnMeshEntities(const Mesh& mesh) {
    std::set<std::array<double, 3>> unique;
    auto add = [&](const Vec3& p) { unique.insert({p.x(), p.y(), p.z()}); };
    for (const Vec3& p : mesh.points) add(p);
    for (Index f = 0; f < mesh.nFaces(); ++f) {
        const Index b = mesh.facePointOffsets[f], n = mesh.facePointOffsets[f + 1] - b;
        for (Index i = 0; i < n; ++i) add(0.5 * (mesh.points[mesh.facePoints[b + i]] + mesh.points[mesh.facePoints[b + (i + 1) % n]]));
        if (n == 3) add(0.25 * (mesh.points[mesh.facePoints[b]] + mesh.points[mesh.facePoints[b + 1]]) + 0.5 * mesh.points[mesh.facePoints[b + 2]]);
        else add(0.25 * (mesh.points[mesh.facePoints[b]] + mesh.points[mesh.facePoints[b + 1]] + mesh.points[mesh.facePoints[b + 2]] + mesh.points[mesh.facePoints[b + 3]]));
    }
    std::vector<Vec3> points;
    for (const auto& p : unique) points.emplace_back(p[0], p[1], p[2]);
    return points;
}

} // namespace

struct RandomCase {
    CellType type;
    double jitter;
};

class RandomPoints : public ::testing::TestWithParam<RandomCase> {};

// Against a loop over all cells: exactly one cell contains each point of the box, none outside it, and
// locate() finds that cell from no hint and from a random hint.
TEST_P(RandomPoints, MatchBruteForce) {
    const Vec3 lower(0.1, -0.2, 0.0), upper(0.4, 0.1, 0.7);
    const Mesh mesh = boxMesh(GetParam().type, {4, 4, 6}, GetParam().jitter, lower, upper);
    const PointLocator locator(mesh);
    const std::vector<Vec3> points = randomPoints(lower, upper, 100000, 11);
    std::mt19937 rng(5);
    std::uniform_int_distribution<Index> anyCell(0, mesh.nCells() - 1);
    int inside = 0;
    for (const Vec3& x : points) {
        const std::vector<Index> found = bruteForce(locator, mesh, x);
        const bool inBox = insideBox(x, lower, upper);
        ASSERT_EQ(found.size(), inBox ? 1u : 0u) << "point " << x.transpose();
        const Index expected = inBox ? found[0] : -1;
        ASSERT_EQ(locator.locate(x), expected) << "point " << x.transpose();
        ASSERT_EQ(locator.locate(x, anyCell(rng)), expected) << "point " << x.transpose();
        inside += inBox;
    }
    EXPECT_GT(inside, 50000);   // the sample really exercises the interior
}

INSTANTIATE_TEST_SUITE_P(Boxes, RandomPoints,
                         ::testing::Values(RandomCase{CellType::Tetra, 0.25}, RandomCase{CellType::Hexa, 0.0},
                                           RandomCase{CellType::Prism, 0.0}),
                         [](const auto& info) { return std::string(cellTypeName(info.param.type)); });

class EntityPoints : public ::testing::TestWithParam<CellType> {};

// Points exactly on faces, edges and vertices, inside and on the boundary: exactly one cell contains each,
// and every hint leads to it.
TEST_P(EntityPoints, UniqueCellFromEveryHint) {
    const Mesh mesh = boxMesh(GetParam(), {4, 2, 4}, 0.0, Vec3(-0.5, 0.25, 1.0), Vec3(0.5, 0.75, 2.0));
    const PointLocator locator(mesh);
    const std::vector<Vec3> points = pointsOnMeshEntities(mesh);
    ASSERT_GT(points.size(), static_cast<std::size_t>(mesh.nPoints()));
    for (const Vec3& x : points) {
        const std::vector<Index> found = bruteForce(locator, mesh, x);
        ASSERT_EQ(found.size(), 1u) << "point " << x.transpose();
        ASSERT_EQ(locator.locate(x), found[0]);
        for (Index hint = 0; hint < mesh.nCells(); ++hint) ASSERT_EQ(locator.locate(x, hint), found[0]) << "hint " << hint;
    }
}

INSTANTIATE_TEST_SUITE_P(Boxes, EntityPoints, ::testing::Values(CellType::Hexa, CellType::Tetra, CellType::Prism),
                         [](const auto& info) { return std::string(cellTypeName(info.param)); });

TEST(PointLocator, OutsidePointsAreInNoCell) {
    const Mesh mesh = boxMesh(CellType::Tetra, {3, 3, 3}, 0.2);
    const PointLocator locator(mesh);
    const double eps = 1e-9;
    for (const Vec3& x : {Vec3(-eps, 0.5, 0.5), Vec3(1 + eps, 0.5, 0.5), Vec3(0.5, 0.5, 1 + eps), Vec3(3, 3, 3),
                          Vec3(-1e6, 0, 0), Vec3(0.5, -0.5, 0.5)}) {
        EXPECT_EQ(locator.locate(x), -1) << x.transpose();
        for (Index hint = 0; hint < mesh.nCells(); hint += 7) EXPECT_EQ(locator.locate(x, hint), -1);
    }
    EXPECT_EQ(locator.locate(Vec3(std::nan(""), 0.5, 0.5)), -1);
}

// Warped hexahedra: face planes leave slivers of overlap and gap along edges. The answer is still
// deterministic and hint-independent, and it is a cell that contains the point whenever one does.
TEST(PointLocator, WarpedHexahedraAreConsistent) {
    const Mesh mesh = boxMesh(CellType::Hexa, {5, 5, 5}, 0.3);
    const PointLocator locator(mesh);
    std::mt19937 rng(3);
    std::uniform_int_distribution<Index> anyCell(0, mesh.nCells() - 1);
    for (const Vec3& x : randomPoints(Vec3::Zero(), Vec3::Ones(), 20000, 9)) {
        const std::vector<Index> found = bruteForce(locator, mesh, x);
        const Index cell = locator.locate(x);
        if (!found.empty()) { ASSERT_EQ(cell, found.front()) << x.transpose(); }   // the lowest-numbered claimant
        ASSERT_EQ(locator.locate(x, anyCell(rng)), cell);
        if (!insideBox(x, Vec3::Zero(), Vec3::Ones())) { ASSERT_EQ(cell, -1); }
    }
}

TEST(PointLocator, LocateAllMatchesLocate) {
    const Mesh mesh = boxMesh(CellType::Tetra, {6, 6, 6}, 0.25);
    const PointLocator locator(mesh);
    const std::vector<Vec3> points = randomPoints(Vec3::Zero(), Vec3::Ones(), 20000, 21);
    std::vector<Index> cells;
    locator.locateAll(points, cells);
    ASSERT_EQ(cells.size(), points.size());
    for (std::size_t i = 0; i < points.size(); ++i) ASSERT_EQ(cells[i], locator.locate(points[i]));
    // With the previous cells as hints after a small move: the same answer as without hints.
    std::vector<Vec3> moved = points;
    for (Vec3& p : moved) p += Vec3(0.01, -0.02, 0.015);
    std::vector<Index> hinted = cells;
    locator.locateAll(moved, hinted);
    for (std::size_t i = 0; i < moved.size(); ++i) ASSERT_EQ(hinted[i], locator.locate(moved[i]));
}

// Mesh vertices of a jittered tetrahedral mesh with non-binary coordinates: the orientation of a vertex
// against a face through it is exactly zero only in exact arithmetic, so this exercises the exact fallback
// and the symbolic tie-break where a dozen or more cells meet.
TEST(PointLocator, VerticesOfJitteredTetMeshAreUnique) {
    const Mesh mesh = boxMesh(CellType::Tetra, {4, 3, 5}, 0.3, Vec3(0.1, 0.3, -0.7), Vec3(0.47, 0.61, 0.3));
    const PointLocator locator(mesh);
    std::mt19937 rng(13);
    std::uniform_int_distribution<Index> anyCell(0, mesh.nCells() - 1);
    for (const Vec3& x : mesh.points) {
        const std::vector<Index> found = bruteForce(locator, mesh, x);
        ASSERT_EQ(found.size(), 1u) << "vertex " << x.transpose();
        ASSERT_EQ(locator.locate(x), found[0]);
        for (int i = 0; i < 20; ++i) ASSERT_EQ(locator.locate(x, anyCell(rng)), found[0]);
    }
}
