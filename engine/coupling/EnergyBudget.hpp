#pragma once
// The parcels' mechanical energy against what the gas can have given them: a health check that stops a
// coupled run whose exchange makes energy (a blow-up that may otherwise only show as parcels leaving).
//
// For the mixture of incompressible gas and parcels, the mechanical energy balance over the domain is
//   d/dt (KE_parcels + PE_parcels) + d/dt (gas energy inside) = −∮ (p_rgh + ½ ρ_g |u|²) u·n dA − dissipation,
// with every dissipation (drag, contacts, viscosity) ≥ 0 (the two-fluid energy equation; Anderson & Jackson
// 1967, Gidaspow 1994 Ch. 1): the gas brings in its total head, pressure plus potential (p_rgh = p − ρ_g g·x
// holds both) plus kinetic energy per volume. So the rise of the parcels' KE + PE since the start cannot
// exceed the boundary work W = ∫ −∮ (p_rgh + ½ ρ_g |u|²) u·n dA dt, where for the gas u·n dA is the
// superficial face flux. The check allows twice W plus a margin of a tenth of the parcels' weight times the
// domain height (elastic energy of initial overlaps, the first-order face values, the gas's own energy
// inside): a numerical instability makes energy orders of magnitude faster (a fine-powder bed at 35 W of
// supply reached 3 900 J in 1.3 s), and a physical bed stays far below, since most of W is dissipated.
// The potential energy is measured from the domain's lowest point, so every parcel's energy is ≥ 0 and a
// parcel leaving the domain only lowers the sum: removals make the check more lenient, never trip it.
#include <string>

#include "engine/dem/ParcelArrays.hpp"
#include "engine/gas/CellFields.hpp"
#include "mesh/Mesh.hpp"

namespace cgdem::coupling {

// −Σ over boundary faces of (p_rgh + ½ ρ_g |u|²) φ_f [W], with φ_f the outward superficial volumetric flux and
// the total head of the face's cell (first order at the face).
double boundaryPower(const mesh::Mesh& mesh, const gas::ScalarField& pressureRgh, const gas::VectorField& velocity,
                     const std::vector<double>& flux, double gasDensity);

// KE (translation and rotation) + PE (−m g·(x − datum)) of the parcels [J], summed in parcel order; with the
// datum at the domain's lowest point every term is ≥ 0.
double parcelMechanicalEnergy(const dem::ParcelArrays& parcels, const mesh::Vec3& gravity, const mesh::Vec3& datum);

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
