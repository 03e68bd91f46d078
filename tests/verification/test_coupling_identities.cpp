// The coupling's conservation identities for every voidage and smoothing mode, on hexahedra and tetrahedra, with
// parcels straddling cells and parcels larger than cells:
//   voidage:  Σ (1 − ε_k) V_k = Σ V_parcel (before clamping) to 1e-10 relative;
//   momentum: Σ drag on parcels = − Σ_k V_k (S_k − K_k u_k), the drag source the gas receives, to 1e-10,
//             with the cell gas velocity at the parcels and with the gradient-reconstructed one.
#include <gtest/gtest.h>

#include "CouplingTestSupport.hpp"
#include "engine/coupling/ParcelDrag.hpp"

using namespace cgdem;
using namespace cgdem::coupling;
using cgdem::coupling::test::Rig;

namespace {
struct Mode {
    VoidageModel voidage;
    Smoothing smoothing;
    mesh::CellType cells;
    double diameterOverCell;   // parcel diameter / cell edge
};

std::string nameOf(const Mode& m) {
    return std::string(m.voidage == VoidageModel::Centroid ? "centroid" : "divided") + "/" +
           (m.smoothing == Smoothing::None ? "none" : m.smoothing == Smoothing::CellClusters ? "clusters" : "diffusion") +
           "/" + (m.cells == mesh::CellType::Hexa ? "hex" : "tet") + "/d=" + std::to_string(m.diameterOverCell);
}

dem::ParcelArrays randomParcels(std::size_t n, double diameter, double box, unsigned seed) {
    dem::ParcelArrays parcels(false);
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    for (std::size_t i = 0; i < n; ++i) {
        // Centres anywhere in the box, so parcels straddle faces and poke out of walls.
        const mesh::Vec3 x(box * u(rng), box * u(rng), box * u(rng));
        const double l = 1.0 + 2.0 * u(rng);
        test::addParcel(parcels, x, diameter / l, l, 2500.0, mesh::Vec3(u(rng) - 0.5, u(rng) - 0.5, u(rng)));
    }
    return parcels;
}
} // namespace

TEST(CouplingIdentities, VoidageAndMomentumForEveryMode) {
    const double box = 0.04, cell = 0.005;
    std::vector<Mode> modes;
    for (auto v : {VoidageModel::Centroid, VoidageModel::Divided})
        for (auto s : {Smoothing::None, Smoothing::CellClusters, Smoothing::Diffusion})
            for (auto c : {mesh::CellType::Hexa, mesh::CellType::Tetra})
                for (double ratio : {0.5, 2.0}) modes.push_back({v, s, c, ratio});
    for (const Mode& m : modes) {
        CouplingSettings settings;
        settings.voidage = m.voidage;
        settings.smoothing = m.smoothing;
        settings.bandwidth = 2 * cell;
        settings.clusterTarget = mesh::ClusterCellCount{8};
        settings.minVoidage = 0.35;
        const int n = static_cast<int>(box / cell);
        Rig rig(test::box(mesh::Vec3::Zero(), mesh::Vec3::Constant(box), {n, n, n}, m.cells), settings);
        // Enough parcels that some cells overfill (exercises the excess spreading and the clamp).
        const double d = m.diameterOverCell * cell;
        const std::size_t count = m.diameterOverCell > 1 ? 300 : 3000;
        dem::ParcelArrays parcels = randomParcels(count, d, box, 11);
        rig.locate(parcels);
        double parcelVolume = 0.0;
        for (double r : parcels.radius) parcelVolume += 4.0 / 3.0 * M_PI * r * r * r;

        CouplingSystem& c = rig.coupling;
        c.mapVoidage(parcels);
        c.smooth();
        double solids = 0.0;
        for (double s : c.solids()) solids += s;
        EXPECT_NEAR(solids, parcelVolume, 1e-10 * parcelVolume) << nameOf(m);
        c.finishVoidage();
        double solidsFromVoidage = 0.0;
        for (mesh::Index k = 0; k < rig.mesh->nCells(); ++k) solidsFromVoidage += (1.0 - c.voidage()[k]) * rig.mesh->cellVolumes[k];
        if (c.clampedCells() == 0) {
            EXPECT_NEAR(solidsFromVoidage, parcelVolume, 1e-10 * parcelVolume) << nameOf(m);
        }
        for (double e : c.voidage()) ASSERT_TRUE(e >= settings.minVoidage && e <= 1.0) << nameOf(m);

        // Momentum: a swirling gas and random parcel velocities, implicit (with other forces) and explicit.
        gas::VectorField u(rig.mesh->nCells(), 3);
        for (mesh::Index k = 0; k < rig.mesh->nCells(); ++k) {
            const mesh::Vec3& x = rig.mesh->cellCentres[k];
            u.row(k) << std::sin(80 * x.y()), std::cos(60 * x.z()), 1.0 + x.x() * 20;
        }
        std::vector<mesh::Vec3> other(parcels.size());
        for (std::size_t i = 0; i < parcels.size(); ++i) other[i] = parcels.mass[i] * mesh::Vec3(0.3, -0.2, -9.81);
        for (bool implicit : {true, false})
          for (auto at : {GasVelocityAtParcel::Cell, GasVelocityAtParcel::Gradient}) {
            CouplingSettings s2 = settings;
            s2.implicitDrag = implicit;
            s2.gasVelocityAtParcel = at;
            Rig rig2(rig.mesh, s2);
            rig2.coupling.mapVoidage(parcels);
            rig2.coupling.smooth();
            rig2.coupling.finishVoidage();
            rig2.coupling.reconstructGasVelocity(parcels, GasFields{&u, nullptr});
            rig2.coupling.computeDrag(parcels, other, GasFields{&u, nullptr}, 1e-3);
            if (at == GasVelocityAtParcel::Gradient) {
                // The drag saw the reconstructed velocity, not the cell value.
                double largest = 0.0;
                for (std::size_t i = 0; i < parcels.size(); ++i)
                    if (parcels.cell[i] >= 0)
                        largest = std::max(largest, (rig2.coupling.parcelGasVelocity()[i] - mesh::Vec3(u.row(parcels.cell[i]).transpose())).norm());
                EXPECT_GT(largest, 1e-3) << nameOf(m);
            }
            rig2.coupling.exchange(parcels.size(), parcels.cell);
            mesh::Vec3 onParcels = mesh::Vec3::Zero(), scale = mesh::Vec3::Zero();
            for (const auto& f : rig2.coupling.dragForce()) { onParcels += f; scale += f.cwiseAbs(); }
            mesh::Vec3 onGas = mesh::Vec3::Zero();
            for (mesh::Index k = 0; k < rig.mesh->nCells(); ++k)
                onGas += rig.mesh->cellVolumes[k] *
                         (rig2.coupling.exchangeSource()[k] - rig2.coupling.exchangeCoefficient()[k] * u.row(k).transpose());
            ASSERT_GT(scale.norm(), 0.0);
            EXPECT_LT((onParcels + onGas).norm(), 1e-10 * scale.norm())
                << nameOf(m) << (implicit ? " implicit" : " explicit") << (at == GasVelocityAtParcel::Gradient ? " gradient" : " cell");
          }
    }
}

TEST(CouplingIdentities, SatellitesSplitTheSphereEvenly) {
    const auto& s = dividedSatellites();
    EXPECT_EQ(s.size(), 29u);
    EXPECT_EQ(s[0].norm(), 0.0);
    int inner = 0, outer = 0;
    mesh::Vec3 sum = mesh::Vec3::Zero();
    for (const auto& p : s) {
        sum += p;
        if (std::abs(p.norm() - 0.6276) < 1e-12) ++inner;
        if (std::abs(p.norm() - 0.9085) < 1e-12) ++outer;
    }
    EXPECT_EQ(inner, 14);
    EXPECT_EQ(outer, 14);
    EXPECT_LT(sum.norm(), 1e-14);   // symmetric: the centroid of the shares is the parcel centre
}

TEST(CouplingIdentities, ParcelLargerThanItsCellSpreadsAndClampsAreCounted) {
    // One parcel of diameter 3 cells in the middle of a 5^3 box: its centroid cell alone could not hold it.
    CouplingSettings settings;
    settings.voidage = VoidageModel::Centroid;
    settings.minVoidage = 0.35;
    Rig rig(test::box(mesh::Vec3::Zero(), mesh::Vec3::Constant(0.05), {5, 5, 5}), settings);
    dem::ParcelArrays parcels(false);
    test::addParcel(parcels, mesh::Vec3::Constant(0.025), 0.03, 1.0, 2500.0);
    rig.locate(parcels);
    rig.coupling.mapVoidage(parcels);
    rig.coupling.finishVoidage();
    const double vp = 4.0 / 3.0 * M_PI * std::pow(0.015, 3);
    double solids = 0.0;
    int occupied = 0;
    for (double s : rig.coupling.solids()) { solids += s; occupied += s > 0.0; }
    EXPECT_NEAR(solids, vp, 1e-12 * vp);
    EXPECT_GT(rig.coupling.spreadCells(), 0);
    EXPECT_GE(occupied, 7);   // the centre cell and at least its six face neighbours
    EXPECT_EQ(rig.coupling.clampedCells(), 0);
    for (double e : rig.coupling.voidage()) EXPECT_GE(e, settings.minVoidage - 1e-12);

    // A box packed far beyond capacity: the spreading runs out of room and the clamp counts cells.
    dem::ParcelArrays packed(false);
    for (int i = 0; i < 5; ++i) for (int j = 0; j < 5; ++j) for (int k = 0; k < 5; ++k)
        test::addParcel(packed, mesh::Vec3(0.005 + 0.01 * i, 0.005 + 0.01 * j, 0.005 + 0.01 * k), 0.0115, 1.0, 2500.0);
    rig.locate(packed);
    rig.coupling.mapVoidage(packed);
    rig.coupling.finishVoidage();
    // More solids than the whole box can hold at ε_min: nearly every cell ends clamped (the spreading
    // leaves the remainder wherever its last pass put it).
    EXPECT_GT(rig.coupling.clampedCells(), 100);
    EXPECT_LT(rig.coupling.minVoidageSeen(), 0.35);
}
