#include "engine/gas/WallFunctions.hpp"

#include <algorithm>
#include <cmath>

namespace cgdem::gas::wall {

double uPlus(double yPlus) { return yPlus <= kYPlusLaminar ? yPlus : std::log(kLogLawE * yPlus) / kKappa; }

double frictionVelocity(double speed, double wallDistance, double kinematicViscosity) {
    if (!(speed > 0.0) || !(wallDistance > 0.0)) return 0.0;
    const double y = wallDistance, nu = kinematicViscosity;
    // Sublayer: U / u_tau = y u_tau / nu, so u_tau = sqrt(U nu / y), valid while its y+ <= 11.225.
    const double laminar = std::sqrt(speed * nu / y);
    if (laminar * y / nu <= kYPlusLaminar) return laminar;
    // Log law: g(u) = u ln(E y u / nu) - kappa U = 0 is increasing and convex in u for y+ > 1/E, and the
    // sublayer value lies below the root (there u+ = y+ exceeds the log law), so Newton's first step
    // lands above the root and the iterates then decrease monotonically onto it.
    double u = laminar;
    for (int iteration = 0; iteration < 100; ++iteration) {
        const double g = u * std::log(kLogLawE * y * u / nu) - kKappa * speed;
        const double slope = std::log(kLogLawE * y * u / nu) + 1.0;
        const double next = u - g / slope;
        if (std::abs(next - u) <= 1e-14 * u) return next;
        u = next;
    }
    return u;
}

WallCellValues standardWallFunction(double k, double tangentialSpeed, double wallDistance, double density,
                                    double viscosity) {
    WallCellValues values;
    const double cmu25 = std::pow(kEquilibriumCmu, 0.25), cmu75 = std::pow(kEquilibriumCmu, 0.75);
    const double kPositive = std::max(k, 0.0), y = wallDistance;
    const double uStar = cmu25 * std::sqrt(kPositive);
    values.yStar = density * uStar * y / viscosity;
    if (values.yStar > kYPlusLaminar) {
        values.effectiveViscosity = viscosity * values.yStar * kKappa / std::log(kLogLawE * values.yStar);
        const double shear = values.effectiveViscosity * tangentialSpeed / y;
        values.production = shear * shear / (kKappa * density * uStar * y);
        values.dissipation = cmu75 * kPositive * std::sqrt(kPositive) / (kKappa * y);
    } else {
        // Viscous sublayer: laminar shear, no turbulence production, and the near-wall limit of the
        // dissipation rate, eps -> 2 nu k / y^2.
        values.effectiveViscosity = viscosity;
        values.production = 0.0;
        values.dissipation = 2.0 * viscosity / density * kPositive / (y * y);
    }
    return values;
}

} // namespace cgdem::gas::wall
