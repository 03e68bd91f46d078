#pragma once
// The fluid force on one parcel over a coupling step of length Δt (PHYSICS.md §1–2, Model A), as the DEM
// holds it constant over its sub-steps:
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
// flow. It equals the explicit form as a → 0. F_other is the non-fluid force of the last DEM gather
// (contacts, gravity) plus the pressure-gradient force.
// The gas receives exactly −F_drag, linearised as −K' u + (K' v^n + a/(1 + a) F_other) (MomentumExchange).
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
    double coefficient = 0.0;            // K' (implicit) or K_i (explicit) [kg/s]
    Vec3 gasSource = Vec3::Zero();       // the explicit part the gas gets: K' v + a/(1 + a) F_other [N]
    double slip = 0.0;                   // the slip speed K_i was evaluated at [m/s]
};

ParcelDragResult parcelDrag(const ParcelDragInput& in, const CoefficientOfSlip& coefficient, double dt, bool implicit);

// The root s in [0, target] of s (1 + rate K(s)) = target (rate = Δt/m ≥ 0), to a relative 1e-12 of target.
double implicitSlip(double target, double rate, const CoefficientOfSlip& coefficient);

} // namespace cgdem::coupling
