#pragma once
// The fluid force on one parcel over a coupling step of length Δt (Model A, Zhou et al. 2010; drag per
// primary particle), as the DEM holds it constant over its sub-steps:
//   K_i(s) = H_d W V0 β/φ (ε, Re(s)),  Re = ε ρ_g d0 s / μ,  s = |u − v|   (the exchange coefficient [kg/s])
//   explicit:  F_drag = K_i(|u − v^n|) (u − v^n)
//   implicit:  backward Euler of m dv/dt = F_other + K_i(|u − v|) (u − v) over the coupling step, with the
//              coefficient taken at the NEW slip (not lagged):
//                v^{n+1} = [v^n + Δt (F_other + K u)/m] / (1 + a),  a = K Δt / m,  K = K_i(|u − v^{n+1}|),
//              and the held force that reproduces it when the other forces F_other stay as they were:
//                F_drag = K' (u − v^n) − a/(1 + a) F_other,  K' = K / (1 + a).
// The new slip is w^{n+1} = w*/(1 + a) with w* = u − v^n − Δt F_other/m, so only its magnitude s is
// unknown: s (1 + Δt K_i(s)/m) = |w*|, whose left side increases with s for any drag whose force K_i(s) s
// grows with the slip; the root in [0, |w*|] is unique and found by a bracketed secant. Backward Euler
// of a scalar relaxation with a force decreasing in v is stable and monotone for any Δt: v^{n+1} lies
// between v^n and the equilibrium, so a settling parcel approaches its terminal velocity without overshoot
// even at Δt ≫ τ_p (fine powders), where the coefficient lagged at the old slip overshoots above Stokes
// flow. It equals the explicit form as a → 0. F_other is the non-fluid force (contacts, walls, gravity)
// averaged over the sub-steps of the last gas step, plus the pressure-gradient force.
// This single step over Δt is the gas's prediction of the parcel's response: the gas gets −F_drag at the
// gas velocity u^n it was evaluated with, linearised with the full K, −K u + (K u^n − F_drag): at u = u^n
// exactly −F_drag. The full K, not the free parcel's K' = K/(1 + a), is the response of a parcel held by
// its contacts (a packed bed), and it keeps the explicit part a velocity-sized K (u^n − w^{n+1}); with K'
// the gas would balance a/(1 + a) F_other, the contact support amplified by 1 + a ≫ 1 for a fine powder,
// against its pressure gradient, and every discretisation difference between the two becomes a jet. The parcel itself integrates K (u − v) implicitly in
// every DEM sub-step with its current contact forces (engine/dem/FluidForces.hpp); the two differ by the
// sub-steps' departure from this prediction, reported as coupling.drag_momentum_mismatch.
#include <functional>

#include "mesh/Mesh.hpp"

namespace cgdem::coupling {

using Vec3 = mesh::Vec3;

// K_i as a function of the slip speed s = |u − v| [m/s] → [kg/s]; the rest of its arguments (ε, d0, l,
// H_d) are fixed over the coupling step.
using CoefficientOfSlip = std::function<double(double)>;

struct ParcelDragInput {
    Vec3 gasVelocity = Vec3::Zero();     // interstitial u at the parcel [m/s]
    Vec3 velocity = Vec3::Zero();        // v^n [m/s]
    Vec3 otherForce = Vec3::Zero();      // F_other [N]
    double mass = 0.0;                   // m [kg]
};

struct ParcelDragResult {
    Vec3 force = Vec3::Zero();           // F_drag on the parcel [N]
    double coefficient = 0.0;            // the gas's implicit coefficient K_i [kg/s]
    Vec3 gasSource = Vec3::Zero();       // the explicit part the gas gets: K u^n − F_drag [N]
    double slip = 0.0;                   // the slip speed K_i was evaluated at [m/s]
};

ParcelDragResult parcelDrag(const ParcelDragInput& in, const CoefficientOfSlip& coefficient, double dt, bool implicit);

// The root s in [0, target] of s (1 + rate K(s)) = target (rate = Δt/m ≥ 0), to a relative 1e-12 of target.
double implicitSlip(double target, double rate, const CoefficientOfSlip& coefficient);

} // namespace cgdem::coupling
