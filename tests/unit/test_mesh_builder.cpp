// Finite-volume addressing and geometry from generated box meshes: exact volumes and areas, closed cells,
// OpenFOAM face ordering, and the topology errors a bad element soup must raise.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

#include "mesh/BoxMesh.hpp"
#include "mesh/InputError.hpp"
#include "mesh/MeshBuilder.hpp"
#include "mesh/MeshGeometry.hpp"
#include "mesh/MeshQuality.hpp"

using namespace cgdem;
using namespace cgdem::mesh;
using ::testing::HasSubstr;

namespace {

BoxSpec bedSpec(CellType type, std::array<int, 3> cells) {
    BoxSpec spec;
    spec.upper = Vec3(0.15, 0.15, 0.7);
    spec.cells = cells;
    spec.type = type;
    spec.sideNames = {"walls", "walls", "walls", "walls", "inlet", "outlet"};
    return spec;
}

void expectClosedCells(const Mesh& mesh) {
    for (Index c = 0; c < mesh.nCells(); ++c) ASSERT_LE(cellClosureError(mesh, c), 1e-12) << "cell " << c;
}

} // namespace

class BoxOfEachType : public ::testing::TestWithParam<CellType> {};

TEST_P(BoxOfEachType, VolumeAreaAndAddressing) {
    const Mesh mesh = buildMesh(makeBoxMesh(bedSpec(GetParam(), {5, 4, 7})));
    const double volume = 0.15 * 0.15 * 0.7;
    EXPECT_NEAR(mesh.totalVolume(), volume, 1e-12 * volume);
    const int inlet = mesh.findPatch("inlet");
    ASSERT_GE(inlet, 0);
    EXPECT_NEAR(mesh.patchArea(inlet), 0.0225, 1e-12 * 0.0225);
    EXPECT_NEAR(mesh.patchArea(mesh.findPatch("outlet")), 0.0225, 1e-12 * 0.0225);
    EXPECT_NEAR(mesh.patchArea(mesh.findPatch("walls")), 4 * 0.15 * 0.7, 1e-12);
    expectClosedCells(mesh);

    // Internal faces first, upper-triangular: owner < neighbour, sorted by owner then neighbour.
    for (Index f = 0; f < mesh.nInternalFaces; ++f) {
        ASSERT_LT(mesh.owner[f], mesh.neighbour[f]);
        if (f > 0) {
            ASSERT_TRUE(mesh.owner[f - 1] < mesh.owner[f] ||
                        (mesh.owner[f - 1] == mesh.owner[f] && mesh.neighbour[f - 1] < mesh.neighbour[f]));
        }
        // Area vector points from owner to neighbour.
        ASSERT_GT(mesh.faceAreas[f].dot(mesh.cellCentres[mesh.neighbour[f]] - mesh.cellCentres[mesh.owner[f]]), 0.0);
    }
    // Boundary faces point out of the box.
    const Vec3 centre(0.075, 0.075, 0.35);
    for (Index f = mesh.nInternalFaces; f < mesh.nFaces(); ++f)
        ASSERT_GT(mesh.faceAreas[f].dot(mesh.faceCentres[f] - centre), 0.0);
    // Patches cover all boundary faces contiguously.
    Index covered = 0;
    for (const Patch& p : mesh.patches) {
        EXPECT_EQ(p.start, mesh.nInternalFaces + covered);
        covered += p.size;
    }
    EXPECT_EQ(covered, mesh.nBoundaryFaces());
    // Every cell has the number of faces of its shape; Euler-type count: 2 * internal + boundary = sides.
    EXPECT_EQ(2 * mesh.nInternalFaces + mesh.nBoundaryFaces(), static_cast<Index>(mesh.cellFaces.size()));
}

INSTANTIATE_TEST_SUITE_P(CellTypes, BoxOfEachType, ::testing::Values(CellType::Hexa, CellType::Tetra, CellType::Prism));

TEST(MeshGeometry, CellCentresAndWeightsOnRegularHexes) {
    BoxSpec spec;
    spec.cells = {3, 3, 3};
    const Mesh mesh = buildMesh(makeBoxMesh(spec));
    for (Index c = 0; c < mesh.nCells(); ++c) {
        EXPECT_NEAR(mesh.cellVolumes[c], 1.0 / 27.0, 1e-15);
        // The centre of cell (i,j,k) of a unit box cut into thirds.
        const Index i = c % 3, j = (c / 3) % 3, k = c / 9;
        EXPECT_NEAR((mesh.cellCentres[c] - Vec3((i + 0.5) / 3, (j + 0.5) / 3, (k + 0.5) / 3)).norm(), 0.0, 1e-14);
    }
    for (Index f = 0; f < mesh.nInternalFaces; ++f) EXPECT_NEAR(mesh.faceWeights[f], 0.5, 1e-14);
    const MeshQuality q = computeQuality(mesh);
    EXPECT_NEAR(q.maxNonOrthogonality, 0.0, 1e-6);
    EXPECT_NEAR(q.maxSkewness, 0.0, 1e-12);
    EXPECT_NEAR(q.maxAspectRatio, 1.0, 1e-12);
}

TEST(MeshGeometry, WarpedHexesStayClosedAndConserveVolume) {
    BoxSpec spec;
    spec.cells = {6, 5, 4};
    spec.jitter = 0.3;   // non-planar quads everywhere inside
    const Mesh mesh = buildMesh(makeBoxMesh(spec));
    EXPECT_NEAR(mesh.totalVolume(), 1.0, 1e-12);
    expectClosedCells(mesh);
    const MeshQuality q = computeQuality(mesh);
    EXPECT_GT(q.maxNonOrthogonality, 1.0);   // the jitter did make the mesh non-orthogonal
    // The volume-weighted centroid of all cells is the box centre (first moment of the box).
    Vec3 moment = Vec3::Zero();
    for (Index c = 0; c < mesh.nCells(); ++c) moment += mesh.cellVolumes[c] * mesh.cellCentres[c];
    EXPECT_NEAR((moment - Vec3(0.5, 0.5, 0.5)).norm(), 0.0, 1e-12);
}

TEST(MeshGeometry, NonPlanarFaceAreaIsTheProjectedArea) {
    // A quad bent out of plane: its area vector equals the sum over any triangulation (closed-surface
    // property), independent of the fan centre: check against the two-triangle split along either diagonal.
    const std::array<Vec3, 4> quad{Vec3(0, 0, 0), Vec3(1, 0, 0.2), Vec3(1, 1, 0), Vec3(0, 1, 0.3)};
    const FaceGeometry g = faceGeometry(quad);
    const Vec3 split1 = 0.5 * (quad[1] - quad[0]).cross(quad[2] - quad[0]) + 0.5 * (quad[2] - quad[0]).cross(quad[3] - quad[0]);
    const Vec3 split2 = 0.5 * (quad[1] - quad[0]).cross(quad[3] - quad[0]) + 0.5 * (quad[2] - quad[1]).cross(quad[3] - quad[1]);
    EXPECT_NEAR((g.area - split1).norm(), 0.0, 1e-15);
    EXPECT_NEAR((g.area - split2).norm(), 0.0, 1e-15);
}

// --- topology and element errors ---------------------------------------------------------------------

namespace {
RawMesh unitCube() {
    BoxSpec spec;
    spec.cells = {2, 2, 2};
    return makeBoxMesh(spec);
}
} // namespace

TEST(MeshBuilderErrors, InvertedCellNamesTheElement) {
    RawMesh raw = unitCube();
    std::swap(raw.cellPoints[1], raw.cellPoints[3]);   // mirror element 1: negative volume
    try {
        buildMesh(raw);
        FAIL();
    } catch (const InputError& e) {
        EXPECT_THAT(e.what(), HasSubstr("box mesh: 1 inverted or zero-volume"));
        EXPECT_THAT(e.what(), HasSubstr("element 1 (hexahedron) at (0.25, 0.25, 0.25)"));
    }
}

TEST(MeshBuilderErrors, ZeroVolumeCell) {
    RawMesh raw = unitCube();
    // Collapse the top face of cell 0 onto its bottom face.
    for (int i = 4; i < 8; ++i) raw.points[raw.cellPoints[i]].z() = 0.0;
    EXPECT_THROW(buildMesh(raw), InputError);
}

TEST(MeshBuilderErrors, OpenBoundaryNamesAFace) {
    RawMesh raw = unitCube();
    // Drop one surface element of the z-max side: that boundary face is in no physical group.
    SurfaceGroup& top = raw.surfaceGroups.back();
    top.facePoints.resize(top.facePoints.size() - 4);
    top.facePointOffsets.pop_back();
    top.elementTags.pop_back();
    try {
        buildMesh(raw);
        FAIL();
    } catch (const InputError& e) {
        EXPECT_THAT(e.what(), HasSubstr("1 boundary face(s) belong to no physical surface group"));
        EXPECT_THAT(e.what(), HasSubstr("face of element"));
    }
}

TEST(MeshBuilderErrors, DisconnectedRegions) {
    RawMesh a = unitCube();
    BoxSpec far;
    far.lower = Vec3(5, 5, 5);
    far.upper = Vec3(6, 6, 6);
    far.cells = {1, 1, 1};
    RawMesh b = makeBoxMesh(far);
    const Index offset = static_cast<Index>(a.points.size());
    a.points.insert(a.points.end(), b.points.begin(), b.points.end());
    a.pointTags.insert(a.pointTags.end(), b.pointTags.begin(), b.pointTags.end());
    std::vector<Index> nodes(8);
    for (int i = 0; i < 8; ++i) nodes[i] = b.cellPoints[i] + offset;
    a.addCell(CellType::Hexa, nodes.data(), 999);
    for (std::size_t g = 0; g < b.surfaceGroups.size(); ++g) {
        for (std::size_t e = 0; e + 1 < b.surfaceGroups[g].facePointOffsets.size(); ++e) {
            for (Index k = b.surfaceGroups[g].facePointOffsets[e]; k < b.surfaceGroups[g].facePointOffsets[e + 1]; ++k)
                a.surfaceGroups[g].facePoints.push_back(b.surfaceGroups[g].facePoints[k] + offset);
            a.surfaceGroups[g].facePointOffsets.push_back(static_cast<Index>(a.surfaceGroups[g].facePoints.size()));
            a.surfaceGroups[g].elementTags.push_back(1000 + static_cast<std::int64_t>(e));
        }
    }
    try {
        buildMesh(a);
        FAIL();
    } catch (const InputError& e) {
        EXPECT_THAT(e.what(), HasSubstr("2 disconnected regions"));
        EXPECT_THAT(e.what(), HasSubstr("element 999 at (5.5, 5.5, 5.5)"));
    }
}

TEST(MeshBuilderErrors, NonManifoldFace) {
    RawMesh raw = unitCube();
    // A duplicate of element 1 makes its faces shared by three cells.
    std::vector<Index> nodes(raw.cellPoints.begin() + 8, raw.cellPoints.begin() + 16);
    raw.addCell(CellType::Hexa, nodes.data(), 77);
    EXPECT_THROW(
        {
            try { buildMesh(raw); } catch (const InputError& e) {
                EXPECT_THAT(e.what(), HasSubstr("non-manifold face"));
                throw;
            }
        },
        InputError);
}

TEST(MeshBuilderErrors, NonFiniteCoordinateNamesTheNode) {
    RawMesh raw = unitCube();
    raw.points[5].y() = std::nan("");
    try {
        buildMesh(raw);
        FAIL();
    } catch (const InputError& e) {
        EXPECT_THAT(e.what(), HasSubstr("node 6 has a non-finite coordinate"));
    }
}

TEST(MeshBuilderErrors, NoVolumeElements) {
    RawMesh raw = unitCube();
    raw.cellTypes.clear();
    raw.cellPointOffsets = {0};
    raw.cellPoints.clear();
    raw.cellTags.clear();
    try {
        buildMesh(raw);
        FAIL();
    } catch (const InputError& e) {
        EXPECT_THAT(e.what(), HasSubstr("2-D mesh"));
    }
}

TEST(MeshBuilderErrors, SurfaceElementInsideTheVolume) {
    RawMesh raw = unitCube();
    // The internal face between cells 0 and 1 (x = 0.5) added to a physical group: a baffle.
    SurfaceGroup& g = raw.surfaceGroups[0];
    const Index* hex = raw.cellPoints.data();
    for (int q : {1, 2, 6, 5}) g.facePoints.push_back(hex[q]);
    g.facePointOffsets.push_back(static_cast<Index>(g.facePoints.size()));
    g.elementTags.push_back(4242);
    try {
        buildMesh(raw);
        FAIL();
    } catch (const InputError& e) {
        EXPECT_THAT(e.what(), HasSubstr("surface element 4242 of physical group 'xmin'"));
    }
    BuildOptions lenient;
    lenient.ignoreInternalSurfaceElements = true;
    EXPECT_NO_THROW(buildMesh(raw, lenient));
}
