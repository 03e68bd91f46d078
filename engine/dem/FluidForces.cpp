#include "engine/dem/FluidForces.hpp"

#include <stdexcept>

#include "engine/dem/ColumnStream.hpp"

namespace cgdem::dem {

namespace {
template <class T>
void adoptColumn(graph::FieldStore& store, std::vector<T>& column, const char* name, const char* output, const char* unit,
                 T initial) {
    store.adopt<T>(graph::fieldSpec(name, "coupling", graph::Location::Parcel, unit, output, true), column, initial);
}
} // namespace

void FluidForces::enable() {
    if (enabled()) return;
    enabled_ = true;
    adoptColumn<Vec3>(store_, heldForce_, "coupling.held_force", "", "N", Vec3::Zero());
    adoptColumn<double>(store_, dragCoefficient_, "coupling.drag_coefficient", "", "kg/s", 0.0);
    adoptColumn<Vec3>(store_, gasVelocity_, "coupling.gas_velocity_at_parcel", "", "m/s", Vec3::Zero());
    // At the parcel's current velocity: the drag the parcel feels, written as the .vtp's drag_force.
    adoptColumn<Vec3>(store_, dragForce_, "coupling.drag_force", "drag_force", "N", Vec3::Zero());
    adoptColumn<Vec3>(store_, unchargedImpulse_, "coupling.uncharged_impulse", "", "N s", Vec3::Zero());
    adoptColumn<std::int32_t>(store_, couplingCell_, "coupling.coupling_cell", "", "", -1);
    adoptColumn<Vec3>(store_, otherImpulse_, "coupling.other_impulse", "", "N s", Vec3::Zero());
    elapsed = 0.0;
    removedImpulse.clear();
    removedCell.clear();
    // A leaving parcel hands on what the gas was not yet charged for (FluidForces.hpp).
    store_.onParcelRemoval([this](const std::vector<char>& keep) {
        const auto& cell = couplingCell();
        const auto& impulse = unchargedImpulse();
        for (std::size_t i = 0; i < keep.size(); ++i)
            if (!keep[i] && cell[i] >= 0) {
                removedImpulse.push_back(impulse[i]);
                removedCell.push_back(cell[i]);
            }
    });
}

void FluidForces::clearRemoved() {
    removedImpulse.clear();
    removedCell.clear();
}

std::size_t FluidForces::memoryBytes() const {
    return removedImpulse.capacity() * sizeof(Vec3) + removedCell.capacity() * sizeof(std::int32_t);
}

void FluidForces::saveCheckpoint(std::ostream& out) const {
    graph::checkpoint::write<std::uint8_t>(out, enabled() ? 1 : 0);
    if (!enabled()) return;
    graph::checkpoint::write(out, elapsed);
    column::write(out, removedImpulse);
    column::write(out, removedCell);
}

void FluidForces::loadCheckpoint(std::istream& in) {
    const bool saved = graph::checkpoint::read<std::uint8_t>(in) != 0;
    if (saved != enabled())
        throw std::runtime_error(saved ? "the checkpoint holds the gas's forces on the parcels, this scene has no gas"
                                       : "this scene couples the parcels to a gas, the checkpoint has no gas forces");
    if (!saved) return;
    elapsed = graph::checkpoint::read<double>(in);
    column::read(in, removedImpulse);
    column::readSized(in, removedCell, removedImpulse.size(), "fluid.removed_cell");
}

} // namespace cgdem::dem
