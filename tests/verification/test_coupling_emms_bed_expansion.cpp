// EMMS (Jurtz et al. 2020, Sec. 2.2): the EMMS-corrected drag reduces the bed expansion of a fine-powder column.
//
// A Geldart A powder (70 µm FCC-like, 1500 kg/m³, air) in a 42 × 42 mm column of 7 mm hexahedra, coarse-
// grained at l = 40 (2.8 mm parcels, 2 760 of them, 32 mm of packed solids), fluidized at U = 0.1 m/s, about
// 40 U_mf (Wen & Yu 1966: U_mf ≈ 2.4 mm/s). Run once with Gidaspow drag and once with Gidaspow × H_d of
// Yang et al. (2003); h_p (Jurtz Eq. 7, summary.json bed.mean_height_m) is time-averaged over the second
// half of a 1 s run (the initial fill at 26 % solids has expanded or contracted by 0.3 s).
//
// The expected order of the reduction, from the homogeneous expansion of the same drag laws: with the
// solids at rest the drag on the solids per unit volume carries their buoyant weight, H_d β (U/ε) =
// φ ε (ρ_p − ρ_g) g (Model A: the solids feel −∇p too), and the bed height scales as 1/(1 − ε). Gidaspow
// (Wen–Yu above ε = 0.8, nearly Stokes: U = u_t ε^4.65 with u_t = 0.22 m/s) expands to ε ≈ 0.84; Yang's
// H_d falls from 1 at ε = 0.77 to 0.42 at 0.8 and 0.15 at 0.82, so the corrected bed cannot expand past
// ε ≈ 0.8: h_EMMS / h_Gidaspow ≈ (1 − 0.84) / (1 − 0.80) ≈ 0.8. The test solves both balances with the
// registered models (so the prediction is the code's own laws, not a number typed in) and requires the
// measured reduction to be at least half the predicted one and at most 1.5 times it (a bubbling column in
// 6 × 6 cells is not the homogeneous bed, but H_d < 1 must lower it by a comparable amount), and in both
// runs the time-averaged total pressure drop to carry the bed within 5 % (momentum balance of the column;
// as in test_paper_scenes_quick.cpp the taps sit at the first and last cell centres).
// Measured (cgdem on this case, one core): h_p 0.0930 m (Gidaspow) and 0.0719 m (yang2003), 22.7 % lower
// against 31.9 % predicted; total drop −1.1 % and −1.0 % of the expected; about 25 s per run. The gas step
// is 0.5 ms because at 1 ms the corrected bed (which pulses: H_d drops from 1 to 0.15 between ε = 0.77 and
// 0.82, so a homogeneous bed there is unstable) had a drop 10 % short although the fluid forces on the
// parcels carried 99 % of its weight (Σ (drag + pressure force)_z / Σ m g, averaged per step): at that step
// the gas side and the parcel side disagree on the pressure force in this pulsing bed. Not explained yet;
// the semi-implicit exchange's lag K (u^{n+1} − u^n), which correlates with the pulsation, is the suspect.
#include "TestFolder.hpp"
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>

#include "CgdemProcess.hpp"
#include "engine/coupling/DragLaw.hpp"
#include "engine/coupling/EmmsCorrection.hpp"
#include "io/SummaryJson.hpp"
#include "stability/StabilityRun.hpp"

using namespace cgdem;
using cgdem::test::runCgdem;

namespace {

constexpr double kGravity = 9.81;
constexpr double kDiameter = 70e-6, kParticleDensity = 1500.0, kGasDensity = 1.2, kViscosity = 1.8e-5;
constexpr double kVelocity = 0.1, kScaleFactor = 40.0, kWidth = 0.042, kHeight = 0.21, kCell = 0.007;
constexpr long kParcels = 2760;

// The voidage at which the drag of a bed at rest first no longer exceeds its buoyant weight.
double homogeneousVoidage(const std::string& correction) {
    const auto drag = coupling::makeDragLaw("gidaspow");
    std::unique_ptr<coupling::EmmsCorrection> emms;
    if (correction != "none") {
        CouplingParams p;
        p.dragCorrection = correction;
        emms = coupling::makeEmmsCorrection(p, cgdem::test::testFolder());
    }
    const double weight = (kParticleDensity - kGasDensity) * kGravity;
    for (double eps = 0.45; eps < 0.999; eps += 1e-4) {
        const double slip = kVelocity / eps;
        const coupling::DragInput in{eps, eps * kGasDensity * kDiameter * slip / kViscosity, kViscosity, kDiameter};
        const double hd = emms ? emms->correction(eps, kGasDensity * kDiameter * slip / kViscosity) : 1.0;
        // (β/φ) H_d (U/ε) = ε (ρ_p − ρ_g) g
        if (hd * drag->betaPerSolids(in) * slip <= eps * weight) return eps;
    }
    return 1.0;
}

struct ColumnRun {
    io::SummaryJson summary;
    double height = 0.0, drop = 0.0, expectedDrop = 0.0;
};

ColumnRun runColumn(const std::string& correction) {
    const auto dir = cgdem::test::testFolder() / ("fcc_" + correction);
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
    std::ofstream(dir / "column.geo") << stability::boxGeo(kWidth, kHeight);
    const double half = kWidth / 2;
    std::ofstream(dir / "case.toml")
        << "[mesh]\nfile = \"column.geo\"\nsize = " << kCell << "\nelements = \"hex\"\n"
        << "[boundary.inlet]\ntype = \"velocity_inlet\"\nnormal_velocity = " << kVelocity << "\n"
        << "[boundary.outlet]\ntype = \"pressure_outlet\"\n[boundary.walls]\ntype = \"wall\"\n"
        << "[particles]\ndensity = " << kParticleDensity << "\ndiameter = " << kDiameter << "\ncount = " << kParcels
        << "\ncount_of = \"parcels\"\nfill = \"box [0, 0, 0.001] [" << kWidth << ", " << kWidth << ", 0.07]\"\n"
        << "youngs_modulus = 1e6\nrestitution = 0.9\nfriction = 0.3\n"
        << "[coarse_graining]\nscale_factor = " << kScaleFactor << "\ncontact_scaling = \"l2\"\n"
        << "[gas]\ndensity = " << kGasDensity << "\nviscosity = " << kViscosity << "\ndt = 5e-4\npressure_tolerance = 1e-8\n"
        << "[coupling]\ndrag = \"gidaspow\"\ndrag_correction = \"" << correction << "\"\n"
        << "[time]\nend = 1.0\n"
        << "[output]\nvtk_interval = 0\nstatistics_from = 0.5\n"
        << "[[output.probe]]\nname = \"bottom\"\npoint = [" << half << ", " << half << ", " << kCell / 2 << "]\n"
        << "[[output.probe]]\nname = \"top\"\npoint = [" << half << ", " << half << ", " << kHeight - kCell / 2 << "]\n"
        << "[[output.pressure_drop]]\nname = \"total\"\nfrom = \"bottom\"\nto = \"top\"\n";
    std::string log;
    const int code = runCgdem("run " + dir.string() + " --threads 1 --quiet --out " + (dir / "out").string(), log);
    EXPECT_EQ(code, 0) << log;
    ColumnRun run{io::SummaryJson::read(dir / "out" / "summary.json")};
    const auto& s = run.summary;
    EXPECT_FALSE(s.at("health.nan").get<bool>());
    EXPECT_EQ(s.at("conservation.parcels_lost").get<long>(), 0);
    EXPECT_EQ(s.at("conservation.parcels_exited").get<long>(), 0);
    run.height = s.at("bed.mean_height_m").get<double>();
    run.drop = s.at("pressure").at("total").at("mean_pa").get<double>();
    // Between the cell-centre taps: the buoyant bed weight per area, less the solids below the lower tap,
    // plus the gas head between the taps (test_paper_scenes_quick.cpp).
    const double parcelDiameter = kScaleFactor * kDiameter;
    const double weightPerArea = kParcels * kParticleDensity * M_PI * std::pow(parcelDiameter, 3) / 6.0 * kGravity / (kWidth * kWidth);
    const double eps0 = s.at("voidage_profile.voidage").front().get<double>();
    run.expectedDrop = weightPerArea * (1.0 - kGasDensity / kParticleDensity) -
                       (kParticleDensity - kGasDensity) * kGravity * (1.0 - eps0) * kCell / 2 + kGasDensity * kGravity * (kHeight - kCell);
    std::printf("drag_correction %s: h_p %.4f m (rms %.4f), total drop %.1f Pa (std %.1f), expected %.1f Pa (%+.2f %%), %.1f s wall\n",
                correction.c_str(), run.height, s.at("bed.rms_height_m").get<double>(), run.drop,
                s.at("pressure").at("total").at("std_pa").get<double>(), run.expectedDrop, 100 * (run.drop / run.expectedDrop - 1),
                s.at("wall_time_s").get<double>());
    return run;
}

} // namespace

TEST(EmmsBedExpansion, Yang2003LowersTheFinePowderBed) {
    const double epsNone = homogeneousVoidage("none"), epsEmms = homogeneousVoidage("yang2003");
    const double predicted = 1.0 - (1.0 - epsNone) / (1.0 - epsEmms);   // relative reduction of h
    std::printf("homogeneous expansion at U = %.3f m/s: eps %.4f (gidaspow), %.4f (yang2003): h lower by %.1f %%\n", kVelocity,
                epsNone, epsEmms, 100 * predicted);
    ASSERT_GT(predicted, 0.1) << "the case is one where the correction matters";

    const ColumnRun plain = runColumn("none"), corrected = runColumn("yang2003");
    const double measured = 1.0 - corrected.height / plain.height;
    std::printf("measured: h_p lower by %.1f %% with yang2003 (predicted %.1f %%)\n", 100 * measured, 100 * predicted);
    EXPECT_GT(measured, 0.5 * predicted);
    EXPECT_LT(measured, 1.5 * predicted);
    EXPECT_NEAR(plain.drop, plain.expectedDrop, 0.05 * plain.expectedDrop);
    EXPECT_NEAR(corrected.drop, corrected.expectedDrop, 0.05 * corrected.expectedDrop);
}
