#include "engine/dem/LinearSpringDashpot.hpp"

#include <cmath>

namespace cgdem::dem {

double LinearSpringDashpot::normalStiffness(const PairProperties& pair) {
    const double sqrtRadius = std::sqrt(pair.radius);
    const double velocity = pair.characteristicVelocity;
    return 16.0 / 15.0 * sqrtRadius * pair.youngs *
           std::pow(15.0 * pair.mass * velocity * velocity / (16.0 * sqrtRadius * pair.youngs), 0.2);
}

NormalResponse LinearSpringDashpot::evaluate(const PairProperties& pair, double overlap, double approachSpeed) const {
    const double kn = normalStiffness(pair);
    const double kt = tangentialToNormalStiffness * kn;
    NormalResponse r;
    r.force = kn * overlap - 2.0 * pair.beta * std::sqrt(pair.mass * kn) * approachSpeed;
    r.normalStiffness = kn;
    r.tangentialStiffness = kt;
    r.tangentialDamping = -2.0 * pair.beta * std::sqrt(pair.mass * kt);
    return r;
}

CGDEM_REGISTER_MODEL(NormalContactModel, LinearSpringDashpot, "linear_spring_dashpot");

} // namespace cgdem::dem
