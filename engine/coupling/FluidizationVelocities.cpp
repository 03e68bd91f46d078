#include "engine/coupling/FluidizationVelocities.hpp"

#include <cmath>

namespace cgdem::coupling {

double archimedesNumber(const FluidizationInputs& in) {
    const double d = in.particleDiameter;
    return d * d * d * in.gasDensity * (in.particleDensity - in.gasDensity) * in.gravity /
           (in.gasViscosity * in.gasViscosity);
}

double minimumFluidizationVelocityWenYu(const FluidizationInputs& in) {
    const double reynolds = std::sqrt(33.7 * 33.7 + 0.0408 * archimedesNumber(in)) - 33.7;
    return reynolds * in.gasViscosity / (in.gasDensity * in.particleDiameter);
}

double terminalVelocitySchillerNaumann(const FluidizationInputs& in) {
    // Weight less buoyancy equals drag, (π/6) d³ Δρ g = C_d(Re) (π/8) ρ_g u² d², i.e. u² C_d(Re) = 4 d Δρ g / (3 ρ_g):
    // the left side grows monotonically with u, so bisection on u converges from any bracket.
    const double d = in.particleDiameter;
    const double target = 4.0 * d * (in.particleDensity - in.gasDensity) * in.gravity / (3.0 * in.gasDensity);
    auto excess = [&](double u) {
        const double reynolds = in.gasDensity * u * d / in.gasViscosity;
        const double dragCoefficient = reynolds < 1000.0 ? 24.0 / reynolds * (1.0 + 0.15 * std::pow(reynolds, 0.687)) : 0.44;
        return u * u * dragCoefficient - target;
    };
    double low = 0.0, high = 1.0;
    while (excess(high) < 0.0 && high < 1e6) high *= 2.0;
    for (int k = 0; k < 200 && high - low > 1e-12 * high; ++k) {
        const double mid = 0.5 * (low + high);
        (excess(mid) < 0.0 ? low : high) = mid;
    }
    return 0.5 * (low + high);
}

} // namespace cgdem::coupling
