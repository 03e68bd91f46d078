#pragma once
// Parcel volume to cell solids volume, the first half of the voidage ε_k = 1 − S_k / V_k:
//  * centroid (PCM): the whole parcel volume goes to the cell holding its centre;
//  * divided (CFDEM dividedVoidFraction): the volume is split equally over 29 satellite points — the
//    centre and two shells of 14 points (6 on the axes, 8 on the diagonals) at 0.6276 R and 0.9085 R, which
//    split the sphere into 29 parts of nearly equal volume — each share going to the cell holding its
//    point. A satellite outside the mesh (a parcel touching a wall) gives its share to the parcel's own
//    cell. A parcel larger than the cells thus spreads over the cells its satellites fall in.
// Then, for parcels much larger than cells (or dense packing on small cells), a cell whose solids exceed
// its capacity (1 − ε_min) V_k passes the excess to its face neighbours in proportion to their free
// capacity (or, when all are full, by volume, so it travels further out in the next pass), in a fixed cell order, pass after pass until nothing moves (at most 64 passes); this moves volume, never creates or drops it, so
// Σ S_k = Σ V_parcel holds to rounding (the voidage identity the tests check) before any clamping.
#include <array>
#include <cstdint>
#include <vector>

#include "engine/graph/CaseParams.hpp"
#include "mesh/Mesh.hpp"
#include "mesh/PointLocator.hpp"

namespace cgdem::coupling {

using VoidageModel = cgdem::VoidageModel;   // the config's coupling.voidage (engine/graph/CaseParams.hpp)

// The 29 satellite offsets of a unit sphere (core, 14 at 0.6276, 14 at 0.9085).
const std::array<mesh::Vec3, 29>& dividedSatellites();

struct ParcelVolumes {
    const std::vector<mesh::Vec3>* positions = nullptr;
    const std::vector<double>* radii = nullptr;
    const std::vector<std::int32_t>* cells = nullptr;   // cell of each centre (from dem.locate), -1 = unknown
};

struct SolidsMapping {
    std::vector<double> solids;   // S_k [m³] per cell
    long long spreadCells = 0;    // cells whose excess was passed to neighbours
};

// Solids volume per cell. `capacityVoidage` = ε_min (the floor the excess spreading aims to keep).
SolidsMapping mapSolids(const mesh::Mesh& mesh, const mesh::PointLocator& locator, const ParcelVolumes& parcels,
                        VoidageModel model, double capacityVoidage);

// Spreads S_k above (1 − ε_min) V_k to face neighbours (see above); returns the number of cells spread.
long long spreadExcess(const mesh::Mesh& mesh, std::vector<double>& solids, double capacityVoidage);

// ε_k = 1 − S_k / V_k.
std::vector<double> voidageOf(const mesh::Mesh& mesh, const std::vector<double>& solids);
// Clamps ε ≥ ε_min in place; returns the number of cells more than a rounding error below ε_min (a cell that
// spreadExcess filled to the floor is not one).
long long clampVoidage(std::vector<double>& voidage, double minVoidage);

} // namespace cgdem::coupling
