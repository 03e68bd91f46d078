#include "engine/dem/Filling.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <unordered_map>
#include <vector>

#include <fmt/format.h>

#include "mesh/InputError.hpp"

namespace cgdem::dem {

namespace {
// l d0 of the largest parcel the diameters make (size classes may carry their own l).
double largestParcelDiameter(const DemSystem& dem, std::span<const double> primaryDiameters) {
    double largest = 0.0;
    for (const double d0 : primaryDiameters) largest = std::max(largest, dem.scaleFactorOf(d0) * d0);
    return largest;
}
} // namespace

std::size_t fillBox(DemSystem& dem, const FillBox& box, std::span<const double> primaryDiameters, unsigned seed,
                    std::size_t attemptsPerParcel, const std::function<bool(const Vec3&, double)>& accept) {
    const std::size_t count = primaryDiameters.size();
    if (count == 0) return 0;
    // The draws are those of std::uniform_real_distribution(lower, upper) per axis, u (b − a) + a, z first:
    // the fills (and so the runs) of earlier versions, whose compiler drew the three axes right to left.
    const double largest = largestParcelDiameter(dem, primaryDiameters);
    if (!((box.upper - box.lower).array() > largest).all())
        throw InputError(fmt::format("particles.fill: the box is smaller than one parcel of diameter {:.4g} m", largest));
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    // Hash grid with cell = the largest diameter: overlapping partners lie in the 27 neighbouring cells.
    auto cellOf = [&](const Vec3& x) {
        return Eigen::Vector3i(static_cast<int>(std::floor((x.x() - box.lower.x()) / largest)),
                               static_cast<int>(std::floor((x.y() - box.lower.y()) / largest)),
                               static_cast<int>(std::floor((x.z() - box.lower.z()) / largest)));
    };
    auto hash = [](int i, int j, int k) {
        return (static_cast<std::int64_t>(i) * 73856093) ^ (static_cast<std::int64_t>(j) * 19349663) ^
               (static_cast<std::int64_t>(k) * 83492791);
    };
    struct Placed {
        Vec3 centre;
        double radius;
    };
    std::unordered_map<std::int64_t, std::vector<Placed>> grid;
    std::size_t placed = 0;
    const std::size_t maxAttempts = attemptsPerParcel * count;
    for (std::size_t attempt = 0; placed < count && attempt < maxAttempts; ++attempt) {
        const double radius = 0.5 * dem.scaleFactorOf(primaryDiameters[placed]) * primaryDiameters[placed];
        const Vec3 lower = box.lower + Vec3::Constant(radius), upper = box.upper - Vec3::Constant(radius);
        Vec3 x;
        for (int axis = 2; axis >= 0; --axis) x[axis] = unit(rng) * (upper[axis] - lower[axis]) + lower[axis];
        const Eigen::Vector3i c = cellOf(x);
        bool free = true;
        for (int dk = -1; dk <= 1 && free; ++dk)
            for (int dj = -1; dj <= 1 && free; ++dj)
                for (int di = -1; di <= 1 && free; ++di) {
                    auto it = grid.find(hash(c.x() + di, c.y() + dj, c.z() + dk));
                    if (it == grid.end()) continue;
                    for (const Placed& other : it->second) {
                        const double reach = other.radius + radius;
                        if ((other.centre - x).squaredNorm() < reach * reach) { free = false; break; }
                    }
                }
        if (!free || (accept && !accept(x, radius))) continue;
        grid[hash(c.x(), c.y(), c.z())].push_back({x, radius});
        dem.insert(x, Vec3::Zero(), primaryDiameters[placed]);
        ++placed;
    }
    if (placed < count)
        throw InputError(fmt::format("particles.count: placed only {} of {} parcels (diameter up to {:.4g} m) in the "
                                     "fill region without overlap; enlarge the region or reduce the count",
                                     placed, count, largest));
    return placed;
}

std::size_t fillBox(DemSystem& dem, const FillBox& box, std::size_t count, double primaryDiameter, unsigned seed,
                    std::size_t attemptsPerParcel, const std::function<bool(const Vec3&, double)>& accept) {
    const std::vector<double> diameters(count, primaryDiameter);
    return fillBox(dem, box, diameters, seed, attemptsPerParcel, accept);
}

std::size_t fillLattice(DemSystem& dem, const FillBox& box, std::span<const double> primaryDiameters,
                        double solidsFraction, unsigned seed, const std::function<bool(const Vec3&, double)>& accept) {
    const std::size_t count = primaryDiameters.size();
    if (count == 0) return 0;
    const double diameter = largestParcelDiameter(dem, primaryDiameters);
    const double radius = 0.5 * diameter;
    const double touching = std::numbers::pi / (3.0 * std::numbers::sqrt2);
    if (!(solidsFraction > 0.0 && solidsFraction <= touching))
        throw InputError(fmt::format("particles.fill_solids_fraction = {}: expected 0 < fraction <= {:.4f} (touching "
                                     "face-centred cubic packing)", solidsFraction, touching));
    const double edge = diameter * std::cbrt(2.0 * std::numbers::pi / (3.0 * solidsFraction));
    // Nearest lattice neighbours are a/√2 apart; jitter of at most a third of the gap on each parcel keeps
    // every pair apart (rounding guard: a fraction at the touching limit gets no jitter).
    const double jitter = std::max(0.0, (edge / std::numbers::sqrt2 - diameter) / 3.0);
    const Vec3 lower = box.lower + Vec3::Constant(radius + jitter), upper = box.upper - Vec3::Constant(radius + jitter);
    if (!(upper.array() > lower.array()).all())
        throw InputError(fmt::format("particles.fill: the box is smaller than one parcel of diameter {:.4g} m", diameter));
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> unit(-1.0, 1.0);
    auto jittered = [&](const Vec3& site) {
        Vec3 offset;
        do offset = Vec3(unit(rng), unit(rng), unit(rng));
        while (offset.squaredNorm() > 1.0);
        return Vec3(site + jitter * offset);
    };
    const double half = 0.5 * edge;
    const int columns = static_cast<int>(std::floor((upper.x() - lower.x()) / half)) + 1;
    const int rows = static_cast<int>(std::floor((upper.y() - lower.y()) / half)) + 1;
    std::size_t placed = 0;
    std::vector<Vec3> layer;
    // Layer k at z = k a/2 holds the sites (i, j) a/2 with i + j + k even: the fcc lattice.
    for (int k = 0; placed < count; ++k) {
        const double z = lower.z() + k * half;
        if (z > upper.z()) break;
        layer.clear();
        for (int j = 0; j < rows; ++j)
            for (int i = (j + k) % 2; i < columns; i += 2) {
                const Vec3 site(lower.x() + i * half, lower.y() + j * half, z);
                if (!accept || accept(site, radius + jitter)) layer.push_back(site);
            }
        if (placed + layer.size() > count) std::shuffle(layer.begin(), layer.end(), rng);
        for (const Vec3& site : layer) {
            if (placed == count) break;
            dem.insert(jittered(site), Vec3::Zero(), primaryDiameters[placed]);
            ++placed;
        }
    }
    if (placed < count)
        throw InputError(fmt::format("particles.count: the lattice at solids fraction {} holds only {} of {} parcels "
                                     "(diameter up to {:.4g} m) in the fill region; raise the region's top or the fraction",
                                     solidsFraction, placed, count, diameter));
    return placed;
}

std::size_t fillLattice(DemSystem& dem, const FillBox& box, std::size_t count, double primaryDiameter,
                        double solidsFraction, unsigned seed, const std::function<bool(const Vec3&, double)>& accept) {
    const std::vector<double> diameters(count, primaryDiameter);
    return fillLattice(dem, box, diameters, solidsFraction, seed, accept);
}

} // namespace cgdem::dem
