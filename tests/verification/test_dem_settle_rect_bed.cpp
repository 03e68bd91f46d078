// The pure-DEM settling case cases/settle_rect_bed at CI size (VALIDATION.md §1, issue 3): the paper's glass
// at l = 3 poured into the rect_bed column settles with no parcel lost and a bed voidage in the range of a
// random packing; and the bed-voidage measure itself is exact on a lattice whose voidage is known.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <numbers>

#include "DemTestSupport.hpp"
#include "engine/dem/BedVoidage.hpp"
#include "io/CaseRun.hpp"
#include "io/Config.hpp"
#include "io/SummaryJson.hpp"

using namespace cgdem;
namespace fs = std::filesystem;

TEST(SettleRectBed, BedVoidageOfACubicLatticeIsOneMinusPiOverSix) {
    // n x n x m parcels of diameter d on a simple cubic lattice filling a box of n d x n d x H exactly from
    // the floor: h_p = 2 mean(z) = m d, bed volume n² d² m d, voidage 1 − π/6 whatever the column height H.
    const double d = 0.004;
    const int n = 5, layers = 4;
    dem::demtest::BoxWalls box = dem::demtest::makeBoxWalls(dem::Vec3::Zero(), dem::Vec3(n * d, n * d, 0.05), {5, 5, 7});
    dem::ParcelArrays parcels(false);
    for (int k = 0; k < layers; ++k)
        for (int j = 0; j < n; ++j)
            for (int i = 0; i < n; ++i)
                parcels.add(dem::Vec3((i + 0.5) * d, (j + 0.5) * d, (k + 0.5) * d), dem::Vec3::Zero(), 0.5 * d, 1.0, d, 1.0, 0,
                            k * n * n + j * n + i);
    const dem::BedMeasures bed = dem::measureBed(parcels, *box.mesh);
    EXPECT_NEAR(bed.meanHeight, layers * d, 1e-12);
    EXPECT_NEAR(bed.bedVolume, n * d * n * d * layers * d, 1e-15);
    EXPECT_NEAR(bed.voidage, 1.0 - std::numbers::pi / 6.0, 1e-10);
    // The mesh volume below a height between cell layers is linear in the height.
    EXPECT_NEAR(dem::meshVolumeBelow(*box.mesh, 0.0123), n * d * n * d * 0.0123, 1e-15);
}

TEST(SettleRectBed, SmallBedSettlesWithNoParcelLostAndARandomPackingVoidage) {
    // 2 700 parcels (72 900 primary particles at l = 3): about three parcel layers over the 150 x 150 mm floor.
    const fs::path out = fs::path(CGDEM_TEST_TMP) / "settle";
    fs::remove_all(out);
    const CaseParams params = io::loadConfig(fs::path(CGDEM_SOURCE_DIR) / "cases/settle_rect_bed",
                                             {"particles.count=72900", "particles.fill=box [0, 0, 0] [0.15, 0.15, 0.025]",
                                              "time.end=0.3", "output.vtk_interval=0.15"});
    io::RunOptions options;
    options.quiet = true;
    options.threads = 2;
    options.outDir = out;
    io::runCase(params, options);
    const auto summary = io::SummaryJson::read(out / "summary.json");
    EXPECT_EQ(summary.at("parcels").get<long>(), 2700);
    EXPECT_EQ(summary.at("conservation.parcels_lost").get<long>(), 0);
    EXPECT_EQ(summary.at("conservation.parcels_inserted").get<long>(), 2700);
    // Settled: the kinetic energy is a tiny part of the potential energy the parcels released falling.
    const double mass = 2700 * 2523.0 * std::numbers::pi / 6.0 * std::pow(3 * 1.52e-3, 3);
    const double released = mass * 9.81 * 0.5 * (0.025 - summary.at("bed.settled_height_m").get<double>());
    EXPECT_GT(released, 0.0);
    EXPECT_LT(summary.at("dem.kinetic_energy_j").get<double>(), 1e-3 * released);
    const double voidage = summary.at("bed.settled_voidage").get<double>();
    std::printf("2700 parcels: h_p = %.4f m, settled voidage %.4f, max overlap %.4f d\n",
                summary.at("bed.settled_height_m").get<double>(), voidage, summary.at("health.max_overlap_rel").get<double>());
    // A few layers over a flat floor pack looser than a deep bed (wall effect); random packings lie within.
    EXPECT_GT(voidage, 0.34);
    EXPECT_LT(voidage, 0.50);
    EXPECT_LT(summary.at("health.max_overlap_rel").get<double>(), 0.02);
    EXPECT_TRUE(fs::exists(out / "parcels_000002.vtp"));
}
