#pragma once
// Coarse-graining rules (Jurtz et al. 2020, Sec. 2.1) and the DEM time-step criteria (Rayleigh, Hertz).
//
// Contact scaling: a parcel pair force is the contact law of two primary particles (R0 = R/l, m0 = m/l³)
// at overlap δ/l (and tangential spring δ_t/l) with the parcels' relative velocity, multiplied by l^k:
//   l3 → k = 3 (Jurtz Eq. 3), l2 → k = 2 (for Hertz: the parcels as large particles, e kept),
//   restitution → k = 2 with e_CG = sqrt(1 + (e0² − 1) l (1 − ε_C)^(1/3)) (Lu & Benyahia),
//   restitution_l3 → k = 3 with e_CG.
// Time-step basis: parcel (PBCG, the parcel diameter enters the Rayleigh/Hertz criteria) or particle
// (CG, the primary diameter).
#include <optional>
#include <string>

#include "engine/graph/CaseParams.hpp"

namespace cgdem::dem {

using ContactScaling = cgdem::ContactScaling;   // the config's (engine/graph/CaseParams.hpp)
using TimeStepBasis = cgdem::TimeStepBasis;

struct CoarseGrainingRules {
    double scaleFactor = 1.0;          // l
    ContactScaling contactScaling = ContactScaling::L3;
    TimeStepBasis timeStepBasis = TimeStepBasis::Parcel;
    double forceExponent = 3.0;        // k of F_parcel = l^k F_primary
    double restitution = 1.0;          // the e the contact law uses (e_CG under restitution scaling)
    // Π scaling (Link et al. 2009; Sutkar et al. 2016; Jurtz Eqs. 1–2): the parcels are particles of their own
    // size l d0 with density ρ_g + (ρ_p0 − ρ_g)/l in a gas of viscosity l μ, and no force is scaled: they
    // collide with the plain contact law of their radius and mass, and their drag is that of one particle
    // of diameter l d0 (W = 1). Both Re = ρ_g d u/μ and the ratio of drag to net weight keep their values.
    bool piScaling = false;
    double parcelDensity = 0.0;        // density of the parcels' material [kg/m3] (ρ_p0, or ρ_CG under Π)
    double contactLawScale() const { return piScaling ? 1.0 : scaleFactor; }   // l of the ContactLaw
};

// Validates and resolves the [coarse_graining] section against [particles]; throws InputError starting
// with the offending key for out-of-range values and combinations that make no sense.
// gasDensity: that of [gas], if any (Π scaling needs it).
CoarseGrainingRules resolveCoarseGraining(const ParticleParams& particles, const CoarseGrainingParams& params,
                                          std::optional<double> gasDensity = std::nullopt);

// Lu & Benyahia restitution of a parcel; throws InputError when the square root's argument is ≤ 0.
double restitutionLuBenyahia(double restitution, double scaleFactor, double parcelVoidage);

// Rayleigh time Δt_R = π R sqrt(ρ/G) / (0.1631 ν + 0.8766), G = Y / (2(1 + ν)) [s].
double rayleighTime(double radius, double density, double youngsModulus, double poissonRatio);
// Hertz contact duration t_H = 2.87 (m*² / (R* Y*² v))^(1/5) [s].
double hertzContactTime(double effectiveMass, double effectiveRadius, double effectiveYoungs, double impactSpeed);

// Largest ω Δt for which velocity Verlet (damping from the half-step velocity) of a linear oscillator of
// damping ratio ζ stays bounded: 2 (sqrt(1 + ζ²) − ζ).
double verletDampedStabilityLimit(double dampingRatio);
// Factor (≤ 1 for k ≥ 2) on the parcel's Rayleigh time for a contact scaled by l^k instead of l²: the
// stiffness ratio l^(k−2) and the damping-ratio growth l^((k−2)/2) both shorten the stable step.
double scaledContactTimeFactor(double scaleFactor, double forceExponent, double unscaledDampingRatio);
struct DemTimeStep {
    double dt = 0.0;              // the DEM step to run [s]
    double rayleigh = 0.0;        // governing Δt_R: min(basis, scaled-contact equivalent) [s]
    double basisRayleigh = 0.0;   // Δt_R of the basis diameter [s]
    double contactFactor = 1.0;   // scaledContactTimeFactor of the contact scaling
    double basisDiameter = 0.0;   // [m]
    bool automatic = false;       // dem_dt = "auto": 0.2 Δt_R
};
// Δt_R is the smaller of the basis diameter's Rayleigh time and the parcel's times scaledContactTimeFactor
// (an L3 contact is stiffer and more damped than the Rayleigh criterion of the parcel assumes).
// "auto" (time.dem_dt empty) gives 0.2 Δt_R; an explicit step above 0.3 Δt_R is refused with an
// InputError naming time.dem_dt and the limit unless time.force_dt is set.
DemTimeStep demTimeStep(const ParticleParams& particles, const CoarseGrainingRules& rules, const TimeParams& time);

} // namespace cgdem::dem
