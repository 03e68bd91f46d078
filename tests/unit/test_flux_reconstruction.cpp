// FluxReconstruction (fvc::reconstruct): the cell vector of face fluxes is exact for the fluxes of a
// uniform vector on hexahedra, tetrahedra and prisms, regular and jittered (to rounding), and on a
// regular hex grid it is the face-average of a linear field (second order there).
#include <gtest/gtest.h>

#include <cmath>

#include "engine/gas/FluxReconstruction.hpp"
#include "mesh/BoxMesh.hpp"
#include "mesh/MeshBuilder.hpp"

using namespace cgdem;

namespace {
mesh::Mesh boxOf(mesh::CellType type, double jitter) {
    mesh::BoxSpec spec;
    spec.cells = {4, 3, 5};
    spec.upper = mesh::Vec3(0.04, 0.03, 0.05);
    spec.type = type;
    spec.jitter = jitter;
    return mesh::buildMesh(mesh::makeBoxMesh(spec));
}
} // namespace

TEST(FluxReconstruction, UniformVectorIsExactOnEveryCellType) {
    const gas::Vec3 v(0.3, -1.7, 2.5);
    for (const mesh::CellType type : {mesh::CellType::Hexa, mesh::CellType::Tetra, mesh::CellType::Prism})
        for (const double jitter : {0.0, 0.25}) {
            const mesh::Mesh m = boxOf(type, jitter);
            std::vector<double> flux(static_cast<std::size_t>(m.nFaces()));
            for (mesh::Index f = 0; f < m.nFaces(); ++f) flux[static_cast<std::size_t>(f)] = v.dot(m.faceAreas[f]);
            gas::VectorField out;
            gas::FluxReconstruction(m).reconstruct(flux, out);
            double worst = 0.0;
            for (mesh::Index c = 0; c < m.nCells(); ++c) worst = std::max(worst, (out.row(c).transpose() - v).norm());
            EXPECT_LT(worst, 1e-12 * v.norm()) << "cell type " << static_cast<int>(type) << ", jitter " << jitter;
        }
}

TEST(FluxReconstruction, LinearFieldOnRegularHexahedraIsExactAtTheCentre) {
    // v(x) = A x: on a regular hexahedron the opposite faces' fluxes average to v at the centre.
    const mesh::Mesh m = boxOf(mesh::CellType::Hexa, 0.0);
    Eigen::Matrix3d a;
    a << 1.0, 2.0, -0.5, 0.3, -1.0, 4.0, 2.0, 0.1, 0.7;
    std::vector<double> flux(static_cast<std::size_t>(m.nFaces()));
    for (mesh::Index f = 0; f < m.nFaces(); ++f) flux[static_cast<std::size_t>(f)] = (a * m.faceCentres[f]).dot(m.faceAreas[f]);
    gas::VectorField out;
    gas::FluxReconstruction(m).reconstruct(flux, out);
    for (mesh::Index c = 0; c < m.nCells(); ++c)
        EXPECT_LT((out.row(c).transpose() - a * m.cellCentres[c]).norm(), 1e-12) << "cell " << c;
}
