// The gas velocity at a parcel reconstructed from its cell (engine/coupling/GasVelocityReconstruction):
// a linear field is reproduced exactly at arbitrary positions inside every interior cell of a hexahedral
// and a tetrahedral mesh (the least-squares gradient is exact for linear fields, and an interior cell lies
// inside the hull of its vertex neighbours' centres, so the clip stays inactive); next to a wall, and for a
// field with a jump, the value stays inside the range of the cell values around the cell.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "engine/coupling/GasVelocityReconstruction.hpp"
#include "mesh/BoxMesh.hpp"
#include "mesh/MeshBuilder.hpp"

using namespace cgdem;
using coupling::GasVelocityReconstruction;
using mesh::Vec3;

namespace {

mesh::Mesh boxMesh(mesh::CellType type, int n) {
    mesh::BoxSpec spec;
    spec.lower = Vec3(-0.02, 0.01, 0.0);
    spec.upper = Vec3(0.03, 0.05, 0.06);
    spec.cells = {n, n, n + 1};
    spec.type = type;
    return mesh::buildMesh(mesh::makeBoxMesh(spec));
}

// u = a + G x with every entry of G non-zero (shear, strain and rotation).
Vec3 linear(const Vec3& x) {
    Eigen::Matrix3d g;
    g << 3.0, -1.5, 2.2, 0.7, -4.0, 1.1, -2.5, 0.9, 5.0;
    return Vec3(0.4, -0.3, 1.2) + g * x;
}

gas::VectorField sample(const mesh::Mesh& m, Vec3 (*field)(const Vec3&)) {
    gas::VectorField u(m.nCells(), 3);
    for (mesh::Index c = 0; c < m.nCells(); ++c) u.row(c) = field(m.cellCentres[c]).transpose();
    return u;
}

// A random point of the (convex) cell: a random convex combination of its vertices.
Vec3 randomPointIn(const mesh::Mesh& m, mesh::Index c, std::mt19937& rng) {
    std::uniform_real_distribution<double> u(0.0, 1.0);
    Vec3 x = Vec3::Zero();
    double total = 0.0;
    for (mesh::Index k = m.cellPointOffsets[c]; k < m.cellPointOffsets[c + 1]; ++k) {
        const double w = std::pow(u(rng), 4);   // skewed weights reach towards the vertices
        x += w * m.points[m.cellPoints[k]];
        total += w;
    }
    return x / total;
}

// Points on the box boundary.
std::vector<char> boundaryPoints(const mesh::Mesh& m) {
    std::vector<char> onBoundary(m.nPoints(), 0);
    for (mesh::Index f = m.nInternalFaces; f < m.nFaces(); ++f)
        for (mesh::Index k = m.facePointOffsets[f]; k < m.facePointOffsets[f + 1]; ++k) onBoundary[m.facePoints[k]] = 1;
    return onBoundary;
}

bool touchesBoundary(const mesh::Mesh& m, mesh::Index c, const std::vector<char>& onBoundary) {
    for (mesh::Index k = m.cellPointOffsets[c]; k < m.cellPointOffsets[c + 1]; ++k)
        if (onBoundary[m.cellPoints[k]]) return true;
    return false;
}

void expectLinearReproduced(mesh::CellType type, int n) {
    const mesh::Mesh m = boxMesh(type, n);
    GasVelocityReconstruction reconstruction(m);
    reconstruction.update(sample(m, linear));
    const auto onBoundary = boundaryPoints(m);
    std::mt19937 rng(7);
    double worst = 0.0;
    long interior = 0;
    for (mesh::Index c = 0; c < m.nCells(); ++c) {
        if (touchesBoundary(m, c, onBoundary)) continue;
        ++interior;
        for (int k = 0; k < 8; ++k) {
            const Vec3 x = randomPointIn(m, c, rng), exact = linear(x);
            worst = std::max(worst, (reconstruction.at(c, x) - exact).norm() / exact.norm());
        }
        // Also at the vertices themselves, the farthest points from the centre.
        for (mesh::Index k = m.cellPointOffsets[c]; k < m.cellPointOffsets[c + 1]; ++k) {
            const Vec3& x = m.points[m.cellPoints[k]];
            worst = std::max(worst, (reconstruction.at(c, x) - linear(x)).norm() / linear(x).norm());
        }
    }
    ASSERT_GT(interior, 10) << "the mesh has interior cells";
    EXPECT_LT(worst, 1e-12) << interior << " interior cells";
}

} // namespace

TEST(GasVelocityReconstruction, LinearFieldExactInInteriorHexahedra) { expectLinearReproduced(mesh::CellType::Hexa, 6); }
TEST(GasVelocityReconstruction, LinearFieldExactInInteriorTetrahedra) { expectLinearReproduced(mesh::CellType::Tetra, 5); }

// Cells at a wall: the clip bounds are the min/max over the cell and its vertex neighbours, every
// reconstructed value lies within them, and at the wall-side vertices of a linear field the extrapolation
// exceeds them somewhere (so the clip is what keeps the value bounded).
TEST(GasVelocityReconstruction, BoundedAtAWall) {
    for (auto type : {mesh::CellType::Hexa, mesh::CellType::Tetra}) {
        const mesh::Mesh m = boxMesh(type, 4);
        const gas::VectorField u = sample(m, linear);
        GasVelocityReconstruction reconstruction(m);
        reconstruction.update(u);
        const auto onBoundary = boundaryPoints(m);
        std::mt19937 rng(3);
        long clipped = 0;
        for (mesh::Index c = 0; c < m.nCells(); ++c) {
            if (!touchesBoundary(m, c, onBoundary)) continue;
            Vec3 lo = u.row(c).transpose(), hi = lo;
            for (mesh::Index k : reconstruction.vertexNeighbours(c)) {
                lo = lo.cwiseMin(u.row(k).transpose());
                hi = hi.cwiseMax(u.row(k).transpose());
            }
            ASSERT_EQ(Vec3(reconstruction.lower().row(c).transpose()), lo);
            ASSERT_EQ(Vec3(reconstruction.upper().row(c).transpose()), hi);
            std::vector<Vec3> points;
            for (int k = 0; k < 4; ++k) points.push_back(randomPointIn(m, c, rng));
            for (mesh::Index k = m.cellPointOffsets[c]; k < m.cellPointOffsets[c + 1]; ++k) points.push_back(m.points[m.cellPoints[k]]);
            for (const Vec3& x : points) {
                const Vec3 v = reconstruction.at(c, x), raw = reconstruction.unclipped(c, x);
                for (int i = 0; i < 3; ++i) {
                    ASSERT_GE(v[i], lo[i]);
                    ASSERT_LE(v[i], hi[i]);
                }
                clipped += (raw - v).norm() > 1e-9 * raw.norm();
            }
        }
        EXPECT_GT(clipped, 0) << "some wall-side extrapolation needs the clip";
    }
}

// A jump (a no-slip wall layer under a plug flow): the reconstruction never undershoots zero nor
// overshoots the plug speed, anywhere, although the unclipped one does.
TEST(GasVelocityReconstruction, NoNewExtremaAtAJump) {
    for (auto type : {mesh::CellType::Hexa, mesh::CellType::Tetra}) {
        const mesh::Mesh m = boxMesh(type, 5);
        gas::VectorField u(m.nCells(), 3);
        for (mesh::Index c = 0; c < m.nCells(); ++c) u.row(c) << (m.cellCentres[c].z() < 0.015 ? 0.0 : 2.0), 0.0, 0.0;
        GasVelocityReconstruction reconstruction(m);
        reconstruction.update(u);
        std::mt19937 rng(5);
        double lowest = 1e9, highest = -1e9, rawLowest = 1e9, rawHighest = -1e9;
        for (mesh::Index c = 0; c < m.nCells(); ++c)
            for (int k = 0; k < 6; ++k) {
                const Vec3 x = randomPointIn(m, c, rng);
                lowest = std::min(lowest, reconstruction.at(c, x).x());
                highest = std::max(highest, reconstruction.at(c, x).x());
                rawLowest = std::min(rawLowest, reconstruction.unclipped(c, x).x());
                rawHighest = std::max(rawHighest, reconstruction.unclipped(c, x).x());
            }
        EXPECT_GE(lowest, 0.0);
        EXPECT_LE(highest, 2.0);
        EXPECT_LT(rawLowest, -1e-3) << "the unclipped extrapolation undershoots";
        EXPECT_GT(rawHighest, 2.0 + 1e-3) << "and overshoots";
    }
}
