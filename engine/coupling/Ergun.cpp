// Ergun (1952), as the dense-side branch of Gidaspow (1994, "Multiphase flow and fluidization"):
//   β = 150 φ² μ / (ε d0²) + 1.75 φ ρ_g |u − v| / d0.
// With ρ_g |u − v| / d0 = Re μ / (ε d0²):  β/φ = μ / d0² · (150 φ + 1.75 Re) / ε.
// Valid for packed and dense beds (ε ≲ 0.8); at φ → 0 it keeps only the inertial term.
#include "engine/coupling/DragLaw.hpp"

namespace cgdem::coupling {

double ergunBetaPerSolids(const DragInput& in) {
    const double solids = 1.0 - in.voidage;
    return in.viscosity / (in.diameter * in.diameter) * (150.0 * solids + 1.75 * in.reynolds) / in.voidage;
}

namespace {
class Ergun final : public DragLaw {
public:
    std::string name() const override { return "ergun"; }
    double betaPerSolids(const DragInput& in) const override { return ergunBetaPerSolids(in); }
};
} // namespace

CGDEM_REGISTER_MODEL(DragLaw, Ergun, "ergun");

} // namespace cgdem::coupling
