#include "engine/dem/ParcelArrays.hpp"

namespace cgdem::dem {

namespace {
template <class T>
int adopt(graph::FieldStore& store, std::vector<T>& column, const char* name, const char* output, const char* unit,
          T initial = T{}) {
    // Every core column is carried across steps.
    return store.adopt<T>(graph::fieldSpec(name, "dem", graph::Location::Parcel, unit, output, true), column, initial).id();
}
} // namespace

ParcelArrays::ParcelArrays(bool withRotation) : ParcelArrays(std::make_unique<graph::FieldStore>(), nullptr, withRotation) {}

ParcelArrays::ParcelArrays(graph::FieldStore& fieldStore, bool withRotation) : ParcelArrays(nullptr, &fieldStore, withRotation) {}

// Declaration order is output order in the .vtp files.
ParcelArrays::ParcelArrays(std::unique_ptr<graph::FieldStore> own, graph::FieldStore* given, bool withRotation)
    : ownStore_(std::move(own)), store(given ? *given : *ownStore_), rotation(withRotation),
      radiusOut_(std::make_shared<const std::vector<double>*>(&radius)) {
    fieldIds_ = {adopt(store, position, "dem.position", "", "m", Vec3(Vec3::Zero())),
                 adopt(store, velocity, "dem.velocity", "velocity", "m/s", Vec3(Vec3::Zero())),
                 adopt(store, force, "dem.force", "force", "N", Vec3(Vec3::Zero())),
                 adopt(store, radius, "dem.radius", "", "m"),
                 adopt(store, mass, "dem.mass", "mass", "kg"),
                 adopt(store, primaryDiameter, "dem.primary_diameter", "primary_diameter", "m"),
                 adopt(store, scaleFactor, "dem.scale_factor", "scale_factor", "1"),
                 adopt(store, material, "dem.material", "", ""),
                 adopt(store, cell, "dem.cell", "", "", std::int32_t{-1}),
                 adopt(store, id, "dem.id", "id", "")};
    if (rotation) {
        fieldIds_.push_back(adopt(store, angularVelocity, "dem.angular_velocity", "angular_velocity", "rad/s", Vec3(Vec3::Zero())));
        fieldIds_.push_back(adopt(store, torque, "dem.torque", "", "N m", Vec3(Vec3::Zero())));
        fieldIds_.push_back(adopt(store, inertia, "dem.inertia", "", "kg m2"));
    }
    // Derived for output: the diameter from the radius.
    auto diameter = std::make_shared<std::vector<double>>();
    store.declareDerived(graph::fieldSpec("dem.diameter", "dem", graph::Location::Parcel, "m", "diameter"), 1, [radii = radiusOut_, diameter] {
        const std::vector<double>& r = **radii;
        diameter->resize(r.size());
        for (std::size_t i = 0; i < diameter->size(); ++i) (*diameter)[i] = 2.0 * r[i];
        return std::span<const double>(*diameter);
    });
}

ParcelArrays::ParcelArrays(ParcelArrays&& o) noexcept
    : ownStore_(std::move(o.ownStore_)), store(o.store), rotation(o.rotation), position(std::move(o.position)),
      velocity(std::move(o.velocity)), force(std::move(o.force)), radius(std::move(o.radius)), mass(std::move(o.mass)),
      primaryDiameter(std::move(o.primaryDiameter)), scaleFactor(std::move(o.scaleFactor)), material(std::move(o.material)),
      cell(std::move(o.cell)), id(std::move(o.id)), angularVelocity(std::move(o.angularVelocity)), torque(std::move(o.torque)),
      inertia(std::move(o.inertia)), fieldIds_(std::move(o.fieldIds_)), radiusOut_(std::move(o.radiusOut_)) {
    rebindAll();
}

void ParcelArrays::rebindAll() {
    void* columns[] = {&position, &velocity, &force, &radius, &mass, &primaryDiameter, &scaleFactor, &material, &cell, &id,
                       &angularVelocity, &torque, &inertia};
    for (std::size_t k = 0; k < fieldIds_.size(); ++k) store.rebind(fieldIds_[k], columns[k]);
    *radiusOut_ = &radius;
}

std::size_t ParcelArrays::add(const Vec3& x, const Vec3& v, double parcelRadius, double parcelMass, double d0,
                              double l, std::uint16_t materialIndex, ParcelId parcelId) {
    const std::size_t i = store.appendParcels(1);
    position[i] = x;
    velocity[i] = v;
    radius[i] = parcelRadius;
    mass[i] = parcelMass;
    primaryDiameter[i] = d0;
    scaleFactor[i] = l;
    material[i] = materialIndex;
    id[i] = parcelId;
    if (rotation) inertia[i] = 0.4 * parcelMass * parcelRadius * parcelRadius;
    return i;
}

std::size_t ParcelArrays::memoryBytes() const {
    std::size_t bytes = 0;
    for (int f = 0; f < store.size(); ++f)
        if (store.spec(f).location == graph::Location::Parcel) bytes += store.bytes(f);
    return bytes;
}

} // namespace cgdem::dem
