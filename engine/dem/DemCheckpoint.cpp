#include "engine/dem/DemCheckpoint.hpp"

#include <stdexcept>

#include <fmt/format.h>

#include "engine/dem/ColumnStream.hpp"
#include "engine/dem/WallContacts.hpp"

namespace cgdem::dem {

namespace ck = graph::checkpoint;

namespace {
// Bumped whenever the layout below changes; io/Checkpoint's file version covers only the framing.
constexpr std::uint32_t kDemSectionLayout = 5;   // 5: parcel and pair columns in the field section

// A column that is either unused (empty) or one entry per parcel / pair.
template <class T>
void readOptional(std::istream& in, std::vector<T>& values, std::size_t expected, const char* what) {
    column::read(in, values);
    if (!values.empty() && values.size() != expected)
        throw std::runtime_error(fmt::format("DEM column '{}' holds {} entries, expected 0 or {}", what, values.size(), expected));
}
} // namespace

void NeighbourList::saveCheckpoint(std::ostream& out) const {
    ck::write<std::uint8_t>(out, valid_ ? 1 : 0);
    ck::write<std::int64_t>(out, builds);
    ck::write(out, skin);
    column::write(out, first);
    column::write(out, second);
    column::write(out, firstOffsets);
    column::write(out, secondOffsets);
    column::write(out, secondPairs);
    column::write(out, referencePosition_);
}

void NeighbourList::loadCheckpoint(std::istream& in, std::size_t parcelCount, std::size_t builtCount) {
    // A list invalidated by a removal since its build (parcels leaving in the step the checkpoint ends) still
    // holds the indices of `builtCount` parcels: the next rebuild reads them only to carry the contact history
    // by the ids of that build.
    valid_ = ck::read<std::uint8_t>(in) != 0;
    builds = static_cast<long>(ck::read<std::int64_t>(in));
    skin = ck::read<double>(in);
    column::read(in, first);
    column::readSized(in, second, first.size(), "neighbours.second");
    readOptional(in, firstOffsets, builtCount + 1, "neighbours.first_offsets");
    readOptional(in, secondOffsets, builtCount + 1, "neighbours.second_offsets");
    column::readSized(in, secondPairs, first.size(), "neighbours.second_pairs");
    column::read(in, referencePosition_);
    for (const std::uint32_t i : first) if (i >= builtCount) throw std::runtime_error("neighbour list names a parcel beyond the count");
    for (const std::uint32_t j : second) if (j >= builtCount) throw std::runtime_error("neighbour list names a parcel beyond the count");
    if (valid_ && builtCount != parcelCount) throw std::runtime_error("a valid neighbour list of another parcel count");
    for (const std::uint32_t p : secondPairs) if (p >= first.size()) throw std::runtime_error("neighbour list names a pair beyond the count");
    if (valid_ && (firstOffsets.size() != parcelCount + 1 || referencePosition_.size() != parcelCount))
        throw std::runtime_error("a valid neighbour list of another parcel count");
}

void DemSystem::saveCheckpoint(std::ostream& out) const {
    ck::write(out, kDemSectionLayout);
    // The parcel columns (core and registered) are the field store's section (FieldStore::saveCheckpoint).
    fluid.saveCheckpoint(out);
    column::write(out, wallParcels);
    column::write(out, wallForce);
    column::write(out, wallTorque);
    ck::write(out, counters);
    ck::write<std::int64_t>(out, nextId_);
    ck::write<std::int64_t>(out, steps_);
    ck::write<std::int64_t>(out, rebuildsSinceSort_);
    ck::write<std::uint8_t>(out, forcesCurrent_ ? 1 : 0);
    ck::write(out, pairOverlapRelative_);
    ck::write(out, wallOverlapRelative_);
    column::write(out, oldIds_);
    neighbours.saveCheckpoint(out);   // the pair columns are contact-pair fields of the store's section
}

void DemSystem::loadCheckpoint(std::istream& in) {
    const auto layout = ck::read<std::uint32_t>(in);
    if (layout != kDemSectionLayout)
        throw std::runtime_error(fmt::format("DEM section layout {}, this cgdem reads layout {}", layout, kDemSectionLayout));
    const std::size_t n = parcels.size();   // restored by the field section, read before this one
    fluid.loadCheckpoint(in);
    column::read(in, wallParcels);
    for (std::size_t k = 0; k < wallParcels.size(); ++k)
        if (wallParcels[k] >= n || (k > 0 && wallParcels[k] <= wallParcels[k - 1]))
            throw std::runtime_error("the near-wall parcel list is not increasing within the parcel count");
    readOptional(in, wallForce, wallParcels.size(), "wall_force");
    readOptional(in, wallTorque, wallParcels.size(), "wall_torque");
    counters = ck::read<DemCounters>(in);
    nextId_ = ck::read<std::int64_t>(in);
    steps_ = static_cast<long>(ck::read<std::int64_t>(in));
    rebuildsSinceSort_ = static_cast<long>(ck::read<std::int64_t>(in));
    forcesCurrent_ = ck::read<std::uint8_t>(in) != 0;
    pairOverlapRelative_ = ck::read<double>(in);
    wallOverlapRelative_ = ck::read<double>(in);
    column::read(in, oldIds_);
    // oldIds_ holds the ids of the last build (empty before the first).
    neighbours.loadCheckpoint(in, n, oldIds_.empty() ? n : oldIds_.size());
    // Each pair column (restored by the field section) holds one entry per pair if this scene uses it and
    // none otherwise, as resizePairs makes them: the pair pass and the next rebuild's history transfer index
    // them by pair unchecked, so a column of another length (a checkpoint edited) is refused.
    const std::size_t nPairs = neighbours.pairCount();
    const bool rotation = parcels.rotation, rolling = rolling_ != nullptr;
    const bool rollingHistory = rolling && rolling_->needsHistory();
    auto pairColumn = [&](const auto& values, bool used, const char* what) {
        const std::size_t expected = used ? nPairs : 0;
        if (values.size() != expected)
            throw std::runtime_error(fmt::format("DEM column '{}' holds {} entries, expected {} ({} pairs; rotation {}, rolling "
                                                 "model {})", what, values.size(), expected, nPairs, rotation ? "on" : "off",
                                                 rolling ? rolling_->name() : std::string("none")));
    };
    pairColumn(pairs.tangentialSpring, true, "pairs.tangential_spring");
    pairColumn(pairs.rollingSpring, rollingHistory, "pairs.rolling_spring");
    pairColumn(pairs.force, true, "pairs.force");
    pairColumn(pairs.torqueFirst, rotation, "pairs.torque_first");
    pairColumn(pairs.torqueSecond, rotation, "pairs.torque_second");
    pairColumn(pairs.normal, rolling, "pairs.normal");
    pairColumn(pairs.normalForce, rolling, "pairs.normal_force");
    pairColumn(pairs.normalStiffness, rolling, "pairs.normal_stiffness");
    pairColumn(pairs.rollingTorque, rolling, "pairs.rolling_torque");
    if (counters.inserted - counters.exited - counters.lost != static_cast<long long>(n))
        throw std::runtime_error(fmt::format("DEM counters inserted {} - exited {} - lost {} do not balance {} parcels",
                                             counters.inserted, counters.exited, counters.lost, n));
}

void WallContacts::saveCheckpoint(std::ostream& out) const {
    ck::write<std::int64_t>(out, candidateBuild_);
    column::write(out, nearIds_);
    column::write(out, candidateOffsets_);
    column::write(out, candidates_);
    column::write(out, slotCount_);
    column::write(out, slotKey_);
    column::write(out, slotNormal_);
    column::write(out, slotSpring_);
    column::write(out, slotRollingSpring_);
}

void WallContacts::loadCheckpoint(std::istream& in) {
    candidateBuild_ = static_cast<long>(ck::read<std::int64_t>(in));
    // Slots and candidates are per near-wall parcel of the last wall pass. A removal since (parcels leaving
    // through an outlet in the step the checkpoint ends) emptied the DEM's near-wall list but not these:
    // compute() rebuilds them from the ids at the next pass, so both lengths are valid.
    column::read(in, nearIds_);
    const std::size_t n = nearIds_.size();
    if (!dem_->wallParcels.empty() && dem_->wallParcels.size() != n)
        throw std::runtime_error(fmt::format("DEM column 'walls.near_ids' holds {} entries, expected 0 or {}", n,
                                             dem_->wallParcels.size()));
    readOptional(in, candidateOffsets_, n + 1, "walls.candidate_offsets");
    column::read(in, candidates_);
    if (!candidateOffsets_.empty() && candidateOffsets_.back() != candidates_.size())
        throw std::runtime_error("wall candidate offsets do not match the candidate count");
    for (const std::uint32_t t : candidates_)
        if (t >= surface_->triangleVertices.size()) throw std::runtime_error("wall candidate names a triangle beyond the surface");
    readOptional(in, slotCount_, n, "walls.slot_count");
    readOptional(in, slotKey_, n * kSlots, "walls.slot_key");
    readOptional(in, slotNormal_, n * kSlots, "walls.slot_normal");
    readOptional(in, slotSpring_, n * kSlots, "walls.slot_spring");
    readOptional(in, slotRollingSpring_, n * kSlots, "walls.slot_rolling_spring");
    parcelOrderSeen_ = dem_->parcels.store.parcelOrderVersion();   // the restored indices are current
}

void registerDemCheckpoint(graph::SimulationState& state, DemSystem& dem) {
    graph::SimulationState* owner = &state;
    state.checkpointSections.push_back(
        {"dem",
         [owner, &dem](std::ostream& out) {
             dem.saveCheckpoint(out);
             const WallContacts* walls = owner->find<WallContacts>();
             ck::write<std::uint8_t>(out, walls ? 1 : 0);
             if (walls) walls->saveCheckpoint(out);
         },
         [owner, &dem](std::istream& in) {
             dem.loadCheckpoint(in);
             WallContacts* walls = owner->find<WallContacts>();
             const bool savedWalls = ck::read<std::uint8_t>(in) != 0;
             if (savedWalls != (walls != nullptr))
                 throw std::runtime_error(savedWalls ? "the checkpoint has wall contacts, this scene has no walls"
                                                     : "this scene has walls, the checkpoint has no wall contacts");
             if (walls) walls->loadCheckpoint(in);
         }});
}

} // namespace cgdem::dem
