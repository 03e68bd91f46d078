#pragma once
// The fluid force on one parcel over a coupling step of length Δt (PHYSICS.md §1–2, Model A), as the DEM
// holds it constant over its sub-steps:
//   K_i = H_d W V0 β/φ (ε, Re),  Re = ε ρ_g d0 |u − v| / μ      (the parcel's exchange coefficient [kg/s])
//   explicit:  F_drag = K_i (u − v)
//   implicit:  the held force that reproduces v^{n+1} = [v^n + Δt (F_other + K_i u)/m] / (1 + a),
//              a = K_i Δt / m, when the other forces F_other stay as they were:
//              F_drag = K'_i (u − v) − a/(1 + a) F_other,  K'_i = K_i / (1 + a).
// The implicit form is stable for any Δt (fine powders, τ_p = m / K_i ≪ Δt: the parcel then relaxes to the
// gas velocity plus the settling slip in one step) and equals the explicit one as a → 0. F_other is the
// non-fluid force of the last DEM gather (contacts, gravity) plus the pressure-gradient force.
// The gas receives exactly −F_drag, linearised as −K'_i u + (K'_i v + a/(1 + a) F_other) (MomentumExchange).
#include "mesh/Mesh.hpp"

namespace cgdem::coupling {

using Vec3 = mesh::Vec3;

struct ParcelDragInput {
    Vec3 gasVelocity = Vec3::Zero();     // interstitial u at the parcel [m/s]
    Vec3 velocity = Vec3::Zero();        // v [m/s]
    Vec3 otherForce = Vec3::Zero();      // F_other [N]
    double mass = 0.0;                   // m [kg]
    double coefficient = 0.0;            // K_i [kg/s]
};

struct ParcelDragResult {
    Vec3 force = Vec3::Zero();           // F_drag on the parcel [N]
    double coefficient = 0.0;            // K'_i (implicit) or K_i (explicit) [kg/s]
    Vec3 gasSource = Vec3::Zero();       // the explicit part the gas gets: K' v + a/(1 + a) F_other [N]
};

ParcelDragResult parcelDrag(const ParcelDragInput& in, double dt, bool implicit);

} // namespace cgdem::coupling
