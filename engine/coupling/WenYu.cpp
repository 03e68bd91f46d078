// Wen & Yu (1966), Chem. Eng. Prog. Symp. Ser. 62:
//   β = ¾ C_d ε φ ρ_g |u − v| ε^(−2.65) / d0, C_d Schiller–Naumann at Re = ε ρ_g d0 |u − v| / μ.
// With ρ_g |u − v| / d0 = Re μ / (ε d0²):  β/φ = ¾ (C_d Re) ε^(−2.65) μ / d0², finite as Re → 0; for a
// single particle (ε → 1) f = V0 β/φ (u − v) = 3π μ d0 (1 + 0.15 Re^0.687)(u − v), Schiller–Naumann.
#include <cmath>

#include "engine/coupling/DragLaw.hpp"

namespace cgdem::coupling {

double wenYuBetaPerSolids(const DragInput& in) {
    return 0.75 * schillerNaumannCdRe(in.reynolds) * std::pow(in.voidage, -2.65) * in.viscosity /
           (in.diameter * in.diameter);
}

namespace {
class WenYu final : public DragLaw {
public:
    std::string name() const override { return "wen_yu"; }
    double betaPerSolids(const DragInput& in) const override { return wenYuBetaPerSolids(in); }
};
} // namespace

CGDEM_REGISTER_MODEL(DragLaw, WenYu, "wen_yu");

} // namespace cgdem::coupling
