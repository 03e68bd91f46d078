// Gidaspow (1994): Ergun for ε ≤ 0.8, Wen–Yu above (the switch is discontinuous in β).
// gidaspow_blend (MFiX GIDASPOW_BLEND, Lathouwers & Bellan 2000): ψ = ½ + atan(262.5 (ε − 0.8)) / π,
// β = (1 − ψ) β_Ergun + ψ β_WenYu, continuous across ε = 0.8.
#include <cmath>

#include "engine/coupling/DragLaw.hpp"

namespace cgdem::coupling {
namespace {

class Gidaspow final : public DragLaw {
public:
    std::string name() const override { return "gidaspow"; }
    double betaPerSolids(const DragInput& in) const override {
        return in.voidage <= 0.8 ? ergunBetaPerSolids(in) : wenYuBetaPerSolids(in);
    }
};

class GidaspowBlend final : public DragLaw {
public:
    std::string name() const override { return "gidaspow_blend"; }
    double betaPerSolids(const DragInput& in) const override {
        const double psi = 0.5 + std::atan(262.5 * (in.voidage - 0.8)) / M_PI;
        return (1.0 - psi) * ergunBetaPerSolids(in) + psi * wenYuBetaPerSolids(in);
    }
};

} // namespace

CGDEM_REGISTER_MODEL(DragLaw, Gidaspow, "gidaspow");
CGDEM_REGISTER_MODEL(DragLaw, GidaspowBlend, "gidaspow_blend");

} // namespace cgdem::coupling
