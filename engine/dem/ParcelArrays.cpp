#include "engine/dem/ParcelArrays.hpp"

#include <stdexcept>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "engine/dem/ColumnStream.hpp"

namespace cgdem::dem {

namespace {
// Applies f to every allocated column; the one place that lists them, so add/compact/permute/memory
// cannot forget a column.
template <class Arrays, class F>
void forEachColumn(Arrays& p, F&& f) {
    f(p.position);
    f(p.velocity);
    f(p.force);
    f(p.radius);
    f(p.mass);
    f(p.primaryDiameter);
    f(p.scaleFactor);
    f(p.material);
    f(p.cell);
    f(p.id);
    if (p.rotation) {
        f(p.angularVelocity);
        f(p.torque);
        f(p.inertia);
    }
}
} // namespace

std::size_t ParcelArrays::add(const Vec3& x, const Vec3& v, double parcelRadius, double parcelMass, double d0,
                              double l, std::uint16_t materialIndex, ParcelId parcelId) {
    position.push_back(x);
    velocity.push_back(v);
    force.push_back(Vec3::Zero());
    radius.push_back(parcelRadius);
    mass.push_back(parcelMass);
    primaryDiameter.push_back(d0);
    scaleFactor.push_back(l);
    material.push_back(materialIndex);
    cell.push_back(-1);
    id.push_back(parcelId);
    if (rotation) {
        angularVelocity.push_back(Vec3::Zero());
        torque.push_back(Vec3::Zero());
        inertia.push_back(0.4 * parcelMass * parcelRadius * parcelRadius);
    }
    return position.size() - 1;
}

void ParcelArrays::reserve(std::size_t n) {
    forEachColumn(*this, [n](auto& column) { column.reserve(n); });
}

void ParcelArrays::compact(const std::vector<char>& keep) {
    if (keep.size() != size()) throw std::logic_error("ParcelArrays::compact: mask size differs from parcel count");
    forEachColumn(*this, [&](auto& column) {
        std::size_t out = 0;
        for (std::size_t i = 0; i < column.size(); ++i)
            if (keep[i]) column[out++] = column[i];
        column.resize(out);
    });
}

void ParcelArrays::permute(const std::vector<std::size_t>& order) {
    if (order.size() != size()) throw std::logic_error("ParcelArrays::permute: order size differs from parcel count");
    forEachColumn(*this, [&](auto& column) {
        const auto copy = column;
        tbb::parallel_for(tbb::blocked_range<std::size_t>(0, order.size(), 4096), [&](const tbb::blocked_range<std::size_t>& r) {
            for (std::size_t k = r.begin(); k < r.end(); ++k) column[k] = copy[order[k]];
        });
    });
}

std::size_t ParcelArrays::memoryBytes() const {
    std::size_t bytes = 0;
    forEachColumn(*this, [&](const auto& column) { bytes += column.capacity() * sizeof(column[0]); });
    return bytes;
}

std::size_t ParcelArrays::bytesPerParcel() const {
    std::size_t bytes = 0;
    forEachColumn(*this, [&](const auto& column) { bytes += sizeof(column[0]); });
    return bytes;
}

void ParcelArrays::saveCheckpoint(std::ostream& out) const {
    graph::checkpoint::write<std::uint8_t>(out, rotation ? 1 : 0);
    graph::checkpoint::write<std::uint64_t>(out, size());
    forEachColumn(*this, [&](const auto& column) { column::write(out, column); });
}

void ParcelArrays::loadCheckpoint(std::istream& in) {
    const bool savedRotation = graph::checkpoint::read<std::uint8_t>(in) != 0;
    if (savedRotation != rotation)
        throw std::runtime_error(fmt::format("parcels saved with rotation {}, this case has rotation {}", savedRotation, rotation));
    const auto n = static_cast<std::size_t>(graph::checkpoint::read<std::uint64_t>(in));
    forEachColumn(*this, [&](auto& column) { column::readSized(in, column, n, "parcels"); });
}

} // namespace cgdem::dem
