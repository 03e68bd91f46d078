// k and its dissipation rate stay positive and bounded on a bad mesh: a duct of
// jittered Kuhn tetrahedra from boxes of aspect ratio 16 (0.02 x 0.00125 x 0.01 m), air at 5 m/s from a
// uniform inlet into gas at rest (an impulsive start, and a wall-shear layer from the inlet corner), walls
// all round, a time step of Courant number 0.8 on the thin cell direction, 150 steps (3/4 of a
// flow-through time). After every step: every k and e finite and above zero, mu_t below its guard, the gas
// speed below 2 U / eps_min (the jittered cells at the inlet corners accelerate the start-up flow
// locally); over the run, k below U^2 (twice the kinetic energy of the inflow, from which all of k is
// drawn; the inlet k is 1.5 (0.05 U)^2). The same with a voidage that varies from 0.45 to 1 across the
// duct (the eps weighting).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "../verification/GasTestSupport.hpp"

using namespace cgdem;
using namespace cgdem::gas;

namespace {

void runStretchedTetDuct(bool variableVoidage) {
    mesh::BoxSpec spec;
    spec.upper = Vec3(0.2, 0.02, 0.02);
    spec.cells = {10, 16, 2};
    spec.type = mesh::CellType::Tetra;
    spec.jitter = 0.2;
    spec.sideNames = {"inlet", "outlet", "walls", "walls", "walls", "walls"};
    auto mesh = test::boxMesh(spec);
    GasSettings settings;
    settings.gravity.setZero();
    settings.turbulence = TurbulenceModel::RealizableKEpsilon;
    settings.turbulenceLengthScale = 0.0014;
    const double speed = 5.0;
    auto inlet = test::boundaryOf("inlet", BoundaryType::VelocityInlet);
    inlet.normalVelocity = speed;
    GasSolver solver = test::makeSolver(mesh, settings, {{"inlet", inlet}, {"outlet", test::boundaryOf("outlet", BoundaryType::PressureOutlet)},
                                                         {"walls", test::boundaryOf("walls", BoundaryType::Wall)}});
    if (variableVoidage) solver.prescribeVoidage([](const Vec3& x) { return 0.45 + 0.55 * std::abs(x.y() - 0.01) / 0.01; });
    // U dt = 1 mm. (At dt = 1e-3 the laminar solver itself diverges on this mesh once the viscosity is
    // 100 times that of air, mu = 2e-3 Pa s, as mu_t is here: the limit is the gas solver's, not the model's.)
    const double dt = 2e-4;
    long clipped = 0;
    double largestK = 0.0, largestRatio = 0.0, largestSpeed = 0.0;
    const double minVoidage = solver.state().voidage.minCoeff();
    for (int step = 0; step < 150; ++step) {
        solver.advance(dt);
        const TurbulenceStepReport report = solver.advanceTurbulence(dt);
        clipped += report.clippedK + report.clippedDissipation;
        const TurbulenceFields& f = solver.turbulence()->fields();
        ASSERT_TRUE(f.k.allFinite() && f.dissipation.allFinite() && f.turbulentViscosity.allFinite()) << "step " << step;
        ASSERT_GT(f.k.minCoeff(), 0.0) << "step " << step;
        ASSERT_GT(f.dissipation.minCoeff(), 0.0) << "step " << step;
        ASSERT_EQ(report.cappedViscosity, 0) << "step " << step;
        largestK = std::max(largestK, f.k.maxCoeff());
        largestRatio = std::max(largestRatio, f.turbulentViscosity.maxCoeff() / settings.viscosity);
        largestSpeed = std::max(largestSpeed, test::maxSpeed(solver.state()));
        ASSERT_LT(test::maxSpeed(solver.state()), 2.0 * speed / minVoidage) << "step " << step;
    }
    std::printf("%s: largest k = %.4g m2/s2 (1/2 U^2 = %.4g), largest mu_t/mu = %.1f, largest gas speed %.3g m/s, "
                "final %.3g m/s, cells clipped %ld\n",
                variableVoidage ? "variable voidage" : "uniform voidage", largestK, 0.5 * speed * speed, largestRatio,
                largestSpeed, test::maxSpeed(solver.state()), clipped);
    EXPECT_LT(largestK, speed * speed);
    EXPECT_LT(largestRatio, RealizableKEpsilon::kMaxViscosityRatio);
}

} // namespace

TEST(GasTurbulenceBounded, StretchedJitteredTetrahedra) { runStretchedTetDuct(false); }

TEST(GasTurbulenceBounded, StretchedJitteredTetrahedraWithVariableVoidage) { runStretchedTetDuct(true); }
