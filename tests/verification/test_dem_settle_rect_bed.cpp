// The pure-DEM settling case cases/settle_rect_bed at CI size (issue 3): the paper's glass
// at l = 3 poured into the rect_bed column settles with no parcel lost and a bed voidage in the range of a
// random packing; and the bed-voidage measure itself is exact on a lattice whose voidage is known.
#include "TestFolder.hpp"
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <numbers>

#include "DemTestSupport.hpp"
#include "engine/dem/BedVoidage.hpp"
#include "engine/dem/CoarseGraining.hpp"
#include "engine/dem/SizeDistribution.hpp"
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

namespace {
// A case run into a fresh `out` on 2 threads; its summary.json.
io::SummaryJson runParams(const CaseParams& params, const fs::path& out) {
    fs::remove_all(out);
    io::RunOptions options;
    options.quiet = true;
    options.threads = 2;
    options.outDir = out;
    io::runCase(params, options);
    return io::SummaryJson::read(out / "summary.json");
}

// cases/settle_rect_bed with the overrides.
io::SummaryJson runSettle(const fs::path& out, const std::vector<std::string>& overrides) {
    return runParams(io::loadConfig(fs::path(CGDEM_SOURCE_DIR) / "cases/settle_rect_bed", overrides), out);
}
} // namespace

TEST(SettleRectBed, SmallBedSettlesWithNoParcelLostAndARandomPackingVoidage) {
    // 2 700 parcels (72 900 primary particles at l = 3): about three parcel layers over the 150 x 150 mm floor.
    const fs::path out = cgdem::test::testFolder() / "settle";
    const auto summary = runSettle(out, {"particles.count=72900", "particles.fill=box [0, 0, 0] [0.15, 0.15, 0.025]",
                                         "time.end=0.3", "output.vtk_interval=0.15"});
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

TEST(SettleRectBed, LogNormalBedSettlesWithItsSauterMeanAndTheStepOfItsSmallestParcel) {
    // The same bed with a log-normal by volume of d32 = 1.52 mm and σ_g = 1.3 (truncated at σ_g^±3): the parcels
    // carry that Sauter mean, and the automatic DEM step is that of a bed of the smallest parcels alone.
    const std::vector<std::string> overrides{"particles.count=72900", "particles.fill=box [0, 0, 0] [0.15, 0.15, 0.03]",
                                             "particles.size_distribution=log_normal", "particles.geometric_std=1.3",
                                             "time.end=0.3", "output.vtk_interval=0"};
    const auto summary = runSettle(cgdem::test::testFolder() / "settle_log_normal", overrides);
    const CaseParams params = io::loadConfig(fs::path(CGDEM_SOURCE_DIR) / "cases/settle_rect_bed", overrides);
    EXPECT_EQ(summary.at("parcels").get<long>(), 2700);
    EXPECT_EQ(summary.at("conservation.parcels_lost").get<long>(), 0);
    const double sauter = summary.at("particles.sauter_diameter_m").get<double>();
    const dem::SizeDistribution sizes = dem::SizeDistribution::fromParams(*params.particles);
    const double smallest = 3.0 * sizes.smallest();
    // The step of a monodisperse bed of the smallest primaries (with the case's contact scaling).
    ParticleParams smallestOnly = *params.particles;
    smallestOnly.sizeDistribution = SizeDistributionKind::Monodisperse;
    smallestOnly.diameter = sizes.smallest();
    const double expectedDt =
        dem::demTimeStep(smallestOnly, dem::resolveCoarseGraining(smallestOnly, params.coarseGraining), params.time).dt;
    const double voidage = summary.at("bed.settled_voidage").get<double>();
    std::printf("log-normal bed: d32 %.4f mm, parcels %.3f-%.3f mm, dt %.4g s (smallest-parcel step %.4g s), voidage %.4f, "
                "max overlap %.4f\n", sauter * 1e3, smallest * 1e3, 3e3 * sizes.largest(),
                summary.at("time.dt_dem_s").get<double>(), expectedDt, voidage,
                summary.at("health.max_overlap_rel").get<double>());
    EXPECT_NEAR(sauter / 1.52e-3, 1.0, 0.03);   // 2 700 draws: the sample d32 scatters by ≈ 0.5 %
    // The run may shorten the step by a little to fit whole steps into its intervals; a step from the Sauter
    // mean would be 2.2 times longer.
    EXPECT_LE(summary.at("time.dt_dem_s").get<double>(), expectedDt * (1.0 + 1e-12));
    EXPECT_GT(summary.at("time.dt_dem_s").get<double>(), 0.95 * expectedDt);
    EXPECT_GT(voidage, 0.30);
    EXPECT_LT(voidage, 0.50);
    EXPECT_LT(summary.at("health.max_overlap_rel").get<double>(), 0.02);
}

namespace {
// cases/settle_rect_bed with the size classes `table` ([[particles.size_class]] entries) in place of its one
// diameter, written to a fresh case folder `name`, loaded with the overrides.
CaseParams classesCase(const std::string& name, const std::string& table, const std::vector<std::string>& overrides) {
    std::ifstream in(fs::path(CGDEM_SOURCE_DIR) / "cases/settle_rect_bed/case.toml");
    std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    auto replace = [&text](const std::string& from, const std::string& to) {
        const auto at = text.find(from);
        EXPECT_NE(at, std::string::npos) << from;
        if (at != std::string::npos) text.replace(at, from.size(), to);
    };
    replace("file = \"../rect_bed/rect_bed.geo\"",
            "file = \"" + (fs::path(CGDEM_SOURCE_DIR) / "cases/rect_bed/rect_bed.geo").string() + "\"");
    replace("diameter = 1.52e-3\n", "size_distribution = \"classes\"\n");
    text += "\n" + table;
    const fs::path dir = cgdem::test::testFolder() / name;
    fs::create_directories(dir);
    std::ofstream(dir / "case.toml") << text;
    return io::loadConfig(dir, overrides);
}

// The automatic DEM step of a bed of primaries d0 alone at scale factor l (the case's contact scaling).
double stepOfClass(const CaseParams& params, double d0, double l) {
    ParticleParams alone = *params.particles;
    alone.sizeDistribution = SizeDistributionKind::Monodisperse;
    alone.sizeClasses.clear();
    alone.diameter = d0;
    CoarseGrainingParams coarse = params.coarseGraining;
    coarse.scaleFactor = l;
    return dem::demTimeStep(alone, dem::resolveCoarseGraining(alone, coarse), params.time).dt;
}
} // namespace

TEST(SettleRectBed, SizeClassBedCarriesTheTableSauterMeanAndTheStepOfItsSmallestClass) {
    // Three sieve fractions by mass (1.0, 1.52, 2.0 mm: 25, 50, 25 %) in place of the one diameter: the parcels
    // are allotted to the classes, so the fill's d32 is the table's, and the automatic step is that of the
    // smallest class.
    const CaseParams params = classesCase("settle_classes_case",
                                          "[[particles.size_class]]\ndiameter = 1.0e-3\nfraction = 0.25\n"
                                          "[[particles.size_class]]\ndiameter = 1.52e-3\nfraction = 0.5\n"
                                          "[[particles.size_class]]\ndiameter = 2.0e-3\nfraction = 0.25\n",
                                          {"particles.count=72900", "particles.fill=box [0, 0, 0] [0.15, 0.15, 0.03]",
                                           "time.end=0.3", "output.vtk_interval=0"});
    const auto summary = runParams(params, cgdem::test::testFolder() / "settle_classes");
    EXPECT_EQ(summary.at("parcels").get<long>(), 2700);
    EXPECT_EQ(summary.at("conservation.parcels_lost").get<long>(), 0);
    const double tableSauter = 1.0 / (0.25 / 1.0e-3 + 0.5 / 1.52e-3 + 0.25 / 2.0e-3);
    // Allotted to within one parcel per class of 2 700: the d32 of the fill is the table's to 1e-3.
    EXPECT_NEAR(summary.at("particles.sauter_diameter_m").get<double>() / tableSauter, 1.0, 1e-3);
    const double expectedDt = stepOfClass(params, 1.0e-3, 3.0);
    const double voidage = summary.at("bed.settled_voidage").get<double>();
    std::printf("size classes: d32 %.4f mm (table %.4f mm), dt %.4g s (smallest class %.4g s), voidage %.4f, max overlap %.4f\n",
                summary.at("particles.sauter_diameter_m").get<double>() * 1e3, tableSauter * 1e3,
                summary.at("time.dt_dem_s").get<double>(), expectedDt, voidage,
                summary.at("health.max_overlap_rel").get<double>());
    EXPECT_LE(summary.at("time.dt_dem_s").get<double>(), expectedDt * (1.0 + 1e-12));
    EXPECT_GT(summary.at("time.dt_dem_s").get<double>(), 0.95 * expectedDt);
    EXPECT_GT(voidage, 0.30);
    EXPECT_LT(voidage, 0.50);
    EXPECT_LT(summary.at("health.max_overlap_rel").get<double>(), 0.02);
}

TEST(SettleRectBed, SizeClassesOfTheirOwnScaleFactorHoldTheirPrimariesInEqualParcels) {
    // Fines of 1 mm at l = 6 and coarse 2 mm at the case's l = 3 (30 and 70 % by mass): both make 6 mm parcels. Of
    // 291 600 primaries (3 484 parcels, about five parcel layers), class c gets N n_c / l_c³ parcels (n_c its number fraction), so the parcels still hold the
    // table's primaries: their number, their d32, and a step no longer than either class's alone.
    const CaseParams params = classesCase("settle_own_l_case",
                                          "[[particles.size_class]]\ndiameter = 1.0e-3\nfraction = 0.3\nscale_factor = 6.0\n"
                                          "[[particles.size_class]]\ndiameter = 2.0e-3\nfraction = 0.7\n",
                                          {"particles.count=291600", "particles.fill=box [0, 0, 0] [0.15, 0.15, 0.1]",
                                           "time.end=0.3", "output.vtk_interval=0"});
    const auto summary = runParams(params, cgdem::test::testFolder() / "settle_own_l");
    const double fines = 0.3 / 1.0, coarse = 0.7 / 8.0;   // number weights f / d³ (mm)
    const double nFines = fines / (fines + coarse), nCoarse = coarse / (fines + coarse);
    const long expectedParcels = std::lround(291600 * (nFines / 216.0 + nCoarse / 27.0));
    EXPECT_EQ(summary.at("parcels").get<long>(), expectedParcels);
    EXPECT_EQ(summary.at("conservation.parcels_lost").get<long>(), 0);
    // One parcel more or fewer in a class is up to 216 primaries.
    EXPECT_NEAR(summary.at("particles_represented").get<double>(), 291600.0, 216.0);
    const double tableSauter = 1.0 / (0.3 / 1.0e-3 + 0.7 / 2.0e-3);
    EXPECT_NEAR(summary.at("particles.sauter_diameter_m").get<double>() / tableSauter, 1.0, 0.01);
    const double expectedDt = std::min(stepOfClass(params, 1.0e-3, 6.0), stepOfClass(params, 2.0e-3, 3.0));
    std::printf("own-l classes: %ld parcels, %.0f primaries, d32 %.4f mm (table %.4f mm), dt %.4g s (classes %.4g, %.4g s), "
                "voidage %.4f, max overlap %.4f\n", summary.at("parcels").get<long>(),
                summary.at("particles_represented").get<double>(), summary.at("particles.sauter_diameter_m").get<double>() * 1e3,
                tableSauter * 1e3, summary.at("time.dt_dem_s").get<double>(), stepOfClass(params, 1.0e-3, 6.0),
                stepOfClass(params, 2.0e-3, 3.0), summary.at("bed.settled_voidage").get<double>(),
                summary.at("health.max_overlap_rel").get<double>());
    EXPECT_LE(summary.at("time.dt_dem_s").get<double>(), expectedDt * (1.0 + 1e-12));
    EXPECT_GT(summary.at("time.dt_dem_s").get<double>(), 0.95 * expectedDt);
    EXPECT_GT(summary.at("bed.settled_voidage").get<double>(), 0.30);
    EXPECT_LT(summary.at("bed.settled_voidage").get<double>(), 0.50);
    EXPECT_LT(summary.at("health.max_overlap_rel").get<double>(), 0.02);
}
