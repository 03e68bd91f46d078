#include "engine/dem/ContactLaw.hpp"

#include <cmath>

#include "engine/dem/TangentialHistory.hpp"

namespace cgdem::dem {

ContactLaw::ContactLaw(const NormalContactModel& model, double scaleFactor, double forceExponent)
    : model_(&model), scale_(scaleFactor), forceExponent_(forceExponent),
      forceFactor_(std::pow(scaleFactor, forceExponent)) {}

ContactOutcome ContactLaw::evaluate(const PairProperties& pair, const ContactKinematics& contact,
                                    Eigen::Vector3d& spring, double dt) const {
    const bool own = pair.scaleFactor > 0.0;
    const double scale = own ? pair.scaleFactor : scale_;
    const double forceFactor = own ? std::pow(scale, forceExponent_) : forceFactor_;
    PairProperties primary = pair;
    primary.radius = pair.radius / scale;
    primary.mass = pair.mass / (scale * scale * scale);
    const double approachSpeed = contact.relativeVelocity.dot(contact.normal);
    const NormalResponse r = model_->evaluate(primary, contact.overlap / scale, approachSpeed);
    ContactOutcome out;
    const double normalForce = forceFactor * r.force;
    out.normalForce = std::abs(normalForce);
    out.normalStiffness = forceFactor / scale * r.normalStiffness;
    const Eigen::Vector3d tangentialVelocity = contact.relativeVelocity - approachSpeed * contact.normal;
    const TangentialResult t =
        tangentialForce(spring, contact.normal, tangentialVelocity, dt, forceFactor / scale * r.tangentialStiffness,
                        forceFactor * r.tangentialDamping, pair.friction * out.normalForce);
    out.tangentialForce = t.force;
    out.sliding = t.sliding;
    out.force = t.force - normalForce * contact.normal;
    return out;
}

} // namespace cgdem::dem
