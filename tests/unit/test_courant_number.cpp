// The Courant numbers the gas step is checked by (engine/gas/CourantNumber.hpp), against their closed forms on
// a box of non-cubic hexahedra in uniform flow along z: the cell number is the interstitial speed times dt
// over the cells' depth along the flow, the inlet number the superficial speed times dt over the mean cell size.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "engine/gas/CourantNumber.hpp"
#include "mesh/BoxMesh.hpp"
#include "mesh/MeshBuilder.hpp"

using namespace cgdem;

TEST(CourantNumber, UniformFlowThroughAnisotropicCellsMatchesTheClosedForms) {
    mesh::BoxSpec spec;
    spec.upper = mesh::Vec3(0.1, 0.05, 0.2);
    spec.cells = {10, 5, 40};   // 10 x 10 x 5 mm cells: the flow crosses their 5 mm depth
    const mesh::Mesh m = mesh::buildMesh(mesh::makeBoxMesh(spec));
    const double superficial = 1.3, voidage = 0.5, dt = 1e-3;
    std::vector<double> flux(m.nFaces());
    for (mesh::Index f = 0; f < m.nFaces(); ++f) flux[f] = superficial * m.faceAreas[f].z();   // U_s e_z . S_f
    gas::ScalarField eps = gas::ScalarField::Constant(m.nCells(), voidage);

    const gas::CourantMaximum cell = gas::maxCourantNumber(m, flux, eps, dt);
    EXPECT_NEAR(cell.value, superficial / voidage * dt / 0.005, 1e-12);
    EXPECT_GE(cell.cell, 0);

    gas::GasBoundary boundary;
    boundary.patches.resize(m.patches.size());
    boundary.patches[m.findPatch("zmin")].kind = gas::BoundaryKind::VelocityInlet;
    const gas::CourantMaximum inlet = gas::maxInletCourantNumber(m, boundary, flux, dt);
    EXPECT_NEAR(inlet.value, superficial * dt / std::cbrt(0.01 * 0.01 * 0.005), 1e-12);
    // The outlet's outflow is no inflow: with only the top marked as an inlet there is none.
    gas::GasBoundary top;
    top.patches.resize(m.patches.size());
    top.patches[m.findPatch("zmax")].kind = gas::BoundaryKind::VelocityInlet;
    EXPECT_EQ(gas::maxInletCourantNumber(m, top, flux, dt).value, 0.0);
}
