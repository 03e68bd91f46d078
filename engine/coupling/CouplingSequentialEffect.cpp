// coupling.gas_to_parcels (only when coupling.scheme = "sequential"): after the gas step, the gas velocity
// u^{n+1} of every parcel's coupling cell for the DEM sub-steps of the same step, which wait for it.
//
// Why: in the concurrent scheme the parcels relax towards the gas of step n while the gas, implicit in its
// own velocity, relaxes towards the parcels of step n; the gas is charged the drag linearised about u^n,
// −F − K (u^{n+1} − u^n), the parcels receive ∫ K (u^n − v) dt, and the two differ by K Δu each step. Where
// the gas is stiffly bound to the parcels (K Δt ≫ ε ρ_g in a dense bed) Δu is large, and the exchange
// neither conserves momentum nor dissipates energy step by step. Sequentially, with the gas's coefficient
// reduced to K / (1 + K Δt / m) (partial elimination, CouplingSystem::computeDrag), the gas and the parcels
// exchange the same drag. The price: the DEM and gas branches no longer run concurrently.
#include <vector>

#include <tbb/parallel_for.h>

#include "engine/coupling/CouplingSetup.hpp"
#include "engine/dem/DemSetup.hpp"
#include "engine/graph/Effect.hpp"

namespace cgdem::coupling {
namespace {

std::vector<graph::Task> makeTasks(const CaseParams& params, graph::SimulationState& state) {
    couplingSystemOf(params, state);
    dem::DemSystem& dem = dem::demSystemOf(params, state);
    graph::Task task;
    task.name = "coupling.gas_to_parcels";
    task.reads = {"gas.velocity"};
    task.writes = {"coupling.gas_at_parcels"};
    auto velocity = std::make_shared<std::vector<Vec3>>();
    task.body = [&dem, velocity, link = std::make_shared<GasLink>(state.fields)](const graph::StepContext&) {
        if (!dem.fluid.enabled()) return;   // before the first exchange
        const graph::CellVectors& gas = link->velocity->get();
        const std::size_t n = dem.parcels.size();
        velocity->resize(n);
        tbb::parallel_for(std::size_t(0), n, [&](std::size_t i) {
            const std::int32_t c = dem.fluid.couplingCell()[i];
            if (c < 0) { (*velocity)[i] = dem.fluid.gasVelocity()[i]; return; }
            (*velocity)[i] = gas.row(c).transpose();
        });
        dem.updateFluidGasVelocity(*velocity);
    };
    return {task};
}

} // namespace

CGDEM_REGISTER_EFFECT(graph::Effect{"coupling.gas_to_parcels", graph::Phase::Couple,
                                    "sequential coupling: the new gas velocity at the parcels before their sub-steps",
                                    [](const CaseParams& p) { return coupled(p) && p.coupling.scheme == CouplingScheme::Sequential; },
                                    makeTasks});

} // namespace cgdem::coupling
