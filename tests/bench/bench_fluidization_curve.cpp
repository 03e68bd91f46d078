// The full fluidization curve of the paper's glass (1.52 mm, 2523 kg/m³, air; Jurtz et al. 2020 Fig. 2,
// U_mf = 0.84 m/s) in a square column of coarse-grained parcels (tests/verification/FluidizationCurve.hpp):
// poured at 0.2 m/s, then the gas stepped up through nine levels to 1.7 m/s (or down from 1.7 with
// --down 1). Prints ΔP per level, U_mf from the intersection of the packed-bed branch (levels below
// 0.7 m/s) with the plateau (U ≥ 1.5 × 0.84 m/s), the plateau error against the buoyancy-corrected bed
// weight, and the wall time. The figures in the report came from
//   bench_fluidization_curve --parcels 5100 --width 0.08 --youngs 1e6 --friction 0.05 --dt-gas 1e-3
//       --settle 0.15 --average 0.1 --fill 0.35 --plateau-settle 0.2 --plateau-average 0.6
// (143.7 s on one core of the loaded 2-core machine: U_mf 0.832 m/s, −1.0 %; plateau −2.1 % of W/A,
// while the gas carries 98 % of the weight there: walls and distributor hold the rest).
// Options: --parcels N --scale-factor L --width W --youngs E --friction F --dt-gas S --fill S --settle S
//   --average S --plateau-settle S --plateau-average S --threads N --down 1
#include <cstdio>
#include <cstdlib>
#include <string>

#include <tbb/global_control.h>

#include "../verification/FluidizationCurve.hpp"

using namespace cgdem;

int main(int argc, char** argv) {
    coupling::test::FluidizationSpec spec;
    spec.folder = std::filesystem::temp_directory_path() / "cgdem_bench_fluidization";
    spec.sourceDir = CGDEM_SOURCE_DIR;
    spec.velocities = {0.2, 0.35, 0.5, 0.65, 0.8, 1.0, 1.3, 1.5, 1.7};
    spec.plateauFrom = 1.5 * 0.84;
    int threads = 1;
    for (int a = 1; a + 1 < argc; a += 2) {
        const std::string key = argv[a];
        const char* value = argv[a + 1];
        if (key == "--parcels") spec.parcels = std::atol(value);
        else if (key == "--scale-factor") spec.scaleFactor = std::atof(value);
        else if (key == "--settle") spec.settleTime = std::atof(value);
        else if (key == "--average") spec.averageTime = std::atof(value);
        else if (key == "--fill") spec.fillTime = std::atof(value);
        else if (key == "--dt-gas") spec.gasDt = std::atof(value);
        else if (key == "--youngs") spec.youngsModulus = std::atof(value);
        else if (key == "--friction") spec.friction = std::atof(value);
        else if (key == "--down") spec.velocities = {1.7, 1.5, 1.3, 1.0, 0.8, 0.65, 0.5, 0.35, 0.2};
        else if (key == "--threads") threads = std::atoi(value);
        else if (key == "--width") spec.width = std::atof(value);
        else if (key == "--plateau-settle") spec.plateauSettleTime = std::atof(value);
        else if (key == "--plateau-average") spec.plateauAverageTime = std::atof(value);
        else { std::fprintf(stderr, "unknown option %s\n", key.c_str()); return 1; }
    }
    tbb::global_control control(tbb::global_control::max_allowed_parallelism, threads);
    const coupling::test::FluidizationCurve curve = coupling::test::runFluidizationCurve(spec);
    std::printf("%ld parcels (l = %g), bed weight per area %.2f Pa\n", curve.parcels, spec.scaleFactor, curve.bedWeightPerArea);
    std::printf("   U [m/s]   dP [Pa]   std [Pa]   dP / (W/A)   gas share of the weight\n");
    for (const auto& p : curve.points)
        std::printf("  %7.3f  %8.2f  %8.2f   %.4f       %.4f\n", p.velocity, p.pressureDrop, p.spread, p.pressureDrop / p.weightPerArea,
                    p.fluidSupport);
    const auto figures = coupling::test::analyseFluidizationCurve(curve, 0.7, 1.5 * 0.84);
    std::printf("U_mf %.4f m/s (paper 0.84: %+.2f %%), plateau (U >= 1.26 m/s) %.2f Pa: %+.2f %% of W/A\n",
                figures.minimumFluidization, 100 * (figures.minimumFluidization / 0.84 - 1), figures.plateau,
                100 * figures.plateauError);
    std::printf("wall time %.1f s on %d thread(s)\n", curve.wallSeconds, threads);
    return 0;
}
