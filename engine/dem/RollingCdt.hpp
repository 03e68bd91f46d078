#pragma once
// Constant directional torque (Ai et al. 2011, type A; LIGGGHTS rolling_model_cdt):
//   M_r = −μ_r R* |F_n| ω_r / |ω_r|,  ω_r the rolling part of ω_i − ω_j.
// A sphere rolling on a plane then decelerates at 5/7 μ_r g and stops after 7 u0² / (10 μ_r g).
// Known limitation of type A: the torque chatters about ω_r = 0 once the sphere has stopped.
#include "engine/dem/RollingModel.hpp"

namespace cgdem::dem {

class RollingCdt final : public RollingModel {
public:
    std::string name() const override { return "cdt"; }
    Eigen::Vector3d torque(const RollingInput& input, Eigen::Vector3d& spring) const override;
    bool needsHistory() const override { return false; }
};

} // namespace cgdem::dem
