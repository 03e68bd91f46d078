// Continuity per step (<= 1e-8 relative) in a developing channel flow whose voidage
// changes in time and space (the d(eps)/dt term of the pressure equation), BDF2 and Euler, hex and
// jittered tets; 1 vs 2 threads give bitwise identical fields; the pressure solves before a step's last
// stop at their residual reduction without changing the step beyond the splitting error, and orthogonal
// hexahedra get no non-orthogonal solve.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstring>

#include <tbb/global_control.h>

#include "GasTestSupport.hpp"

using namespace cgdem;
using namespace cgdem::gas;

namespace {

struct RunResult {
    VectorField velocity;
    ScalarField pressure;
    std::vector<double> flux;
    double worstContinuity = 0.0;        // |net mass imbalance| / boundary flux, worst step
    double worstLocalContinuity = 0.0;   // sum of |cell imbalances| / boundary flux, worst step
    int pressureIterations = 0;
    int pressureSolves = 0;
};

RunResult runChannel(mesh::CellType type, TimeScheme timeScheme, int steps, double pressureReduction = GasSettings{}.pressureReduction) {
    mesh::BoxSpec spec;
    spec.upper = Vec3(0.2, 0.05, 0.05);
    spec.cells = {16, 5, 5};
    spec.type = type;
    spec.jitter = type == mesh::CellType::Tetra ? 0.2 : 0.0;
    spec.sideNames = {"inlet", "outlet", "walls", "walls", "walls", "walls"};
    auto mesh = test::boxMesh(spec);
    GasSettings settings;
    settings.density = 1.2;
    settings.viscosity = 1e-3;
    settings.timeScheme = timeScheme;
    settings.pressureReduction = pressureReduction;
    auto inlet = test::boundaryOf("inlet", BoundaryType::VelocityInlet);
    inlet.velocity = Vector3{0.5, 0.05, 0.0};
    GasSolver solver = test::makeSolver(mesh, settings, {{"inlet", inlet}, {"outlet", test::boundaryOf("outlet", BoundaryType::PressureOutlet)},
                                                         {"walls", test::boundaryOf("walls", BoundaryType::Wall)}});
    RunResult result;
    const double dt = 2e-3;
    // A voidage wave as the coupling would deliver it: cell values only, faces interpolated.
    const auto setVoidage = [&](double t) {
        for (mesh::Index c = 0; c < mesh->nCells(); ++c) {
            const Vec3& x = mesh->cellCentres[c];
            solver.state().voidage[c] = 0.7 + 0.15 * std::sin(30.0 * x.x() - 40.0 * t) * std::cos(20.0 * x.y());
        }
    };
    // The wave is there from the start, as a bed is when the gas starts. From ε = 1 the first step would see
    // d(ε)/dt = −150 /s, a 50 m/s kick (Courant number 10) that the jittered tetrahedra with the cell-gradient
    // velocity update did not survive (10^13 m/s after 15 steps, measured) while continuity still held.
    setVoidage(0.0);
    solver.state().voidageOld = solver.state().voidage;
    solver.state().voidageOldOld = solver.state().voidage;
    for (int step = 0; step < steps; ++step) {
        setVoidage((step + 1) * dt);
        const GasStepReport report = solver.advance(dt);
        EXPECT_TRUE(report.converged) << "step " << step;
        // The wave drives the gas at about (dε/dt) L / ε ≈ 1 m/s on top of the 0.5 m/s inflow.
        EXPECT_LT(test::maxSpeed(solver.state()), 5.0) << "step " << step;
        result.worstContinuity = std::max(result.worstContinuity, report.continuityGlobal);
        result.worstLocalContinuity = std::max(result.worstLocalContinuity, report.continuityLocal);
        result.pressureIterations += report.pressureIterations;
        result.pressureSolves += report.pressureSolves;
    }
    result.velocity = solver.state().velocity;
    result.pressure = solver.state().pressure;
    result.flux = solver.state().flux;
    return result;
}

} // namespace

TEST(GasContinuity, PerStepImbalanceBelow1e8WithChangingVoidage) {
    for (auto type : {mesh::CellType::Hexa, mesh::CellType::Tetra})
        for (auto scheme : {TimeScheme::Euler, TimeScheme::Bdf2}) {
            const RunResult run = runChannel(type, scheme, 15);
            EXPECT_LE(run.worstContinuity, 1e-8) << "type " << static_cast<int>(type) << " scheme " << static_cast<int>(scheme);
            // Cell by cell the imbalance is the pressure solver's residual (tolerance 1e-10 on the 2-norm of b;
            // this sums |r_c| over up to 2 400 cells, up to √N = 49 times the 2-norm). Measured: 6.9e-10 at most
            // (tetrahedra).
            EXPECT_LE(run.worstLocalContinuity, 1e-7) << "type " << static_cast<int>(type) << " scheme " << static_cast<int>(scheme);
            std::printf("continuity: global %.3g, local %.3g\n", run.worstContinuity, run.worstLocalContinuity);
            EXPECT_TRUE(run.velocity.allFinite());
        }
}

TEST(GasDeterminism, OneAndTwoThreadsBitwiseIdentical) {
    RunResult one, two;
    {
        tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 1);
        one = runChannel(mesh::CellType::Tetra, TimeScheme::Bdf2, 8);
    }
    {
        tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 2);
        two = runChannel(mesh::CellType::Tetra, TimeScheme::Bdf2, 8);
    }
    ASSERT_EQ(one.velocity.size(), two.velocity.size());
    EXPECT_EQ(std::memcmp(one.velocity.data(), two.velocity.data(), sizeof(double) * one.velocity.size()), 0);
    EXPECT_EQ(std::memcmp(one.pressure.data(), two.pressure.data(), sizeof(double) * one.pressure.size()), 0);
    EXPECT_EQ(std::memcmp(one.flux.data(), two.flux.data(), sizeof(double) * one.flux.size()), 0);
    EXPECT_EQ(one.pressureIterations, two.pressureIterations);
    EXPECT_GT(one.velocity.cwiseAbs().maxCoeff(), 0.1);   // the flow actually developed
}

TEST(GasPressureSolves, OnlyTheLastSolveOfAStepGoesToTheTolerance) {
    // OpenFOAM's relTol / pFinal: the first corrector's fluxes are replaced by the second's, so its solves may
    // stop at a 200-fold residual reduction (the default). The step then differs from the all-converged one by the PISO
    // splitting error the second corrector leaves, far below the flow, and continuity (the test above, at the
    // default reduction) still holds to the last solve's tolerance.
    for (auto type : {mesh::CellType::Hexa, mesh::CellType::Tetra}) {
        const RunResult exact = runChannel(type, TimeScheme::Euler, 15, 0.0);
        const RunResult reduced = runChannel(type, TimeScheme::Euler, 15, 0.005);
        const double difference = (reduced.velocity - exact.velocity).rowwise().norm().maxCoeff();
        const double speed = exact.velocity.rowwise().norm().maxCoeff();
        std::printf("type %d: pressure iterations %d -> %d, largest velocity difference %.3g of %.3g m/s\n",
                    static_cast<int>(type), exact.pressureIterations, reduced.pressureIterations, difference, speed);
        EXPECT_LT(reduced.pressureIterations, 0.8 * exact.pressureIterations) << "type " << static_cast<int>(type);
        EXPECT_LT(difference, 1e-3 * speed) << "type " << static_cast<int>(type);
    }
}

TEST(GasPressureSolves, NoNonOrthogonalSolveWithoutNonOrthogonalFaces) {
    // Two correctors with one non-orthogonal corrector each (the defaults): four solves per step on jittered
    // tetrahedra, two on a box of hexahedra, whose deferred part k·∇p is zero on every face.
    constexpr int steps = 3;
    EXPECT_EQ(runChannel(mesh::CellType::Hexa, TimeScheme::Euler, steps).pressureSolves, 2 * steps);
    EXPECT_EQ(runChannel(mesh::CellType::Tetra, TimeScheme::Euler, steps).pressureSolves, 4 * steps);
}
