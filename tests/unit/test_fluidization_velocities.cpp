// U_mf (Wen & Yu 1966) and the terminal velocity (Schiller & Naumann drag) that `cgdem check` and the results
// block report: against the paper's figure for its glass and against the closed forms of the Stokes and
// Newton regimes.
#include <gtest/gtest.h>

#include <cmath>

#include "engine/coupling/FluidizationVelocities.hpp"

using namespace cgdem::coupling;

TEST(FluidizationVelocities, WenYuGivesThePapersMinimumFluidizationOfItsGlass) {
    // Jurtz et al. 2020, Sec. 3.1: 1.52 mm glass of 2523 kg/m3 in air, U_mf = 0.84 m/s.
    const FluidizationInputs glass{1.52e-3, 2523.0, 1.2, 1.8e-5, 9.81};
    EXPECT_NEAR(minimumFluidizationVelocityWenYu(glass), 0.84, 0.02 * 0.84);
    // The Archimedes number itself, by hand: d³ ρ_g Δρ g / μ².
    EXPECT_NEAR(archimedesNumber(glass), std::pow(1.52e-3, 3) * 1.2 * 2521.8 * 9.81 / (1.8e-5 * 1.8e-5), 1e-6 * 3.2e5);
}

TEST(FluidizationVelocities, TerminalVelocityMeetsStokesAndNewtonLimits) {
    // Re ≈ 2e-3: Stokes, u = g d² Δρ / (18 μ), within the 0.15 Re^0.687 ≈ 0.2 % of Schiller & Naumann.
    const FluidizationInputs fine{10e-6, 1000.0, 1.2, 1.8e-5, 9.81};
    const double stokes = 9.81 * 1e-10 * 998.8 / (18.0 * 1.8e-5);
    EXPECT_NEAR(terminalVelocitySchillerNaumann(fine), stokes, 0.005 * stokes);
    EXPECT_LT(terminalVelocitySchillerNaumann(fine), stokes);   // the correction only adds drag
    // Re ≈ 3e4: Newton's C_d = 0.44, u = sqrt(4 g d Δρ / (3 ρ_g 0.44)).
    const FluidizationInputs coarse{10e-3, 7800.0, 1.2, 1.8e-5, 9.81};
    const double newton = std::sqrt(4.0 * 9.81 * 10e-3 * 7798.8 / (3.0 * 1.2 * 0.44));
    EXPECT_NEAR(terminalVelocitySchillerNaumann(coarse), newton, 1e-9 * newton);
}
