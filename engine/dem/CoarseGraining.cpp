#include "engine/dem/CoarseGraining.hpp"
#include "engine/dem/SizeDistribution.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include <fmt/format.h>

#include "engine/dem/ContactModel.hpp"
#include "mesh/InputError.hpp"

namespace cgdem::dem {

double restitutionLuBenyahia(double restitution, double scaleFactor, double parcelVoidage) {
    const double argument =
        1.0 + (restitution * restitution - 1.0) * scaleFactor * std::cbrt(1.0 - parcelVoidage);
    if (!(argument > 0.0))
        throw InputError(fmt::format(
            "coarse_graining.contact_scaling: restitution scaling (Lu & Benyahia) gives e_CG² = 1 + (e² − 1) l "
            "(1 − ε_C)^(1/3) = {:.4g} ≤ 0 for e = {}, l = {}, ε_C = {}; use a smaller scale factor or l2/l3 scaling",
            argument, restitution, scaleFactor, parcelVoidage));
    return std::sqrt(argument);
}

CoarseGrainingRules resolveCoarseGraining(const ParticleParams& particles, const CoarseGrainingParams& params,
                                          std::optional<double> gasDensity) {
    CoarseGrainingRules rules;
    if (!(params.scaleFactor >= 1.0) || !std::isfinite(params.scaleFactor))
        throw InputError(fmt::format("coarse_graining.scale_factor: expected a finite value ≥ 1, got {}",
                                     params.scaleFactor));
    rules.scaleFactor = params.scaleFactor;
    if (!(particles.restitution > 0.0 && particles.restitution <= 1.0))
        throw InputError(fmt::format("particles.restitution: expected 0 < e ≤ 1, got {}", particles.restitution));

    rules.contactScaling = params.contactScaling;
    const bool byRestitution =
        rules.contactScaling == ContactScaling::Restitution || rules.contactScaling == ContactScaling::RestitutionL3;
    rules.forceExponent =
        (rules.contactScaling == ContactScaling::L3 || rules.contactScaling == ContactScaling::RestitutionL3) ? 3.0 : 2.0;
    if (byRestitution) {
        if (!(params.parcelVoidage >= 0.0 && params.parcelVoidage < 1.0))
            throw InputError(fmt::format("coarse_graining.parcel_voidage: expected 0 ≤ ε_C < 1, got {}",
                                         params.parcelVoidage));
        rules.restitution = restitutionLuBenyahia(particles.restitution, rules.scaleFactor, params.parcelVoidage);
    } else {
        rules.restitution = particles.restitution;
    }

    rules.timeStepBasis = params.timeStepBasis;

    rules.parcelDensity = particles.density;
    if (params.propertyScaling == PropertyScaling::Pi) {
        if (!gasDensity)
            throw InputError("coarse_graining.property_scaling = \"pi\" scales the particle density against the gas's "
                             "and the gas viscosity; it needs a [gas] section (use contact_scaling for a pure-DEM run)");
        if (!(particles.density > *gasDensity))
            throw InputError(fmt::format("coarse_graining.property_scaling = \"pi\": the particle density {} kg/m3 "
                                         "must exceed the gas density {} kg/m3", particles.density, *gasDensity));
        rules.piScaling = true;
        // Jurtz Eq. 2: ρ_p,CG = ρ_g + (ρ_p0 − ρ_g)/l; the contact is that of a particle of the parcel's size,
        // which for Hertz is the l² scaling of the primary law.
        rules.parcelDensity = *gasDensity + (particles.density - *gasDensity) / rules.scaleFactor;
        rules.contactScaling = ContactScaling::L2;
        rules.forceExponent = 2.0;
        rules.restitution = particles.restitution;
    }

    // Combinations that make no sense.
    if (particles.rollingFriction > 0.0 && !particles.rotation)
        throw InputError("particles.rolling_friction: rolling resistance acts on the angular velocity, but "
                         "particles.rotation = false; enable rotation or set rolling_friction = 0");
    return rules;
}

double rayleighTime(double radius, double density, double youngsModulus, double poissonRatio) {
    const double shearModulus = youngsModulus / (2.0 * (1.0 + poissonRatio));
    return M_PI * radius * std::sqrt(density / shearModulus) / (0.1631 * poissonRatio + 0.8766);
}

double hertzContactTime(double effectiveMass, double effectiveRadius, double effectiveYoungs, double impactSpeed) {
    return 2.87 * std::pow(effectiveMass * effectiveMass /
                               (effectiveRadius * effectiveYoungs * effectiveYoungs * impactSpeed), 0.2);
}

double verletDampedStabilityLimit(double dampingRatio) {
    return 2.0 * (std::sqrt(1.0 + dampingRatio * dampingRatio) - dampingRatio);
}

double scaledContactTimeFactor(double scaleFactor, double forceExponent, double unscaledDampingRatio) {
    // F = l^k F0(δ/l, v) on a parcel of mass l³ m0: the tangent stiffness is l^(k-1) k0, the dashpot l^k γ0.
    // Against the parcel-sized particle of the same material (k = 2, which keeps e): ω grows by
    // l^((k-2)/2) and the damping ratio ζ = γ / (2 sqrt(k m)) by the same factor. Velocity Verlet of a
    // damped oscillator is stable for ω Δt < 2 (sqrt(1 + ζ²) − ζ): the step has to shrink by both.
    const double s = std::pow(scaleFactor, 0.5 * (forceExponent - 2.0));
    const double zeta0 = unscaledDampingRatio;
    return verletDampedStabilityLimit(s * zeta0) / (s * verletDampedStabilityLimit(zeta0));
}

DemTimeStep demTimeStep(const ParticleParams& particles, const CoarseGrainingRules& rules, const TimeParams& time) {
    if (!(particles.diameter > 0.0))
        throw InputError(fmt::format("particles.diameter: expected d > 0, got {}", particles.diameter));
    DemTimeStep result;
    // The smallest primary of a size distribution has the shortest Rayleigh time; size classes of their own
    // l each have their parcels' criteria, and the shortest governs (a contact of two classes has an l* and
    // radii between theirs).
    std::vector<std::pair<double, double>> candidates;   // (primary diameter, l)
    for (const SizeClassParams& sizeClass : particles.sizeClasses)
        if (sizeClass.scaleFactor && particles.sizeDistribution == SizeDistributionKind::Classes)
            candidates.emplace_back(sizeClass.diameter, *sizeClass.scaleFactor);
    if (!candidates.empty()) {
        for (const SizeClassParams& sizeClass : particles.sizeClasses)
            if (!sizeClass.scaleFactor) candidates.emplace_back(sizeClass.diameter, rules.scaleFactor);
    } else {
        candidates.emplace_back(SizeDistribution::fromParams(particles).smallest(), rules.scaleFactor);
    }
    const double density = rules.parcelDensity > 0.0 ? rules.parcelDensity : particles.density;
    // The Rayleigh criterion holds for a particle of the parcel's size and material (k = 2); under L3
    // scaling the parcel contact is l times stiffer and sqrt(l) times more damped than that (Jurtz
    // et al. 2020, Eq. 3), so its Rayleigh-equivalent time is shorter by scaledContactTimeFactor. Damping ratio of the
    // unscaled law: sqrt(5/6) |β_e| for Hertz–Mindlin (LIGGGHTS), |β_e| for the linear spring–dashpot.
    const double beta = std::abs(dampingBeta(rules.restitution));
    const double zeta0 = makeContactModel(particles.contact)->dampingRatio(beta);
    result.rayleigh = std::numeric_limits<double>::infinity();
    for (const auto& [primary, scale] : candidates) {
        const double basisDiameter = rules.timeStepBasis == TimeStepBasis::Parcel ? primary * scale : primary;
        const double basisRayleigh =
            rayleighTime(0.5 * basisDiameter, density, particles.youngsModulus, particles.poissonRatio);
        const double contactFactor = scaledContactTimeFactor(rules.piScaling ? 1.0 : scale, rules.forceExponent, zeta0);
        const double parcelRayleigh =
            rayleighTime(0.5 * primary * scale, density, particles.youngsModulus, particles.poissonRatio);
        const double rayleigh = std::min(basisRayleigh, contactFactor * parcelRayleigh);
        if (rayleigh < result.rayleigh) {
            result.rayleigh = rayleigh;
            result.basisDiameter = basisDiameter;
            result.basisRayleigh = basisRayleigh;
            result.contactFactor = contactFactor;
        }
    }
    if (!time.demDt) {
        result.automatic = true;
        result.dt = 0.2 * result.rayleigh;
        return result;
    }
    const double dt = *time.demDt;
    if (!(dt > 0.0) || !std::isfinite(dt))
        throw InputError(fmt::format("time.dem_dt: expected a positive step or \"auto\", got {}", dt));
    const double limit = 0.3 * result.rayleigh;
    if (dt > limit && !time.forceDt)
        throw InputError(fmt::format(
            "time.dem_dt: {:.4g} s exceeds the limit 0.3 Δt_R = {:.4g} s (Rayleigh time {:.4g} s of the {} "
            "diameter {:.4g} m{}); use a smaller step, dem_dt = \"auto\" ({:.4g} s), or set time.force_dt = true",
            dt, limit, result.rayleigh, rules.timeStepBasis == TimeStepBasis::Parcel ? "parcel" : "particle",
            result.basisDiameter,
            result.rayleigh < result.basisRayleigh
                ? fmt::format(", times {:.3g} for the {}-scaled contact's stiffness and damping", result.contactFactor,
                              nameOf(rules.contactScaling))
                : std::string(),
            0.2 * result.rayleigh));
    result.dt = dt;
    return result;
}

} // namespace cgdem::dem
