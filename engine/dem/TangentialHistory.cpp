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
    // The Coulomb limit bounds the whole tangential force (elastic + damping, as LAMMPS gran/*/history):
    // bounding only the elastic part (LIGGGHTS) lets the dashpot exceed μ|F_n| at the first step of a
    // sliding contact, a spurious impulse that visibly shifts the sliding-to-rolling transition.
    const Eigen::Vector3d damped = -stiffness * spring - damping * tangentialVelocity;
    const double total = damped.norm();
    if (total > frictionLimit) {
        r.sliding = true;
        r.force = damped * (frictionLimit / total);
        // The spring that, with the same damping, gives the limited force.
        spring = stiffness > 0.0 ? Eigen::Vector3d(-(r.force + damping * tangentialVelocity) / stiffness)
                                 : Eigen::Vector3d::Zero();
    } else {
        r.force = damped;
    }
    return r;
}

} // namespace cgdem::dem
