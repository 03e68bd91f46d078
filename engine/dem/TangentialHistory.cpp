#include "engine/dem/TangentialHistory.hpp"

#include <cmath>

namespace cgdem::dem {

TangentialResult tangentialForce(Eigen::Vector3d& spring, const Eigen::Vector3d& normal,
                                 const Eigen::Vector3d& tangentialVelocity, double dt, double stiffness,
                                 double damping, double frictionLimit) {
    // Rotate the stored spring into the current tangent plane, keeping its length (the contact frame
    // turns as the pair rolls around each other).
    const double oldLength = spring.norm();
    if (oldLength > 0.0) {
        spring -= normal * normal.dot(spring);
        const double projectedLength = spring.norm();
        if (projectedLength > 0.0) spring *= oldLength / projectedLength;
    }
    spring += tangentialVelocity * dt;
    TangentialResult r;
    const Eigen::Vector3d elastic = -stiffness * spring;
    const double elasticNorm = elastic.norm();
    if (elasticNorm > frictionLimit) {
        r.sliding = true;
        r.force = elasticNorm > 0.0 ? Eigen::Vector3d(elastic * (frictionLimit / elasticNorm))
                                    : Eigen::Vector3d::Zero();
        spring = stiffness > 0.0 ? Eigen::Vector3d(-r.force / stiffness) : Eigen::Vector3d::Zero();
    } else {
        r.force = elastic - damping * tangentialVelocity;
    }
    return r;
}

} // namespace cgdem::dem
