#pragma once
// Random non-overlapping placement of monodisperse parcels (random sequential addition with a seed):
// each try draws a centre uniformly in the region shrunk by the radius and keeps it if it overlaps no
// parcel placed so far (a hash grid of cell = diameter makes each test O(1)). Deterministic for a seed.
// Settling under gravity afterwards is the caller's run (DemSystem::step until the kinetic energy is small).
#include <cstddef>

#include "engine/dem/DemSystem.hpp"

namespace cgdem::dem {

struct FillBox {
    Vec3 lower = Vec3::Zero();
    Vec3 upper = Vec3::Ones();
};

// Inserts `count` parcels of primary diameter d0 (parcel diameter l d0) into the box; returns the number
// placed. Throws InputError("particles.count: ...") when the box cannot hold them within the attempts
// (random sequential addition jams near a solids fraction of 0.38).
std::size_t fillBox(DemSystem& dem, const FillBox& box, std::size_t count, double primaryDiameter, unsigned seed,
                    std::size_t attemptsPerParcel = 200);

} // namespace cgdem::dem
