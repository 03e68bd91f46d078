#pragma once
// Random non-overlapping spheres of one diameter in a periodic box at a given solids fraction, for the
// frozen packed-bed checks: uniform random centres, then the overlaps are relaxed by moving every
// overlapping pair apart along its line of centres (half the overlap each, applied at once: Gauss–Seidel
// sweeps on a cell list rebuilt every sweep) until no two centres are closer than d (minimum image). Below random close packing (φ ≈ 0.64)
// this converges; the result is an amorphous packing, deterministic for a given seed.
#include <array>
#include <cmath>
#include <random>
#include <stdexcept>
#include <vector>

#include "mesh/Mesh.hpp"

namespace cgdem::coupling::test {

inline std::vector<mesh::Vec3> randomPacking(const mesh::Vec3& size, double diameter, double solidsFraction,
                                             unsigned seed = 7, int maxSweeps = 20000) {
    const double particleVolume = M_PI / 6.0 * diameter * diameter * diameter;
    const auto n = static_cast<std::size_t>(std::llround(solidsFraction * size.prod() / particleVolume));
    std::mt19937_64 random(seed);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    std::vector<mesh::Vec3> x(n);
    for (auto& p : x) p = mesh::Vec3(unit(random) * size.x(), unit(random) * size.y(), unit(random) * size.z());

    std::array<int, 3> bins{};
    for (int d = 0; d < 3; ++d) bins[d] = std::max(3, static_cast<int>(size[d] / diameter));
    const auto wrap = [&](mesh::Vec3& p) {
        for (int d = 0; d < 3; ++d) p[d] -= size[d] * std::floor(p[d] / size[d]);
    };
    const double target = diameter * (1.0 + 1e-3);   // a little clearance: fewer pairs re-close, and no contact
    std::vector<std::vector<std::size_t>> cells(static_cast<std::size_t>(bins[0] * bins[1] * bins[2]));
    for (int sweep = 0; sweep < maxSweeps; ++sweep) {
        for (auto& c : cells) c.clear();
        const auto binOf = [&](const mesh::Vec3& p, int d) { return std::min(bins[d] - 1, static_cast<int>(p[d] / size[d] * bins[d])); };
        for (std::size_t i = 0; i < n; ++i)
            cells[static_cast<std::size_t>((binOf(x[i], 0) * bins[1] + binOf(x[i], 1)) * bins[2] + binOf(x[i], 2))].push_back(i);
        bool overlap = false;
        for (std::size_t i = 0; i < n; ++i) {
            const int b[3] = {binOf(x[i], 0), binOf(x[i], 1), binOf(x[i], 2)};
            for (int dx = -1; dx <= 1; ++dx)
                for (int dy = -1; dy <= 1; ++dy)
                    for (int dz = -1; dz <= 1; ++dz) {
                        const int c0 = (b[0] + dx + bins[0]) % bins[0], c1 = (b[1] + dy + bins[1]) % bins[1],
                                  c2 = (b[2] + dz + bins[2]) % bins[2];
                        for (std::size_t j : cells[static_cast<std::size_t>((c0 * bins[1] + c1) * bins[2] + c2)]) {
                            if (j <= i) continue;
                            mesh::Vec3 r = x[j] - x[i];
                            for (int d = 0; d < 3; ++d) r[d] -= size[d] * std::round(r[d] / size[d]);
                            const double distance = r.norm();
                            if (distance >= diameter) continue;
                            overlap = true;
                            const mesh::Vec3 normal = distance > 0.0 ? mesh::Vec3(r / distance) : mesh::Vec3(1, 0, 0);
                            const mesh::Vec3 push = 0.5 * (target - distance) * normal;
                            x[i] -= push;
                            x[j] += push;
                            wrap(x[i]);
                            wrap(x[j]);
                        }
                    }
        }
        if (!overlap) return x;   // a sweep that moved nothing: its cell list was exact
    }
    throw std::runtime_error("randomPacking: overlaps remain after the sweep limit (solids fraction too close to close packing?)");
}

} // namespace cgdem::coupling::test
