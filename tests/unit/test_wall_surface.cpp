// Wall triangles for DEM contacts from the boundary patches of a box: exact areas, inward normals, the
// box edges as the only creases, and a spatial query equal to a brute-force scan.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <random>

#include "mesh/BoxMesh.hpp"
#include "mesh/InputError.hpp"
#include "mesh/MeshBuilder.hpp"
#include "mesh/WallSurface.hpp"

using namespace cgdem;
using namespace cgdem::mesh;

namespace {

const Vec3 kLower(0.0, 0.0, 0.0), kUpper(0.15, 0.1, 0.4);
constexpr std::array<int, 3> kCells{3, 2, 5};

Mesh bedMesh(CellType type, double jitter = 0.0) {
    BoxSpec spec;
    spec.lower = kLower;
    spec.upper = kUpper;
    spec.cells = kCells;
    spec.type = type;
    spec.jitter = jitter;
    spec.sideNames = {"walls", "walls", "walls", "walls", "inlet", "outlet"};
    return buildMesh(makeBoxMesh(spec));
}

int countKind(const WallSurface& wall, EdgeKind kind) {
    int n = 0;
    for (Index e = 0; e < wall.nEdges(); ++e) n += wall.edgeKinds[e] == kind;
    return n;
}

} // namespace

class WallOnBox : public ::testing::TestWithParam<CellType> {};

TEST_P(WallOnBox, AreasNormalsAndTopology) {
    const Mesh mesh = bedMesh(GetParam());
    const WallSurface wall(mesh, {"walls", "inlet", "outlet"});
    const Vec3 size = kUpper - kLower;
    const double expectedArea[3] = {2 * (size.x() + size.y()) * size.z(), size.x() * size.y(), size.x() * size.y()};
    std::array<double, 3> area{0, 0, 0};
    const Vec3 centre = 0.5 * (kLower + kUpper);
    for (Index t = 0; t < wall.nTriangles(); ++t) {
        area[wall.trianglePatch[t]] += wall.triangleAreas[t];
        const auto& v = wall.triangleVertices[t];
        const Vec3 centroid = (wall.vertices[v[0]] + wall.vertices[v[1]] + wall.vertices[v[2]]) / 3.0;
        // Into the domain: towards the box centre, opposite to the face's outward area vector, and the
        // right-hand normal of the vertex order.
        EXPECT_GT(wall.triangleNormals[t].dot(centre - centroid), 0.0);
        EXPECT_NEAR(wall.triangleNormals[t].dot(-mesh.faceAreas[wall.triangleFace[t]].normalized()), 1.0, 1e-12);
        const Vec3 rightHand = (wall.vertices[v[1]] - wall.vertices[v[0]]).cross(wall.vertices[v[2]] - wall.vertices[v[0]]);
        EXPECT_NEAR(rightHand.normalized().dot(wall.triangleNormals[t]), 1.0, 1e-12);
        EXPECT_NEAR(wall.triangleNormals[t].norm(), 1.0, 1e-12);
    }
    for (int p = 0; p < 3; ++p) {
        EXPECT_NEAR(area[p], expectedArea[p], 1e-12 * expectedArea[p]) << wall.patchNames[p];
        EXPECT_NEAR(area[p], mesh.patchArea(wall.meshPatches[p]), 1e-12 * expectedArea[p]);
    }
    // A quadrilateral gives four triangles, a triangle one.
    Index expectedTriangles = 0;
    for (Index f = mesh.nInternalFaces; f < mesh.nFaces(); ++f)
        expectedTriangles += mesh.facePointOffsets[f + 1] - mesh.facePointOffsets[f] == 3 ? 1 : 4;
    EXPECT_EQ(wall.nTriangles(), expectedTriangles);

    // Creases: exactly the 12 box edges, each cut into its cells' segments, all valleys from inside.
    const int boxEdgeSegments = 4 * (kCells[0] + kCells[1] + kCells[2]);
    EXPECT_EQ(countKind(wall, EdgeKind::Concave), boxEdgeSegments);
    EXPECT_EQ(countKind(wall, EdgeKind::Convex), 0);
    EXPECT_EQ(countKind(wall, EdgeKind::Open), 0);
    for (Index e = 0; e < wall.nEdges(); ++e) {
        if (!wall.isCrease(e)) continue;
        const Vec3& a = wall.vertices[wall.edgeVertices[e][0]];
        const Vec3& b = wall.vertices[wall.edgeVertices[e][1]];
        int onBoxSides = 0;   // a box edge lies on two box sides
        for (int axis = 0; axis < 3; ++axis)
            onBoxSides += (a[axis] == kLower[axis] && b[axis] == kLower[axis]) || (a[axis] == kUpper[axis] && b[axis] == kUpper[axis]);
        EXPECT_EQ(onBoxSides, 2) << "crease " << e;
    }
    // A closed surface of genus 0: V - E + F = 2, and every edge has two triangles.
    EXPECT_EQ(wall.nVertices() - wall.nEdges() + wall.nTriangles(), 2);

    // Vertex -> triangle lists agree with the triangles.
    for (Index q = 0; q < wall.nVertices(); ++q)
        for (Index k = wall.vertexTriangleOffsets[q]; k < wall.vertexTriangleOffsets[q + 1]; ++k) {
            const auto& v = wall.triangleVertices[wall.vertexTriangles[k]];
            EXPECT_TRUE(v[0] == q || v[1] == q || v[2] == q);
        }
    EXPECT_EQ(wall.vertexTriangles.size(), 3u * wall.nTriangles());
}

TEST_P(WallOnBox, SidesOnlyHaveOpenRims) {
    const Mesh mesh = bedMesh(GetParam());
    const WallSurface wall(mesh, {"walls"});
    EXPECT_EQ(countKind(wall, EdgeKind::Concave), 4 * kCells[2]);   // the vertical box edges
    EXPECT_EQ(countKind(wall, EdgeKind::Open), 2 * 2 * (kCells[0] + kCells[1]));   // bottom and top rims
    EXPECT_EQ(countKind(wall, EdgeKind::Convex), 0);
}

TEST_P(WallOnBox, QueryEqualsBruteForce) {
    const Mesh mesh = bedMesh(GetParam(), 0.0);
    const WallSurface wall(mesh, {"walls", "inlet", "outlet"});
    std::mt19937 rng(17);
    std::uniform_real_distribution<double> unit(-0.2, 1.2);
    std::uniform_real_distribution<double> radius(0.0, 0.08);
    std::vector<Index> found;
    int nonEmpty = 0;
    for (int trial = 0; trial < 3000; ++trial) {
        const Vec3 c = kLower + Vec3(unit(rng), unit(rng), unit(rng)).cwiseProduct(kUpper - kLower);
        const double r = radius(rng);
        wall.query(c, r, found);
        std::vector<Index> expected;
        for (Index t = 0; t < wall.nTriangles(); ++t) {
            bool overlap = true;
            for (int axis = 0; axis < 3; ++axis) {
                double lo = std::numeric_limits<double>::infinity(), hi = -lo;
                for (Index q : wall.triangleVertices[t]) {
                    lo = std::min(lo, wall.vertices[q][axis]);
                    hi = std::max(hi, wall.vertices[q][axis]);
                }
                overlap = overlap && lo <= c[axis] + r && hi >= c[axis] - r;
            }
            if (overlap) expected.push_back(t);
        }
        ASSERT_EQ(found, expected) << "sphere at " << c.transpose() << " radius " << r;
        nonEmpty += !expected.empty();
    }
    EXPECT_GT(nonEmpty, 500);
}

INSTANTIATE_TEST_SUITE_P(Boxes, WallOnBox, ::testing::Values(CellType::Hexa, CellType::Tetra, CellType::Prism),
                         [](const auto& info) { return std::string(cellTypeName(info.param)); });

TEST(WallSurface, WarpedQuadsKeepTheFiniteVolumeArea) {
    // Jitter moves only interior points, so warp the box itself: shift one top corner upwards.
    BoxSpec spec;
    spec.cells = {2, 2, 2};
    RawMesh raw = makeBoxMesh(spec);
    raw.points.back() += Vec3(0.0, 0.0, 0.2);
    const Mesh mesh = buildMesh(raw);
    const WallSurface wall(mesh, {"zmax"});
    Vec3 triangleSum = Vec3::Zero();
    for (Index t = 0; t < wall.nTriangles(); ++t) triangleSum -= wall.triangleAreas[t] * wall.triangleNormals[t];
    Vec3 faceSum = Vec3::Zero();
    const Patch& top = mesh.patches[mesh.findPatch("zmax")];
    for (Index f = top.start; f < top.start + top.size; ++f) faceSum += mesh.faceAreas[f];
    EXPECT_LT((triangleSum - faceSum).norm(), 1e-14);
    EXPECT_GT(countKind(wall, EdgeKind::Convex) + countKind(wall, EdgeKind::Concave), 0);   // warped: real creases
}

TEST(WallSurface, RefusesUnknownPatch) {
    const Mesh mesh = bedMesh(CellType::Hexa);
    try {
        WallSurface wall(mesh, {"walls", "wal"});
        FAIL() << "no error";
    } catch (const InputError& e) {
        EXPECT_THAT(e.what(), ::testing::HasSubstr("'wal'"));
        EXPECT_THAT(e.what(), ::testing::HasSubstr("inlet"));
    }
    EXPECT_THROW(WallSurface(mesh, {}), InputError);
}
