// The energy-budget health check of coupled runs (engine/coupling/EnergyBudget.hpp): the boundary pressure
// work of a known flux and pressure field, the parcels' mechanical energy, and the budget's trip point.
#include <gtest/gtest.h>

#include "engine/coupling/EnergyBudget.hpp"
#include "mesh/BoxMesh.hpp"
#include "mesh/MeshBuilder.hpp"

using namespace cgdem;
using namespace cgdem::coupling;

namespace {
struct Duct {
    // A 1 m duct along x, 10 x 2 x 2 cells; Q enters through x = 0 and leaves through x = 1.
    mesh::Mesh mesh;
    std::vector<double> flux;
    double rate = 0.003;   // [m3/s]
    Duct() {
        mesh::BoxSpec spec;
        spec.upper = mesh::Vec3(1.0, 0.2, 0.2);
        spec.cells = {10, 2, 2};
        mesh = mesh::buildMesh(mesh::makeBoxMesh(spec));
        flux.assign(static_cast<std::size_t>(mesh.nFaces()), 0.0);
        for (mesh::Index f = static_cast<mesh::Index>(mesh.neighbour.size()); f < mesh.nFaces(); ++f) {
            const double x = mesh.faceCentres[f].x();
            if (x < 1e-12) flux[f] = -rate / 4.0;              // outward flux negative: inflow
            else if (x > 1.0 - 1e-12) flux[f] = rate / 4.0;
        }
    }
};
} // namespace

TEST(EnergyBudget, BoundaryWorkIsTheHeadDropBetweenTheEndCellsTimesTheFlow) {
    Duct duct;
    const auto cells = static_cast<Eigen::Index>(duct.mesh.cellCentres.size());
    // Linear p_rgh from 1000 Pa at x = 0 to 0 at x = 1 (the end cells' centres are at 0.05 and 0.95 m), gas
    // at rest in the cells: the work is the pressure drop between the end cells times the flow.
    gas::ScalarField pressure(cells);
    for (Eigen::Index c = 0; c < cells; ++c) pressure[c] = 1000.0 * (1.0 - duct.mesh.cellCentres[c].x());
    gas::VectorField velocity = gas::VectorField::Zero(cells, 3);
    EXPECT_NEAR(boundaryPower(duct.mesh, pressure, velocity, duct.flux, 1.2), (950.0 - 50.0) * duct.rate, 1e-12);
    // Uniform p_rgh and a gas that leaves faster than it enters: the kinetic head ½ ρ (u_in² − u_out²) Q.
    pressure.setZero();
    for (Eigen::Index c = 0; c < cells; ++c) velocity(c, 0) = duct.mesh.cellCentres[c].x() < 0.5 ? 2.0 : 3.0;
    EXPECT_NEAR(boundaryPower(duct.mesh, pressure, velocity, duct.flux, 1.2), 0.5 * 1.2 * (4.0 - 9.0) * duct.rate, 1e-12);
}

TEST(EnergyBudget, ParcelEnergyIsKineticPlusPotential) {
    dem::ParcelArrays parcels(true);
    parcels.add(mesh::Vec3(0.0, 0.0, 2.0), mesh::Vec3(3.0, 0.0, 4.0), 0.01, 0.5, 0.01, 1.0, 0, 0);
    parcels.angularVelocity[0] = mesh::Vec3(0.0, 10.0, 0.0);
    const double rotational = 0.5 * parcels.inertia[0] * 100.0;
    EXPECT_NEAR(parcelMechanicalEnergy(parcels, mesh::Vec3(0.0, 0.0, -9.81), mesh::Vec3(0.0, 0.0, 0.5)),
                0.5 * 0.5 * 25.0 + 0.5 * 9.81 * 1.5 + rotational, 1e-12);
}

TEST(EnergyBudget, TripsOnlyWhenTheGainExceedsTwiceTheSupplyPlusTheMargin) {
    EnergyBudget budget(5.0);
    EXPECT_TRUE(budget.account(100.0, 0.0, 0.1).empty()) << "the first call sets the start";
    // 10 W for 1 s: allowance 2 × 10 + 5 = 25 J.
    for (int k = 1; k <= 10; ++k) EXPECT_TRUE(budget.account(100.0 + k, 10.0, 0.1).empty());
    EXPECT_NEAR(budget.supplied(), 10.0, 1e-12);
    EXPECT_TRUE(budget.account(124.9, 0.0, 0.1).empty());
    const std::string failed = budget.account(125.1, 0.0, 0.1);
    EXPECT_NE(failed.find("energy budget"), std::string::npos) << failed;
    EXPECT_NE(failed.find("25.1 J"), std::string::npos) << failed;
    // Negative boundary work (a pressure-driven outflow) gives no allowance beyond the margin.
    EnergyBudget draining(1.0);
    (void)draining.account(0.0, 0.0, 1.0);
    EXPECT_TRUE(draining.account(0.9, -50.0, 1.0).empty());
    EXPECT_FALSE(draining.account(1.1, 0.0, 1.0).empty());
}
