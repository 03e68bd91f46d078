#include "engine/dem/Filling.hpp"

#include <cmath>
#include <random>
#include <unordered_map>
#include <vector>

#include <fmt/format.h>

#include "mesh/InputError.hpp"

namespace cgdem::dem {

std::size_t fillBox(DemSystem& dem, const FillBox& box, std::size_t count, double primaryDiameter, unsigned seed,
                    std::size_t attemptsPerParcel) {
    const double diameter = dem.settings().coarseGraining.scaleFactor * primaryDiameter;
    const double radius = 0.5 * diameter;
    const Vec3 lower = box.lower + Vec3::Constant(radius), upper = box.upper - Vec3::Constant(radius);
    if (!(upper.array() > lower.array()).all())
        throw InputError(fmt::format("particles.fill: the box is smaller than one parcel of diameter {:.4g} m", diameter));
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> ux(lower.x(), upper.x()), uy(lower.y(), upper.y()), uz(lower.z(), upper.z());
    // Hash grid with cell = diameter: overlapping partners lie in the 27 neighbouring cells.
    auto cellOf = [&](const Vec3& x) {
        return Eigen::Vector3i(static_cast<int>(std::floor((x.x() - box.lower.x()) / diameter)),
                               static_cast<int>(std::floor((x.y() - box.lower.y()) / diameter)),
                               static_cast<int>(std::floor((x.z() - box.lower.z()) / diameter)));
    };
    auto hash = [](int i, int j, int k) {
        return (static_cast<std::int64_t>(i) * 73856093) ^ (static_cast<std::int64_t>(j) * 19349663) ^
               (static_cast<std::int64_t>(k) * 83492791);
    };
    std::unordered_map<std::int64_t, std::vector<Vec3>> grid;
    std::size_t placed = 0;
    const std::size_t maxAttempts = attemptsPerParcel * std::max<std::size_t>(count, 1);
    for (std::size_t attempt = 0; placed < count && attempt < maxAttempts; ++attempt) {
        const Vec3 x(ux(rng), uy(rng), uz(rng));
        const Eigen::Vector3i c = cellOf(x);
        bool free = true;
        for (int dk = -1; dk <= 1 && free; ++dk)
            for (int dj = -1; dj <= 1 && free; ++dj)
                for (int di = -1; di <= 1 && free; ++di) {
                    auto it = grid.find(hash(c.x() + di, c.y() + dj, c.z() + dk));
                    if (it == grid.end()) continue;
                    for (const Vec3& other : it->second)
                        if ((other - x).squaredNorm() < diameter * diameter) { free = false; break; }
                }
        if (!free) continue;
        grid[hash(c.x(), c.y(), c.z())].push_back(x);
        dem.insert(x, Vec3::Zero(), primaryDiameter);
        ++placed;
    }
    if (placed < count)
        throw InputError(fmt::format("particles.count: placed only {} of {} parcels of diameter {:.4g} m in the fill "
                                     "box without overlap; enlarge the box or reduce the count",
                                     placed, count, diameter));
    return placed;
}

} // namespace cgdem::dem
