// The case geometries read through gmsh and addressed: exact volumes and inlet areas of the rectangular
// bed on hexahedra and tetrahedra, closed cells, and the semi-circular column's cross-section.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "io/CaseMesh.hpp"
#include "mesh/Mesh.hpp"
#include "mesh/MeshGeometry.hpp"

using namespace cgdem;
using namespace cgdem::mesh;

namespace {
const std::filesystem::path kCases = std::filesystem::path(CGDEM_SOURCE_DIR) / "cases";

double maxClosureError(const Mesh& mesh) {
    double worst = 0.0;
    for (Index c = 0; c < mesh.nCells(); ++c) worst = std::max(worst, cellClosureError(mesh, c));
    return worst;
}
} // namespace

class RectBed : public ::testing::TestWithParam<std::pair<const char*, double>> {};

TEST_P(RectBed, VolumeInletAreaAndClosedCells) {
    const auto [elements, size] = GetParam();
    const Mesh mesh = io::loadMeshFile(kCases / "rect_bed" / "rect_bed.geo", size, elements, false);
    const double volume = 0.15 * 0.15 * 0.7, inletArea = 0.15 * 0.15;
    EXPECT_NEAR(mesh.totalVolume(), volume, 1e-10 * volume);
    EXPECT_NEAR(mesh.patchArea(mesh.findPatch("inlet")), inletArea, 1e-10 * inletArea);
    EXPECT_NEAR(mesh.patchArea(mesh.findPatch("outlet")), inletArea, 1e-10 * inletArea);
    EXPECT_NEAR(mesh.patchArea(mesh.findPatch("walls")), 4 * 0.15 * 0.7, 1e-10 * 0.42);
    EXPECT_LE(maxClosureError(mesh), 1e-12);
    for (CellType t : mesh.cellTypes) ASSERT_EQ(t, std::string(elements) == "hex" ? CellType::Hexa : CellType::Tetra);
}

INSTANTIATE_TEST_SUITE_P(Elements, RectBed,
                         ::testing::Values(std::make_pair("hex", 0.01), std::make_pair("tet", 0.015)));

TEST(PsriColumn, CrossSectionWidthDepthAndVolume) {
    const Mesh mesh = io::loadMeshFile(kCases / "psri_semicircular" / "psri.geo", 0.011, "auto", false);
    const double width = 0.2858, depth = 0.1517, height = 3.0;
    // Circle of radius R whose chord of length `width` lies at distance c from the centre, the column
    // being the larger part of the disc: (width/2)^2 = R^2 - c^2, depth = R + c.
    const double c = (depth * depth - width * width / 4.0) / (2.0 * depth);
    const double radius = depth - c;
    const double cutSegment = radius * radius * std::acos(c / radius) - c * std::sqrt(radius * radius - c * c);
    const double area = std::numbers::pi * radius * radius - cutSegment;
    EXPECT_NEAR(mesh.totalVolume(), area * height, 0.005 * area * height);
    EXPECT_NEAR(mesh.patchArea(mesh.findPatch("inlet")), area, 0.005 * area);
    Vec3 lo = mesh.points.front(), hi = lo;
    for (const Vec3& p : mesh.points) { lo = lo.cwiseMin(p); hi = hi.cwiseMax(p); }
    EXPECT_NEAR(hi.y() - lo.y(), depth, 1e-9);
    EXPECT_NEAR(hi.z() - lo.z(), height, 1e-9);
    // The flat wall is the plane y = lo.y; its width is the chord.
    double flatLo = 1e9, flatHi = -1e9;
    for (const Vec3& p : mesh.points)
        if (std::abs(p.y() - lo.y()) < 1e-12) { flatLo = std::min(flatLo, p.x()); flatHi = std::max(flatHi, p.x()); }
    EXPECT_NEAR(flatHi - flatLo, width, 1e-9);
    EXPECT_LE(maxClosureError(mesh), 1e-12);
}
