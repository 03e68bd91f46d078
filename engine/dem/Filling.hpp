#pragma once
// Non-overlapping placement of monodisperse parcels, deterministic for a seed:
//  * random sequential addition: each try draws a centre uniformly in the region shrunk by the radius and
//    keeps it if it overlaps no parcel placed so far (a hash grid of cell = diameter makes each test O(1));
//    it jams near 38 % solids (Widom 1966; Cooper 1988);
//  * a face-centred cubic lattice of a chosen solids fraction, filled layer by layer from the bottom of the
//    region up, with a small random jitter: dense initial beds (a fluidized bed's settled packing is 45–60 %
//    solids) that random addition cannot reach.
// Settling under gravity afterwards is the caller's run (DemSystem::step until the kinetic energy is small).
#include <cstddef>
#include <functional>
#include <span>

#include "engine/dem/DemSystem.hpp"

namespace cgdem::dem {

struct FillBox {
    Vec3 lower = Vec3::Zero();
    Vec3 upper = Vec3::Ones();
};

// Inserts one parcel per primary diameter d0 (parcel diameter l d0), in the order given (largest first packs
// densest), into the box; returns the number placed. Throws InputError("particles.count: ...") when the box cannot hold them within the attempts
// (random sequential addition jams near a solids fraction of 0.38).
// `accept`, when given, must also hold for a candidate centre and radius (e.g. inside a curved mesh).
std::size_t fillBox(DemSystem& dem, const FillBox& box, std::span<const double> primaryDiameters, unsigned seed,
                    std::size_t attemptsPerParcel = 200,
                    const std::function<bool(const Vec3& centre, double radius)>& accept = {});
// Monodisperse: `count` parcels of primary diameter d0.
std::size_t fillBox(DemSystem& dem, const FillBox& box, std::size_t count, double primaryDiameter, unsigned seed,
                    std::size_t attemptsPerParcel = 200,
                    const std::function<bool(const Vec3& centre, double radius)>& accept = {});

// Inserts one parcel per primary diameter on a face-centred cubic lattice of solids fraction `solidsFraction`
// (0 < φ ≤ 0.7405, the touching fcc packing π/(3√2)) for the largest of them, of diameter d: cubic cell edge
// a = d (2π / (3 φ))^(1/3), 4 sites per cell, layers a/2 apart from the bottom of the box up, the first site
// at box.lower + (r + jitter) in each direction. Each parcel is jittered by up to a third of the gap to its
// lattice neighbours, (a/√2 − d)/3, so that the packing has no exact symmetry. Sites must also satisfy
// `accept`; the top layer is filled at random sites (by the seed). Throws InputError("particles.count: ...") when the box holds fewer sites than `count`.
std::size_t fillLattice(DemSystem& dem, const FillBox& box, std::span<const double> primaryDiameters,
                        double solidsFraction, unsigned seed,
                        const std::function<bool(const Vec3& centre, double radius)>& accept = {});
// Monodisperse: `count` parcels of primary diameter d0.
std::size_t fillLattice(DemSystem& dem, const FillBox& box, std::size_t count, double primaryDiameter,
                        double solidsFraction, unsigned seed,
                        const std::function<bool(const Vec3& centre, double radius)>& accept = {});

} // namespace cgdem::dem
