#include "engine/dem/RollingEpsd.hpp"

#include <cmath>

namespace cgdem::dem {

Eigen::Vector3d RollingEpsd::torque(const RollingInput& input, Eigen::Vector3d& spring) const {
    const Eigen::Vector3d rolling = rollingPart(input.relativeAngularVelocity, input.normal);
    const double stiffness = 2.25 * input.normalStiffness * input.rollingFriction * input.rollingFriction *
                             input.radius * input.radius;
    // Keep the spring in the current tangent plane (its normal part would be a twisting torque).
    spring -= input.normal * input.normal.dot(spring);
    spring -= stiffness * input.dt * rolling;
    const double limit = input.rollingFriction * input.radius * input.normalForce;
    const double springNorm = spring.norm();
    if (springNorm >= limit) {
        if (springNorm > 0.0) spring *= limit / springNorm;
        return spring;
    }
    const double damping = input.rollingDamping * 2.0 * std::sqrt(input.rollingInertia * stiffness);
    return spring - damping * rolling;
}

CGDEM_REGISTER_MODEL(RollingModel, RollingEpsd, "epsd");

} // namespace cgdem::dem
