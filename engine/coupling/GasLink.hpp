#pragma once
// What the coupling reads from the gas and gives it, as fields of the run's store by name (declared by the
// gas effect in GasState, engine/gas/GasState.hpp): the coupling needs none of the solver's types. The gas
// effect is built after the coupling effects (effects are built in name order), so each handle is resolved
// at its first use, once.
#include "engine/coupling/CouplingSystem.hpp"
#include "engine/graph/FieldStore.hpp"

namespace cgdem::coupling {

struct GasLink {
    explicit GasLink(graph::FieldStore& store)
        : velocity(store, "gas.velocity"), pressureGradient(store, "gas.pressure_gradient"), pressure(store, "gas.pressure"),
          flux(store, "gas.flux"), voidage(store, "gas.voidage"), voidageOld(store, "gas.voidage_old"),
          voidageOldOld(store, "gas.voidage_old_old"), voidageRate(store, "gas.voidage_rate"),
          exchangeCoefficient(store, "gas.exchange_coefficient"), exchangeSource(store, "gas.exchange_source") {}

    graph::ValueRef<graph::CellVectors> velocity;           // interstitial u [m/s]
    graph::ValueRef<graph::CellVectors> pressureGradient;   // least-squares ∇p_rgh [Pa/m]
    graph::ValueRef<graph::CellScalars> pressure;           // p_rgh [Pa]
    graph::FieldRef<double> flux;                           // superficial face flux [m3/s]
    graph::ValueRef<graph::CellScalars> voidage, voidageOld, voidageOldOld, voidageRate;
    graph::ValueRef<graph::CellScalars> exchangeCoefficient;   // K [kg/(m3 s)]
    graph::ValueRef<graph::CellVectors> exchangeSource;       // S [N/m3]

    GasFields fields() const { return {&velocity->get(), &pressureGradient->get()}; }
};

// Hands ε to the gas for its next step. On the first coupling step the earlier time levels are set to the
// same field: the gas took step 0 before any voidage existed, and ∂ε/∂t must not see the parcels appear.
void giveVoidageToGas(const CouplingSystem& coupling, const GasLink& gas, bool firstStep);

} // namespace cgdem::coupling
