#pragma once
// The normal contact family (contact.normal/*): a model maps the overlap and approach speed of one
// contact with given effective properties to the normal force and the stiffness/damping the tangential
// history and the rolling model use. Models are pure: no state, inputs in, force out.
// Effective properties follow the LIGGGHTS conventions (DemSystem.cpp); walls use R* = R_i, m* = m_i.
#include <cmath>
#include <memory>
#include <string>

#include "engine/dem/ModelRegistry.hpp"

namespace cgdem::dem {

struct PairProperties {
    double radius = 0.0;     // R* [m]
    double mass = 0.0;       // m* [kg]
    double youngs = 0.0;     // Y* [Pa]
    double shear = 0.0;      // G* [Pa]
    double beta = 0.0;       // β_e = ln e / sqrt(ln² e + π²), in (-1, 0]
    double friction = 0.0;   // sliding friction μ
    double characteristicVelocity = 1.0;   // V_c of the linear spring–dashpot [m/s]
    double scaleFactor = 0.0;   // l of this contact when the parcels' l differ by size class; 0 = the law's own
};

// β_e from a restitution coefficient e in (0, 1].
inline double dampingBeta(double restitution) {
    const double logE = std::log(restitution);
    return logE / std::sqrt(logE * logE + M_PI * M_PI);
}

struct NormalResponse {
    double force = 0.0;                // along the separating direction: elastic + damping [N]; may be < 0
    double normalStiffness = 0.0;      // secant stiffness F_elastic / δ, used by the EPSD rolling model [N/m]
    double tangentialStiffness = 0.0;  // k_t [N/m]
    double tangentialDamping = 0.0;    // γ_t [N s/m]
};

class NormalContactModel {
public:
    static std::string family() { return "contact"; }
    virtual ~NormalContactModel() = default;
    virtual std::string name() const = 0;
    // overlap δ > 0 [m]; approachSpeed = (v_i − v_j)·n at the contact point, > 0 when approaching [m/s].
    virtual NormalResponse evaluate(const PairProperties& pair, double overlap, double approachSpeed) const = 0;
    // Damping ratio ζ of the unscaled law for |β_e| (the DEM time-step criteria, CoarseGraining.cpp).
    virtual double dampingRatio(double absBeta) const = 0;
    // Whether the law needs particles.characteristic_velocity (a V_c > 0).
    virtual bool needsCharacteristicVelocity() const { return false; }
};

using ContactModelRegistry = ModelRegistry<NormalContactModel>;

// Creates the model named in the config (`key` names the entry for the error message).
std::unique_ptr<NormalContactModel> makeContactModel(const std::string& name,
                                                     const std::string& key = "particles.contact");

} // namespace cgdem::dem
