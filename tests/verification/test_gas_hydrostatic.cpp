// Gas at rest under gravity stays at rest on a jittered tetrahedral mesh: with a
// non-uniform voidage, Model A's -eps grad p + eps rho g balances for the hydrostatic p whatever eps is,
// and the solver must keep |u| < 1e-10 m/s while recovering p = p_out + rho |g| (z_top - z).
#include <gtest/gtest.h>

#include <cmath>

#include "GasTestSupport.hpp"

using namespace cgdem;
using namespace cgdem::gas;

TEST(GasHydrostatic, AtRestOnJitteredTetsWithNonUniformVoidage) {
    mesh::BoxSpec spec;
    spec.upper = Vec3(0.1, 0.1, 0.3);
    spec.cells = {5, 5, 12};
    spec.type = mesh::CellType::Tetra;
    spec.jitter = 0.25;
    spec.sideNames = {"walls", "walls", "walls", "walls", "walls", "outlet"};
    auto mesh = test::boxMesh(spec);
    GasSettings settings;
    settings.density = 1.2;
    settings.viscosity = 1.8e-5;
    settings.gravity = Vec3(0.0, 0.0, -9.81);
    auto outlet = test::boundaryOf("outlet", BoundaryType::PressureOutlet);
    outlet.pressure = 250.0;
    GasSolver solver = test::makeSolver(mesh, settings, {{"walls", test::boundaryOf("walls", BoundaryType::Wall)}, {"outlet", outlet}});
    solver.prescribeVoidage([](const Vec3& x) { return 0.45 + 0.5 * x.z() / 0.3 + 0.03 * std::sin(60.0 * x.x()); });
    for (int step = 0; step < 20; ++step) {
        const GasStepReport report = solver.advance(1e-3);
        ASSERT_TRUE(report.converged) << "step " << step;
        ASSERT_LT(test::maxSpeed(solver.state()), 1e-10) << "step " << step;
    }
    const ScalarField p = solver.staticPressure();
    double worst = 0.0;
    for (mesh::Index c = 0; c < mesh->nCells(); ++c) {
        const double expected = outlet.pressure + settings.density * 9.81 * (0.3 - mesh->cellCentres[c].z());
        worst = std::max(worst, std::abs(p[c] - expected));
    }
    EXPECT_LT(worst, 1e-9 * settings.density * 9.81 * 0.3);
}

TEST(GasHydrostatic, AtRestWithModelB) {
    // Model B carries -(1 - eps) rho g explicitly: at uniform eps the balance is again exact.
    mesh::BoxSpec spec;
    spec.upper = Vec3(0.1, 0.1, 0.3);
    spec.cells = {4, 4, 8};
    spec.type = mesh::CellType::Tetra;
    spec.jitter = 0.2;
    spec.sideNames = {"walls", "walls", "walls", "walls", "walls", "outlet"};
    auto mesh = test::boxMesh(spec);
    GasSettings settings;
    settings.model = MomentumModel::B;
    GasSolver solver = test::makeSolver(mesh, settings, {{"walls", test::boundaryOf("walls", BoundaryType::Wall)},
                                                         {"outlet", test::boundaryOf("outlet", BoundaryType::PressureOutlet)}});
    for (int step = 0; step < 5; ++step) solver.advance(1e-3);
    EXPECT_LT(test::maxSpeed(solver.state()), 1e-10);
}
