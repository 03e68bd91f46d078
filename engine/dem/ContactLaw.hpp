#pragma once
// One contact's force from its kinematics: the normal model, the tangential history with the Coulomb
// limit, and the coarse-graining contact scaling (Jurtz et al. 2020, Sec. 2.1): the law of two primary particles
// (R0* = R*/l, m0* = m*/l³) at overlap δ/l and spring δ_t/l with the parcels' relative velocity, times l^k.
// In parcel terms: F_n = l^k F_n0, k_t = l^(k−1) k_t0, γ_t = l^k γ_t0, and the same Coulomb limit.
// Used for parcel pairs and parcel–wall contacts alike (a wall has v = ω = 0, R* = R_i, m* = m_i).
// Size classes of their own l give a contact its own l (PairProperties::scaleFactor): l* = R*/R0*, the
// ratio of the parcels' effective radius to their primaries', which is l for two parcels of one l.
#include <Eigen/Core>
#include <Eigen/Geometry>

#include "engine/dem/ContactModel.hpp"

namespace cgdem::dem {

struct ContactKinematics {
    Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();   // unit, from parcel i towards j (or the wall)
    double overlap = 0.0;                                // δ > 0 [m]
    Eigen::Vector3d relativeVelocity = Eigen::Vector3d::Zero();   // v_i − v_j at the contact point [m/s]
};

struct ContactOutcome {
    Eigen::Vector3d force = Eigen::Vector3d::Zero();   // on parcel i [N]
    Eigen::Vector3d tangentialForce = Eigen::Vector3d::Zero();   // its tangential part (torques) [N]
    double normalForce = 0.0;       // |F_n| [N]
    double normalStiffness = 0.0;   // parcel-level secant k_n [N/m]
    bool sliding = false;
};

class ContactLaw {
public:
    ContactLaw(const NormalContactModel& model, double scaleFactor, double forceExponent);
    // `pair` holds the parcels' effective properties; `spring` (the tangential history) is updated.
    ContactOutcome evaluate(const PairProperties& pair, const ContactKinematics& contact, Eigen::Vector3d& spring,
                            double dt) const;
    double scaleFactor() const { return scale_; }

private:
    const NormalContactModel* model_;
    double scale_;
    double forceExponent_;      // k
    double forceFactor_;        // l^k
};

} // namespace cgdem::dem
