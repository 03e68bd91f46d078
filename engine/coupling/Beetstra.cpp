// Beetstra, van der Hoef & Kuipers (2007), AIChE J. 53:489 (lattice-Boltzmann fit, Re up to 1000):
//   β = 18 μ ε φ F / d0²,  F = 10φ/ε² + ε²(1 + 1.5√φ) + 0.413 Re/(24 ε²) · [1/ε + 3εφ + 8.4 Re^(−0.343)]
//                                                             / [1 + 10^(3φ) Re^(−(1+4φ)/2)].
// The inertial term is rewritten with n = (1 + 4φ)/2 as
//   0.413/(24 ε²) · (Re/ε + 3εφ Re + 8.4 Re^0.657) Re^n / (Re^n + 10^(3φ)),
// which is the same for Re > 0 and tends to 0 (not 0·∞) as Re → 0.
#include <cmath>

#include "engine/coupling/DragLaw.hpp"

namespace cgdem::coupling {
namespace {

class Beetstra final : public DragLaw {
public:
    std::string name() const override { return "beetstra"; }
    double betaPerSolids(const DragInput& in) const override {
        const double eps = in.voidage, phi = 1.0 - eps, re = in.reynolds;
        double inertial = 0.0;
        if (re > 0.0) {
            const double n = 0.5 * (1.0 + 4.0 * phi);
            const double ren = std::pow(re, n);
            inertial = 0.413 / (24.0 * eps * eps) * (re / eps + 3.0 * eps * phi * re + 8.4 * std::pow(re, 0.657)) * ren /
                       (ren + std::pow(10.0, 3.0 * phi));
        }
        const double f = 10.0 * phi / (eps * eps) + eps * eps * (1.0 + 1.5 * std::sqrt(phi)) + inertial;
        return 18.0 * in.viscosity * eps * f / (in.diameter * in.diameter);
    }
};

} // namespace

CGDEM_REGISTER_MODEL(DragLaw, Beetstra, "beetstra");

} // namespace cgdem::coupling
