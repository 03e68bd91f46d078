// Least-squares cell gradients (engine/gas/LeastSquaresGradient): the quadratic fit reproduces a quadratic
// field's gradient exactly and its face-normal gradients (the viscous and pressure fluxes) exactly on any
// cell shape; the linear fit reproduces only linear fields, and on tetrahedra its face gradients of a
// quadratic field carry an error that does not shrink with the cell size relative to the flux.
#include <gtest/gtest.h>

#include <cmath>

#include "engine/gas/FaceDeltas.hpp"
#include "engine/gas/LeastSquaresGradient.hpp"
#include "mesh/BoxMesh.hpp"
#include "mesh/MeshBuilder.hpp"

using namespace cgdem;
using namespace cgdem::gas;

namespace {

double quadratic(const Vec3& x) {
    return 0.3 + 1.1 * x.x() - 0.7 * x.y() + 0.4 * x.z() + 2.0 * x.x() * x.x() - 1.5 * x.y() * x.z() + 0.8 * x.z() * x.z() +
           0.6 * x.x() * x.y();
}
Vec3 quadraticGradient(const Vec3& x) {
    return Vec3(1.1 + 4.0 * x.x() + 0.6 * x.y(), -0.7 - 1.5 * x.z() + 0.6 * x.x(), 0.4 - 1.5 * x.y() + 1.6 * x.z());
}

struct FaceErrors { double gradient = 0.0, faceFlux = 0.0; };

// Largest cell-gradient error and largest face-normal-gradient error per unit area, relative to |grad|.
FaceErrors errors(mesh::CellType type, int divisions, GradientOrder order) {
    mesh::BoxSpec spec;
    spec.cells = {divisions, divisions, divisions};
    spec.type = type;
    spec.sideNames = {"box", "box", "box", "box", "box", "box"};
    const mesh::Mesh m = mesh::buildMesh(mesh::makeBoxMesh(spec));
    const FaceDeltas deltas = FaceDeltas::fromMesh(m);
    const LeastSquaresGradient gradient(m, deltas, std::vector<char>(m.nBoundaryFaces(), 1), order);
    std::vector<double> cells(m.nCells()), boundary(m.nBoundaryFaces());
    for (mesh::Index c = 0; c < m.nCells(); ++c) cells[c] = quadratic(m.cellCentres[c]);
    for (mesh::Index b = 0; b < m.nBoundaryFaces(); ++b) boundary[b] = quadratic(m.faceCentres[m.nInternalFaces + b]);
    VectorField g;
    HessianField h;
    gradient.compute(cells.data(), boundary.data(), g, h);
    FaceErrors e;
    for (mesh::Index c = 0; c < m.nCells(); ++c)
        e.gradient = std::max(e.gradient, (g.row(c).transpose() - quadraticGradient(m.cellCentres[c])).norm());
    for (mesh::Index f = 0; f < m.nFaces(); ++f) {
        const double neighbourValue = m.isInternal(f) ? cells[m.neighbour[f]] : boundary[f - m.nInternalFaces];
        const double flux = deltas.orthogonal[f] * (neighbourValue - cells[m.owner[f]]) + gradient.faceCorrection(f, g, h);
        const double exact = quadraticGradient(m.faceCentres[f]).dot(m.faceAreas[f]);
        e.faceFlux = std::max(e.faceFlux, std::abs(flux - exact) / m.faceAreas[f].norm());
    }
    return e;
}

} // namespace

TEST(LeastSquaresGradient, QuadraticFitIsExactForQuadraticFieldsOnTetrahedraAndPrisms) {
    for (mesh::CellType type : {mesh::CellType::Tetra, mesh::CellType::Prism, mesh::CellType::Hexa}) {
        const FaceErrors e = errors(type, 5, GradientOrder::Quadratic);
        EXPECT_LT(e.gradient, 1e-9) << static_cast<int>(type);
        EXPECT_LT(e.faceFlux, 1e-9) << static_cast<int>(type);
    }
}

TEST(LeastSquaresGradient, LinearFitLeavesAFirstOrderFaceErrorOnTetrahedra) {
    // The linear fit's face gradient error is O(h) in absolute terms on the Kuhn tetrahedra: halving h
    // halves it (not quarter), the inconsistency the quadratic fit removes.
    const double coarse = errors(mesh::CellType::Tetra, 4, GradientOrder::Linear).faceFlux;
    const double fine = errors(mesh::CellType::Tetra, 8, GradientOrder::Linear).faceFlux;
    EXPECT_GT(coarse, 1e-2);
    EXPECT_GT(fine / coarse, 0.35);
}
