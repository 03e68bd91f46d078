// The fluidization curve of the paper's glass (Jurtz et al. 2020 Fig. 2: 1.52 mm,
// 2523 kg/m³, air, U_mf = 0.84 m/s), reduced to fit the suite: parcels of l = 3 poured into a square
// column (tests/verification/FluidizationCurve.hpp), then two packed-bed levels and two plateau levels
// (U ≥ 1.5 U_mf) with the gas stepped upward. U_mf from the intersection of the packed-bed branch
// (ΔP = a U + b U² through its two levels) with the plateau mean must be within 10 % of 0.84 m/s, and
// the plateau mean ΔP within 5 % (the window's statistical uncertainty; see below) of the buoyancy-corrected
// bed weight per area. Runs in ≈ 30–45 s on one
// core. The full curve (nine levels, longer windows) is tests/bench/bench_fluidization_curve.
#include "TestFolder.hpp"
#include <gtest/gtest.h>

#include <tbb/global_control.h>

#include "FluidizationCurve.hpp"

using namespace cgdem;

TEST(CouplingFluidizationCurve, MinimumFluidizationAndPlateau) {
    tbb::global_control oneThread(tbb::global_control::max_allowed_parallelism, 1);   // the budget is one core
    coupling::test::FluidizationSpec spec;
    spec.folder = cgdem::test::testFolder() / "column";
    spec.sourceDir = CGDEM_SOURCE_DIR;
    spec.parcels = 5100;                  // 66 mm of packed bed in an 80 × 80 mm column (8 × 8 × 20 cells)
    spec.width = 0.08;
    spec.youngsModulus = 1e6;             // soft contacts: DEM step 0.12 ms, overlaps ≈ 1.5 % of d at the bottom
    spec.gasDt = 1e-3;
    // Low sliding friction: the column is 17.5 parcel diameters wide (the paper's is ~100 particle
    // diameters), so with C_fs = 0.15 the walls carry part of the bed and the poured bed packs looser:
    // the same run gives U_mf +5.6 % and a plateau 3.4 % below W/A. At 0.05 the check sees the coupling.
    spec.friction = 0.05;
    spec.velocities = {0.3, 0.6, 1.0, 1.5};   // 1.0: passes U_mf (the plug breaks away from the walls)
    spec.fillTime = 0.3;                  // poured at 0.3 m/s
    spec.settleTime = 0.05;               // a packed bed answers a new U within a few gas steps
    spec.averageTime = 0.05;
    spec.plateauFrom = 1.5 * 0.84;
    spec.plateauSettleTime = 0.2;
    spec.plateauAverageTime = 0.6;
    const coupling::test::FluidizationCurve curve = coupling::test::runFluidizationCurve(spec);
    for (const auto& p : curve.points)
        std::printf("U %.3f m/s: dP %.2f Pa (std %.2f), dP / (W/A) %.4f, gas carries %.4f of the weight\n", p.velocity,
                    p.pressureDrop, p.spread, p.pressureDrop / p.weightPerArea, p.fluidSupport);
    const auto figures = coupling::test::analyseFluidizationCurve(curve, 0.84, spec.plateauFrom);
    std::printf("%ld parcels, W/A %.2f Pa: U_mf %.4f m/s (%+.2f %% of 0.84), plateau %+.2f %% of W/A; %.1f s wall\n",
                curve.parcels, curve.bedWeightPerArea, figures.minimumFluidization, 100 * (figures.minimumFluidization / 0.84 - 1),
                100 * figures.plateauError, curve.wallSeconds);
    EXPECT_NEAR(figures.minimumFluidization, 0.84, 0.1 * 0.84);
    // The plateau level bubbles with a ΔP standard deviation of ~16 % of W/A and slug periods of a few
    // tenths of a second, so the mean of this 0.6 s window is uncertain by a few per cent: two variants of
    // the gas solver's face weights for HbyA (full or local diagonal) gave -0.8 % and -3.6 %. The suite therefore checks 5 %; the 2 % target is a
    // long-window figure of tests/bench/bench_fluidization_curve (-2.1 % over its window, reported in the
    // coupling issue's note).
    EXPECT_NEAR(figures.plateauError, 0.0, 0.05);
}
