#pragma once
// Limited face value of a convected cell field on an unstructured mesh, in the NVD/TVD form of Jasak,
// Weller & Gosman (1999, Int. J. Numer. Meth. Fluids 31, 431): with C the upwind and D the downwind cell,
// r = 2 d_CD . (grad phi)_C / (phi_D - phi_C) - 1 plays the role of the structured-grid ratio of
// successive gradients, and phi_f = phi_C + psi(r) (1 - w_C) (phi_D - phi_C), where (1 - w_C) is the
// share of the linear interpolation. psi = 1 is central differencing, psi = 0 upwind.
#include <cmath>

#include "engine/gas/GasSettings.hpp"

namespace cgdem::gas {

// Face value increment phi_f - phi_C.
inline double limitedIncrement(ConvectionScheme scheme, double upwind, double downwind, double upwindGradientAlongD,
                               double linearShare) {
    if (scheme == ConvectionScheme::Upwind) return 0.0;
    const double difference = downwind - upwind;
    // OpenFOAM's guard (NVDTVD.H): a vanishing face difference against a finite cell gradient means a
    // steep extremum, where r is large with the sign of the ratio.
    double r;
    if (std::abs(upwindGradientAlongD) >= 1000.0 * std::abs(difference))
        r = 2.0 * 1000.0 * (upwindGradientAlongD >= 0.0 ? 1.0 : -1.0) * (difference >= 0.0 ? 1.0 : -1.0) - 1.0;
    else
        r = 2.0 * upwindGradientAlongD / difference - 1.0;
    const double psi = (r + std::abs(r)) / (1.0 + std::abs(r));   // van Leer (1974)
    return psi * linearShare * difference;
}

} // namespace cgdem::gas
