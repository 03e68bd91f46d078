// A single parcel settling in a large quiescent box: the coupling's drag and
// pressure-gradient (buoyancy) force, integrated by the DEM as in a coupled run, must bring the parcel
// to the Schiller–Naumann terminal velocity solved here from (ρp − ρg) V g = 3π μ d v (1 + 0.15 Re^0.687):
// at Re ≈ 0.1, 10 and 500 within 1 %, explicit at Δt = τ_p / 20 and implicit at Δt = 10 τ_p (stable and
// monotone at every Re: the implicit coefficient is evaluated at the new slip, ParcelDrag.hpp). Coarse-graining invariance: parcels of l = 1…5 (W = l³) settle at the particle's velocity.
#include <gtest/gtest.h>

#include "CouplingTestSupport.hpp"
#include "engine/dem/DemSystem.hpp"

using namespace cgdem;
using namespace cgdem::coupling;

namespace {
constexpr double rhoP = 2500.0, rhoG = 1.184, mu = 1.855e-5, g = 9.81;

double schillerNaumannTerminal(double d) {
    const double weight = (rhoP - rhoG) * M_PI / 6 * d * d * d * g;
    double lo = 0.0, hi = 100.0;
    for (int k = 0; k < 200; ++k) {
        const double v = 0.5 * (lo + hi), re = rhoG * d * v / mu;
        (3 * M_PI * mu * d * v * (1 + 0.15 * std::pow(re, 0.687)) > weight ? hi : lo) = v;
    }
    return 0.5 * (lo + hi);
}

double diameterForReynolds(double target) {
    double lo = 1e-6, hi = 1e-2;
    for (int k = 0; k < 200; ++k) {
        const double d = std::sqrt(lo * hi);
        (rhoG * d * schillerNaumannTerminal(d) / mu > target ? hi : lo) = d;
    }
    return std::sqrt(lo * hi);
}

struct Settling {
    std::vector<double> speeds;   // |v| after each coupling step
    bool finite = true;
};

// Steps the parcel through the DEM between coupling steps, one DEM sub-step per coupling step (the
// stiffest split): drag, buoyancy and gravity as the coupling hands them to the DEM (FluidForces.hpp).
Settling settleWith(const CouplingSettings& settings, const dem::DemSettings& demSettings, double d0, double dt,
                    int steps);

Settling settle(double d0, double l, double dt, int steps, bool implicit) {
    CouplingSettings settings;
    settings.drag = "wen_yu";
    settings.implicitDrag = implicit;
    settings.gasDensity = rhoG;
    settings.gasViscosity = mu;
    settings.gravity = mesh::Vec3(0, 0, -g);
    dem::DemSettings demSettings;
    demSettings.gravity = settings.gravity;
    demSettings.density = rhoP;
    demSettings.rotation = false;
    demSettings.coarseGraining.scaleFactor = l;
    return settleWith(settings, demSettings, d0, dt, steps);
}

// The same parcel with the settings a case with [coarse_graining] property_scaling = "pi" resolves to.
Settling settlePi(double d0, double l, double dt, int steps) {
    CaseParams params;
    params.gravity = {0.0, 0.0, -g};
    params.gas = GasParams{};
    params.gas->density = rhoG;
    params.gas->viscosity = mu;
    params.particles = ParticleParams{};
    params.particles->density = rhoP;
    params.particles->diameter = d0;
    params.particles->rotation = false;
    params.coarseGraining.scaleFactor = l;
    params.coarseGraining.propertyScaling = PropertyScaling::Pi;
    params.coupling.drag = "wen_yu";
    const CouplingSettings settings = CouplingSettings::fromParams(params);
    EXPECT_TRUE(settings.piScaling);
    EXPECT_DOUBLE_EQ(settings.gasViscosity, l * mu);
    dem::DemSettings demSettings = dem::DemSettings::fromParams(params);
    EXPECT_DOUBLE_EQ(demSettings.density, rhoG + (rhoP - rhoG) / l);
    return settleWith(settings, demSettings, d0, dt, steps);
}

Settling settleWith(const CouplingSettings& settings, const dem::DemSettings& demSettings, double d0, double dt,
                    int steps) {
    test::Rig rig(test::box(mesh::Vec3::Zero(), mesh::Vec3::Constant(0.3), {3, 3, 3}), settings);
    dem::DemSystem dem(demSettings);
    dem.insert(mesh::Vec3::Constant(0.15), mesh::Vec3::Zero(), d0);
    dem.computeForces();
    rig.locate(dem.parcels);
    rig.coupling.mapVoidage(dem.parcels);
    rig.coupling.finishVoidage();
    gas::VectorField still = gas::VectorField::Zero(rig.mesh->nCells(), 3);   // u = 0, ∇p_rgh = 0
    const GasFields gas{&still, &still};
    Settling out;
    for (int k = 0; k < steps; ++k) {
        rig.locate(dem.parcels);
        rig.coupling.computeDrag(dem.parcels, {dem.nonFluidForce(0)}, gas, dt);
        const CouplingSystem::ParcelFluidForces f = rig.coupling.parcelFluidForces();
        dem.setFluidForces(f.pressureForce, f.coefficient, f.gasVelocity, f.predictedDrag, dem.parcels.cell, dt);
        dem.step(dt, k);
        // The box stands for an unbounded quiescent gas: the parcel is put back at its centre each step.
        dem.parcels.position[0] = mesh::Vec3::Constant(0.15);
        out.finite = out.finite && dem.parcels.velocity[0].allFinite();
        out.speeds.push_back(dem.parcels.velocity[0].norm());
    }
    return out;
}

double stokesTime(double d) { return rhoP * d * d / (18 * mu); }
} // namespace

TEST(CouplingTerminalVelocity, SchillerNaumannExplicitAndImplicit) {
    for (double re : {0.1, 10.0, 500.0}) {
        const double d = diameterForReynolds(re), vt = schillerNaumannTerminal(d);
        // τ_p at the terminal slip (the drag coefficient is larger there than in Stokes flow).
        const double tau = stokesTime(d) / (1 + 0.15 * std::pow(re, 0.687));
        const Settling explicitRun = settle(d, 1.0, tau / 20, 20 * 30, false);
        const Settling implicitRun = settle(d, 1.0, 10 * tau, 60, true);
        ASSERT_TRUE(explicitRun.finite && implicitRun.finite);
        std::printf("Re_t %.3g: d %.4g m, v_t %.5g m/s, explicit %.5g, implicit (dt = 10 tau_p) %.5g\n", re, d, vt,
                    explicitRun.speeds.back(), implicitRun.speeds.back());
        EXPECT_NEAR(explicitRun.speeds.back(), vt, 0.01 * vt) << "Re " << re;
        EXPECT_NEAR(implicitRun.speeds.back(), vt, 0.01 * vt) << "Re " << re;
        // Stable and monotone at every Re: the coefficient is taken at the new slip (backward Euler of a
        // relaxation whose force decreases with v), so the speed rises step by step and never passes v_t.
        for (std::size_t k = 1; k < implicitRun.speeds.size(); ++k) {
            ASSERT_GE(implicitRun.speeds[k], implicitRun.speeds[k - 1] - 1e-12 * vt) << "Re " << re << ": not monotone at step " << k;
            ASSERT_LE(implicitRun.speeds[k], vt * (1 + 1e-9)) << "Re " << re << ": overshoot at step " << k;
        }
    }
}

TEST(CouplingTerminalVelocity, ImplicitSlipSolvesTheBackwardEulerEquation) {
    // s (1 + r K(s)) = s* for a Newton-regime K ∝ s (where a fixed point on K would not converge), an
    // Ergun-like K = A + B s and a constant K (closed form s*/(1 + r K)).
    const double target = 3.0, rate = 50.0;
    for (const CoefficientOfSlip& k : {CoefficientOfSlip([](double s) { return 0.7 * s; }),
                                       CoefficientOfSlip([](double s) { return 0.2 + 0.05 * s; }),
                                       CoefficientOfSlip([](double) { return 0.4; })}) {
        const double s = implicitSlip(target, rate, k);
        EXPECT_NEAR(s * (1 + rate * k(s)), target, 1e-11 * target);
        EXPECT_GE(s, 0.0);
        EXPECT_LE(s, target);
    }
    EXPECT_NEAR(implicitSlip(target, rate, [](double) { return 0.4; }), target / (1 + rate * 0.4), 1e-12 * target);
    EXPECT_EQ(implicitSlip(0.0, rate, [](double) { return 0.4; }), 0.0);
}

TEST(CouplingTerminalVelocity, ExplicitDragAtTenRelaxationTimesIsWhatImplicitFixes) {
    // The check has teeth: the explicit form at Δt = 10 τ_p oscillates with growing amplitude until the
    // DEM's finiteness check stops the run, or ends far from v_t.
    const double d = diameterForReynolds(0.1), tau = stokesTime(d);
    const double vt = schillerNaumannTerminal(d);
    try {
        const Settling run = settle(d, 1.0, 10 * tau, 20, false);
        EXPECT_TRUE(!run.finite || std::abs(run.speeds.back() - vt) > vt);
    } catch (const std::exception& e) {
        EXPECT_NE(std::string(e.what()).find("non-finite"), std::string::npos) << e.what();
    }
}

TEST(CouplingTerminalVelocity, CoarseGrainingInvariance) {
    const double d0 = diameterForReynolds(10.0), vt = schillerNaumannTerminal(d0);
    const double tau = stokesTime(d0) / (1 + 0.15 * std::pow(10.0, 0.687));
    for (double l : {1.0, 2.0, 3.0, 4.0, 5.0}) {
        const Settling run = settle(d0, l, tau / 10, 300, true);
        std::printf("l = %g: v = %.6g m/s (particle %.6g)\n", l, run.speeds.back(), vt);
        EXPECT_NEAR(run.speeds.back(), vt, 0.01 * vt) << "l = " << l;
    }
}

TEST(CouplingTerminalVelocity, PiScalingKeepsTheTerminalVelocityAtEveryReynoldsNumber) {
    // Π scaling (Jurtz Eqs. 1–2): a particle of l d0 and density ρ_g + (ρ_p − ρ_g)/l in a gas of viscosity l μ
    // has Re = ρ_g (l d0) v / (l μ) and drag l² F0 against a net weight l² (ρ_p − ρ_g) V0 g: it settles at the
    // primary particle's velocity for any drag law of Re, here at Re ≈ 0.1, 10 and 500.
    for (const double reynolds : {0.1, 10.0, 500.0}) {
        const double d0 = diameterForReynolds(reynolds), vt = schillerNaumannTerminal(d0);
        const double tau = stokesTime(d0) / (1 + 0.15 * std::pow(reynolds, 0.687));
        for (const double l : {2.0, 3.0, 5.0}) {
            const Settling run = settlePi(d0, l, tau, 300);
            std::printf("Re %g, pi scaling l = %g: v = %.6g m/s (particle %.6g)\n", reynolds, l, run.speeds.back(), vt);
            EXPECT_TRUE(run.finite);
            EXPECT_NEAR(run.speeds.back(), vt, 0.01 * vt) << "Re " << reynolds << ", l = " << l;
        }
    }
}
