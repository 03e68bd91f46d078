// Laminar flow in a square duct: a uniform inflow develops into the fully developed
// profile whose centre-line velocity, from the series solution (White, Viscous Fluid Flow, 3rd ed.,
// Eq. 3-48 and 3-50) for a duct of half-widths b = c, is
//   u_c / U_mean = (16 c^2 / pi^3) sum_i (-1)^((i-1)/2) / i^3 [1 - 1/cosh(i pi b / 2c)]
//                  / ((c^2 / 3) [1 - (192 c / (pi^5 b)) sum_i tanh(i pi b / 2c) / i^5]),  i = 1, 3, 5, ...
// The computed centre-line velocity far downstream must be within 1 %.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "GasTestSupport.hpp"

using namespace cgdem;
using namespace cgdem::gas;

namespace {
double seriesCentreLineRatio() {
    const double pi = 3.14159265358979323846, b = 0.5, c = 0.5;
    double centre = 0.0, flow = 0.0;
    for (int i = 1; i < 200; i += 2) {
        centre += ((i - 1) / 2 % 2 == 0 ? 1.0 : -1.0) / (i * i * i) * (1.0 - 1.0 / std::cosh(i * pi * b / (2 * c)));
        flow += std::tanh(i * pi * b / (2 * c)) / std::pow(i, 5);
    }
    const double uCentre = 16 * c * c / (pi * pi * pi) * centre;           // per G / mu
    const double uMean = c * c / 3.0 * (1.0 - 192 * c / (std::pow(pi, 5) * b) * flow);   // Q / (4 b c) per G / mu
    return uCentre / uMean;
}
} // namespace

// 15 x 15 cells across give 2.0695 against 2.0963 (1.3 %), 21 x 21 give 2.0824 (0.66 %), 25 x 25 give
// 2.0865 (0.47 %): second order. The steady state is reached by SIMPLE iterations with relaxation; the
// PISO march at dt = 0.1 (viscous number mu dt / (rho h^2) ~ 4) does not settle.
TEST(GasSquareDuct, CentreLineVelocityMatchesSeriesSolution) {
    mesh::BoxSpec spec;
    spec.upper = Vec3(1.0, 1.0, 3.0);
    spec.cells = {21, 21, 24};   // odd count: a cell centre sits on the duct axis
    spec.sideNames = {"walls", "walls", "walls", "walls", "inlet", "outlet"};
    auto mesh = test::boxMesh(spec);
    GasSettings settings;
    settings.density = 1.0;
    settings.viscosity = 0.1;   // Re = U D / nu = 10: entrance length ~ (0.6 + 0.056 Re) D ~ 1.2 D
    settings.gravity.setZero();
    settings.pressureSolver.tolerance = 1e-8;
    settings.outerCorrectors = 3;
    settings.velocityRelaxation = 0.7;
    settings.pressureRelaxation = 0.3;
    auto inlet = test::boundaryOf("inlet", BoundaryType::VelocityInlet);
    inlet.normalVelocity = 1.0;
    GasSolver solver = test::makeSolver(mesh, settings, {{"inlet", inlet}, {"outlet", test::boundaryOf("outlet", BoundaryType::PressureOutlet)},
                                                         {"walls", test::boundaryOf("walls", BoundaryType::Wall)}});
    solver.setVelocity([](const Vec3&) { return Vec3(0, 0, 1.0); });
    double change = 1.0;
    int steps = 0;
    for (; steps < 400 && change > 1e-7; ++steps) {
        const VectorField before = solver.state().velocity;
        solver.advance(0.1);
        change = (solver.state().velocity - before).cwiseAbs().maxCoeff();
    }
    ASSERT_LE(change, 1e-7) << "not steady after " << steps << " steps";
    // Axis cell at z ~ 2 (past the entrance length of ~1.2 D, one diameter before the outlet).
    double centre = 0.0;
    for (mesh::Index c = 0; c < mesh->nCells(); ++c) {
        const Vec3& x = mesh->cellCentres[c];
        if (std::abs(x.x() - 0.5) < 1e-9 && std::abs(x.y() - 0.5) < 1e-9 && std::abs(x.z() - 2.0625) < 1e-9) centre = solver.state().velocity(c, 2);
    }
    const double expected = seriesCentreLineRatio() * 1.0;
    std::printf("centre-line u = %.5f, series %.5f (%d steps)\n", centre, expected, steps);
    EXPECT_NEAR(centre, expected, 0.01 * expected);
}
