#pragma once
// Parcels as structs of arrays (MFIX-Exa style columns): one std::vector per quantity, so that each
// phase of a DEM step streams only the columns it touches. Rotation columns (angular velocity, torque,
// moment of inertia) exist only when rotation is on: a scene without rotation allocates none of them.
//
// A parcel of scale factor l stands for l^3 primary particles of diameter d0 = 2 radius / l
// (Jurtz et al. 2020, Sec. 2.1); mass and inertia are the parcel's own (mass = rho pi (l d0)^3 / 6).
#include <cstddef>
#include <cstdint>
#include <memory>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "engine/graph/FieldStore.hpp"

namespace cgdem::dem {

using Vec3 = Eigen::Vector3d;
using ParcelId = std::int64_t;   // stable identity, survives spatial sorting and removal

// The core parcel columns, declared in the run's field store (engine/graph/FieldStore.hpp) by the DEM: the
// members are the store's own vectors, so the DEM's inner loops index them directly, and every column any
// effect registers at Location::Parcel moves with them on add, compact and permute.
struct ParcelArrays {
private:
    std::unique_ptr<graph::FieldStore> ownStore_;   // parcels outside a run (tests, tools) own their store

public:
    ParcelArrays(graph::FieldStore& store, bool withRotation);
    explicit ParcelArrays(bool withRotation = true);
    // A moved-to set names the same columns (and takes over an owned store).
    ParcelArrays(ParcelArrays&& other) noexcept;
    ParcelArrays(const ParcelArrays&) = delete;
    ParcelArrays& operator=(const ParcelArrays&) = delete;

    graph::FieldStore& store;
    const bool rotation;

private:
    // Stand-ins for the rotation columns of a scene without rotation: empty, never grown.
    std::vector<Vec3> noRotationVectors_[2];
    std::vector<double> noInertia_;

public:
    std::vector<Vec3>& position;          // [m]
    std::vector<Vec3>& velocity;          // [m/s]
    std::vector<Vec3>& force;             // total force of the last gather [N]
    std::vector<double>& radius;          // parcel radius [m]
    std::vector<double>& mass;            // [kg]
    std::vector<double>& primaryDiameter; // d0 [m]
    std::vector<double>& scaleFactor;     // l = d_parcel / d0
    std::vector<std::uint16_t>& material; // index into the material table
    std::vector<std::int32_t>& cell;      // mesh cell holding the centre, -1 = not located
    std::vector<ParcelId>& id;
    // Only when rotation is on (empty otherwise):
    std::vector<Vec3>& angularVelocity;   // [rad/s]
    std::vector<Vec3>& torque;            // [N m]
    std::vector<double>& inertia;         // moment of inertia of a solid sphere, 2/5 m r^2 [kg m^2]

    std::size_t size() const { return position.size(); }
    bool empty() const { return position.empty(); }

    // Appends one parcel at rest (every registered parcel column grows); inertia follows from mass and
    // radius. Returns its index.
    std::size_t add(const Vec3& x, const Vec3& v, double parcelRadius, double parcelMass, double d0, double l,
                    std::uint16_t materialIndex, ParcelId parcelId);
    void reserve(std::size_t n) { store.reserveParcels(n); }
    // Keeps the parcels where keep[i] is true, in their order (removal of exited or lost parcels).
    void compact(const std::vector<char>& keep) { store.compactParcels(keep); }
    // Reorders every parcel column: new index k holds old parcel order[k] (spatial sorting for locality).
    void permute(const std::vector<std::size_t>& order) { store.permuteParcels(order); }

    // Heap bytes of all parcel columns of the store and their per-parcel cost (capacity, not only size).
    std::size_t memoryBytes() const;
    std::size_t bytesPerParcel() const { return store.bytesPerParcel(); }
};

} // namespace cgdem::dem
