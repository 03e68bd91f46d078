#pragma once
// The rolling-resistance family (rolling/*), Ai et al. (2011) classification as in LIGGGHTS
// rolling_model_cdt (type A) and rolling_model_epsd (type C). A model maps the relative rolling of one
// contact to a torque on parcel i (parcel j gets the opposite). Pure apart from the per-contact history
// the caller keeps (the EPSD spring torque).
#include <memory>
#include <string>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "engine/dem/ModelRegistry.hpp"

namespace cgdem::dem {

struct RollingInput {
    Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();           // unit contact normal
    Eigen::Vector3d relativeAngularVelocity = Eigen::Vector3d::Zero();   // ω_i − ω_j [rad/s]
    double normalForce = 0.0;        // |F_n| [N]
    double radius = 0.0;             // R* [m]
    double normalStiffness = 0.0;    // k_n of the normal model [N/m]
    double rollingInertia = 0.0;     // I_r = 1/(1/(I_i + m_i r_i²) + 1/(I_j + m_j r_j²)) [kg m²]
    double rollingFriction = 0.0;    // μ_r
    double rollingDamping = 0.0;     // η_r, viscous damping ratio (EPSD)
    double dt = 0.0;
};

class RollingModel {
public:
    static std::string family() { return "rolling"; }
    virtual ~RollingModel() = default;
    virtual std::string name() const = 0;
    // Torque on parcel i [N m]; `spring` is the contact's rolling history (unused by history-free models).
    virtual Eigen::Vector3d torque(const RollingInput& input, Eigen::Vector3d& spring) const = 0;
    virtual bool needsHistory() const = 0;
};

using RollingModelRegistry = ModelRegistry<RollingModel>;

std::unique_ptr<RollingModel> makeRollingModel(const std::string& name,
                                               const std::string& key = "particles.rolling_model");

// The rolling part of ω_i − ω_j: its component along the normal is twisting, not rolling.
inline Eigen::Vector3d rollingPart(const Eigen::Vector3d& relativeAngularVelocity, const Eigen::Vector3d& normal) {
    return relativeAngularVelocity - normal * normal.dot(relativeAngularVelocity);
}

} // namespace cgdem::dem
