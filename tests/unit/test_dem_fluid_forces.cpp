// The DEM's integration of the gas's forces (engine/dem/FluidForces.hpp): implicit drag in every sub-step.
//  * A parcel released at rest in a gas moving at u, with δt K/m = 5 (a fine powder at a coarse DEM step),
//    approaches u + g m/K monotonically, never passes it, and ends there to rounding (backward Euler's
//    fixed point is the exact terminal slip).
//  * The drag impulse the DEM books (uncharged + δt·prediction) equals m Δv − m g T: the momentum the
//    gas gave the parcel, to rounding.
//  * The held (explicit) drag keeps velocity Verlet's two half-kicks: a constant force F moves v by F T/m.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>

#include "engine/dem/DemSystem.hpp"

using namespace cgdem;
using dem::Vec3;

namespace {
std::unique_ptr<dem::DemSystem> oneParcel() {
    dem::DemSettings settings;
    settings.rotation = false;
    settings.density = 1500.0;
    settings.gravity = Vec3(0.0, 0.0, -9.81);
    auto system = std::make_unique<dem::DemSystem>(settings);
    system->insert(Vec3::Zero(), Vec3::Zero(), 1e-3);
    system->computeForces();
    return system;
}
} // namespace

TEST(DemFluidForces, StiffImplicitDragRelaxesMonotonicallyToTheTerminalSlip) {
    const auto owner = oneParcel();
    dem::DemSystem& system = *owner;
    const double m = system.parcels.mass[0], dt = 1e-3, k = 5.0 * m / dt;
    const Vec3 u(0.2, 0.0, 0.5), g = system.settings().gravity;
    const Vec3 terminal = u + m * g / k;
    system.setFluidForces({Vec3::Zero()}, {k}, {u}, {Vec3::Zero()}, {0}, 20 * dt);
    double previousDistance = (system.parcels.velocity[0] - terminal).norm();
    for (int step = 0; step < 20; ++step) {
        system.step(dt, step);
        const double distance = (system.parcels.velocity[0] - terminal).norm();
        ASSERT_LE(distance, previousDistance * (1 + 1e-12)) << "not monotone at step " << step;
        // Each component lies between the start (0) and the terminal value: no overshoot.
        for (int d = 0; d < 3; ++d)
            ASSERT_LE(std::abs(system.parcels.velocity[0][d]), std::abs(terminal[d]) * (1 + 1e-12) + 1e-15) << "overshoot, step " << step;
        previousDistance = distance;
    }
    EXPECT_LT((system.parcels.velocity[0] - terminal).norm(), 1e-12 * terminal.norm());
    // Booked impulse (uncharged + the zero prediction) = m Δv − m g T.
    const Vec3 expected = m * system.parcels.velocity[0] - m * g * (20 * dt);
    EXPECT_LT((system.fluid.unchargedImpulse()[0] - expected).norm(), 1e-12 * expected.norm());
    // The averaged non-fluid force is gravity (no contacts).
    EXPECT_LT((system.averageNonFluidForce(0) - m * g).norm(), 1e-12 * m * g.norm());
}

TEST(DemFluidForces, HeldDragKeepsBothHalfKicks) {
    const auto owner = oneParcel();
    dem::DemSystem& system = *owner;
    const double m = system.parcels.mass[0], dt = 1e-4;
    const Vec3 held = -m * system.settings().gravity + Vec3(m * 2.0, 0.0, 0.0);   // cancels g, pushes x at 2 m/s²
    system.setFluidForces({Vec3::Zero()}, {0.0}, {Vec3::Zero()}, {held}, {0}, 100 * dt);
    for (int step = 0; step < 100; ++step) system.step(dt, step);
    EXPECT_NEAR(system.parcels.velocity[0].x(), 2.0 * 100 * dt, 1e-12);
    EXPECT_NEAR(system.parcels.velocity[0].z(), 0.0, 1e-12);
    // x = ½ a T² exactly for a constant force under velocity Verlet.
    EXPECT_NEAR(system.parcels.position[0].x(), 0.5 * 2.0 * std::pow(100 * dt, 2), 1e-12);
    // Booked: the held drag over T, minus the prediction (the same held drag) = 0.
    EXPECT_LT(system.fluid.unchargedImpulse()[0].norm(), 1e-15);
}
