#include "engine/dem/ContactLaw.hpp"

#include <cmath>

#include "engine/dem/TangentialHistory.hpp"

namespace cgdem::dem {

ContactLaw::ContactLaw(const NormalContactModel& model, double scaleFactor, double forceExponent)
    : model_(&model), scale_(scaleFactor), forceFactor_(std::pow(scaleFactor, forceExponent)) {}

ContactOutcome ContactLaw::evaluate(const PairProperties& pair, const ContactKinematics& contact,
                                    Eigen::Vector3d& spring, double dt) const {
    PairProperties primary = pair;
    primary.radius = pair.radius / scale_;
    primary.mass = pair.mass / (scale_ * scale_ * scale_);
    const double approachSpeed = contact.relativeVelocity.dot(contact.normal);
    const NormalResponse r = model_->evaluate(primary, contact.overlap / scale_, approachSpeed);
    ContactOutcome out;
    const double normalForce = forceFactor_ * r.force;
    out.normalForce = std::abs(normalForce);
    out.normalStiffness = forceFactor_ / scale_ * r.normalStiffness;
    const Eigen::Vector3d tangentialVelocity = contact.relativeVelocity - approachSpeed * contact.normal;
    const TangentialResult t =
        tangentialForce(spring, contact.normal, tangentialVelocity, dt, forceFactor_ / scale_ * r.tangentialStiffness,
                        forceFactor_ * r.tangentialDamping, pair.friction * out.normalForce);
    out.tangentialForce = t.force;
    out.sliding = t.sliding;
    out.force = t.force - normalForce * contact.normal;
    return out;
}

} // namespace cgdem::dem
