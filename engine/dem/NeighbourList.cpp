#include "engine/dem/NeighbourList.hpp"

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <stdexcept>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_reduce.h>

namespace cgdem::dem {

namespace {

struct Bins {
    Vec3 lower = Vec3::Zero();
    Vec3 size = Vec3::Ones();              // edge of one bin per direction [m]
    std::array<long, 3> count{1, 1, 1};
    std::vector<std::uint32_t> start;     // CSR over bins into members
    std::vector<std::uint32_t> members;   // parcel indices, bin by bin, increasing within a bin
    std::vector<std::uint32_t> binOf;

    long index(long ix, long iy, long iz) const { return (iz * count[1] + iy) * count[0] + ix; }
    std::array<long, 3> coordinates(const Vec3& x) const {
        std::array<long, 3> c{};
        for (int d = 0; d < 3; ++d)
            c[d] = std::clamp(static_cast<long>(std::floor((x[d] - lower[d]) / size[d])), 0L, count[d] - 1);
        return c;
    }
};

// Bins of edge ≥ binSize over the parcels' bounding box, at most about 2 bins per parcel so that a few
// stray parcels far away cannot make the grid huge. Counting sort: deterministic.
Bins makeBins(const ParcelArrays& parcels, double binSize) {
    Bins bins;
    const std::size_t n = parcels.size();
    using Box = std::pair<Vec3, Vec3>;
    const Box box = tbb::parallel_reduce(
        tbb::blocked_range<std::size_t>(0, n), Box{Vec3::Constant(INFINITY), Vec3::Constant(-INFINITY)},
        [&](const tbb::blocked_range<std::size_t>& r, Box b) {
            for (std::size_t i = r.begin(); i < r.end(); ++i) {
                b.first = b.first.cwiseMin(parcels.position[i]);
                b.second = b.second.cwiseMax(parcels.position[i]);
            }
            return b;
        },
        [](const Box& a, const Box& b) { return Box{a.first.cwiseMin(b.first), a.second.cwiseMax(b.second)}; });
    if (n == 0) {
        bins.start.assign(2, 0);
        return bins;
    }
    if (!box.first.allFinite() || !box.second.allFinite())
        throw std::runtime_error("neighbour search: non-finite parcel position");
    const Vec3 extent = (box.second - box.first).cwiseMax(Vec3::Constant(binSize));
    double edge = binSize;
    const double maxBins = 2.0 * static_cast<double>(n) + 27.0;
    while ((extent / edge).array().floor().prod() > maxBins) edge *= 1.26;
    bins.lower = box.first;
    for (int d = 0; d < 3; ++d) {
        bins.count[d] = std::max(1L, static_cast<long>(std::floor(extent[d] / edge)));
        bins.size[d] = extent[d] / static_cast<double>(bins.count[d]) * (1.0 + 1e-12);
    }
    const long nBins = bins.count[0] * bins.count[1] * bins.count[2];
    bins.binOf.resize(n);
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n), [&](const tbb::blocked_range<std::size_t>& r) {
        for (std::size_t i = r.begin(); i < r.end(); ++i) {
            const auto c = bins.coordinates(parcels.position[i]);
            bins.binOf[i] = static_cast<std::uint32_t>(bins.index(c[0], c[1], c[2]));
        }
    });
    bins.start.assign(static_cast<std::size_t>(nBins) + 1, 0);
    for (std::size_t i = 0; i < n; ++i) ++bins.start[bins.binOf[i] + 1];
    for (long b = 0; b < nBins; ++b) bins.start[b + 1] += bins.start[b];
    bins.members.resize(n);
    std::vector<std::uint32_t> fill(bins.start.begin(), bins.start.end() - 1);
    for (std::size_t i = 0; i < n; ++i) bins.members[fill[bins.binOf[i]]++] = static_cast<std::uint32_t>(i);
    return bins;
}

double maxRadius(const ParcelArrays& parcels) {
    return tbb::parallel_reduce(
        tbb::blocked_range<std::size_t>(0, parcels.size()), 0.0,
        [&](const tbb::blocked_range<std::size_t>& r, double m) {
            for (std::size_t i = r.begin(); i < r.end(); ++i) m = std::max(m, parcels.radius[i]);
            return m;
        },
        [](double a, double b) { return std::max(a, b); });
}

} // namespace

std::vector<std::size_t> NeighbourList::spatialOrder(const ParcelArrays& parcels, double binSize) {
    const Bins bins = makeBins(parcels, binSize);
    return {bins.members.begin(), bins.members.end()};
}

void NeighbourList::build(const ParcelArrays& parcels, double skinDistance) {
    skin = skinDistance;
    const std::size_t n = parcels.size();
    if (n >= UINT32_MAX) throw std::length_error("neighbour search: more than 2^32 parcels");
    const double reach = 2.0 * maxRadius(parcels) + skin;
    const Bins bins = makeBins(parcels, std::max(reach, 1e-12));

    // Two passes over the parcels (count, then fill at prefix-summed offsets): the pair order is the
    // same for any thread count.
    auto visit = [&](std::size_t i, auto&& onPair) {
        const Vec3& xi = parcels.position[i];
        const auto c = bins.coordinates(xi);
        for (long dz = -1; dz <= 1; ++dz) {
            const long z = c[2] + dz;
            if (z < 0 || z >= bins.count[2]) continue;
            for (long dy = -1; dy <= 1; ++dy) {
                const long y = c[1] + dy;
                if (y < 0 || y >= bins.count[1]) continue;
                for (long dx = -1; dx <= 1; ++dx) {
                    const long x = c[0] + dx;
                    if (x < 0 || x >= bins.count[0]) continue;
                    const long b = bins.index(x, y, z);
                    for (std::uint32_t m = bins.start[b]; m < bins.start[b + 1]; ++m) {
                        const std::uint32_t j = bins.members[m];
                        if (j <= i) continue;
                        const double cutoff = parcels.radius[i] + parcels.radius[j] + skin;
                        if ((parcels.position[j] - xi).squaredNorm() < cutoff * cutoff) onPair(j);
                    }
                }
            }
        }
    };
    firstOffsets.assign(n + 1, 0);
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n), [&](const tbb::blocked_range<std::size_t>& r) {
        for (std::size_t i = r.begin(); i < r.end(); ++i) {
            std::uint32_t count = 0;
            visit(i, [&](std::uint32_t) { ++count; });
            firstOffsets[i + 1] = count;
        }
    });
    for (std::size_t i = 0; i < n; ++i) firstOffsets[i + 1] += firstOffsets[i];
    const std::size_t nPairs = firstOffsets[n];
    first.resize(nPairs);
    second.resize(nPairs);
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n), [&](const tbb::blocked_range<std::size_t>& r) {
        for (std::size_t i = r.begin(); i < r.end(); ++i) {
            std::uint32_t out = firstOffsets[i];
            visit(i, [&](std::uint32_t j) {
                first[out] = static_cast<std::uint32_t>(i);
                second[out++] = j;
            });
            std::sort(second.begin() + firstOffsets[i], second.begin() + firstOffsets[i + 1]);
        }
    });
    // Reverse CSR: counts per second parcel, offsets, a parallel scatter in arbitrary order, then each
    // parcel's short segment sorted: the unique increasing pair order, whatever the threads did.
    secondOffsets.assign(n + 1, 0);
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, nPairs, 4096), [&](const tbb::blocked_range<std::size_t>& r) {
        for (std::size_t p = r.begin(); p < r.end(); ++p)
            std::atomic_ref<std::uint32_t>(secondOffsets[second[p] + 1]).fetch_add(1, std::memory_order_relaxed);
    });
    for (std::size_t i = 0; i < n; ++i) secondOffsets[i + 1] += secondOffsets[i];
    secondPairs.resize(nPairs);
    std::vector<std::uint32_t> fill(secondOffsets.begin(), secondOffsets.end() - 1);
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, nPairs, 4096), [&](const tbb::blocked_range<std::size_t>& r) {
        for (std::size_t p = r.begin(); p < r.end(); ++p) {
            const std::uint32_t slot = std::atomic_ref<std::uint32_t>(fill[second[p]]).fetch_add(1, std::memory_order_relaxed);
            secondPairs[slot] = static_cast<std::uint32_t>(p);
        }
    });
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, 1024), [&](const tbb::blocked_range<std::size_t>& r) {
        for (std::size_t i = r.begin(); i < r.end(); ++i)
            std::sort(secondPairs.begin() + secondOffsets[i], secondPairs.begin() + secondOffsets[i + 1]);
    });

    referencePosition_ = parcels.position;
    valid_ = true;
    ++builds;
}

bool NeighbourList::needsRebuild(const ParcelArrays& parcels) const {
    if (!valid_ || referencePosition_.size() != parcels.size()) return true;
    const double limit2 = 0.25 * skin * skin;
    return tbb::parallel_reduce(
        tbb::blocked_range<std::size_t>(0, parcels.size()), false,
        [&](const tbb::blocked_range<std::size_t>& r, bool moved) {
            for (std::size_t i = r.begin(); i < r.end() && !moved; ++i)
                moved = (parcels.position[i] - referencePosition_[i]).squaredNorm() > limit2;
            return moved;
        },
        [](bool a, bool b) { return a || b; });
}

std::size_t NeighbourList::memoryBytes() const {
    return (first.capacity() + second.capacity() + firstOffsets.capacity() + secondOffsets.capacity() +
            secondPairs.capacity()) * sizeof(std::uint32_t) +
           referencePosition_.capacity() * sizeof(Vec3);
}

} // namespace cgdem::dem
