#pragma once
// Physical and numerical settings of the gas solver, filled from the case's [gas] section (or directly by
// tests). Every choice is an enum; defaults are the PISO set-up (Issa 1986) of GasSolver.hpp. The enums are
// those of the config (engine/graph/CaseParams.hpp, with their names), under the solver's names here.
#include <string>

#include "engine/gas/CellFields.hpp"
#include "engine/gas/LinearSolve.hpp"
#include "engine/graph/CaseParams.hpp"

namespace cgdem::gas {

// Model A: -eps grad p in the gas (Zhou et al. 2010 set II); Model B: -grad p.
using MomentumModel = cgdem::MomentumModel;
// Face value of the convected velocity: first-order upwind, or the TVD van Leer limiter on the
// unstructured NVD form of Jasak (1996), second order where the field is smooth.
using ConvectionScheme = cgdem::ConvectionScheme;
// Implicit Euler or second-order backward differences (BDF2; the first step is Euler).
using TimeScheme = cgdem::TimeScheme;
// Preconditioner of the pressure CG: diagonal scaling, or block diagonal incomplete Cholesky
// (BlockIncompleteCholesky.hpp), chosen by measurement in tests/bench/bench_gas_step.cpp.
// Auto: the two-level cycle from kTwoLevelFromCells cells up, the incomplete Cholesky below (measured in
// tests/bench/bench_gas_step.cpp on the rect_bed column: equal time per step at 73 k cells, the two-level
// 1.8 times faster at 583 k cells with 27 instead of 357 pressure iterations per step, and 2 times slower
// at 10 k cells, where its setup dominates).
using PressurePreconditioner = cgdem::PressurePreconditioner;
constexpr long kTwoLevelFromCells = 100000;

// Cell gradients (LeastSquaresGradient.hpp): the linear fit on the face neighbours, the quadratic fit on the
// vertex neighbours, or "auto": quadratic where the mesh needs it (any cell that is not a hexahedron, or a
// face more than 5 degrees non-orthogonal), linear on orthogonal hexahedra where both are second order.
using GradientChoice = cgdem::GradientChoice;

// The pressure part of the cell velocity after each pressure solve: −(pc rA) ∇p_c from the Gauss gradient,
// or reconstructed from the face flux corrections (FluxReconstruction.hpp). Auto is the config's: fromParams
// resolves it (FaceFlux with [particles]); the solver treats a left-over Auto as CellGradient.
using VelocityUpdate = cgdem::VelocityUpdate;

// Turbulence: none (no turbulence fields, nodes or arrays), or the realizable k–epsilon model
// (RealizableKEpsilon.hpp) with standard wall functions.
using TurbulenceModel = cgdem::TurbulenceModel;

// Largest diagonal of the momentum matrix over its time and exchange terms (ρ ε V / Δt + K V) above which
// a divergence is put down to the step (a Courant or diffusion number of several): PISO's splitting error
// grows with it. Measured: fluidized-bed cases run at 1.0–1.6, parcels twice and three times their
// tetrahedra at 15 and 24 (stable), 0.05 mm prism layers under 5 mm ones at 53–333 (diverge within 11
// steps with PISO, run with outer iterations or without the predictor; tests/stability/test_bad_cell_shapes.cpp).
constexpr double kHighMomentumDominance = 5.0;

struct GasSettings {
    double density = 1.184;           // [kg/m3]
    double viscosity = 1.855e-5;      // [Pa s]
    Vec3 gravity = Vec3(0.0, 0.0, -9.81);   // [m/s2]
    MomentumModel model = MomentumModel::A;
    ConvectionScheme convection = ConvectionScheme::VanLeer;
    TimeScheme timeScheme = TimeScheme::Euler;
    int correctors = 2;                // PISO pressure correctors per outer iteration
    int outerCorrectors = 1;           // > 1 with relaxation < 1: SIMPLE / PIMPLE outer iterations
    int nonOrthogonalCorrectors = 1;   // extra pressure solves for the deferred non-orthogonal part
    double velocityRelaxation = 1.0;   // implicit under-relaxation of the momentum equation (Patankar)
    double pressureRelaxation = 1.0;
    bool momentumPredictor = true;    // PISO (Issa 1986) solves momentum before the pressure correctors
    GradientChoice gradient = GradientChoice::Auto;
    VelocityUpdate velocityUpdate = VelocityUpdate::CellGradient;
    SolverControl pressureSolver{1e-10, 5000};
    // Residual reduction at which the pressure solves before the step's last one stop (OpenFOAM's relTol);
    // the last solve goes to pressureSolver.tolerance. 0: every solve to the tolerance. Measured: on the
    // Goldschmidt-size bench (tests/bench/bench_coupled_bed.cpp) 115 pressure iterations per step at 0,
    // 63.6 at 0.005, 60.8 at 0.05; the impulsive start of tests/stability/test_gas_turbulence_bounded.cpp
    // peaks at 6.30 m/s at 0 and 0.005, 6.64 at 0.01, 12.5 at 0.05 (5 m/s inflow): the first corrector's
    // error survives the second when its solve stops early.
    double pressureReduction = 0.005;
    PressurePreconditioner pressurePreconditioner = PressurePreconditioner::Auto;
    SolverControl momentumSolver{1e-9, 500};
    TurbulenceModel turbulence = TurbulenceModel::Laminar;
    double turbulenceIntensity = 0.05;     // inlet u' / |u|
    double turbulenceLengthScale = 0.01;   // inlet length scale [m]

    // From the case's [gas] section (its choices are already enums: nothing left to refuse).
    // gravity: the case's [case] gravity, shared with the DEM; coupled: the scene has [particles] (what
    // velocity_update = "auto" resolves by); configName: the config file, kept for callers' symmetry.
    static GasSettings fromParams(const GasParams& params, const Vector3& gravity, const std::string& configName,
                                  bool coupled = false);
};

} // namespace cgdem::gas
