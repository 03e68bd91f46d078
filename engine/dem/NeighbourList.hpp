#pragma once
// Binning plus a Verlet list with a skin: all pairs (i < j) whose centres are closer than r_i + r_j + skin,
// rebuilt when any parcel moved more than half the skin since the last build (then no pair can have come
// into contact unseen). Pairs are stored sorted by (first, second) with CSR offsets per first parcel and a
// reverse CSR per second parcel, so forces can be gathered per parcel in a fixed order whatever the
// thread count. Built in parallel with oneTBB; the result does not depend on the thread count.
#include <cstddef>
#include <cstdint>
#include <iosfwd>
#include <vector>

#include "engine/dem/ParcelArrays.hpp"

namespace cgdem::dem {

class NeighbourList {
public:
    void build(const ParcelArrays& parcels, double skin);
    // True when the list is stale: the parcel count changed or some parcel moved more than skin / 2.
    bool needsRebuild(const ParcelArrays& parcels) const;
    void invalidate() { valid_ = false; }
    // The per-parcel half of needsRebuild, for a caller that already streams the positions (the drift):
    // true when the list is not valid for `parcelCount` parcels (then every parcel counts as moved far).
    bool stale(std::size_t parcelCount) const { return !valid_ || referencePosition_.size() != parcelCount; }
    bool movedFar(std::size_t i, const Vec3& x) const { return (x - referencePosition_[i]).squaredNorm() > 0.25 * skin * skin; }

    // Parcel order by bin (z, y, x) for spatial sorting (locality of the pair loops).
    static std::vector<std::size_t> spatialOrder(const ParcelArrays& parcels, double binSize);

    std::size_t pairCount() const { return first.size(); }
    std::size_t memoryBytes() const;
    // The whole list with its reference positions (checkpoints): a restart continues with the same pairs in
    // the same order and rebuilds exactly when the uninterrupted run does.
    void saveCheckpoint(std::ostream& out) const;
    void loadCheckpoint(std::istream& in, std::size_t parcelCount, std::size_t builtCount);

    std::vector<std::uint32_t> first, second;    // pair p joins parcels first[p] < second[p]
    std::vector<std::uint32_t> firstOffsets;     // pairs of parcel i as first: [firstOffsets[i], firstOffsets[i+1])
    std::vector<std::uint32_t> secondOffsets;    // pairs of parcel i as second: secondPairs[secondOffsets[i] ..)
    std::vector<std::uint32_t> secondPairs;      //   in increasing pair order
    long builds = 0;
    double skin = 0.0;

private:
    std::vector<Vec3> referencePosition_;
    bool valid_ = false;
};

} // namespace cgdem::dem
