// Voidage-only EMMS correction of Yang, Wang, Ge & Li (2003), Chem. Eng. J. 96:71, fitted for FCC
// (d = 54 µm, ρ_p = 930 kg/m³): ω(ε) replaces ε^(−2.65) of Wen–Yu, so H_d = ω ε^2.65, for ε > 0.74
// (Ergun below: H_d = 1). The published fit jumps by ≈ 40 % at ε = 0.82; kept as is.
#include <cmath>

#include "engine/coupling/EmmsCorrection.hpp"

namespace cgdem::coupling {
namespace {

class Yang2003 final : public EmmsCorrection {
public:
    std::string name() const override { return "yang2003"; }
    double raw(double eps, double) const override {
        double omega;
        if (eps <= 0.74) return 1.0;
        if (eps <= 0.82) omega = -0.5760 + 0.0214 / (4.0 * (eps - 0.7463) * (eps - 0.7463) + 0.0044);
        else if (eps <= 0.97) omega = -0.0101 + 0.0038 / (4.0 * (eps - 0.7789) * (eps - 0.7789) + 0.0040);
        else omega = -31.8295 + 32.8295 * eps;
        return omega * std::pow(eps, 2.65);
    }
};

} // namespace

CGDEM_REGISTER_MODEL(EmmsCorrection, Yang2003, "yang2003");

} // namespace cgdem::coupling
