#pragma once
// The parcels' mechanical energy against what the gas can have given them: a health check that stops a
// coupled run whose exchange makes energy (a blow-up that may otherwise only show as parcels leaving).
//
// For the mixture of incompressible gas and parcels, the mechanical energy balance over the domain is
//   d/dt (KE_parcels + PE_parcels + KE_gas + PE_gas) = −∮ p u·n dA − (drag, contact and viscous dissipation),
// with every dissipation ≥ 0 (Anderson & Jackson 1967; the two-fluid energy equation of Gidaspow 1994,
// Ch. 1). So the rise of the parcels' KE + PE since the start cannot exceed the boundary pressure work
// W = ∫ −∮ p u·n dA dt, where for the gas u·n dA is the superficial face flux. The check allows twice W plus a
// margin of a tenth of the parcels' weight times the domain height (elastic energy of initial overlaps,
// the first-order face pressure, the gas's own kinetic and potential energy): a numerical instability
// makes energy orders of magnitude faster (a fine-powder bed at 35 W of supply reached 3 900 J in 1.3 s),
// and a physical bed stays far below, since most of W is dissipated by drag.
// Parcels leaving the domain take their energy with them, so removals only make the check more lenient.
#include <string>

#include "engine/dem/ParcelArrays.hpp"
#include "engine/gas/CellFields.hpp"
#include "mesh/Mesh.hpp"

namespace cgdem::coupling {

// −Σ over boundary faces of p_f φ_f [W], with φ_f the outward superficial volumetric flux and p_f the static
// pressure of the face's cell, p_rgh + ρ_g g·x_f (first order at the face).
double boundaryPressurePower(const mesh::Mesh& mesh, const gas::ScalarField& pressureRgh, const std::vector<double>& flux,
                             double gasDensity, const mesh::Vec3& gravity);

// KE (translation and rotation) + PE (−m g·x) of the parcels [J], summed in parcel order.
double parcelMechanicalEnergy(const dem::ParcelArrays& parcels, const mesh::Vec3& gravity);

class EnergyBudget {
public:
    // margin: the absolute allowance [J] (a tenth of the parcels' weight times the domain height).
    explicit EnergyBudget(double margin) : margin_(margin) {}
    // Once per coupling step: the parcels' energy now and the boundary power over the step just taken.
    // Returns an empty string while the budget holds, else the message of the failed check.
    std::string account(double parcelEnergy, double boundaryPower, double dt);

    double initial() const { return initial_; }
    double supplied() const { return supplied_; }
    double gain() const { return gain_; }
    double worstShare() const { return worstShare_; }   // max of gain / allowance so far

private:
    double margin_ = 0.0;
    bool started_ = false;
    double initial_ = 0.0, supplied_ = 0.0, gain_ = 0.0, worstShare_ = 0.0;
};

} // namespace cgdem::coupling
