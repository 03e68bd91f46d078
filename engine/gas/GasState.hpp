#pragma once
// Fields of the volume-averaged gas (Zhou et al. 2010) on one mesh, as structs of arrays. Velocity is
// interstitial (u; the superficial velocity is eps u); the solved pressure is p_rgh = p - rho g . x, so
// that gravity enters through the pressure only and gas at rest stays exactly at rest on any mesh; the
// static pressure is recovered for output. The coupling writes voidage, exchangeCoefficient and
// exchangeSource before a gas step (lagged by one step, see engine/graph/Effect.hpp).
#include <cstddef>
#include <vector>

#include "engine/gas/CellFields.hpp"
#include "engine/graph/FieldStore.hpp"

namespace cgdem::gas {

// The arrays are the solver's own members, adopted by the run's field store (engine/graph/FieldStore.hpp)
// with owner "gas" when constructed: the solver's loops use them directly, the coupling reaches them by name
// (gas.velocity, gas.flux, gas.voidage, ...) without the solver's types, and checkpoints, memory and `cgdem
// graph --fields` see them with every other field.
struct GasState {
    GasState(graph::FieldStore& store, long cells, long faces, long boundaryFaces);
    GasState(const GasState&) = delete;
    GasState& operator=(const GasState&) = delete;

    VectorField velocity, velocityOld, velocityOldOld;      // u at n+1 (current), n, n-1 [m/s]
    ScalarField pressure;                                   // p_rgh [Pa]
    std::vector<double> flux, fluxOld, fluxOldOld;          // superficial face flux eps_f u_f . S_f [m3/s]
    ScalarField voidage, voidageOld, voidageOldOld;         // eps at n+1, n, n-1
    std::vector<double> faceVoidage;                        // eps on every face
    // d(eps)/dt per cell [1/s] for the continuity equation, given by the coupling from the parcels' volume
    // flux (coupling.voidage_rate = "solids_flux"); empty: the time levels' difference of `voidage`.
    ScalarField voidageRate;
    bool faceVoidageGiven = false;                          // true: faceVoidage is prescribed, not interpolated
    ScalarField exchangeCoefficient;                        // K: -K u^{n+1} in the momentum equation [kg/(m3 s)]
    VectorField exchangeSource;                             // explicit momentum source S [N/m3]
    VectorField boundaryVelocity;                           // u on each boundary face
    long steps = 0;                                         // completed gas steps

    std::size_t memoryBytes() const;   // the fields' bytes (the store's, also reported with the fields)
};

} // namespace cgdem::gas
