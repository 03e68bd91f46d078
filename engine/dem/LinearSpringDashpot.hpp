#pragma once
// Linear spring–dashpot (LIGGGHTS normal_model_hooke with a characteristic velocity V_c):
//   k_n = 16/15 sqrt(R*) Y* [15 m* V_c² / (16 sqrt(R*) Y*)]^(1/5)
//   γ_n = sqrt(4 m* k_n ln²e / (ln²e + π²)) = −2 β_e sqrt(m* k_n)
//   F_n = k_n δ + γ_n v_n;  k_t = 2/7 k_n, γ_t with the same damping ratio: −2 β_e sqrt(m* k_t)
// so that a free collision lasts t_c = π / sqrt(k_n/m* − γ_n²/(4 m*²)) and rebounds with exactly e
// (the force is not clipped at zero, as in LIGGGHTS' default). SI units.
#include "engine/dem/ContactModel.hpp"

namespace cgdem::dem {

class LinearSpringDashpot final : public NormalContactModel {
public:
    std::string name() const override { return "linear_spring_dashpot"; }
    NormalResponse evaluate(const PairProperties& pair, double overlap, double approachSpeed) const override;
    double dampingRatio(double absBeta) const override { return absBeta; }   // γ_n = 2 |β_e| sqrt(m* k_n)
    bool needsCharacteristicVelocity() const override { return true; }
    static double normalStiffness(const PairProperties& pair);
    static constexpr double tangentialToNormalStiffness = 2.0 / 7.0;
};

} // namespace cgdem::dem
