// DEM time step and coarse-graining input rules (Jurtz et al. 2020, Sec. 2.1): "auto" is 0.2 Δt_R of
// the basis diameter, an explicit step above 0.3 Δt_R is refused unless forced, nonsense is refused.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

#include <fmt/format.h>

#include "engine/dem/CoarseGraining.hpp"
#include "engine/dem/ContactModel.hpp"
#include "engine/dem/DemSystem.hpp"
#include "engine/dem/RollingModel.hpp"
#include "mesh/InputError.hpp"

using namespace cgdem;
using namespace cgdem::dem;
using ::testing::HasSubstr;
using ::testing::StartsWith;

namespace {
ParticleParams glass() {
    ParticleParams p;
    p.density = 2523;
    p.diameter = 1.52e-3;
    p.youngsModulus = 1e7;
    p.poissonRatio = 0.3;
    p.restitution = 0.97;
    return p;
}
double rayleigh(double d, const ParticleParams& p) {
    const double shear = p.youngsModulus / (2 * (1 + p.poissonRatio));
    return M_PI * 0.5 * d * std::sqrt(p.density / shear) / (0.1631 * p.poissonRatio + 0.8766);
}
} // namespace

TEST(DemTimeStep, AutoIsTwentyPercentOfRayleighOfTheBasisDiameter) {
    CoarseGrainingParams cg;
    cg.scaleFactor = 3;
    cg.contactScaling = ContactScaling::L2;   // the parcels as large particles: the Rayleigh criterion applies as it is
    const ParticleParams p = glass();
    TimeParams t;
    const DemTimeStep parcel = demTimeStep(p, resolveCoarseGraining(p, cg), t);
    EXPECT_NEAR(parcel.dt, 0.2 * rayleigh(3 * p.diameter, p), 1e-15);
    cg.timeStepBasis = TimeStepBasis::Particle;
    const DemTimeStep particle = demTimeStep(p, resolveCoarseGraining(p, cg), t);
    EXPECT_NEAR(particle.dt, 0.2 * rayleigh(p.diameter, p), 1e-15);
}

namespace {
// Velocity Verlet as DemSystem integrates it (half kick, drift, force from x and the half-step velocity,
// half kick) on x'' = −x − 2 ζ x' (ω = 1): bounded after 4000 steps or not.
bool verletStaysBounded(double h, double zeta) {
    double x = 1.0, v = 0.0, a = -x;
    for (int n = 0; n < 4000; ++n) {
        v += 0.5 * h * a;
        x += h * v;
        a = -x - 2.0 * zeta * v;
        v += 0.5 * h * a;
        if (std::abs(x) + std::abs(v) > 1e6) return false;
    }
    return true;
}
} // namespace

TEST(DemTimeStep, DampedVerletStabilityLimitMatchesTheIntegrator) {
    for (double zeta : {0.0, 0.2, 1.0, 2.4, 5.0}) {
        const double limit = verletDampedStabilityLimit(zeta);
        EXPECT_TRUE(verletStaysBounded(0.98 * limit, zeta)) << "ζ = " << zeta;
        EXPECT_FALSE(verletStaysBounded(1.02 * limit, zeta)) << "ζ = " << zeta;
    }
}

// Jurtz et al. 2020, Eq. 3: an L3 parcel contact is l times stiffer and sqrt(l) times more damped than the
// parcel-sized particle's, so the auto step is 0.2 Δt_R(parcel) / sqrt(l) · f(ζ0 sqrt(l)) / f(ζ0),
// f(ζ) = sqrt(1 + ζ²) − ζ, ζ0 = sqrt(5/6) |β_e| (Hertz–Mindlin); L2 keeps the parcel's Δt_R.
TEST(DemTimeStep, L3AutoStepAccountsForTheScaledStiffnessAndDamping) {
    ParticleParams p;   // the FCC parcels of the semi-circular column at l = 150
    p.density = 1200;
    p.diameter = 64e-6;
    p.youngsModulus = 1e6;
    p.poissonRatio = 0.3;
    p.restitution = 0.5;
    CoarseGrainingParams cg;
    cg.scaleFactor = 150;
    TimeParams t;
    const DemTimeStep l3 = demTimeStep(p, resolveCoarseGraining(p, cg), t);
    const double logE = std::log(0.5);
    const double zeta0 = std::sqrt(5.0 / 6.0) * std::abs(logE) / std::sqrt(logE * logE + M_PI * M_PI);
    auto f = [](double z) { return std::sqrt(1 + z * z) - z; };
    const double s = std::sqrt(150.0);
    EXPECT_NEAR(l3.dt, 0.2 * rayleigh(150 * p.diameter, p) / s * f(s * zeta0) / f(zeta0), 1e-12 * l3.dt);
    EXPECT_NEAR(l3.dt, 3.6e-6, 0.05e-6);   // was 1.8e-4 s, unstable in the scene above ~1.5e-5 s
    cg.contactScaling = ContactScaling::L2;
    EXPECT_NEAR(demTimeStep(p, resolveCoarseGraining(p, cg), t).dt, 0.2 * rayleigh(150 * p.diameter, p), 1e-15);
    // The primary's Rayleigh time is shorter still: the particle basis keeps it.
    cg.contactScaling = ContactScaling::L3;
    cg.timeStepBasis = TimeStepBasis::Particle;
    EXPECT_NEAR(demTimeStep(p, resolveCoarseGraining(p, cg), t).dt, 0.2 * rayleigh(p.diameter, p), 1e-15);
    // An explicit step above 0.3 of the scaled Rayleigh time is refused, naming the scaling.
    cg.timeStepBasis = TimeStepBasis::Parcel;
    t.demDt = 2e-5;
    EXPECT_THAT([&] { demTimeStep(p, resolveCoarseGraining(p, cg), t); },
                ::testing::ThrowsMessage<InputError>(HasSubstr("l3-scaled contact")));
}

TEST(DemTimeStep, ExplicitStepAboveThirtyPercentIsRefusedUnlessForced) {
    const ParticleParams p = glass();
    const CoarseGrainingRules rules = resolveCoarseGraining(p, {});
    const double limit = 0.3 * rayleigh(p.diameter, p);
    TimeParams t;
    t.demDt = 0.99 * limit;
    EXPECT_DOUBLE_EQ(demTimeStep(p, rules, t).dt, 0.99 * limit);
    t.demDt = 1.01 * limit;
    try {
        demTimeStep(p, rules, t);
        FAIL();
    } catch (const InputError& e) {
        EXPECT_THAT(e.what(), StartsWith("time.dem_dt:"));
        EXPECT_THAT(e.what(), HasSubstr("force_dt"));
        EXPECT_THAT(e.what(), HasSubstr(fmt::format("{:.4g}", limit)));
    }
    t.forceDt = true;
    EXPECT_DOUBLE_EQ(demTimeStep(p, rules, t).dt, 1.01 * limit);
}

TEST(DemTimeStep, CoarseGrainingRulesAndRefusals) {
    const ParticleParams p = glass();
    CoarseGrainingParams cg;
    cg.scaleFactor = 2;
    cg.contactScaling = ContactScaling::L2;
    EXPECT_EQ(resolveCoarseGraining(p, cg).forceExponent, 2.0);
    cg.contactScaling = ContactScaling::RestitutionL3;
    const CoarseGrainingRules lb = resolveCoarseGraining(p, cg);
    EXPECT_EQ(lb.forceExponent, 3.0);
    EXPECT_NEAR(lb.restitution, std::sqrt(1 + (0.97 * 0.97 - 1) * 2 * std::cbrt(1 - cg.parcelVoidage)), 1e-15);
    cg.scaleFactor = 100;   // e_CG² < 0
    EXPECT_THAT([&] { resolveCoarseGraining(p, cg); },
                ::testing::ThrowsMessage<InputError>(StartsWith("coarse_graining.contact_scaling:")));
    cg.scaleFactor = 0.5;
    EXPECT_THAT([&] { resolveCoarseGraining(p, cg); },
                ::testing::ThrowsMessage<InputError>(StartsWith("coarse_graining.scale_factor:")));
    cg.scaleFactor = 2;
    // An unknown scaling no longer reaches the engine (the choice is an enum): its name is not in the table the
    // config reader parses by, so the schema refuses it (tests/unit/test_config.cpp).
    EXPECT_FALSE(choiceOf<ContactScaling>("L4").has_value());
    cg.contactScaling = ContactScaling::L3;
    ParticleParams noRotation = p;
    noRotation.rotation = false;
    noRotation.rollingFriction = 0.01;
    EXPECT_THAT([&] { resolveCoarseGraining(noRotation, cg); },
                ::testing::ThrowsMessage<InputError>(StartsWith("particles.rolling_friction:")));
}

TEST(DemTimeStep, UnknownModelNamesListTheValidOnes) {
    EXPECT_THAT([] { makeContactModel("hertz"); },
                ::testing::ThrowsMessage<InputError>(
                    HasSubstr("particles.contact: unknown contact model 'hertz'; valid: hertz_mindlin, linear_spring_dashpot")));
    EXPECT_THAT([] { makeRollingModel("type_b"); },
                ::testing::ThrowsMessage<InputError>(HasSubstr("valid: cdt, epsd")));
}

TEST(DemTimeStep, PiScalingCollidesAsParticlesOfTheParcelSizeAndScaledDensity) {
    // Π scaling: ρ_CG = ρ_g + (ρ_p − ρ_g)/l (Jurtz Eq. 2), the plain contact law of the parcel (no force factor),
    // and the Rayleigh time of a particle of l d0 and ρ_CG.
    ParticleParams p;
    p.density = 2523.0;
    p.diameter = 1.52e-3;
    p.restitution = 0.9;
    CoarseGrainingParams cg;
    cg.scaleFactor = 3.0;
    cg.propertyScaling = PropertyScaling::Pi;
    const CoarseGrainingRules rules = resolveCoarseGraining(p, cg, 1.2);
    EXPECT_TRUE(rules.piScaling);
    EXPECT_DOUBLE_EQ(rules.parcelDensity, 1.2 + (2523.0 - 1.2) / 3.0);
    EXPECT_EQ(rules.contactLawScale(), 1.0);
    EXPECT_EQ(rules.restitution, 0.9);
    const TimeParams t;
    const DemTimeStep step = demTimeStep(p, rules, t);
    EXPECT_NEAR(step.dt, 0.2 * rayleighTime(0.5 * 3.0 * p.diameter, rules.parcelDensity, p.youngsModulus, p.poissonRatio),
                1e-15);
    EXPECT_THAT([&] { resolveCoarseGraining(p, cg); }, ::testing::ThrowsMessage<InputError>(::testing::HasSubstr("[gas]")));
    EXPECT_FALSE(choiceOf<PropertyScaling>("psi").has_value());   // refused by the schema, as any unknown name
}

TEST(DemTimeStep, SizeClassesOfTheirOwnScaleFactorTakeTheShortestClassStepOrAreRefusedWhereNoOneLExists) {
    CaseParams params;
    params.particles = glass();
    params.particles->sizeDistribution = SizeDistributionKind::Classes;
    params.particles->distributionBasis = DistributionBasis::Volume;
    params.particles->sizeClasses = {{1.0e-3, 0.3, 6.0}, {2.0e-3, 0.7, std::nullopt}};
    params.particles->diameter = 1.0 / (0.3 / 1.0e-3 + 0.7 / 2.0e-3);
    params.coarseGraining.scaleFactor = 3.0;
    const DemSettings settings = DemSettings::fromParams(params);
    ASSERT_EQ(settings.classScaleFactors.size(), 2u);
    EXPECT_EQ(settings.classScaleFactors[0], std::make_pair(1.0e-3, 6.0));
    EXPECT_EQ(settings.classScaleFactors[1], std::make_pair(2.0e-3, 3.0));
    // Both classes make 6 mm parcels; the l = 6 contact is the stiffer and more damped (L3): its step governs.
    ParticleParams fines = glass();
    fines.diameter = 1.0e-3;
    CoarseGrainingParams l6;
    l6.scaleFactor = 6.0;
    ParticleParams coarse = glass();
    coarse.diameter = 2.0e-3;
    CoarseGrainingParams l3;
    l3.scaleFactor = 3.0;
    const double finesDt = demTimeStep(fines, resolveCoarseGraining(fines, l6), {}).dt;
    const double coarseDt = demTimeStep(coarse, resolveCoarseGraining(coarse, l3), {}).dt;
    EXPECT_LT(finesDt, coarseDt);
    EXPECT_DOUBLE_EQ(settings.dt, finesDt);
    // No single l: Π scaling (one gas viscosity l μ) and the restitution scalings (e_CG of one l) are refused.
    CaseParams pi = params;
    pi.gas = GasParams{};
    pi.coarseGraining.propertyScaling = PropertyScaling::Pi;
    EXPECT_THAT([&] { (void)DemSettings::fromParams(pi); },
                ::testing::ThrowsMessage<InputError>(::testing::HasSubstr("particles.size_class.scale_factor")));
    CaseParams lu = params;
    lu.coarseGraining.contactScaling = ContactScaling::Restitution;
    lu.coarseGraining.parcelVoidage = 0.4;
    EXPECT_THAT([&] { (void)DemSettings::fromParams(lu); },
                ::testing::ThrowsMessage<InputError>(::testing::HasSubstr("restitution scalings")));
}
