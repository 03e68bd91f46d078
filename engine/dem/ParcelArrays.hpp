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

// The core parcel columns: the DEM's own vectors (its inner loops index them directly), adopted by the run's
// field store (engine/graph/FieldStore.hpp), so every column any effect registers at Location::Parcel moves
// with them on add, compact and permute, and checkpoints, output and memory reports see them as fields.
struct ParcelArrays {
private:
    std::unique_ptr<graph::FieldStore> ownStore_;   // parcels outside a run (tests, tools) own their store
    ParcelArrays(std::unique_ptr<graph::FieldStore> own, graph::FieldStore* given, bool withRotation);

public:
    ParcelArrays(graph::FieldStore& store, bool withRotation);
    explicit ParcelArrays(bool withRotation = true);
    // A moved-to set takes over the columns (and an owned store), which it rebinds in the store.
    ParcelArrays(ParcelArrays&& other) noexcept;
    ParcelArrays(const ParcelArrays&) = delete;
    ParcelArrays& operator=(const ParcelArrays&) = delete;

    graph::FieldStore& store;
    const bool rotation;

    std::vector<Vec3> position;          // [m]
    std::vector<Vec3> velocity;          // [m/s]
    std::vector<Vec3> force;             // total force of the last gather [N]
    std::vector<double> radius;          // parcel radius [m]
    std::vector<double> mass;            // [kg]
    std::vector<double> primaryDiameter; // d0 [m]
    std::vector<double> scaleFactor;     // l = d_parcel / d0
    std::vector<std::uint16_t> material; // index into the material table
    std::vector<std::int32_t> cell;      // mesh cell holding the centre, -1 = not located
    std::vector<ParcelId> id;
    // Only when rotation is on (empty, and no field, otherwise):
    std::vector<Vec3> angularVelocity;   // [rad/s]
    std::vector<Vec3> torque;            // [N m]
    std::vector<double> inertia;         // moment of inertia of a solid sphere, 2/5 m r^2 [kg m^2]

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

private:
    void rebindAll();
    std::vector<int> fieldIds_;                               // of the adopted columns, in member order
    std::shared_ptr<const std::vector<double>*> radiusOut_;   // what the derived diameter reads
};

} // namespace cgdem::dem
