#pragma once
// The gas's forces on the parcels of a coupled run, as the DEM integrates them over the sub-steps of one
// gas step (Model A of Zhou et al. 2010, drag per primary particle). The coupling sets, once per gas
// step and per parcel:
//   heldForce        the pressure-gradient force −V_p ∇p, constant over the sub-steps,
//   dragCoefficient  K_i [kg/s] of the drag K_i (u − v), integrated implicitly in every sub-step, or 0
//                    for a drag held constant (explicit coupling),
//   gasVelocity      the interstitial gas velocity u at the parcel.
// Implicit drag in every sub-step, not a force held from the coupling instant: the drag of a fine powder
// relaxes the slip within τ_p = m/K ≪ Δt_gas, while contact forces change from sub-step to sub-step; a
// held force that balances the contacts of one instant (the single backward-Euler step over Δt_gas)
// drives parcels through walls once the contacts move on. Within velocity Verlet the other forces keep
// their two half-kicks and the drag is integrated by backward Euler over the whole sub-step at its end,
//   v_{k+1} (1 + δt K/m) = v_{k+½} + ½δt F_{k+1}/m + δt K u/m,
// which is L-stable and monotone for any δt K/m and has the exact terminal slip F/K as its fixed point
// (the trapezoidal rule is A-stable but oscillates once δt K/m > 2). A held drag (K = 0) keeps both
// half-kicks.
// The gas was charged, for this gas step, the coupling's single-step prediction of the drag (ParcelDrag.hpp)
// at the same gas velocity u; each parcel accumulates the impulse it received beyond that prediction,
// ∫ K (u − v) dt − Δt F_predicted, for the run's momentum bookkeeping (CouplingSystem::exchange).
// Removed parcels hand theirs on.
#include <cstdint>
#include <iosfwd>
#include <vector>

#include "engine/dem/ParcelArrays.hpp"

namespace cgdem::dem {

// The per-parcel columns are fields of the run's store (Location::Parcel, owner "coupling"), adopted by
// enable(): they move with the parcels, are checkpointed and reported with every other field.
class FluidForces {
public:
    explicit FluidForces(graph::FieldStore& store) : store_(store) {}
    FluidForces(const FluidForces&) = delete;   // the store's removal hook refers to this object
    FluidForces& operator=(const FluidForces&) = delete;

    std::vector<Vec3>& heldForce() { return heldForce_; }                    // [N]
    const std::vector<Vec3>& heldForce() const { return heldForce_; }
    std::vector<double>& dragCoefficient() { return dragCoefficient_; }      // K_i [kg/s]
    const std::vector<double>& dragCoefficient() const { return dragCoefficient_; }
    std::vector<Vec3>& gasVelocity() { return gasVelocity_; }                // u [m/s]
    const std::vector<Vec3>& gasVelocity() const { return gasVelocity_; }
    std::vector<Vec3>& dragForce() { return dragForce_; }                    // drag at the parcel's current velocity [N]
    const std::vector<Vec3>& dragForce() const { return dragForce_; }
    // ∫ drag dt − Δt F_predicted since the last coupling [N s]
    std::vector<Vec3>& unchargedImpulse() { return unchargedImpulse_; }
    const std::vector<Vec3>& unchargedImpulse() const { return unchargedImpulse_; }
    // The cell the parcel exchanged momentum with, −1 = none.
    std::vector<std::int32_t>& couplingCell() { return couplingCell_; }
    const std::vector<std::int32_t>& couplingCell() const { return couplingCell_; }
    // ∫ F_other dt (contacts, walls, gravity) since the last coupling over `elapsed` seconds: the coupling
    // predicts the drag of the next gas step with this average, not with one sub-step's contact force,
    // which fluctuates on the contact time scale and would hand the gas the contact network's noise.
    std::vector<Vec3>& otherImpulse() { return otherImpulse_; }              // [N s]
    const std::vector<Vec3>& otherImpulse() const { return otherImpulse_; }
    double elapsed = 0.0;                     // [s]
    // Uncharged impulse of parcels removed since the last coupling, with their coupling cell.
    std::vector<Vec3> removedImpulse;
    std::vector<std::int32_t> removedCell;

    bool enabled() const { return enabled_; }
    // A coupled run: declares the columns (zero for every parcel present) and the removal hook that keeps
    // the uncharged impulse of a leaving parcel.
    void enable();
    void clearRemoved();                      // at a coupling, after the gas was charged

    std::size_t memoryBytes() const;          // the removed parcels' impulses (the columns are the store's)
    void saveCheckpoint(std::ostream& out) const;
    void loadCheckpoint(std::istream& in);

private:
    graph::FieldStore& store_;
    bool enabled_ = false;
    // The DEM's own vectors, adopted by the store as parcel fields when enabled (empty otherwise).
    std::vector<Vec3> heldForce_, gasVelocity_, dragForce_, unchargedImpulse_, otherImpulse_;
    std::vector<double> dragCoefficient_;
    std::vector<std::int32_t> couplingCell_;
};

} // namespace cgdem::dem
