#pragma once
// Hertz–Mindlin (no slip), as LIGGGHTS normal_model_hertz + tangential_model_history:
//   S_n = 2 Y* sqrt(R* δ),  S_t = 8 G* sqrt(R* δ)
//   F_n = 4/3 Y* sqrt(R*) δ^(3/2) − 2 sqrt(5/6) β_e sqrt(S_n m*) v_n
//   k_t = S_t,  γ_t = −2 sqrt(5/6) β_e sqrt(S_t m*)
// (Tsuji et al. 1992; Di Renzo & Di Maio 2004; LIGGGHTS hertz.) SI units; valid for small overlaps
// δ ≪ R* and elastic impacts below the yield velocity.
#include "engine/dem/ContactModel.hpp"

namespace cgdem::dem {

class HertzMindlin final : public NormalContactModel {
public:
    std::string name() const override { return "hertz_mindlin"; }
    NormalResponse evaluate(const PairProperties& pair, double overlap, double approachSpeed) const override;
    double dampingRatio(double absBeta) const override;   // sqrt(5/6) |β_e| (LIGGGHTS)
};

} // namespace cgdem::dem
