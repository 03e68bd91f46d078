#include "engine/dem/FluidForces.hpp"

#include "engine/dem/ColumnStream.hpp"

namespace cgdem::dem {

namespace {
template <class T>
void compactColumn(std::vector<T>& column, const std::vector<char>& keep) {
    std::size_t out = 0;
    for (std::size_t i = 0; i < keep.size(); ++i) if (keep[i]) column[out++] = column[i];
    column.resize(out);
}
template <class T>
void permuteColumn(std::vector<T>& column, const std::vector<std::size_t>& order) {
    std::vector<T> copy = column;
    for (std::size_t k = 0; k < order.size(); ++k) column[k] = copy[order[k]];
}
template <class T>
std::size_t bytesOf(const std::vector<T>& v) { return v.capacity() * sizeof(T); }
} // namespace

void FluidForces::enable(std::size_t n) {
    enabled_ = true;
    heldForce.assign(n, Vec3::Zero());
    dragCoefficient.assign(n, 0.0);
    gasVelocity.assign(n, Vec3::Zero());
    dragForce.assign(n, Vec3::Zero());
    unchargedImpulse.assign(n, Vec3::Zero());
    couplingCell.assign(n, -1);
    otherImpulse.assign(n, Vec3::Zero());
    elapsed = 0.0;
    removedImpulse.clear();
    removedCell.clear();
}

void FluidForces::pushParcel() {
    if (!enabled_) return;
    heldForce.push_back(Vec3::Zero());
    dragCoefficient.push_back(0.0);
    gasVelocity.push_back(Vec3::Zero());
    dragForce.push_back(Vec3::Zero());
    unchargedImpulse.push_back(Vec3::Zero());
    couplingCell.push_back(-1);
    otherImpulse.push_back(Vec3::Zero());
}

void FluidForces::compact(const std::vector<char>& keep) {
    if (!enabled_) return;
    for (std::size_t i = 0; i < keep.size(); ++i)
        if (!keep[i] && couplingCell[i] >= 0) {
            removedImpulse.push_back(unchargedImpulse[i]);
            removedCell.push_back(couplingCell[i]);
        }
    compactColumn(heldForce, keep);
    compactColumn(dragCoefficient, keep);
    compactColumn(gasVelocity, keep);
    compactColumn(dragForce, keep);
    compactColumn(unchargedImpulse, keep);
    compactColumn(couplingCell, keep);
    compactColumn(otherImpulse, keep);
}

void FluidForces::permute(const std::vector<std::size_t>& order) {
    if (!enabled_) return;
    permuteColumn(heldForce, order);
    permuteColumn(dragCoefficient, order);
    permuteColumn(gasVelocity, order);
    permuteColumn(dragForce, order);
    permuteColumn(unchargedImpulse, order);
    permuteColumn(couplingCell, order);
    permuteColumn(otherImpulse, order);
}

void FluidForces::clearRemoved() {
    removedImpulse.clear();
    removedCell.clear();
}

std::size_t FluidForces::memoryBytes() const {
    return bytesOf(heldForce) + bytesOf(dragCoefficient) + bytesOf(gasVelocity) + bytesOf(dragForce) +
           bytesOf(unchargedImpulse) + bytesOf(couplingCell) + bytesOf(otherImpulse) + bytesOf(removedImpulse) + bytesOf(removedCell);
}

std::size_t FluidForces::bytesPerParcel() const {
    return enabled_ ? 5 * sizeof(Vec3) + sizeof(double) + sizeof(std::int32_t) : 0;
}

void FluidForces::saveCheckpoint(std::ostream& out) const {
    graph::checkpoint::write<std::uint8_t>(out, enabled_ ? 1 : 0);
    if (!enabled_) return;
    column::write(out, heldForce);
    column::write(out, dragCoefficient);
    column::write(out, gasVelocity);
    column::write(out, dragForce);
    column::write(out, unchargedImpulse);
    column::write(out, couplingCell);
    column::write(out, otherImpulse);
    graph::checkpoint::write(out, elapsed);
    column::write(out, removedImpulse);
    column::write(out, removedCell);
}

void FluidForces::loadCheckpoint(std::istream& in, std::size_t n) {
    enabled_ = graph::checkpoint::read<std::uint8_t>(in) != 0;
    if (!enabled_) {
        *this = FluidForces{};
        return;
    }
    column::readSized(in, heldForce, n, "fluid.held_force");
    column::readSized(in, dragCoefficient, n, "fluid.drag_coefficient");
    column::readSized(in, gasVelocity, n, "fluid.gas_velocity");
    column::readSized(in, dragForce, n, "fluid.drag_force");
    column::readSized(in, unchargedImpulse, n, "fluid.uncharged_impulse");
    column::readSized(in, couplingCell, n, "fluid.coupling_cell");
    column::readSized(in, otherImpulse, n, "fluid.other_impulse");
    elapsed = graph::checkpoint::read<double>(in);
    column::read(in, removedImpulse);
    column::readSized(in, removedCell, removedImpulse.size(), "fluid.removed_cell");
}

} // namespace cgdem::dem
