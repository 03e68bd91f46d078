#pragma once
// Standard wall functions (Launder & Spalding 1974, Comput. Methods Appl. Mech. Eng. 3:269) for the
// wall-adjacent cells of a k–epsilon model: the log law u+ = ln(E y+) / kappa with kappa = 0.41 and
// E = 9.8 above y+ = 11.225 (where the log law meets the linear sublayer u+ = y+), the velocity scale
// u* = Cmu^(1/4) k_P^(1/2) of a local-equilibrium layer, and from it the wall shear stress, the production
// of k and the dissipation rate in the wall-adjacent cell. Pure functions of the cell values.
namespace cgdem::gas::wall {

inline constexpr double kKappa = 0.41;            // von Karman constant
inline constexpr double kLogLawE = 9.8;           // roughness parameter of a smooth wall
inline constexpr double kYPlusLaminar = 11.225;   // intersection of u+ = y+ and u+ = ln(E y+) / kappa
inline constexpr double kEquilibriumCmu = 0.09;   // Cmu of the equilibrium layer the wall function assumes

// u+ of the law of the wall: y+ in the sublayer, ln(E y+) / kappa above kYPlusLaminar.
double uPlus(double yPlus);

// The friction velocity u_tau [m/s] for which a cell at wall distance y [m] with tangential speed
// `speed` [m/s] lies on the law of the wall, speed / u_tau = u+(y u_tau / nu) (Newton on the log law,
// exact in the sublayer); 0 for a fluid at rest.
double frictionVelocity(double speed, double wallDistance, double kinematicViscosity);

// What the wall function prescribes for one wall face of a wall-adjacent cell.
struct WallCellValues {
    double yStar = 0.0;              // rho Cmu^(1/4) k^(1/2) y / mu
    double effectiveViscosity = 0.0; // mu_w with tau_w = mu_w U_t / y: mu y* kappa / ln(E y*), or mu [Pa s]
    double production = 0.0;         // G_k in the cell: tau_w^2 / (kappa rho Cmu^(1/4) k^(1/2) y) [W/m3]
    double dissipation = 0.0;        // Cmu^(3/4) k^(3/2) / (kappa y), or 2 nu k / y^2 in the sublayer [m2/s3]
};

// k [m2/s2], tangential speed of the cell relative to the wall [m/s], wall distance [m].
WallCellValues standardWallFunction(double k, double tangentialSpeed, double wallDistance, double density,
                                    double viscosity);

} // namespace cgdem::gas::wall
