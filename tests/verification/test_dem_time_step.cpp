// DEM time step and coarse-graining input rules (PHYSICS.md §4–5, VALIDATION.md §1): "auto" is 0.2 Δt_R of
// the basis diameter, an explicit step above 0.3 Δt_R is refused unless forced, nonsense is refused.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

#include <fmt/format.h>

#include "engine/dem/CoarseGraining.hpp"
#include "engine/dem/ContactModel.hpp"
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
    const ParticleParams p = glass();
    TimeParams t;
    const DemTimeStep parcel = demTimeStep(p, resolveCoarseGraining(p, cg), t);
    EXPECT_NEAR(parcel.dt, 0.2 * rayleigh(3 * p.diameter, p), 1e-15);
    cg.timeStepBasis = "particle";
    const DemTimeStep particle = demTimeStep(p, resolveCoarseGraining(p, cg), t);
    EXPECT_NEAR(particle.dt, 0.2 * rayleigh(p.diameter, p), 1e-15);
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
    cg.contactScaling = "l2";
    EXPECT_EQ(resolveCoarseGraining(p, cg).forceExponent, 2.0);
    cg.contactScaling = "restitution_l3";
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
    cg.contactScaling = "L4";
    EXPECT_THAT([&] { resolveCoarseGraining(p, cg); },
                ::testing::ThrowsMessage<InputError>(HasSubstr("valid: l2, l3, restitution, restitution_l3")));
    cg.contactScaling = "l3";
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
