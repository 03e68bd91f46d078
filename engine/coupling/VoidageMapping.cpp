#include "engine/coupling/VoidageMapping.hpp"

#include <cmath>

#include <tbb/parallel_for.h>

namespace cgdem::coupling {

namespace {
// Each pass moves excess one cell further out; a parcel of diameter D spreads over ≈ D / h cells.
constexpr int kMaxSpreadPasses = 64;
} // namespace

const std::array<mesh::Vec3, 29>& dividedSatellites() {
    static const std::array<mesh::Vec3, 29> points = [] {
        std::array<mesh::Vec3, 29> p;
        p[0] = mesh::Vec3::Zero();
        int k = 1;
        const double d = 1.0 / std::sqrt(3.0);
        for (double r : {0.6276, 0.9085}) {
            for (int axis = 0; axis < 3; ++axis)
                for (double s : {-1.0, 1.0}) {
                    mesh::Vec3 v = mesh::Vec3::Zero();
                    v[axis] = s * r;
                    p[k++] = v;
                }
            for (double sx : {-1.0, 1.0}) for (double sy : {-1.0, 1.0}) for (double sz : {-1.0, 1.0})
                p[k++] = r * d * mesh::Vec3(sx, sy, sz);
        }
        return p;
    }();
    return points;
}

SolidsMapping mapSolids(const mesh::Mesh& mesh, const mesh::PointLocator& locator, const ParcelVolumes& parcels,
                        VoidageModel model, double capacityVoidage) {
    const auto& x = *parcels.positions;
    const auto& r = *parcels.radii;
    const auto& cells = *parcels.cells;
    const std::size_t n = x.size();
    const int points = model == VoidageModel::Divided ? 29 : 1;
    // Cells of every share in parallel, accumulated serially in parcel order (bitwise reproducible).
    std::vector<mesh::Index> shareCell(n * points);
    tbb::parallel_for(std::size_t(0), n, [&](std::size_t i) {
        mesh::Index home = cells[i] >= 0 ? cells[i] : locator.locate(x[i]);
        if (points == 1) { shareCell[i] = home; return; }
        const auto& satellites = dividedSatellites();
        for (int s = 0; s < points; ++s) {
            const mesh::Index c = s == 0 ? home : locator.locate(x[i] + r[i] * satellites[s], home);
            shareCell[i * points + s] = c >= 0 ? c : home;
        }
    });
    SolidsMapping result;
    result.solids.assign(mesh.nCells(), 0.0);
    for (std::size_t i = 0; i < n; ++i) {
        const double share = 4.0 / 3.0 * M_PI * r[i] * r[i] * r[i] / points;
        for (int s = 0; s < points; ++s) {
            const mesh::Index c = shareCell[i * points + s];
            if (c >= 0) result.solids[c] += share;
        }
    }
    result.spreadCells = spreadExcess(mesh, result.solids, capacityVoidage);
    return result;
}

long long spreadExcess(const mesh::Mesh& mesh, std::vector<double>& solids, double capacityVoidage) {
    const double fill = 1.0 - capacityVoidage;
    long long spread = 0;
    std::vector<mesh::Index> neighbours;
    for (int pass = 0; pass < kMaxSpreadPasses; ++pass) {
        bool any = false;
        for (mesh::Index c = 0; c < mesh.nCells(); ++c) {
            const double excess = solids[c] - fill * mesh.cellVolumes[c];
            if (excess <= 0.0) continue;
            neighbours.clear();
            double room = 0.0;
            for (mesh::Index k = mesh.cellFaceOffsets[c]; k < mesh.cellFaceOffsets[c + 1]; ++k) {
                const mesh::Index f = mesh.cellFaces[k];
                if (!mesh.isInternal(f)) continue;
                const mesh::Index other = mesh.owner[f] == c ? mesh.neighbour[f] : mesh.owner[f];
                const double free = fill * mesh.cellVolumes[other] - solids[other];
                if (free > 0.0) { neighbours.push_back(other); room += free; }
            }
            // Surrounded by full cells: push the whole excess onto them by volume; they pass it further out
            // in the next pass.
            const bool full = room <= 0.0;
            if (full) {
                for (mesh::Index k = mesh.cellFaceOffsets[c]; k < mesh.cellFaceOffsets[c + 1]; ++k) {
                    const mesh::Index f = mesh.cellFaces[k];
                    if (!mesh.isInternal(f)) continue;
                    const mesh::Index other = mesh.owner[f] == c ? mesh.neighbour[f] : mesh.owner[f];
                    neighbours.push_back(other);
                    room += mesh.cellVolumes[other];
                }
                if (neighbours.empty()) continue;   // a single-cell mesh: nowhere to go
            }
            const double moved = full ? excess : std::min(excess, room);
            double given = 0.0;
            for (std::size_t j = 0; j < neighbours.size(); ++j) {
                const mesh::Index other = neighbours[j];
                const double weight = full ? mesh.cellVolumes[other] : fill * mesh.cellVolumes[other] - solids[other];
                // The last neighbour takes the remainder so that exactly `moved` leaves the cell.
                const double part = j + 1 == neighbours.size() ? moved - given : moved * weight / room;
                solids[other] += part;
                given += part;
            }
            solids[c] -= given;
            ++spread;
            any = true;
        }
        if (!any) break;
    }
    return spread;
}

std::vector<double> voidageOf(const mesh::Mesh& mesh, const std::vector<double>& solids) {
    std::vector<double> eps(solids.size());
    for (std::size_t c = 0; c < solids.size(); ++c) eps[c] = 1.0 - solids[c] / mesh.cellVolumes[c];
    return eps;
}

long long clampVoidage(std::vector<double>& voidage, double minVoidage) {
    // A cell that spreadExcess filled to the floor comes out a rounding error below it (1 - (1 - ε) V / V):
    // set to the floor, but not counted, so the count is of cells whose parcels really exceed it.
    const double roundingBand = 1e-12;
    long long clamped = 0;
    for (double& e : voidage) {
        if (e < minVoidage - roundingBand) ++clamped;
        if (e < minVoidage) e = minVoidage;
    }
    return clamped;
}

} // namespace cgdem::coupling
