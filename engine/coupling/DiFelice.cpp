// Di Felice (1994), Int. J. Multiphase Flow 20:153: the force on one particle
//   f = (π/8) C_d ρ_g d0² ε^(2−χ) |u − v| (u − v),  C_d = (0.63 + 4.8/√Re)²,
//   χ = 3.7 − 0.65 exp(−(1.5 − log10 Re)² / 2).
// Equating with f = V0 β/φ (u − v):  β/φ = ¾ (C_d Re) ε^(1−χ) μ / d0² with C_d Re = (0.63 √Re + 4.8)²,
// finite as Re → 0 (where χ → 3.7).
#include <cmath>

#include "engine/coupling/DragLaw.hpp"

namespace cgdem::coupling {
namespace {

class DiFelice final : public DragLaw {
public:
    std::string name() const override { return "di_felice"; }
    double betaPerSolids(const DragInput& in) const override {
        const double re = in.reynolds;
        const double chi = re > 0.0 ? 3.7 - 0.65 * std::exp(-0.5 * std::pow(1.5 - std::log10(re), 2)) : 3.7;
        const double cdRe = std::pow(0.63 * std::sqrt(re) + 4.8, 2);
        return 0.75 * cdRe * std::pow(in.voidage, 1.0 - chi) * in.viscosity / (in.diameter * in.diameter);
    }
};

} // namespace

CGDEM_REGISTER_MODEL(DragLaw, DiFelice, "di_felice");

} // namespace cgdem::coupling
