#pragma once
// Parcels as structs of arrays (MFIX-Exa style columns): one std::vector per quantity, so that each
// phase of a DEM step streams only the columns it touches. Rotation columns (angular velocity, torque,
// moment of inertia) exist only when rotation is on: a scene without rotation allocates none of them.
//
// A parcel of scale factor l stands for l^3 primary particles of diameter d0 = 2 radius / l
// (Jurtz et al. 2020, Sec. 2.1); mass and inertia are the parcel's own (mass = rho pi (l d0)^3 / 6).
#include <cstddef>
#include <cstdint>
#include <iosfwd>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace cgdem::dem {

using Vec3 = Eigen::Vector3d;
using ParcelId = std::int64_t;   // stable identity, survives spatial sorting and removal

struct ParcelArrays {
    explicit ParcelArrays(bool withRotation = true) : rotation(withRotation) {}

    bool rotation;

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
    // Only when rotation is on:
    std::vector<Vec3> angularVelocity;   // [rad/s]
    std::vector<Vec3> torque;            // [N m]
    std::vector<double> inertia;         // moment of inertia of a solid sphere, 2/5 m r^2 [kg m^2]

    std::size_t size() const { return position.size(); }
    bool empty() const { return position.empty(); }

    // Appends one parcel at rest; inertia follows from mass and radius. Returns its index.
    std::size_t add(const Vec3& x, const Vec3& v, double parcelRadius, double parcelMass, double d0, double l,
                    std::uint16_t materialIndex, ParcelId parcelId);
    void reserve(std::size_t n);
    // Keeps the parcels where keep[i] is true, in their order (removal of exited or lost parcels).
    void compact(const std::vector<char>& keep);
    // Reorders every column: new index k holds old parcel order[k] (spatial sorting for locality).
    void permute(const std::vector<std::size_t>& order);

    // Heap bytes of the allocated columns and their per-parcel cost (capacity, not only size).
    std::size_t memoryBytes() const;
    std::size_t bytesPerParcel() const;   // sum of column element sizes: what one more parcel costs

    // Every column, bit for bit (checkpoints). Loading refuses a rotation flag or column lengths that
    // differ from what was saved (std::runtime_error).
    void saveCheckpoint(std::ostream& out) const;
    void loadCheckpoint(std::istream& in);
};

} // namespace cgdem::dem
