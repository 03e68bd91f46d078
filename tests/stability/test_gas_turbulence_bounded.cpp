// k and its dissipation rate stay positive and bounded on a bad mesh (VALIDATION.md section 5): a duct of
// jittered Kuhn tetrahedra from boxes of aspect ratio 16 (0.02 x 0.00125 x 0.01 m), air at 5 m/s from a
// uniform inlet (a wall-shear layer starting at the inlet corner), walls all round, a time step of
// Courant number ~ 4 on the thin cell direction. After every step: every k and e finite and above zero,
// k below the kinetic energy of the inflow (1/2 U^2 times a factor 2 of margin; the inlet k is 1.5 (0.05
// U)^2, and no source can lift k above the mean-flow energy it draws from), mu_t below its guard, the gas
// speed below 3 U. The same with a voidage that varies from 0.45 to 1 across the duct (the eps weighting).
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
    auto inlet = test::boundaryOf("inlet", "velocity_inlet");
    inlet.normalVelocity = speed;
    GasSolver solver = test::makeSolver(mesh, settings, {{"inlet", inlet}, {"outlet", test::boundaryOf("outlet", "pressure_outlet")},
                                                         {"walls", test::boundaryOf("walls", "wall")}});
    if (variableVoidage) solver.prescribeVoidage([](const Vec3& x) { return 0.45 + 0.55 * std::abs(x.y() - 0.01) / 0.01; });
    const double dt = 1e-3;   // U dt = 5 mm: 4 thin cells, a quarter of a long one
    long clipped = 0;
    double largestK = 0.0, largestRatio = 0.0;
    for (int step = 0; step < 60; ++step) {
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
        ASSERT_LT(test::maxSpeed(solver.state()), 3.0 * speed) << "step " << step;
    }
    std::printf("%s: largest k = %.4g m2/s2 (1/2 U^2 = %.4g), largest mu_t/mu = %.1f, cells clipped %ld\n",
                variableVoidage ? "variable voidage" : "uniform voidage", largestK, 0.5 * speed * speed, largestRatio, clipped);
    EXPECT_LT(largestK, speed * speed);
    EXPECT_LT(largestRatio, RealizableKEpsilon::kMaxViscosityRatio);
}

} // namespace

TEST(GasTurbulenceBounded, StretchedJitteredTetrahedra) { runStretchedTetDuct(false); }

TEST(GasTurbulenceBounded, StretchedJitteredTetrahedraWithVariableVoidage) { runStretchedTetDuct(true); }
