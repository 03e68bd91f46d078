// The coupling's checkpoint section. Within a coupling step every array is recomputed from the DEM and
// gas state before it is read (voidage → drag → exchange), and the exchange fields the next gas step
// reads are saved by the gas section (GasState), the fluid forces and drag impulses by the DEM section. What only the
// coupling carries across steps are its run counters: the clamped-cell total and the smallest unclamped
// voidage of the run (summary.json "health" and "coupling"), which a restart would otherwise start from
// zero. The per-cell and per-parcel results are saved too, so that output written before the first
// restarted step (the drag_force parcel field, the last-step counts) is the uninterrupted run's.
#include <cstdint>
#include <istream>
#include <ostream>
#include <stdexcept>
#include <string>

#include <fmt/format.h>

#include "engine/coupling/CouplingSystem.hpp"
#include "engine/dem/ColumnStream.hpp"
#include "engine/graph/CheckpointStream.hpp"

namespace cgdem::coupling {

namespace {
namespace ck = graph::checkpoint;
namespace column = dem::column;

// Bumped whenever the section's contents change, so an older file is refused by name, not misread.
constexpr std::uint32_t kCouplingSectionLayout = 2;

template <class T>
void readCellColumn(std::istream& in, std::vector<T>& values, std::size_t cells, const char* what) {
    column::read(in, values);
    if (values.size() != cells)
        throw std::runtime_error(fmt::format("coupling column '{}' holds {} entries, the mesh has {} cells", what, values.size(), cells));
}

template <class T>
void readParcelColumn(std::istream& in, std::vector<T>& values, std::size_t parcels, const char* what) {
    column::read(in, values);
    if (values.size() != parcels)
        throw std::runtime_error(fmt::format("coupling column '{}' holds {} entries, the drag column {}", what, values.size(), parcels));
}
} // namespace

void CouplingSystem::saveCheckpoint(std::ostream& out) const {
    ck::write(out, kCouplingSectionLayout);
    column::write(out, solids_);
    column::write(out, voidage_);
    column::write(out, cellCoefficient_);
    column::write(out, cellSource_);
    column::write(out, dragForce_);
    column::write(out, pressureForce_);
    column::write(out, gasSource_);
    column::write(out, parcelCoefficient_);
    column::write(out, subStepCoefficient_);
    column::write(out, parcelGasVelocity_);
    column::write(out, correction_);
    for (const Vec3* v : {&chargedToGas_, &receivedByParcels_, &predictedImpulse_})
        for (int d = 0; d < 3; ++d) ck::write(out, (*v)[d]);
    ck::write(out, momentumScale_);
    ck::write(out, predictedScale_);
    ck::write<std::int64_t>(out, clampedCells_);
    ck::write<std::int64_t>(out, clampedTotal_);
    ck::write<std::int64_t>(out, spreadCells_);
    ck::write(out, minVoidageSeen_);
}

void CouplingSystem::loadCheckpoint(std::istream& in) {
    const auto layout = ck::read<std::uint32_t>(in);
    if (layout != kCouplingSectionLayout)
        throw std::runtime_error(fmt::format("coupling section layout {}, this cgdem reads layout {}", layout, kCouplingSectionLayout));
    const std::size_t cells = static_cast<std::size_t>(mesh_->nCells());
    readCellColumn(in, solids_, cells, "solids");
    readCellColumn(in, voidage_, cells, "voidage");
    readCellColumn(in, cellCoefficient_, cells, "exchange_coefficient");
    readCellColumn(in, cellSource_, cells, "exchange_source");
    column::read(in, dragForce_);
    const std::size_t parcels = dragForce_.size();
    readParcelColumn(in, pressureForce_, parcels, "pressure_force");
    readParcelColumn(in, gasSource_, parcels, "gas_source");
    readParcelColumn(in, parcelCoefficient_, parcels, "parcel_coefficient");
    readParcelColumn(in, subStepCoefficient_, parcels, "sub_step_coefficient");
    readParcelColumn(in, parcelGasVelocity_, parcels, "parcel_gas_velocity");
    column::read(in, correction_);   // empty without a drag correction
    if (!correction_.empty() && correction_.size() != parcels)
        throw std::runtime_error(fmt::format("coupling column 'correction' holds {} entries, the drag column {}", correction_.size(), parcels));
    for (Vec3* v : {&chargedToGas_, &receivedByParcels_, &predictedImpulse_})
        for (int d = 0; d < 3; ++d) (*v)[d] = ck::read<double>(in);
    momentumScale_ = ck::read<double>(in);
    predictedScale_ = ck::read<double>(in);
    clampedCells_ = ck::read<std::int64_t>(in);
    clampedTotal_ = ck::read<std::int64_t>(in);
    spreadCells_ = ck::read<std::int64_t>(in);
    minVoidageSeen_ = ck::read<double>(in);
}

} // namespace cgdem::coupling
