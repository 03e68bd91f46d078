// Gauss cell gradients (engine/gas/GaussGradient), the gas's pressure force: exact for a linear field on
// skewed, jittered tetrahedra when the skewness correction is given the exact gradient (and off by O(1)
// there without it); blind to the alternating mode of the two prisms of each split hexahedron, which the
// least-squares fit turns into a gradient of the same sign in both (GasPressure.cpp says why that matters);
// the same to the last bit on one and two threads.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>

#include <tbb/global_control.h>

#include "engine/gas/FaceDeltas.hpp"
#include "engine/gas/GaussGradient.hpp"
#include "engine/gas/LeastSquaresGradient.hpp"
#include "mesh/BoxMesh.hpp"
#include "mesh/MeshBuilder.hpp"

using namespace cgdem;
using namespace cgdem::gas;

namespace {

const Vec3 kSlope(1.3, -0.6, 2.2);
double linear(const Vec3& x) { return 0.4 + kSlope.dot(x); }

mesh::Mesh box(mesh::CellType type, int divisions, double jitter) {
    mesh::BoxSpec spec;
    spec.cells = {divisions, divisions, divisions};
    spec.type = type;
    spec.jitter = jitter;
    spec.sideNames = {"box", "box", "box", "box", "box", "box"};
    return mesh::buildMesh(mesh::makeBoxMesh(spec));
}

// Largest |grad - kSlope| over the cells, with exact boundary values and the given skewness gradient.
double linearError(const mesh::Mesh& m, const FaceDeltas& deltas, const VectorField& skewGradient) {
    std::vector<double> cells(m.nCells()), boundary(m.nBoundaryFaces());
    for (mesh::Index c = 0; c < m.nCells(); ++c) cells[c] = linear(m.cellCentres[c]);
    for (mesh::Index b = 0; b < m.nBoundaryFaces(); ++b) boundary[b] = linear(m.faceCentres[m.nInternalFaces + b]);
    VectorField g;
    gaussGradient(m, deltas, cells.data(), boundary.data(), skewGradient, g);
    double error = 0.0;
    for (mesh::Index c = 0; c < m.nCells(); ++c) error = std::max(error, (g.row(c).transpose() - kSlope).norm());
    return error;
}

} // namespace

TEST(GaussGradient, ExactForLinearFieldsOnSkewedTetrahedraWithTheSkewnessCorrection) {
    const mesh::Mesh m = box(mesh::CellType::Tetra, 5, 0.2);
    const FaceDeltas deltas = FaceDeltas::fromMesh(m);
    ASSERT_FALSE(deltas.skew.empty()) << "Kuhn tetrahedra have skewed faces";
    VectorField exact(m.nCells(), 3), zero = VectorField::Zero(m.nCells(), 3);
    for (mesh::Index c = 0; c < m.nCells(); ++c) exact.row(c) = kSlope.transpose();
    const double corrected = linearError(m, deltas, exact), uncorrected = linearError(m, deltas, zero);
    std::printf("linear field on jittered tetrahedra: largest error %.2e corrected, %.3f uncorrected (|grad| %.3f)\n",
                corrected, uncorrected, kSlope.norm());
    EXPECT_LT(corrected, 1e-11 * kSlope.norm());
    // Without the correction the error is a fraction of the gradient itself, whatever the cell size.
    EXPECT_GT(uncorrected, 0.05 * kSlope.norm());
}

TEST(GaussGradient, SplitHexahedraPrismsAndHexahedraStoreNoSkewnessAndAreExact) {
    for (mesh::CellType type : {mesh::CellType::Prism, mesh::CellType::Hexa}) {
        const mesh::Mesh m = box(type, 4, 0.0);
        const FaceDeltas deltas = FaceDeltas::fromMesh(m);
        EXPECT_TRUE(deltas.skew.empty());
        EXPECT_LT(linearError(m, deltas, VectorField()), 1e-11 * kSlope.norm());
    }
}

TEST(GaussGradient, BlindToTheAlternatingModeOfSplitHexahedraWhereLeastSquaresIsNot) {
    const int n = 6;
    const mesh::Mesh m = box(mesh::CellType::Prism, n, 0.0);
    const FaceDeltas deltas = FaceDeltas::fromMesh(m);
    // +1 in the prism below the diagonal of its hexahedron's xy square, -1 in the one above.
    std::vector<double> mode(m.nCells()), boundary(m.nBoundaryFaces());
    for (mesh::Index c = 0; c < m.nCells(); ++c) {
        const Vec3 x = m.cellCentres[c] * n;
        mode[c] = x.x() - std::floor(x.x()) > x.y() - std::floor(x.y()) ? 1.0 : -1.0;
    }
    for (mesh::Index b = 0; b < m.nBoundaryFaces(); ++b) boundary[b] = mode[m.owner[m.nInternalFaces + b]];
    VectorField gauss, leastSquares;
    HessianField hessian;
    gaussGradient(m, deltas, mode.data(), boundary.data(), VectorField(), gauss);
    const LeastSquaresGradient fit(m, deltas, std::vector<char>(m.nBoundaryFaces(), 1), GradientOrder::Quadratic);
    fit.compute(mode.data(), boundary.data(), leastSquares, hessian);
    // Cells clear of the boundary: the mode's amplitude is 1 over a cell size h = 1/n.
    double gaussLargest = 0.0;
    Vec3 leastSquaresMean = Vec3::Zero();
    int interior = 0;
    for (mesh::Index c = 0; c < m.nCells(); ++c) {
        const Vec3& x = m.cellCentres[c];
        if (x.minCoeff() < 2.0 / n || x.maxCoeff() > 1.0 - 2.0 / n) continue;
        gaussLargest = std::max(gaussLargest, gauss.row(c).norm());
        leastSquaresMean += leastSquares.row(c).transpose();
        ++interior;
    }
    ASSERT_GT(interior, 0);
    leastSquaresMean /= interior;
    std::printf("mode +-1 on %d interior prisms (h = 1/%d): Gauss largest %.2e, least-squares mean (%.3f, %.3f, %.3f)\n",
                interior, n, gaussLargest, leastSquaresMean.x(), leastSquaresMean.y(), leastSquaresMean.z());
    EXPECT_LT(gaussLargest, 1e-10 * n);
    // The least-squares answer does not alternate: its mean over both prism kinds is of the mode's size.
    EXPECT_GT(leastSquaresMean.norm(), 0.1 * n);
}

TEST(GaussGradient, BitwiseIndependentOfTheThreadCount) {
    const mesh::Mesh m = box(mesh::CellType::Tetra, 6, 0.25);
    const FaceDeltas deltas = FaceDeltas::fromMesh(m);
    std::vector<double> cells(m.nCells()), boundary(m.nBoundaryFaces());
    for (mesh::Index c = 0; c < m.nCells(); ++c) cells[c] = std::sin(3.0 * m.cellCentres[c].x()) * m.cellCentres[c].y();
    for (mesh::Index b = 0; b < m.nBoundaryFaces(); ++b) boundary[b] = m.faceCentres[m.nInternalFaces + b].z();
    VectorField skewGradient(m.nCells(), 3);
    for (mesh::Index c = 0; c < m.nCells(); ++c) skewGradient.row(c) = m.cellCentres[c].transpose();
    const auto run = [&](int threads) {
        tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);
        VectorField g;
        gaussGradient(m, deltas, cells.data(), boundary.data(), skewGradient, g);
        return g;
    };
    const VectorField one = run(1), two = run(2);
    EXPECT_EQ(0, std::memcmp(one.data(), two.data(), sizeof(double) * one.size()));
}
