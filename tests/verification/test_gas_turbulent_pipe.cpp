// Fully developed turbulent flow in a circular pipe with the realizable k–epsilon model and standard wall
// functions, the pipe counterpart of test_gas_turbulent_channel.cpp. The pipe is
// tests/verification/meshes/pipe.geo, meshed through the project's gmsh path (io::loadMeshFile): D = 1 m,
// 6 m long, an O-grid cross-section (a wall ring of uniform radial spacing around a square-and-four-blocks
// core, 32 cells around) extruded in 12 hexahedral layers. There are no periodic boundaries, so each inlet
// face takes (u, k, e) of the cell at the same place of the section in the layer at x = 4.25 m of the
// previous step (recycling), u scaled to the bulk velocity U_b: the steady state is the fully developed flow
// over the whole pipe (measured: the layer-mean pressure falls linearly, and the peak velocity of the
// layers agrees to 1e-5 but in the last two before the outlet, within 5e-4). The axial momentum balance gives the wall shear stress from the pressure gradient,
// tau_w = -(dp/dx) D_h / 4, and the Darcy friction factor f = (-dp/dx) D_h / (rho U_b^2 / 2), Re = U_b D_h / nu,
// with D_h = 4 A / P of the mesh (its wall is a 32-sided polygon, D_h 0.5 % below D), is compared with
//   Blasius (1913, Mitt. Forschungsarb. Ing.-Wes. 131): f = 0.316 Re^(-1/4), for Re up to about 1e5, and
//   Colebrook (1939, J. Inst. Civ. Eng. 11:133) for a smooth pipe: 1 / sqrt(f) = -2 log10(2.51 / (Re sqrt(f))).
// The mean velocity of the cells in the log region (30 < y+, y < 0.2 R, y the distance to the nearest wall
// face plane as the wall function measures it) must follow u+ = ln(E y+) / kappa within 5 %, with
// u_tau = sqrt(tau_w / rho) from the same pressure gradient; k and e must stay positive.
//
// convergedModelPipe below solves the same model equations for the same wall-function conditions without
// discretisation error (the radial 1D problem in wall units, 400 stretched cells, cylindrical diffusion),
// as convergedModelChannel does for the channel, to separate model error from discretisation error.
//
// Measured, pipe.geo size -> first cell y+ -> f against Blasius / Colebrook for the finite volume, the
// same for the converged model at R+ = 313 (Re = 1e4) or 2362 (Re = 1e5), and the finite volume against
// the converged model; log-law error of the finite volume. The enabled cases are 0.15 m and 0.03 m:
//   Re = 1e4 (Re_tau 309-316): 0.11 m y+ 33 +0.9 / +3.2 %, model -0.7 / +1.7 %, FV/model +1.5 %, log 6.2 %;
//        0.125 m y+ 38 +0.3 / +2.6 %, model +0.4 / +2.7 %, -0.2 %, log 5.5 %;
//        0.15 m y+ 44 -0.8 / +1.5 %, model +1.7 / +4.1 %, -2.9 %, log 4.6 %;
//        0.167 m y+ 48 -3.1 / -0.9 %, model +2.5 / +4.8 %, -5.9 %, log 3.9 %;
//        0.25 m y+ 69 -1.6 / +0.7 %, model +5.1 / +7.5 %, -7.2 %, no cell in the log region below 0.2 R.
//   Re = 1e5 (Re_tau 2355-2369): 0.02 m y+ 47 +1.0 / -0.2 %, model -4.7 / -6.0 %, FV/model +6.8 %, log 5.3 %;
//        0.03 m y+ 70 +0.5 / -0.8 %, model -3.4 / -4.7 %, +4.6 %, log 3.7 %;
//        0.04 m y+ 93 +0.1 / -1.1 %, model -2.5 / -3.7 %, +3.1 %, log 2.9 %;
//        0.05 m y+ 116 -0.1 / -1.4 %, model -1.7 / -2.9 %, +1.9 %, log 2.2 %.
// So the finite volume is within 5 % of both correlations at both Re for every first-cell y+ from 33 to 116,
// and the log-law check passes from y+ 44 (Re = 1e4) and 70 (Re = 1e5). Two cautions. At Re = 1e5 the
// converged model itself is 3.4 % (Blasius) and 4.7 % (Colebrook) low at y+ 70 — in the pipe, as in the
// channel, the realizable model with standard wall functions under-predicts the friction at high Re and
// small y+ — and the finite volume lands closer to the correlations because its discretisation adds
// +4.6 %; with 16 instead of 8 cells per quarter of the circumference (tried, not kept: 12 288 cells,
// 14 min) f falls to 0.01740 (-2.1 / -3.3 %), about +2 % above the model, but the run had not reached a
// steady state after 3000 steps (change 9e-2), so that figure is indicative only. At Re = 1e4 the
// model is within 5 % of both correlations for y+ up to about 48, and the finite volume lies 3 % below it
// at y+ 44 (two cells in the wall ring). Compared with the channel (Dean's C_f = 0.073 Re^(-1/4), the
// converged model 6.6-7.3 % low) the pipe correlations ask for 8 % more friction at the same Re
// (Blasius' f / 4 = 0.079 Re^(-1/4)), and the converged model comes closer to them in the pipe (-3.4 % of
// Blasius at Re = 1e5, y+ 70, against -6.6 % of Dean in the channel at y+ 68), in part because the log
// law integrated over the disc gives a bulk u+ 1 / (2 kappa) lower than over the half channel at R+ = h+.
// The enabled tests hold f to 5 % of both correlations, the log law to 5 %, the converged model to 5 % of
// both correlations, and the finite volume to 5 % (Re = 1e4) and 6 % (Re = 1e5) of the converged model.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <memory>
#include <numbers>
#include <utility>
#include <vector>

#include "GasTestSupport.hpp"
#include "WallFlowSupport.hpp"
#include "engine/gas/RealizableKEpsilon.hpp"
#include "engine/gas/WallFunctions.hpp"
#include "io/CaseMesh.hpp"

using namespace cgdem;
using namespace cgdem::gas;

namespace {

const char* const kPipeGeometry = CGDEM_SOURCE_DIR "/tests/verification/meshes/pipe.geo";
constexpr double kPipeLength = 6.0;   // [m], as pipe.geo builds it: 12 layers of 0.5 m along x
constexpr double kLayer = 0.5;

struct PipeResult {
    double frictionFactor = 0.0;      // Darcy, from the developed pressure gradient
    double reynolds = 0.0;            // U_b D_h / nu
    double frictionReynolds = 0.0;    // Re_tau = u_tau (D_h / 2) / nu
    double firstCellYPlus = 0.0;
    double worstLogLawError = 0.0;    // max |u+ - u+_log| / u+_log over the log-region cells
    int logLawCells = 0;
    double minK = 0.0, minDissipation = 0.0;
    int steps = 0;
    double change = 0.0;
};

// radialCell: the radial cell edge of pipe.geo's wall ring [m]; the wall-adjacent cell centres lie at
// half of it from the wall.
PipeResult runPipe(double reynolds, double radialCell) {
    auto mesh = std::make_shared<const mesh::Mesh>(io::loadMeshFile(kPipeGeometry, radialCell, "auto", true));
    // The hydraulic diameter of the mesh (its wall is a 32-sided polygon): 4 A / P.
    const int inletPatch = mesh->findPatch("inlet"), wallPatch = mesh->findPatch("wall");
    const double area = mesh->patchArea(inletPatch), perimeter = mesh->patchArea(wallPatch) / kPipeLength;
    const double diameter = 4.0 * area / perimeter, bulk = 1.0, rho = 1.0;
    const double mu = rho * bulk * diameter / reynolds;
    GasSettings settings;
    settings.density = rho;
    settings.viscosity = mu;
    settings.gravity.setZero();
    settings.turbulence = TurbulenceModel::RealizableKEpsilon;
    settings.turbulenceIntensity = 0.05;
    settings.turbulenceLengthScale = 0.07 * diameter;
    settings.pressureSolver.tolerance = 1e-8;
    auto inlet = test::boundaryOf("inlet", BoundaryType::VelocityInlet);
    inlet.normalVelocity = bulk;
    GasSolver solver = test::makeSolver(mesh, settings,
                                        {{"inlet", inlet}, {"outlet", test::boundaryOf("outlet", BoundaryType::PressureOutlet)},
                                         {"wall", test::boundaryOf("wall", BoundaryType::Wall)}});
    solver.setVelocity([&](const Vec3&) { return Vec3(bulk, 0, 0); });
    auto layerCells = [&](double xCentre) {
        std::vector<mesh::Index> cells;
        for (mesh::Index c = 0; c < mesh->nCells(); ++c)
            if (std::abs(mesh->cellCentres[c].x() - xCentre) < 0.25 * kLayer) cells.push_back(c);
        return cells;
    };
    // No periodic boundaries: each inlet face takes (u, k, e) of the cell of the layer at x = 4.25 m with
    // the same place in the cross-section (pipe.geo extrudes one section), from the previous step (the
    // recycling of Lund, Wu & Squires 1998, here of a steady profile), u scaled to the bulk velocity.
    const std::vector<mesh::Index> sample = layerCells(4.25);
    struct Profile { std::vector<double> u, k, dissipation; };
    auto recycled = std::make_shared<Profile>();
    recycled->u.assign(sample.size(), bulk);
    recycled->k.assign(sample.size(), solver.turbulence()->fields().k[0]);
    recycled->dissipation.assign(sample.size(), solver.turbulence()->fields().dissipation[0]);
    auto slotOf = std::make_shared<std::map<std::pair<double, double>, std::size_t>>();
    const mesh::Patch& inletFaces = mesh->patches[inletPatch];
    for (mesh::Index f = inletFaces.start; f < inletFaces.start + inletFaces.size; ++f) {
        const Vec3& x = mesh->faceCentres[f];
        std::size_t nearest = 0;
        double best = std::numeric_limits<double>::max();
        for (std::size_t i = 0; i < sample.size(); ++i) {
            const Vec3& y = mesh->cellCentres[sample[i]];
            const double d = std::hypot(x.y() - y.y(), x.z() - y.z());
            if (d < best) { best = d; nearest = i; }
        }
        EXPECT_LT(best, 1e-9) << "the sample layer is not the inlet section extruded";
        (*slotOf)[{x.y(), x.z()}] = nearest;
    }
    PatchCondition& condition = solver.boundary().patches[inletPatch];
    condition.velocityProfile = [recycled, slotOf](const Vec3& x) {
        return Vec3(recycled->u[slotOf->at({x.y(), x.z()})], 0, 0);
    };
    condition.turbulenceProfile = [recycled, slotOf](const Vec3& x) {
        const std::size_t i = slotOf->at({x.y(), x.z()});
        return std::array<double, 2>{recycled->k[i], recycled->dissipation[i]};
    };
    PipeResult result;
    const double dt = 0.5 * kLayer / bulk;
    for (; result.steps < 3000; ++result.steps) {
        const VectorField before = solver.state().velocity;
        solver.advance(dt);
        solver.advanceTurbulence(dt);
        double flow = 0.0, sampleArea = 0.0;
        for (std::size_t i = 0; i < sample.size(); ++i) {
            const mesh::Index c = sample[i];
            recycled->u[i] = solver.state().velocity(c, 0);
            recycled->k[i] = solver.turbulence()->fields().k[c];
            recycled->dissipation[i] = solver.turbulence()->fields().dissipation[c];
            flow += recycled->u[i] * mesh->cellVolumes[c];
            sampleArea += mesh->cellVolumes[c];
        }
        for (double& u : recycled->u) u *= bulk * sampleArea / flow;
        result.change = (solver.state().velocity - before).cwiseAbs().maxCoeff() / bulk;
        if (result.steps > 50 && result.change < 1e-7) break;
    }
    // Least-squares slope of the cell pressures against x over 1 m < x < 4.5 m (clear of inlet and outlet).
    const double slope = test::pressureSlope(*mesh, solver.staticPressure(), 1.0, 4.5);
    result.frictionFactor = -slope * diameter / (0.5 * rho * bulk * bulk);
    const double tauWall = -slope * diameter / 4.0;   // the axial momentum balance: -dp/dx A = tau_w P
    const double uTau = std::sqrt(tauWall / rho), nu = mu / rho;
    result.reynolds = bulk * diameter / nu;
    result.frictionReynolds = uTau * 0.5 * diameter / nu;
    // Log law in the layer at x = 3.25 m; the wall distance of a cell is that to the nearest wall-face
    // plane (the polygon is convex), as the wall function measures it.
    const mesh::Patch& wallFaces = mesh->patches[wallPatch];
    double firstY = std::numeric_limits<double>::max();
    for (mesh::Index c : layerCells(3.25)) {
        const Vec3& x = mesh->cellCentres[c];
        double y = std::numeric_limits<double>::max();
        for (mesh::Index f = wallFaces.start; f < wallFaces.start + wallFaces.size; ++f) {
            if (std::abs(mesh->faceCentres[f].x() - x.x()) > 0.25 * kLayer) continue;
            y = std::min(y, (mesh->faceCentres[f] - x).dot(mesh->faceAreas[f].normalized()));
        }
        firstY = std::min(firstY, y);
        const double yPlus = y * uTau / nu, uPlus = solver.state().velocity(c, 0) / uTau;
        if (yPlus < 30.0 || y > 0.2 * 0.5 * diameter) continue;
        const double logLaw = std::log(wall::kLogLawE * yPlus) / wall::kKappa;
        result.worstLogLawError = std::max(result.worstLogLawError, std::abs(uPlus - logLaw) / logLaw);
        ++result.logLawCells;
    }
    result.firstCellYPlus = firstY * uTau / nu;
    result.minK = solver.turbulence()->fields().k.minCoeff();
    result.minDissipation = solver.turbulence()->fields().dissipation.minCoeff();
    return result;
}

// The grid-converged solution of the same model equations for the same wall-function conditions: the
// fully developed pipe in wall units (u_tau = nu = 1, radius R+ = Re_tau) on y0+ < y+ < R+ (y+ from the
// wall, r+ = R+ - y+), y0+ the centre of the wall-adjacent cell, where the standard wall functions give
// k+ = Cmu^(-1/2) and e+ = 1 / (kappa y0+) (Dirichlet) and u+ = ln(E y0+) / kappa; symmetry on the axis.
// The total stress is (1 + nu_t+) du+/dy+ = r+/R+ = 1 - y+/R+ (the axial momentum balance of the disc of
// radius r), and k and e follow the realizable model of RealizableKEpsilon.hpp for this pure shear
// (S = |du/dy|, W = 0, so As = sqrt(6) cos(pi/6) and Cmu = 1 / (A0 + As k S / e)), with the cylindrical
// diffusion (1/r) d/dr(r (1 + nu_t+ / sigma) dphi/dr), on 400 cells stretched geometrically from y0+ to
// R+. The bulk velocity U_b+ = (2 / R+^2) int u+ r+ dy+ takes the law of the wall (u+ = y+ below 11.225,
// the log law above) from the wall to y0+; f = 8 / U_b+^2 and Re = 2 R+ U_b+.
struct ConvergedPipe {
    double bulkPlus = 0.0, reynolds = 0.0, frictionFactor = 0.0;
    double change = 0.0;
};

ConvergedPipe convergedModelPipe(double rPlus, double y0Plus, int n = 400) {
    const auto radius = [rPlus](double y) { return rPlus - y; };
    const test::WallLayerProfile profile =
        test::convergedWallLayer(rPlus, y0Plus, n, radius, [rPlus](double y) { return 1.0 - y / rPlus; });
    ConvergedPipe result;
    result.change = profile.change;
    // The bulk: trapezoidal in u+ r+ over the cell centres from y0+, the law of the wall below y0+.
    double y = y0Plus, u = std::log(wall::kLogLawE * y0Plus) / wall::kKappa;
    double integral = test::innerLayerIntegral(y0Plus, radius);
    for (std::size_t i = 0; i < profile.y.size(); ++i) {
        integral += 0.5 * (u * radius(y) + profile.u[i] * radius(profile.y[i])) * (profile.y[i] - y);
        y = profile.y[i]; u = profile.u[i];
    }
    integral += u * 0.5 * radius(y) * radius(y);   // the axis cell: u flat over the last half cell
    result.bulkPlus = 2.0 * integral / (rPlus * rPlus);
    result.reynolds = 2.0 * rPlus * result.bulkPlus;
    result.frictionFactor = 8.0 / (result.bulkPlus * result.bulkPlus);
    return result;
}

double blasius(double reynolds) { return 0.316 * std::pow(reynolds, -0.25); }

// Colebrook (1939) for a smooth pipe, 1 / sqrt(f) = -2 log10(2.51 / (Re sqrt(f))), by fixed-point iteration
// on 1 / sqrt(f) (a contraction: its derivative is 2 / (ln 10 x) < 0.2 here).
double colebrook(double reynolds) {
    double x = 7.0;
    for (int i = 0; i < 100; ++i) x = -2.0 * std::log10(2.51 * x / reynolds);
    return 1.0 / (x * x);
}

void expectPipe(double reynolds, double radialCell, double frictionTolerance, double modelTolerance) {
    const PipeResult r = runPipe(reynolds, radialCell);
    const ConvergedPipe c = convergedModelPipe(r.frictionReynolds, r.firstCellYPlus);
    std::printf("Re = %.0f: f = %.5f, Blasius %.5f (%+.2f %%), Colebrook %.5f (%+.2f %%), Re_tau %.0f, first cell y+ = %.1f, "
                "log-law error %.2f %% over %d cells, %d steps (change %.1e)\n",
                r.reynolds, r.frictionFactor, blasius(r.reynolds), 100.0 * (r.frictionFactor / blasius(r.reynolds) - 1.0),
                colebrook(r.reynolds), 100.0 * (r.frictionFactor / colebrook(r.reynolds) - 1.0), r.frictionReynolds,
                r.firstCellYPlus, 100.0 * r.worstLogLawError, r.logLawCells, r.steps, r.change);
    std::printf("converged model at Re_tau %.0f, y0+ %.1f: f = %.5f (Re = %.0f, Blasius %+.2f %%, Colebrook %+.2f %%); "
                "finite volume / converged %+.2f %%\n",
                r.frictionReynolds, r.firstCellYPlus, c.frictionFactor, c.reynolds,
                100.0 * (c.frictionFactor / blasius(c.reynolds) - 1.0),
                100.0 * (c.frictionFactor / colebrook(c.reynolds) - 1.0), 100.0 * (r.frictionFactor / c.frictionFactor - 1.0));
    EXPECT_LT(r.change, 1e-7) << "not steady";
    EXPECT_NEAR(r.frictionFactor, blasius(r.reynolds), frictionTolerance * blasius(r.reynolds));
    EXPECT_NEAR(r.frictionFactor, colebrook(r.reynolds), frictionTolerance * colebrook(r.reynolds));
    EXPECT_GT(r.firstCellYPlus, 30.0);
    EXPECT_LT(r.firstCellYPlus, 200.0);
    EXPECT_GE(r.logLawCells, 1);
    EXPECT_LT(r.worstLogLawError, 0.05);
    EXPECT_GT(r.minK, 0.0);
    EXPECT_GT(r.minDissipation, 0.0);
    // The model without discretisation error at the same Re_tau and first-cell y+, against the
    // correlations at its own Re, and the finite volume against it (see the head of this file).
    EXPECT_LT(c.change, 1e-10) << "the converged model pipe did not converge";
    EXPECT_NEAR(c.frictionFactor, blasius(c.reynolds), 0.05 * blasius(c.reynolds));
    EXPECT_NEAR(c.frictionFactor, colebrook(c.reynolds), 0.05 * colebrook(c.reynolds));
    EXPECT_NEAR(r.frictionFactor, c.frictionFactor, modelTolerance * c.frictionFactor);
}

} // namespace

// First cell centre at y+ = 44 (pipe.geo at 0.15 m: 2 cells in the wall ring, 1 920 cells) and y+ = 70
// (0.03 m: 8 cells in the ring, 5 376 cells).
TEST(GasTurbulentPipe, FrictionFactorWithin5PercentAndLogLawAtRe1e4) { expectPipe(1e4, 0.15, 0.05, 0.05); }

TEST(GasTurbulentPipe, FrictionFactorWithin5PercentAndLogLawAtRe1e5) { expectPipe(1e5, 0.03, 0.05, 0.06); }

// The reference solver itself: 400 cells against 1600 at both friction Reynolds numbers.
TEST(GasTurbulentPipe, ConvergedModelIsGridConverged) {
    for (const auto& [rPlus, y0Plus] : {std::pair{313.0, 44.2}, std::pair{2362.0, 70.1}}) {
        const ConvergedPipe coarse = convergedModelPipe(rPlus, y0Plus, 400), fine = convergedModelPipe(rPlus, y0Plus, 1600);
        std::printf("R+ = %.0f, y0+ = %.1f: f = %.6f (400 cells), %.6f (1600 cells)\n", rPlus, y0Plus, coarse.frictionFactor,
                    fine.frictionFactor);
        EXPECT_NEAR(coarse.frictionFactor, fine.frictionFactor, 1e-3 * fine.frictionFactor);
    }
}
