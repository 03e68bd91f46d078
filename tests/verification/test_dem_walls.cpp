// A parcel against the walls of a box mesh (classic DEM verification problems): free fall, single bounce
// restitution for both models, repeated bounce heights, sliding to rolling, rolling-resistance stopping
// distance, and a convex/concave feature check.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "DemTestSupport.hpp"

using namespace cgdem;
using namespace cgdem::dem;

namespace {
constexpr double d0 = 2e-3, r = 1e-3, g = 9.81;

struct OneParcel {
    demtest::BoxWalls box = demtest::makeBoxWalls(Vec3(-0.02, -0.02, 0.0), Vec3(0.02, 0.02, 0.2), {2, 2, 4});
    std::unique_ptr<DemSystem> dem;
    std::unique_ptr<WallContacts> walls;
    explicit OneParcel(const DemSettings& s, const Vec3& x, const Vec3& v) {
        dem = std::make_unique<DemSystem>(s);
        walls = std::make_unique<WallContacts>(*dem, box.surface);
        dem->insert(x, v, d0);
    }
};

// Overlap at which a parcel of primaries d0 (scale factor l, contact F = l^k F0(δ/l)) rests on the floor against
// its weight l³ m0 g: l³⁻ᵏ m0 g = 4/3 Y* sqrt(r) (δ/l)^(3/2) with Y* of one material (Hertz).
double restingOverlap(const DemSettings& s) {
    const double l = s.coarseGraining.scaleFactor, k = s.coarseGraining.forceExponent;
    const double mass0 = s.density * 4.0 / 3.0 * M_PI * r * r * r;
    const double ystar = s.youngsModulus / (2.0 * (1.0 - s.poissonRatio * s.poissonRatio));
    return l * std::pow(std::pow(l, 3.0 - k) * mass0 * g / (4.0 / 3.0 * ystar * std::sqrt(r)), 2.0 / 3.0);
}

// Steps a parcel sliding in +x on the floor for `duration`; the time at which the slip speed of its contact
// point, u − ω_y r (ω_y > 0 rolls in +x), first reaches zero, interpolated within the step (−1 if never).
double slidingEnd(OneParcel& p, double radius, double dt, double duration) {
    double end = -1.0, previousSlip = p.dem->parcels.velocity[0].x();
    for (long k = 0; k * dt < duration; ++k) {
        p.dem->step(dt, k);
        const double slip = p.dem->parcels.velocity[0].x() - p.dem->parcels.angularVelocity[0].y() * radius;
        if (end < 0.0 && slip <= 0.0) end = (k + previousSlip / (previousSlip - slip)) * dt;
        previousSlip = slip;
    }
    return end;
}
} // namespace

TEST(DemWalls, FreeFallIsExact) {
    DemSettings s = demtest::baseSettings("hertz_mindlin", 0.9);
    s.gravity = Vec3(0.0, 0.0, -g);
    DemSystem dem(s);   // no walls: nothing but gravity
    const Vec3 x0(0.0, 0.0, 1.0), v0(0.3, -0.1, 2.0);
    dem.insert(x0, v0, d0);
    const double dt = 1e-4;
    const int steps = 3000;
    for (int k = 0; k < steps; ++k) dem.step(dt, k);
    const double t = steps * dt;
    const Vec3 x = x0 + v0 * t + 0.5 * s.gravity * t * t, v = v0 + s.gravity * t;
    EXPECT_LT((dem.parcels.position[0] - x).norm(), 1e-12 * x.norm());
    EXPECT_LT((dem.parcels.velocity[0] - v).norm(), 1e-12 * v.norm());
}

TEST(DemWalls, SingleBounceRestitutionBothModels) {
    for (const char* model : {"hertz_mindlin", "linear_spring_dashpot"})
        for (double e : {0.1, 0.5, 0.9, 0.97}) {
            OneParcel p(demtest::baseSettings(model, e), Vec3(0.003, 0.004, r + 1e-6), Vec3(0, 0, -1.0));
            for (int k = 0; k < 20000 && !(p.dem->parcels.position[0].z() > r * 1.01); ++k) p.dem->step(1e-7, k);
            EXPECT_NEAR(p.dem->parcels.velocity[0].z() / 1.0, e, 0.005 * e) << model << " e = " << e;
            EXPECT_LT(std::abs(p.dem->parcels.velocity[0].x()), 1e-12);
        }
}

TEST(DemWalls, RepeatedBounceHeights) {
    // h_k = (h0 − r) e^(2k) + r for the apex after the k-th bounce (centre height).
    const double e = 0.9, h0 = 0.02;
    DemSettings s = demtest::baseSettings("hertz_mindlin", e);
    s.gravity = Vec3(0, 0, -g);
    OneParcel p(s, Vec3(0.001, 0.002, h0), Vec3::Zero());
    const double dt = 2e-6;
    double previousVz = 0.0;
    int bounce = 0;
    for (long k = 0; k < 2000000 && bounce < 5; ++k) {
        p.dem->step(dt, k);
        const double vz = p.dem->parcels.velocity[0].z();
        if (previousVz > 0.0 && vz <= 0.0) {   // apex: interpolate the height to vz = 0
            ++bounce;
            const double apex = p.dem->parcels.position[0].z() + 0.5 * vz * vz / g;
            const double expected = (h0 - r) * std::pow(e, 2 * bounce) + r;
            EXPECT_NEAR(apex, expected, 0.01 * (expected - r)) << "bounce " << bounce;
        }
        previousVz = vz;
    }
    EXPECT_EQ(bounce, 5);
}

TEST(DemWalls, SlidingToRolling) {
    const double mu = 0.3, u0 = 0.5;
    DemSettings s = demtest::baseSettings("hertz_mindlin", 0.5, mu);
    s.gravity = Vec3(0, 0, -g);
    // Start at the static overlap so there is no bounce: δ from m g = 4/3 Y* sqrt(R) δ^(3/2).
    const double overlap = restingOverlap(s);
    OneParcel p(s, Vec3(-0.015, 0.001, r - overlap), Vec3(u0, 0, 0));
    const double dt = 2e-6;
    const double tSlip = 2.0 * u0 / (7.0 * mu * g);
    const double slipEnd = slidingEnd(p, r, dt, 1.6 * tSlip);
    EXPECT_NEAR(slipEnd, tSlip, 0.005 * tSlip);
    EXPECT_NEAR(p.dem->parcels.velocity[0].x(), 5.0 * u0 / 7.0, 0.005 * 5.0 * u0 / 7.0);
    EXPECT_NEAR(p.dem->parcels.angularVelocity[0].y(), 5.0 * u0 / (7.0 * r), 0.005 * 5.0 * u0 / (7.0 * r));
}

TEST(DemWalls, RollingResistanceStoppingDistance) {
    // Rolling without slip under a constant torque μ_r r |F_n|: deceleration 5/7 μ_r g, distance 7 u0² / (10 μ_r g).
    for (const char* rolling : {"cdt", "epsd"}) {
        const double muR = 0.05, u0 = 0.1;
        DemSettings s = demtest::baseSettings("hertz_mindlin", 0.5, 0.5);
        s.gravity = Vec3(0, 0, -g);
        s.rollingFriction = muR;
        s.rollingModel = rolling;
        const double overlap = restingOverlap(s);
        const double x0 = -0.015;
        OneParcel p(s, Vec3(x0, 0.001, r - overlap), Vec3(u0, 0, 0));
        p.dem->parcels.angularVelocity[0] = Vec3(0, u0 / (r - overlap), 0);
        const double dt = 2e-6;
        double stop = NAN;
        for (long k = 0; k < 2000000; ++k) {
            p.dem->step(dt, k);
            if (p.dem->parcels.velocity[0].x() <= 0.0) {
                stop = p.dem->parcels.position[0].x() - x0;
                break;
            }
        }
        const double expected = 7.0 * u0 * u0 / (10.0 * muR * g);
        EXPECT_NEAR(stop, expected, 0.02 * expected) << rolling;
    }
}

TEST(DemWalls, ConcaveCornerOneContactPerFaceConvexEdgeOnce) {
    DemSettings s = demtest::baseSettings("hertz_mindlin", 0.5);
    OneParcel p(s, Vec3(-0.02 + 0.99 * r, -0.02 + 0.99 * r, 0.99 * r), Vec3::Zero());
    p.dem->computeForces();
    EXPECT_EQ(p.walls->contactsOf(0), 3) << "a box corner: three face contacts, no edge or vertex contact";
    const Vec3 f = p.dem->wallForce[0];
    EXPECT_NEAR(f.x(), f.y(), 1e-12 * f.norm());
    EXPECT_NEAR(f.x(), f.z(), 1e-12 * f.norm());
    EXPECT_GT(f.x(), 0.0);
}

TEST(DemWalls, EachPatchBouncesWithItsOwnWallMaterial) {
    // Glass parcels (e = 0.9, Y = 1e7 Pa) against a floor of its own material (e = 0.5, Y_w = 1e7 or 1e9 Pa,
    // ν_w = 0.25), and against the default walls: e_eff is the patch's e, and the contact lasts the Hertz time
    // of the two-material Y*: 1/Y* = (1 − ν_p²)/Y_p + (1 − ν_w²)/Y_w, with R* = r, m* = m.
    std::vector<double> durationRatios;
    for (const double wallYoungs : {1e7, 1e9}) {
        DemSettings s = demtest::baseSettings("hertz_mindlin", 0.9);
        WallMaterial floor;
        floor.patch = "zmin";
        floor.youngsModulus = wallYoungs;
        floor.poissonRatio = 0.25;
        floor.restitution = 0.5;
        floor.friction = 0.0;
        s.wallMaterials.push_back(floor);
        const double speed = 1.0, dt = 1e-8;
        OneParcel down(s, Vec3(0.003, 0.004, r + 1e-7), Vec3(0, 0, -speed));
        long contactSteps = 0;
        for (int k = 0; k < 200000 && !(down.dem->parcels.position[0].z() > r * 1.01); ++k) {
            down.dem->step(dt, k);
            if (down.walls->contactsOf(0) > 0) ++contactSteps;
        }
        EXPECT_NEAR(down.dem->parcels.velocity[0].z() / speed, 0.5, 0.005 * 0.5) << "floor Y_w " << wallYoungs;
        const double mass = s.density * 4.0 / 3.0 * M_PI * r * r * r;
        const double effectiveYoungs = 1.0 / ((1.0 - 0.09) / s.youngsModulus + (1.0 - 0.0625) / wallYoungs);
        // The damped contact of e = 0.5 lasts longer than the elastic Hertz time by a factor of e alone (the
        // damping is ∝ sqrt(m* k_n), LIGGGHTS): the same factor on both floors means the duration scales as
        // the two-material t_H ∝ Y*^(−2/5).
        const double elastic = hertzContactTime(mass, r, effectiveYoungs, speed);
        std::printf("floor Y_w %.0e Pa: e_eff %.4f, contact %.4g s, elastic Hertz time %.4g s (ratio %.4f)\n", wallYoungs,
                    down.dem->parcels.velocity[0].z() / speed, contactSteps * dt, elastic, contactSteps * dt / elastic);
        durationRatios.push_back(contactSteps * dt / elastic);

        OneParcel side(s, Vec3(0.02 - r - 1e-7, 0.004, 0.1), Vec3(speed, 0, 0));
        for (int k = 0; k < 200000 && !(side.dem->parcels.position[0].x() < 0.02 - r * 1.01); ++k) side.dem->step(dt, k);
        EXPECT_NEAR(-side.dem->parcels.velocity[0].x() / speed, 0.9, 0.005 * 0.9) << "xmax keeps the particles' e";
    }
    ASSERT_EQ(durationRatios.size(), 2u);
    EXPECT_GT(durationRatios[0], 1.0);
    EXPECT_NEAR(durationRatios[1], durationRatios[0], 0.005 * durationRatios[0]);
}

TEST(DemWalls, SlidingToRollingWithTheWallFriction) {
    // Particle friction 0.5, floor friction 0.15: t = 2 u0 / (7 μ_w g), then rolling at 5 u0 / 7 (a slower start
    // than SlidingToRolling's, so that the parcel stays clear of the far wall).
    const double muWall = 0.15, u0 = 0.2;
    DemSettings s = demtest::baseSettings("hertz_mindlin", 0.5, 0.5);
    s.gravity = Vec3(0, 0, -g);
    WallMaterial floor;
    floor.patch = "zmin";
    floor.youngsModulus = s.youngsModulus;
    floor.poissonRatio = s.poissonRatio;
    floor.restitution = 0.5;
    floor.friction = muWall;
    s.wallMaterials.push_back(floor);
    const double overlap = restingOverlap(s);
    OneParcel p(s, Vec3(-0.015, 0.001, r - overlap), Vec3(u0, 0, 0));
    const double dt = 2e-6;
    const double tSlip = 2.0 * u0 / (7.0 * muWall * g);
    const double slipEnd = slidingEnd(p, r, dt, 1.3 * tSlip);
    EXPECT_NEAR(slipEnd, tSlip, 0.005 * tSlip);
    EXPECT_NEAR(p.dem->parcels.velocity[0].x(), 5.0 * u0 / 7.0, 0.005 * 5.0 * u0 / 7.0);
}

TEST(DemWalls, CoarseGrainedParcelRollsAtThePrimarySurfaceSpeed) {
    // Rotation of a parcel (Jurtz et al. 2020, Sec. 2.1): torque from the parcel radius l R0 and the scaled
    // tangential force, inertia 2/5 m (l R0)² ∝ l⁵. Sliding ends at the primary particle's t = 2 u0 / (7 μ g) and
    // the parcel then rolls at ω_CG = 5 u0 / (7 l R0) = ω0 / l: the surface speed of the primaries is kept, for l³
    // and l² contacts.
    const double mu = 0.3, u0 = 0.5;
    for (const double exponent : {3.0, 2.0})
        for (const double l : {1.0, 3.0}) {
            DemSettings s = demtest::baseSettings("hertz_mindlin", 0.5, mu);
            s.gravity = Vec3(0, 0, -g);
            s.coarseGraining.scaleFactor = l;
            s.coarseGraining.forceExponent = exponent;
            const double radius = l * r;
            // Static overlap of F = l^k F0(δ / l) against the parcel weight l³ m0 g.
            const double overlap = restingOverlap(s);
            OneParcel p(s, Vec3(-0.015, 0.001, radius - overlap), Vec3(u0, 0, 0));
            const double dt = 2e-6;
            const double tSlip = 2.0 * u0 / (7.0 * mu * g);
            const double slipEnd = slidingEnd(p, radius, dt, 1.3 * tSlip);
            const double omega0 = 5.0 * u0 / (7.0 * r);
            std::printf("l = %g, k = %g: slip ends %.5f s (%.5f), omega %.3f rad/s = omega0 / %.4f\n", l, exponent, slipEnd,
                        tSlip, p.dem->parcels.angularVelocity[0].y(), omega0 / p.dem->parcels.angularVelocity[0].y());
            EXPECT_NEAR(slipEnd, tSlip, 0.005 * tSlip) << "l = " << l << ", k = " << exponent;
            EXPECT_NEAR(p.dem->parcels.angularVelocity[0].y(), omega0 / l, 0.005 * omega0 / l) << "l = " << l;
        }
}
