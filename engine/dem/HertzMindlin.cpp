#include "engine/dem/HertzMindlin.hpp"

#include <cmath>

namespace cgdem::dem {

NormalResponse HertzMindlin::evaluate(const PairProperties& pair, double overlap, double approachSpeed) const {
    const double contactRadius = std::sqrt(pair.radius * overlap);   // sqrt(R* δ)
    const double normalStiffness = 2.0 * pair.youngs * contactRadius;   // S_n
    const double shearStiffness = 8.0 * pair.shear * contactRadius;     // S_t
    const double dampingFactor = -2.0 * std::sqrt(5.0 / 6.0) * pair.beta;   // ≥ 0
    NormalResponse r;
    const double elastic = (4.0 / 3.0) * pair.youngs * contactRadius * overlap;
    r.force = elastic + dampingFactor * std::sqrt(normalStiffness * pair.mass) * approachSpeed;
    r.normalStiffness = elastic / overlap;
    r.tangentialStiffness = shearStiffness;
    r.tangentialDamping = dampingFactor * std::sqrt(shearStiffness * pair.mass);
    return r;
}

double HertzMindlin::dampingRatio(double absBeta) const { return std::sqrt(5.0 / 6.0) * absBeta; }

CGDEM_REGISTER_MODEL(NormalContactModel, HertzMindlin, "hertz_mindlin");

} // namespace cgdem::dem
