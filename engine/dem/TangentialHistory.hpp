#pragma once
// Tangential spring with history and the Coulomb limit (LIGGGHTS tangential_model_history):
//   δ_t ← δ_t projected on the current tangent plane (magnitude kept), δ_t += v_t Δt;
//   F_t = −k_t δ_t − γ_t v_t;
//   if |F_t| > μ|F_n|: F_t ← μ|F_n| F_t/|F_t| and δ_t = −(F_t + γ_t v_t) / k_t (LAMMPS gran/*/history;
//   LIGGGHTS bounds the elastic part only, which lets the dashpot exceed the limit, see the .cpp).
// The spring δ_t is the per-pair history, kept across neighbour-list rebuilds by the caller.
#include <Eigen/Core>
#include <Eigen/Geometry>

namespace cgdem::dem {

struct TangentialResult {
    Eigen::Vector3d force = Eigen::Vector3d::Zero();   // on parcel i [N]
    bool sliding = false;
};

// `spring` is updated in place. `normal` is the unit contact normal, `tangentialVelocity` the relative
// velocity of i against j at the contact point with its normal part removed. frictionLimit = μ|F_n| [N].
TangentialResult tangentialForce(Eigen::Vector3d& spring, const Eigen::Vector3d& normal,
                                 const Eigen::Vector3d& tangentialVelocity, double dt, double stiffness,
                                 double damping, double frictionLimit);

} // namespace cgdem::dem
