#pragma once
// Elastic–plastic spring–dashpot (Ai et al. 2011, type C; LIGGGHTS rolling_model_epsd):
//   k_r = 2.25 k_n μ_r² R*²;  M_k ← M_k − k_r ω_r Δt, |M_k| capped at μ_r R* |F_n| (full mobilisation);
//   M_d = −η_r 2 sqrt(I_r k_r) ω_r while the spring is below the cap, 0 at full mobilisation;
//   torque on i = M_k + M_d. The spring torque M_k is the contact's rolling history.
#include "engine/dem/RollingModel.hpp"

namespace cgdem::dem {

class RollingEpsd final : public RollingModel {
public:
    std::string name() const override { return "epsd"; }
    Eigen::Vector3d torque(const RollingInput& input, Eigen::Vector3d& spring) const override;
    bool needsHistory() const override { return true; }
};

} // namespace cgdem::dem
