// The voidage rate from the parcels' volume flux (engine/coupling/SolidsFluxRate.hpp): the divergence of a
// linear solids flux, exact volume conservation over a closed box, and its agreement over many steps with
// the voidage change of the parcels' positions.
#include <gtest/gtest.h>

#include <random>

#include "engine/coupling/SolidsFluxRate.hpp"
#include "engine/coupling/VoidageMapping.hpp"
#include "mesh/BoxMesh.hpp"
#include "mesh/MeshBuilder.hpp"
#include "mesh/PointLocator.hpp"

using namespace cgdem;
using namespace cgdem::coupling;

namespace {
mesh::Mesh boxMesh(mesh::CellType type, double jitter) {
    mesh::BoxSpec spec;
    spec.upper = mesh::Vec3(0.4, 0.3, 0.2);
    spec.cells = {8, 6, 4};
    spec.type = type;
    spec.jitter = jitter;
    return mesh::buildMesh(mesh::makeBoxMesh(spec));
}

bool touchesBoundary(const mesh::Mesh& m, std::size_t c) {
    for (mesh::Index k = m.cellFaceOffsets[c]; k < m.cellFaceOffsets[c + 1]; ++k)
        if (!m.isInternal(m.cellFaces[k])) return true;
    return false;
}
} // namespace

TEST(SolidsFluxRate, IsTheDivergenceOfALinearSolidsFlux) {
    // φ_s(x) = 0.2 + 0.5 x moving at v = (0.3, −0.1, 0.2) m/s: ∂ε/∂t = ∇·(φ_s v) = 0.5 · 0.3 = 0.15 1/s,
    // exact on the interior cells of a regular hex grid (linear interpolation of a linear field).
    const mesh::Mesh m = boxMesh(mesh::CellType::Hexa, 0.0);
    const mesh::Vec3 v(0.3, -0.1, 0.2);
    std::vector<mesh::Vec3> flux(static_cast<std::size_t>(m.nCells()));
    for (std::size_t c = 0; c < flux.size(); ++c) flux[c] = (0.2 + 0.5 * m.cellCentres[c].x()) * m.cellVolumes[c] * v;
    const std::vector<double> rate = voidageVolumeRate(m, flux);
    int interior = 0;
    for (std::size_t c = 0; c < rate.size(); ++c) {
        if (touchesBoundary(m, c)) continue;
        ++interior;
        EXPECT_NEAR(rate[c] / m.cellVolumes[c], 0.15, 1e-12) << "cell " << c;
    }
    EXPECT_EQ(interior, 6 * 4 * 2);
}

TEST(SolidsFluxRate, ConservesVolumeOverAClosedBoxOnEveryCellType) {
    // Random parcels and velocities: Σ_k V_k ∂ε_k/∂t = 0 (no solids cross the boundary), on hex, tet and
    // prism cells with jittered points.
    for (mesh::CellType type : {mesh::CellType::Hexa, mesh::CellType::Tetra, mesh::CellType::Prism}) {
        const mesh::Mesh m = boxMesh(type, 0.2);
        const mesh::PointLocator locator(m);
        dem::ParcelArrays parcels(false);
        std::mt19937 random(7);
        std::uniform_real_distribution<double> unit(0.0, 1.0);
        for (int i = 0; i < 300; ++i) {
            const mesh::Vec3 x(0.4 * unit(random), 0.3 * unit(random), 0.2 * unit(random));
            const mesh::Vec3 v(unit(random) - 0.5, unit(random) - 0.5, unit(random) - 0.5);
            parcels.add(x, v, 0.005, 1e-3, 0.01, 1.0, 0, i);
            parcels.cell.back() = static_cast<std::int32_t>(locator.locate(x));
        }
        const std::vector<mesh::Vec3> flux = cellSolidsFlux(static_cast<std::size_t>(m.nCells()), parcels);
        const std::vector<double> rate = voidageVolumeRate(m, flux);
        double sum = 0.0, scale = 0.0;
        for (double r : rate) { sum += r; scale += std::abs(r); }
        EXPECT_GT(scale, 0.0);
        EXPECT_LT(std::abs(sum), 1e-12 * scale) << "cell type " << static_cast<int>(type);
    }
}

TEST(SolidsFluxRate, FollowsThePositionVoidageOfAParcelCrossingTheBox) {
    // One parcel crossing the box along x at 0.1 m/s for 2 s (from x = 0.11 to 0.31 m, through four cell
    // faces): the voidage of the positions jumps as the centre crosses a face, the solids-flux rate
    // displaces the gas smoothly, half ahead of the parcel's cell and half behind it. Integrated over the
    // crossing, each cell's V Δε agrees with the positions' to within half the parcel volume (the share
    // still ahead of or behind the parcel at the ends), with no drift along the path.
    const mesh::Mesh m = boxMesh(mesh::CellType::Hexa, 0.0);
    const mesh::PointLocator locator(m);
    const double r = 0.01, dt = 1e-3, speed = 0.1;
    dem::ParcelArrays parcels(false);
    parcels.add(mesh::Vec3(0.11, 0.125, 0.075), mesh::Vec3(speed, 0.0, 0.0), r, 1e-3, 2.0 * r, 1.0, 0, 0);
    const auto solidsNow = [&] {
        parcels.cell[0] = static_cast<std::int32_t>(locator.locate(parcels.position[0]));
        ParcelVolumes volumes{&parcels.position, &parcels.radius, &parcels.cell};
        return mapSolids(m, locator, volumes, VoidageModel::Centroid, 0.1).solids;
    };
    const std::vector<double> start = solidsNow();
    std::vector<double> integrated(start.size(), 0.0);
    for (int step = 0; step < 2000; ++step) {
        const std::vector<double> rate =
            voidageVolumeRate(m, cellSolidsFlux(start.size(), parcels));
        for (std::size_t c = 0; c < rate.size(); ++c) integrated[c] += dt * rate[c];
        parcels.position[0].x() += dt * speed;
        solidsNow();
    }
    const std::vector<double> end = solidsNow();
    const double parcelVolume = 4.0 / 3.0 * M_PI * r * r * r;
    double net = 0.0;
    for (std::size_t c = 0; c < end.size(); ++c) {
        const double fromPositions = -(end[c] - start[c]);   // V Δε = −ΔS
        EXPECT_NEAR(integrated[c], fromPositions, 0.55 * parcelVolume) << "cell " << c;
        net += integrated[c];
    }
    EXPECT_NEAR(net, 0.0, 1e-15);
}
