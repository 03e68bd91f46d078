// The realizable k–epsilon coefficients (Shih, Liou, Shabbir, Yang & Zhu 1995) and the standard wall
// function (Launder & Spalding 1974) at spot values computed by hand.
#include <gtest/gtest.h>

#include <cmath>

#include "engine/gas/RealizableKEpsilon.hpp"
#include "engine/gas/WallFunctions.hpp"

using namespace cgdem::gas;

// Simple shear du/dy = g: S_12 = S_21 = g/2, W_12 = -W_21 = g/2, so S_ij S_ij = W_ij W_ij = g^2/2,
// U* = g, S = sqrt(2 S_ij S_ij) = g, and S_ij S_jk S_ki = 0, so phi = arccos(0)/3 = pi/6,
// As = sqrt(6) cos(pi/6) = 3/sqrt(2) = 2.12132. With k/e = 3.3/g: Cmu = 1/(4.04 + 2.12132 * 3.3)
// = 1/11.04036 = 0.0905768: close to the 0.09 of the standard model in the equilibrium log layer.
TEST(RealizableKEpsilon, CmuOfSimpleShear) {
    const double g = 20.0;
    Eigen::Matrix3d gradient = Eigen::Matrix3d::Zero();
    gradient(0, 1) = g;
    EXPECT_NEAR(realizable::strainRate(gradient), g, 1e-12);
    EXPECT_NEAR(realizable::cmu(gradient, 3.3, g), 1.0 / (4.04 + 3.0 / std::sqrt(2.0) * 3.3), 1e-12);
    EXPECT_NEAR(realizable::cmu(gradient, 3.3, g), 0.0905768, 1e-7);
}

// Axisymmetric strain S = diag(a, -a/2, -a/2): S_ij S_ij = 1.5 a^2, S_ij S_jk S_ki = 0.75 a^3, so
// W = 0.75 / 1.5^1.5 = 1/sqrt(6), phi = 0 and As = sqrt(6); no rotation, U* = sqrt(1.5) a. With a = 1,
// k = 2, e = 2: Cmu = 1/(4.04 + sqrt(6) sqrt(1.5)) = 1/(4.04 + 3) = 0.1420455.
TEST(RealizableKEpsilon, CmuOfAxisymmetricStrain) {
    Eigen::Matrix3d gradient = Eigen::Matrix3d::Zero();
    gradient.diagonal() << 1.0, -0.5, -0.5;
    EXPECT_NEAR(realizable::cmu(gradient, 2.0, 2.0), 1.0 / 7.04, 1e-12);
    // Reversed (compression): W = -1/sqrt(6), phi = pi/3, As = sqrt(6)/2: Cmu = 1/(4.04 + 1.5) = 0.1805.
    EXPECT_NEAR(realizable::cmu(-gradient, 2.0, 2.0), 1.0 / 5.54, 1e-12);
}

// No strain: Cmu = 1/A0 = 0.247525.
TEST(RealizableKEpsilon, CmuWithoutStrainIsOneOverA0) {
    EXPECT_NEAR(realizable::cmu(Eigen::Matrix3d::Zero(), 1.0, 1.0), 1.0 / 4.04, 1e-15);
}

// C1 = max(0.43, eta/(eta+5)): 0.43 up to eta = 3.7719 (0.43*5/0.57), then eta = 10 gives 2/3, eta = 45
// gives 0.9.
TEST(RealizableKEpsilon, C1AtSpotValues) {
    EXPECT_DOUBLE_EQ(realizable::c1(0.0), 0.43);
    EXPECT_DOUBLE_EQ(realizable::c1(3.3), 0.43);
    EXPECT_NEAR(realizable::c1(10.0), 2.0 / 3.0, 1e-15);
    EXPECT_NEAR(realizable::c1(45.0), 0.9, 1e-15);
    EXPECT_NEAR(realizable::c1(0.43 * 5.0 / 0.57), 0.43, 1e-12);
}

// The inversion of the log law: u_tau = 0.05 m/s, y = 0.01 m, nu = 1e-5 m2/s gives y+ = 50 and
// u+ = ln(9.8 * 50)/0.41 = 15.10831, so U = 0.755415 m/s; frictionVelocity(U) must return 0.05.
TEST(WallFunctions, FrictionVelocityInvertsTheLogLaw) {
    const double uTau = 0.05, y = 0.01, nu = 1e-5;
    EXPECT_NEAR(wall::uPlus(50.0), std::log(490.0) / 0.41, 1e-12);
    EXPECT_NEAR(wall::uPlus(50.0), 15.10831, 1e-5);
    const double speed = uTau * wall::uPlus(uTau * y / nu);
    EXPECT_NEAR(wall::frictionVelocity(speed, y, nu), uTau, 1e-12);
    // High y+ (y+ = 5000) and the sublayer (y+ = 5: U = u_tau y+, u_tau = sqrt(U nu / y)).
    EXPECT_NEAR(wall::frictionVelocity(2.0 * wall::uPlus(2.0 * 0.025 / nu), 0.025, nu), 2.0, 1e-12);
    EXPECT_NEAR(wall::frictionVelocity(0.01 * 5.0, 0.005, nu), 0.01, 1e-14);
    EXPECT_EQ(wall::frictionVelocity(0.0, y, nu), 0.0);
}

// The standard wall function in the log layer: k = 0.0025/sqrt(0.09) gives u* = Cmu^(1/4) k^(1/2) = 0.05,
// y* = 50 (rho = 1, mu = 1e-5, y = 0.01), mu_w = mu y* kappa / ln(E y*) = 1e-5 * 50 * 0.41 / 6.194405
// = 3.30944e-5 Pa s; at U = 0.755415 (the log law at y+ = 50) tau_w = mu_w U / y = 0.0025 = rho u*^2,
// G = tau_w^2 / (kappa rho u* y) = 0.030488 W/m3, e = u*^3 / (kappa y) = 0.030488 (equilibrium: G = e).
TEST(WallFunctions, StandardWallFunctionInTheLogLayer) {
    const double k = 0.0025 / std::sqrt(0.09), y = 0.01, mu = 1e-5;
    const double speed = 0.05 * std::log(490.0) / 0.41;
    const wall::WallCellValues values = wall::standardWallFunction(k, speed, y, 1.0, mu);
    EXPECT_NEAR(values.yStar, 50.0, 1e-10);
    EXPECT_NEAR(values.effectiveViscosity, 1e-5 * 50 * 0.41 / std::log(490.0), 1e-17);
    EXPECT_NEAR(values.effectiveViscosity * speed / y, 0.0025, 1e-14);
    EXPECT_NEAR(values.production, 0.05 * 0.05 * 0.05 / (0.41 * 0.01), 1e-12);
    EXPECT_NEAR(values.dissipation, 0.05 * 0.05 * 0.05 / (0.41 * 0.01), 1e-12);
    EXPECT_NEAR(values.dissipation, 0.0304878, 1e-7);
}

// Below y* = 11.225 the wall shear is laminar, there is no production, and e = 2 nu k / y^2.
TEST(WallFunctions, ViscousSublayerBranch) {
    const double k = 1e-6, y = 1e-3, mu = 1.8e-5, rho = 1.2;
    const wall::WallCellValues values = wall::standardWallFunction(k, 0.1, y, rho, mu);
    EXPECT_LT(values.yStar, wall::kYPlusLaminar);
    EXPECT_DOUBLE_EQ(values.effectiveViscosity, mu);
    EXPECT_EQ(values.production, 0.0);
    EXPECT_NEAR(values.dissipation, 2.0 * mu / rho * k / (y * y), 1e-18);
}
