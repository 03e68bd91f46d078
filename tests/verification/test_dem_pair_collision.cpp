// Head-on collisions of two parcels without gravity (classic DEM verification problems): the effective
// restitution of both contact models, momentum, the Hertz contact duration, coarse-graining contact scaling
// (L2 keeps e, L3 reported), and F_ij = −F_ji of the contact law.
#include <gtest/gtest.h>

#include <algorithm>
#include <vector>

#include <cmath>
#include <cstdio>

#include "DemTestSupport.hpp"
#include "engine/dem/CoarseGraining.hpp"

using namespace cgdem;
using namespace cgdem::dem;

namespace {

struct Collision {
    double restitution = 0.0;
    double duration = 0.0;
    double momentumError = 0.0;   // |Δp| / |p_1|
};

// Two equal parcels (primary diameter d0, scale factor from the settings) approaching at ±speed/2.
Collision collide(const DemSettings& settings, double d0, double speed) {
    DemSystem dem(settings);
    const double r = 0.5 * settings.coarseGraining.scaleFactor * d0;
    dem.insert(Vec3(-r - 1e-6 * r, 0, 0), Vec3(0.5 * speed, 0, 0), d0);
    dem.insert(Vec3(r + 1e-6 * r, 0, 0), Vec3(-0.5 * speed, 0, 0), d0);
    const double mass = dem.parcels.mass[0];
    const double effectiveYoungs = settings.youngsModulus / (2.0 * (1.0 - settings.poissonRatio * settings.poissonRatio));
    // Step: 1/2000 of the larger of the two possible contact times (Hertz estimate).
    const double tH = hertzContactTime(0.5 * mass, 0.5 * r, effectiveYoungs * settings.coarseGraining.scaleFactor, speed);
    const double dt = tH / 2000.0;
    const Vec3 p0 = mass * (dem.parcels.velocity[0] + dem.parcels.velocity[1]);
    Collision out;
    long contactSteps = 0;
    for (int s = 0; s < 20000; ++s) {
        dem.step(dt, s);
        const double gap = (dem.parcels.position[1] - dem.parcels.position[0]).norm() - 2.0 * r;
        if (gap < 0.0) ++contactSteps;
        else if (contactSteps > 0 && gap > 0.01 * r) break;
    }
    const Vec3 p1 = mass * (dem.parcels.velocity[0] + dem.parcels.velocity[1]);
    out.restitution = (dem.parcels.velocity[1].x() - dem.parcels.velocity[0].x()) / speed;
    out.duration = contactSteps * dt;
    out.momentumError = (p1 - p0).norm() / (mass * 0.5 * speed);
    return out;
}

} // namespace

TEST(DemPairCollision, RestitutionAndMomentumBothModels) {
    for (const char* model : {"hertz_mindlin", "linear_spring_dashpot"})
        for (double e : {0.1, 0.5, 0.9, 0.97}) {
            const Collision c = collide(demtest::baseSettings(model, e), 2e-3, 1.0);
            EXPECT_NEAR(c.restitution, e, 0.005 * e) << model << " e = " << e;
            EXPECT_LT(c.momentumError, 1e-12) << model << " e = " << e;
        }
}

TEST(DemPairCollision, RestitutionDoesNotDependOnTheYoungsModulus) {
    // The paper scenes soften the glass to 1e6 or 1e7 Pa for a practical DEM step; the damping follows
    // from e for any stiffness, so the rebound must not change with E: e itself at l = 1, and at l = 3
    // the L3 contact's own effective restitution (0.949 for e = 0.97, see the L2/L3 test below), the same
    // for every E.
    for (const char* model : {"hertz_mindlin", "linear_spring_dashpot"})
        for (double l : {1.0, 3.0}) {
            std::vector<double> rebound;
            for (double youngs : {1e6, 1e7, 6e10}) {
                DemSettings settings = demtest::baseSettings(model, 0.97);
                settings.youngsModulus = youngs;
                settings.coarseGraining.scaleFactor = l;
                rebound.push_back(collide(settings, 1.52e-3, 1.0).restitution);
            }
            const auto [low, high] = std::minmax_element(rebound.begin(), rebound.end());
            EXPECT_LT(*high - *low, 1e-3) << model << " l = " << l;
            if (l == 1.0) {
                EXPECT_NEAR(*low, 0.97, 0.005 * 0.97) << model;
            }
        }
}

TEST(DemPairCollision, HertzContactDuration) {
    const DemSettings s = demtest::baseSettings("hertz_mindlin", 1.0);
    const double d0 = 2e-3, speed = 0.8;
    const Collision c = collide(s, d0, speed);
    const double r = 0.5 * d0, mass = s.density * 4.0 / 3.0 * M_PI * r * r * r;
    const double effectiveYoungs = s.youngsModulus / (2.0 * (1.0 - s.poissonRatio * s.poissonRatio));
    const double expected = hertzContactTime(0.5 * mass, 0.5 * r, effectiveYoungs, speed);
    EXPECT_NEAR(c.duration, expected, 0.01 * expected);
    EXPECT_NEAR(c.restitution, 1.0, 1e-6);
}

TEST(DemPairCollision, L2ScalingKeepsRestitutionL3Reported) {
    for (const char* model : {"hertz_mindlin", "linear_spring_dashpot"}) {
        const double e = 0.9;
        for (int l = 2; l <= 5; ++l) {
            DemSettings s = demtest::baseSettings(model, e);
            s.coarseGraining.scaleFactor = l;
            s.coarseGraining.forceExponent = 2.0;
            const Collision l2 = collide(s, 1e-3, 1.0);
            EXPECT_NEAR(l2.restitution, e, 0.005 * e) << model << " L2, l = " << l;
            s.coarseGraining.forceExponent = 3.0;
            const Collision l3 = collide(s, 1e-3, 1.0);
            std::printf("%s e = %.3f  l = %d  e_eff(L2) = %.5f  e_eff(L3) = %.5f\n", model, e, l, l2.restitution,
                        l3.restitution);
            EXPECT_LT(l3.restitution, e) << "L3 dissipates more than the particle law (stiffer, damping x l)";
        }
    }
}

TEST(DemPairCollision, ForceOnJIsExactlyMinusForceOnI) {
    // The contact law seen from either parcel: swapped normal and relative velocity give −F exactly, and
    // the tangential springs stay exact negatives over a sequence of steps.
    auto model = makeContactModel("hertz_mindlin");
    const ContactLaw law(*model, 3.0, 3.0);
    PairProperties p;
    p.radius = 1e-3;
    p.mass = 2e-6;
    p.youngs = 5e6;
    p.shear = 2e6;
    p.beta = dampingBeta(0.7);
    p.friction = 0.3;
    Vec3 springI = Vec3::Zero(), springJ = Vec3::Zero();
    for (int s = 0; s < 50; ++s) {
        ContactKinematics ij;
        ij.normal = Vec3(1.0, 0.2 * std::sin(0.1 * s), 0.1).normalized();
        ij.overlap = 1e-6 * (1 + s % 7);
        ij.relativeVelocity = Vec3(0.3, -0.2 + 0.01 * s, 0.05 * std::cos(s));
        ContactKinematics ji = ij;
        ji.normal = -ij.normal;
        ji.relativeVelocity = -ij.relativeVelocity;
        const ContactOutcome fi = law.evaluate(p, ij, springI, 1e-6);
        const ContactOutcome fj = law.evaluate(p, ji, springJ, 1e-6);
        for (int d = 0; d < 3; ++d) {
            EXPECT_EQ(fi.force[d], -fj.force[d]);
            EXPECT_EQ(springI[d], -springJ[d]);
        }
        EXPECT_EQ(fi.normalForce, fj.normalForce);
    }
}

TEST(DemPairCollision, ObliqueImpactConservesLinearAndAngularMomentum) {
    DemSystem dem(demtest::baseSettings("hertz_mindlin", 0.8, 0.4));
    const double d0 = 2e-3, r = 1e-3;
    dem.insert(Vec3(0, 0, 0), Vec3(0.5, 0.3, 0), d0);
    dem.insert(Vec3(2 * r + 1e-7, 0.7 * r, 0.2 * r), Vec3(-0.5, 0, 0.1), d0);
    auto angular = [&] {
        Vec3 L = Vec3::Zero();
        for (std::size_t i = 0; i < 2; ++i)
            L += dem.parcels.mass[i] * dem.parcels.position[i].cross(dem.parcels.velocity[i]) +
                 dem.parcels.inertia[i] * dem.parcels.angularVelocity[i];
        return L;
    };
    const Vec3 L0 = angular();
    const Vec3 p0 = dem.parcels.mass[0] * (dem.parcels.velocity[0] + dem.parcels.velocity[1]);
    for (int s = 0; s < 4000; ++s) dem.step(1e-7, s);
    const Vec3 p1 = dem.parcels.mass[0] * (dem.parcels.velocity[0] + dem.parcels.velocity[1]);
    EXPECT_GT(dem.parcels.angularVelocity[0].norm(), 1.0) << "the oblique impact must spin the parcels";
    EXPECT_LT((p1 - p0).norm(), 1e-12 * p0.norm());
    EXPECT_LT((angular() - L0).norm(), 1e-10 * L0.norm());
    // Equal radii: equal lever arms, so both parcels get the same torque from the shared tangential force.
    for (std::size_t p = 0; p < dem.neighbours.pairCount(); ++p)
        for (int d = 0; d < 3; ++d) EXPECT_EQ(dem.pairs.torqueFirst[p][d], dem.pairs.torqueSecond[p][d]);
}

TEST(DemPairCollision, ParcelsOfDifferentScaleFactorsCollideWithTheirEffectiveL) {
    // Size classes of their own l: a 4 mm parcel of 2 mm primaries (l = 2) meets a 4 mm parcel of 1 mm primaries
    // (l = 4). The contact takes l* = R*/R0*: R0i = 1 mm and R0j = 0.5 mm give R0* = 1/3 mm, R* = 1 mm, so
    // l* = 3. Under l² scaling the Hertz law does not depend on l (F = l² F0(δ/l) with R0 = R/l): e is kept
    // exactly, as for parcels of one l; momentum is conserved; under l³ the pair behaves as l = 3 parcels.
    for (const double exponent : {2.0, 3.0}) {
        DemSettings s = demtest::baseSettings("hertz_mindlin", 0.8);
        s.coarseGraining.scaleFactor = 2.0;
        s.coarseGraining.forceExponent = exponent;
        s.classScaleFactors = {{2e-3, 2.0}, {1e-3, 4.0}};
        DemSystem dem(s);
        EXPECT_EQ(dem.scaleFactorOf(1e-3), 4.0);
        EXPECT_EQ(dem.scaleFactorOf(2e-3), 2.0);
        const double r = 2e-3, speed = 0.5;
        dem.insert(Vec3(-r - 1e-9, 0, 0), Vec3(0.5 * speed, 0, 0), 2e-3);
        dem.insert(Vec3(r + 1e-9, 0, 0), Vec3(-0.5 * speed, 0, 0), 1e-3);
        ASSERT_EQ(dem.parcels.radius[0], r);
        ASSERT_EQ(dem.parcels.radius[1], r);
        EXPECT_NEAR(dem.pairProperties(0, 1).scaleFactor, 3.0, 1e-12);
        const double mass = dem.parcels.mass[0];
        const double effectiveYoungs = s.youngsModulus / (2.0 * (1.0 - s.poissonRatio * s.poissonRatio));
        const double dt = hertzContactTime(0.5 * mass, 0.5 * r, effectiveYoungs * 3.0, speed) / 2000.0;
        long contactSteps = 0;
        for (int k = 0; k < 40000; ++k) {
            dem.step(dt, k);
            const double gap = (dem.parcels.position[1] - dem.parcels.position[0]).norm() - 2.0 * r;
            if (gap < 0.0) ++contactSteps;
            else if (contactSteps > 0 && gap > 0.01 * r) break;
        }
        const double restitution = (dem.parcels.velocity[1].x() - dem.parcels.velocity[0].x()) / speed;
        const double momentum = (dem.parcels.velocity[0] + dem.parcels.velocity[1]).norm() * mass;
        std::printf("l = 2 with l = 4, k = %g: e_eff %.4f (e = 0.8), contact %.4g s\n", exponent, restitution, contactSteps * dt);
        EXPECT_LT(momentum, 1e-12 * mass * speed);
        if (exponent == 2.0) {
            EXPECT_NEAR(restitution, 0.8, 0.005 * 0.8);
        } else {
            // The same pair as two parcels of l = 3 (one class): the same e_eff to rounding.
            DemSettings one = demtest::baseSettings("hertz_mindlin", 0.8);
            one.coarseGraining.scaleFactor = 3.0;
            one.coarseGraining.forceExponent = 3.0;
            DemSystem same(one);
            same.insert(Vec3(-r - 1e-9, 0, 0), Vec3(0.5 * speed, 0, 0), r * 2.0 / 3.0);
            same.insert(Vec3(r + 1e-9, 0, 0), Vec3(-0.5 * speed, 0, 0), r * 2.0 / 3.0);
            for (int k = 0; k < 40000; ++k) {
                same.step(dt, k);
                if ((same.parcels.position[1] - same.parcels.position[0]).norm() - 2.0 * r > 0.01 * r) break;
            }
            const double sameRestitution = (same.parcels.velocity[1].x() - same.parcels.velocity[0].x()) / speed;
            EXPECT_NEAR(restitution, sameRestitution, 1e-3);
        }
    }
}
