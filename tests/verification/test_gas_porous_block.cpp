// A porous block with fixed voidage eps and exchange coefficient K filling a slip-walled channel: Model A
// in steady uniform flow reduces to eps dp/dx = -K u with the interstitial u = U / eps, so the pressure
// drops by dP = K U L / eps^2 over a length L (within 0.5 %), and the
// velocity stays uniform. Gravity points against the flow, adding the gas's hydrostatic head. (An embedded block, where K jumps, leaves a local cell-velocity overshoot next
// to the interface with this Rhie-Chow form; see engine/gas/GasPressure.cpp.)
#include <gtest/gtest.h>

#include <cmath>

#include "GasTestSupport.hpp"

using namespace cgdem;
using namespace cgdem::gas;

namespace {

double blockPressureDrop(mesh::CellType type, double jitter, double& maxRelativeSpeedError, double& distance) {
    const double length = 0.3;
    const double eps = 0.6, exchange = 800.0, superficial = 0.1;
    mesh::BoxSpec spec;
    spec.upper = Vec3(length, 0.05, 0.05);
    spec.cells = {30, 3, 3};
    spec.type = type;
    spec.jitter = jitter;
    spec.sideNames = {"inlet", "outlet", "sides", "sides", "sides", "sides"};
    auto mesh = test::boxMesh(spec);
    GasSettings settings;
    settings.density = 1.2;
    settings.viscosity = 1.8e-5;
    settings.gravity = Vec3(-9.81, 0.0, 0.0);   // the channel stands upright: flow against gravity
    auto inlet = test::boundaryOf("inlet", BoundaryType::VelocityInlet);
    inlet.normalVelocity = superficial;
    GasSolver solver = test::makeSolver(mesh, settings, {{"inlet", inlet}, {"outlet", test::boundaryOf("outlet", BoundaryType::PressureOutlet)},
                                                         {"sides", test::boundaryOf("sides", BoundaryType::SlipWall)}});
    solver.prescribeVoidage([&](const Vec3&) { return eps; });
    solver.setVelocity([&](const Vec3&) { return Vec3(superficial / eps, 0.0, 0.0); });
    GasState& state = solver.state();
    for (mesh::Index c = 0; c < mesh->nCells(); ++c) {
        state.exchangeCoefficient[c] = exchange;
    }
    for (int step = 0; step < 30; ++step) {
        const GasStepReport report = solver.advance(0.02);
        EXPECT_TRUE(report.converged);
    }
    maxRelativeSpeedError = 0.0;
    for (mesh::Index c = 0; c < mesh->nCells(); ++c)
        maxRelativeSpeedError = std::max(maxRelativeSpeedError,
                                         (state.velocity.row(c).transpose() - Vec3(superficial / eps, 0, 0)).norm() / (superficial / eps));
    // Pressure difference between the cell slabs next to inlet and outlet, against the closed form over
    // the distance of their centres.
    const ScalarField p = solver.staticPressure();
    double upstream = 0.0, downstream = 0.0, upVolume = 0.0, downVolume = 0.0, xUp = 0.0, xDown = 0.0;
    for (mesh::Index c = 0; c < mesh->nCells(); ++c) {
        const double x = mesh->cellCentres[c].x(), v = mesh->cellVolumes[c];
        if (x < 0.01) { upstream += p[c] * v; upVolume += v; xUp += x * v; }
        if (x > length - 0.01) { downstream += p[c] * v; downVolume += v; xDown += x * v; }
    }
    distance = xDown / downVolume - xUp / upVolume;
    return upstream / upVolume - downstream / downVolume;
}

} // namespace

TEST(GasPorousBlock, PressureDropMatchesKULOverEpsSquared) {
    for (auto [type, name] : {std::pair{mesh::CellType::Hexa, "hex"}, std::pair{mesh::CellType::Tetra, "tet"},
                              std::pair{mesh::CellType::Prism, "prism"}}) {
        double speedError = 0.0, distance = 0.0;
        const double drop = blockPressureDrop(type, 0.0, speedError, distance);
        // eps dp/dx = -K u + eps rho g_x
        const double expected = (800.0 * 0.1 / (0.6 * 0.6) + 1.2 * 9.81) * distance;
        EXPECT_NEAR(drop, expected, 0.005 * expected) << name;
        EXPECT_LT(speedError, 1e-6) << name;
    }
}
