#include "engine/dem/RollingCdt.hpp"

namespace cgdem::dem {

Eigen::Vector3d RollingCdt::torque(const RollingInput& input, Eigen::Vector3d&) const {
    const Eigen::Vector3d rolling = rollingPart(input.relativeAngularVelocity, input.normal);
    const double speed = rolling.norm();
    if (speed == 0.0) return Eigen::Vector3d::Zero();
    return -input.rollingFriction * input.radius * input.normalForce / speed * rolling;
}

CGDEM_REGISTER_MODEL(RollingModel, RollingCdt, "cdt");

} // namespace cgdem::dem
