// Quick versions of the paper's two scenes (Jurtz et al. 2020, Fig. 2 and Sec. 3.2): the real
// cases/rect_bed/case.toml and cases/psri_semicircular/case.toml, run through `cgdem run` with --set
// overrides that shrink them to seconds (coarse mesh, larger l with the same bed mass or a shallower bed,
// softer contacts, larger gas step, short end time). What a run must show: exit 0, no NaN, no lost or
// exited parcel, every probes.csv value finite, and the time-averaged total pressure drop equal to the
// bed's weight per area once it is fluidized (the momentum balance of the column).
//
// The expected drop between the two taps. A tap reads the pressure of the cell that contains it, i.e. at
// the cell-layer centre z_b above the distributor and z_t below the outlet. With the gas steady and the
// solids not accelerating on average, the static-pressure drop carries the buoyant solids between the taps
// and the gas column:
//     dP = W (1 - rho_g/rho_p) / A  -  (rho_p - rho_g) g (1 - eps_0) z_b  +  rho_g g (z_t - z_b),
// W = N_parcels rho_p pi (l d0)^3 / 6 g, A the inlet area, eps_0 the time-averaged voidage of the first
// cell layer (summary.json voidage_profile, whose bins are the mesh's layers), so the second term is the
// bed below the lower tap (7 % of W/A with 25 mm cells). Wall friction and the window's finite length are
// what remains; the tolerance is stated per scene.
#include "TestFolder.hpp"
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "CgdemProcess.hpp"
#include "io/SummaryJson.hpp"

using namespace cgdem;
using cgdem::test::runCgdem;

namespace {

constexpr double gravity = 9.81;

struct SceneRun {
    io::SummaryJson summary;
    std::filesystem::path out;
};

// `runName` names the output folder: ctest runs the tests of this file in parallel.
SceneRun runScene(const std::string& caseName, const std::string& overrides, const std::string& runName = "") {
    const auto out = cgdem::test::testFolder() / (runName.empty() ? caseName : runName);
    std::filesystem::remove_all(out);
    std::string log;
    const int code = runCgdem("run " + std::string(CGDEM_SOURCE_DIR) + "/cases/" + caseName + " --threads 1 --quiet --out " +
                                  out.string() + " " + overrides,
                              log, 400);   // 70-100 s alone; a loaded 2-core machine doubles that
    EXPECT_EQ(code, 0) << log;
    SceneRun run{io::SummaryJson::read(out / "summary.json"), out};
    std::printf("%s", log.c_str());
    return run;
}

// Every value of every probes.csv row is a finite number; returns the row count (header excluded).
long finiteProbeRows(const std::filesystem::path& csv) {
    std::ifstream in(csv);
    std::string line;
    std::getline(in, line);   // header
    long rows = 0;
    while (std::getline(in, line)) {
        std::stringstream fields(line);
        std::string field;
        while (std::getline(fields, field, ',')) {
            const double value = std::stod(field);
            EXPECT_TRUE(std::isfinite(value)) << csv << " row " << rows + 1 << ": " << line;
        }
        ++rows;
    }
    return rows;
}

void expectStable(const SceneRun& run) {
    const auto& s = run.summary;
    EXPECT_FALSE(s.at("health.nan").get<bool>());
    EXPECT_EQ(s.at("conservation.parcels_lost").get<long>(), 0);
    EXPECT_EQ(s.at("conservation.parcels_exited").get<long>(), 0);
    EXPECT_LT(s.at("health.max_overlap_rel").get<double>(), 0.05);   // soft but not interpenetrating
    EXPECT_GT(finiteProbeRows(run.out / "probes.csv"), 100);
}

// The expected tap-to-tap drop above (Pa).
double expectedDrop(const io::SummaryJson& s, double primaryDiameter, double particleDensity, double gasDensity, double inletArea) {
    const double parcels = s.at("parcels").get<double>();
    const double parcelDiameter = s.at("scale_factor").get<double>() * primaryDiameter;
    const double weightPerArea = parcels * particleDensity * M_PI * std::pow(parcelDiameter, 3) / 6.0 * gravity / inletArea;
    const auto& z = s.at("voidage_profile.z_m");
    const auto& eps = s.at("voidage_profile.voidage");
    const double zBottom = z.front().get<double>(), zTop = z.back().get<double>();
    const double below = (particleDensity - gasDensity) * gravity * (1.0 - eps.front().get<double>()) * zBottom;
    const double expected = weightPerArea * (1.0 - gasDensity / particleDensity) - below + gasDensity * gravity * (zTop - zBottom);
    std::printf("W/A %.1f Pa, bed below the lower tap (z %.4f m) %.1f Pa, gas head %.1f Pa: expected drop %.1f Pa\n", weightPerArea,
                zBottom, below, gasDensity * gravity * (zTop - zBottom), expected);
    return expected;
}

} // namespace

// Rectangular Geldart-D bed (Jurtz Fig. 2) at 1.2 m/s: the paper's bed mass (1 108 700 primaries) as
// 5133 parcels of l = 6 (9.1 mm) in 25 mm cells (6 x 6 x 28), E = 1e6 Pa, L2 contact scaling (the L3
// contact of l = 6 is l times stiffer and needs 2.4 times the DEM sub-steps, 103 s instead of 30 s; the
// check is about the gas carrying the bed, not the contact scaling), gas step 0.5 ms, 2 s with the
// statistics over 0.6-2 s (the pour is over by 0.3 s). The bed heaves with a period of about 0.5 s, so
// the 1.4 s window's mean is uncertain by about 3 %, and in a column 16 parcels wide the walls carry a
// few per cent of the weight by friction (tests/verification/test_coupling_fluidization_curve.cpp).
// Measured: −2.4 % (std 176 Pa) with the face-flux velocity that coupled scenes use, HbyA + R(δ)
// (engine/gas/FluxReconstruction.hpp); −5.6 % (std 107 Pa) with its form before 2026-12, R(F)/ε, which
// damped the bubbling; −1.7 % (std 184 Pa) with --set gas.velocity_update=cell_gradient.
// The check is 7 %. ≈ 40 s on one core.
TEST(PaperScenesQuick, RectBedPressureDropCarriesTheBed) {
    const SceneRun run = runScene("rect_bed",
                                  "--set mesh.size=0.025 --set coarse_graining.scale_factor=6 --set coarse_graining.contact_scaling=l2 --set particles.youngs_modulus=1e6 "
                                  "--set gas.dt=5e-4 --set gas.pressure_tolerance=1e-8 --set time.end=2.0 "
                                  "--set output.statistics_from=0.6 --set output.vtk_interval=0 --set output.probe_interval=0");
    expectStable(run);
    const double expected = expectedDrop(run.summary, 1.52e-3, 2523.0, 1.184, 0.15 * 0.15);
    const double drop = run.summary.at("pressure").at("bed").at("mean_pa").get<double>();
    std::printf("rect_bed quick: bed drop %.1f Pa (std %.1f), %+.2f %% of expected; h_p %.4f m; %.1f s wall\n", drop,
                run.summary.at("pressure").at("bed").at("std_pa").get<double>(), 100 * (drop / expected - 1),
                run.summary.at("bed.mean_height_m").get<double>(), run.summary.at("wall_time_s").get<double>());
    EXPECT_NEAR(drop, expected, 0.07 * expected);
}

// Semi-circular FCC bed (Jurtz Sec. 3.2) at 0.107 m/s with Gidaspow: a shallow bed of 11 300 parcels at
// l = 150 (9.6 mm; 0.15 m of solids, ~0.3 m of bed) in 30 mm cells, E = 1e6 Pa, L2 contact scaling (the
// L3 contact at l = 150 is 150 times stiffer and needs a 3.6 µs DEM step: minutes, not seconds), gas step
// 0.4 ms, 0.4 s with the statistics over 0.2-0.4 s (64 µm FCC is fluidized at 0.107 m/s, about 50 U_mf,
// so the bed is suspended within the first 0.1 s); the total drop (0 to the top) within 5 % of the
// expected. This is the fine-powder case that used to blow up in the first gas step (implicit drag per
// DEM sub-step, full-K gas linearisation and flux-reconstructed gas velocity fixed it). ≈ 1 min on one core.
namespace {
// The quick psri scene (cases/psri_semicircular/README.md, "Quick version") with extra overrides.
SceneRun runPsriQuick(const std::string& runName, const std::string& extra) {
    return runScene("psri_semicircular",
                    "--set mesh.size=0.03 --set coarse_graining.scale_factor=150 --set coarse_graining.contact_scaling=l2 "
                    "--set particles.count=11300 --set \"particles.fill=below 0.6\" --set particles.youngs_modulus=1e6 "
                    "--set gas.dt=4e-4 --set gas.pressure_tolerance=1e-8 --set time.end=0.4 --set output.statistics_from=0.2 "
                    "--set output.vtk_interval=0 --set output.probe_interval=0 " + extra,
                    runName);
}

// W/A of the quick psri bed, corrected as expectedDrop does.
double psriExpectedDrop(const SceneRun& run) {
    // The section: the larger part of the circle of radius R cut by the flat wall at distance c from
    // its centre (cases/psri_semicircular/psri.geo).
    const double halfWidth = 0.2858 / 2, depth = 0.1517;
    const double radius = (depth + halfWidth * halfWidth / depth) / 2, offset = depth - radius;
    const double area = M_PI * radius * radius - (radius * radius * std::acos(offset / radius) - offset * std::sqrt(radius * radius - offset * offset));
    return expectedDrop(run.summary, 64e-6, 1200.0, 1.184, area);
}
} // namespace

TEST(PaperScenesQuick, PsriTotalPressureDropCarriesTheBed) {
    const SceneRun run = runPsriQuick("psri_quick", "");
    expectStable(run);
    const double expected = psriExpectedDrop(run);
    const double drop = run.summary.at("pressure").at("total").at("mean_pa").get<double>();
    std::printf("psri quick: total drop %.1f Pa (std %.1f Pa), %+.2f %% of expected; in-bed %.1f Pa\n", drop,
                run.summary.at("pressure").at("total").at("std_pa").get<double>(), 100 * (drop / expected - 1),
                run.summary.at("pressure").at("in_bed").at("mean_pa").get<double>());
    EXPECT_NEAR(drop, expected, 0.05 * expected);
}

TEST(PaperScenesQuick, PsriSolidsFluxVoidageRateRemovesThePressureNoise) {
    // The same scene with d(voidage)/dt from the parcels' volume flux (engine/coupling/SolidsFluxRate.hpp):
    // no displacement pulse when a parcel crosses a face, so the taps read the bed's weight without the
    // noise of the voidage jumps (with the positions' rate the total drop's std is ≈ 30 % of W/A here).
    const SceneRun run = runPsriQuick("psri_quick_solids_flux", "--set coupling.voidage_rate=solids_flux");
    expectStable(run);
    const double expected = psriExpectedDrop(run);
    const double drop = run.summary.at("pressure").at("total").at("mean_pa").get<double>();
    const double spread = run.summary.at("pressure").at("total").at("std_pa").get<double>();
    std::printf("psri quick, solids-flux rate: total drop %.1f Pa (std %.1f Pa), %+.2f %% of expected\n", drop, spread,
                100 * (drop / expected - 1));
    EXPECT_NEAR(drop, expected, 0.025 * expected);
    EXPECT_LT(spread, 0.02 * expected);
}

namespace {
// Mean of probes.csv column `name` over the rows with t in [from, to].
double probeMean(const std::filesystem::path& csv, const std::string& name, double from, double to) {
    std::ifstream in(csv);
    std::string line;
    std::getline(in, line);
    std::stringstream header(line);
    std::string field;
    int column = -1;
    for (int k = 0; std::getline(header, field, ','); ++k)
        if (field == name) column = k;
    EXPECT_GE(column, 0) << csv << " has no column " << name;
    double sum = 0.0;
    long count = 0;
    while (std::getline(in, line)) {
        std::stringstream fields(line);
        double time = 0.0, value = 0.0;
        for (int k = 0; std::getline(fields, field, ','); ++k) {
            if (k == 0) time = std::stod(field);
            if (k == column) value = std::stod(field);
        }
        if (time >= from && time <= to) { sum += value; ++count; }
    }
    EXPECT_GT(count, 0) << csv << ": no row in [" << from << ", " << to << "] s";
    return count > 0 ? sum / count : 0.0;
}
} // namespace

// The paper's full bed mass without smoothing: the 33.7 kg of cases/psri_semicircular as 25 593 parcels of
// 12.8 mm (l = 200, L2) inserted below 2.7 m in 30 mm cells, each parcel 4 % of a cell's volume (the paper's
// 4.28 mm parcels are 3 % of its 11 mm cells), Gidaspow, the solids-flux voidage rate, 0.6 s with statistics
// over 0.3-0.6 s: the reduced-resolution study of the case README. Until the gas velocity of coupled runs
// became HbyA + R(δ) (engine/gas/FluxReconstruction.hpp) the parcels' kinetic energy doubled every 70-100 ms
// from the start (0.3 J at 0.1 s, 8.7 J at 0.6 s, 3 900 J by 1.3 s, the bed blown out through the outlet),
// a numerical instability: the gas supplies 35 W. Now it must carry the bed, lose no parcel, and its
// kinetic energy must stay near its early level: the mean over 0.5-0.6 s within 3 times that over
// 0.2-0.3 s (measured 1.5; 8 before). ≈ 100 s on one core.
TEST(PaperScenesQuick, PsriFullMassUnsmoothedBedKeepsItsEnergy) {
    const SceneRun run = runScene("psri_semicircular",
                                  "--set mesh.size=0.03 --set coarse_graining.scale_factor=200 --set coarse_graining.contact_scaling=l2 "
                                  "--set particles.count=25593 --set particles.youngs_modulus=1e6 --set gas.dt=4e-4 "
                                  "--set gas.pressure_tolerance=1e-8 --set coupling.voidage_rate=solids_flux --set time.end=0.6 "
                                  "--set output.statistics_from=0.3 --set output.vtk_interval=0 --set output.probe_interval=0.002",
                                  "psri_full_mass_unsmoothed");
    expectStable(run);
    const double expected = psriExpectedDrop(run);
    const double drop = run.summary.at("pressure").at("total").at("mean_pa").get<double>();
    const double early = probeMean(run.out / "probes.csv", "kinetic_energy_j", 0.2, 0.3);
    const double late = probeMean(run.out / "probes.csv", "kinetic_energy_j", 0.5, 0.6);
    std::printf("psri full mass, unsmoothed: total drop %.1f Pa (std %.1f Pa), %+.2f %% of expected; parcel KE %.3g J "
                "over 0.2-0.3 s, %.3g J over 0.5-0.6 s (ratio %.2f)\n",
                drop, run.summary.at("pressure").at("total").at("std_pa").get<double>(), 100 * (drop / expected - 1), early,
                late, late / early);
    EXPECT_NEAR(drop, expected, 0.025 * expected);
    EXPECT_LT(late, 3.0 * early);
}
