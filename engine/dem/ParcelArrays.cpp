#include "engine/dem/ParcelArrays.hpp"

namespace cgdem::dem {

namespace {
template <class T>
std::vector<T>& column(graph::FieldStore& store, const char* name, const char* output, bool checkpointed, const char* unit,
                       T initial = T{}) {
    graph::FieldSpec spec;
    spec.name = name;
    spec.owner = "dem";
    spec.location = graph::Location::Parcel;
    spec.outputName = output;
    spec.checkpointed = checkpointed;
    spec.unit = unit;
    return store.declare<T>(std::move(spec), 0, initial).values();
}
} // namespace

// Declaration order is output order in the .vtp files. Every core column is carried across steps.
ParcelArrays::ParcelArrays(bool withRotation) : ParcelArrays(*new graph::FieldStore, withRotation) {
    ownStore_.reset(&store);
}

ParcelArrays::ParcelArrays(graph::FieldStore& fieldStore, bool withRotation)
    : store(fieldStore), rotation(withRotation),
      position(column<Vec3>(store, "dem.position", "", true, "m", Vec3::Zero())),
      velocity(column<Vec3>(store, "dem.velocity", "velocity", true, "m/s", Vec3::Zero())),
      force(column<Vec3>(store, "dem.force", "force", true, "N", Vec3::Zero())),
      radius(column<double>(store, "dem.radius", "", true, "m")),
      mass(column<double>(store, "dem.mass", "mass", true, "kg")),
      primaryDiameter(column<double>(store, "dem.primary_diameter", "primary_diameter", true, "m")),
      scaleFactor(column<double>(store, "dem.scale_factor", "scale_factor", true, "1")),
      material(column<std::uint16_t>(store, "dem.material", "", true, "")),
      cell(column<std::int32_t>(store, "dem.cell", "", true, "", -1)),
      id(column<ParcelId>(store, "dem.id", "id", true, "")),
      angularVelocity(withRotation ? column<Vec3>(store, "dem.angular_velocity", "angular_velocity", true, "rad/s", Vec3::Zero())
                                   : noRotationVectors_[0]),
      torque(withRotation ? column<Vec3>(store, "dem.torque", "", true, "N m", Vec3::Zero()) : noRotationVectors_[1]),
      inertia(withRotation ? column<double>(store, "dem.inertia", "", true, "kg m2") : noInertia_) {
    // Derived for output: the diameter from the radius.
    auto diameter = std::make_shared<std::vector<double>>();
    graph::FieldSpec spec;
    spec.name = "dem.diameter";
    spec.owner = "dem";
    spec.location = graph::Location::Parcel;
    spec.outputName = "diameter";
    spec.unit = "m";
    store.declareDerived(std::move(spec), 1, [radii = &radius, diameter] {
        diameter->resize(radii->size());
        for (std::size_t i = 0; i < diameter->size(); ++i) (*diameter)[i] = 2.0 * (*radii)[i];
        return std::span<const double>(*diameter);
    });
}

ParcelArrays::ParcelArrays(ParcelArrays&& o) noexcept
    : ownStore_(std::move(o.ownStore_)), store(o.store), rotation(o.rotation), position(o.position), velocity(o.velocity),
      force(o.force), radius(o.radius), mass(o.mass), primaryDiameter(o.primaryDiameter), scaleFactor(o.scaleFactor),
      material(o.material), cell(o.cell), id(o.id),
      angularVelocity(o.rotation ? o.angularVelocity : noRotationVectors_[0]),
      torque(o.rotation ? o.torque : noRotationVectors_[1]), inertia(o.rotation ? o.inertia : noInertia_) {}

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
