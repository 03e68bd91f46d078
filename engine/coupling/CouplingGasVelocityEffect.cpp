// coupling.gas_velocity (only when coupling.gas_velocity_at_parcel = "gradient"): the gas velocity at each
// parcel's position, reconstructed from the gas of step n+1 (GasVelocityReconstruction.hpp), for the EMMS
// correction and the drag.
#include "engine/coupling/CouplingSetup.hpp"
#include "engine/dem/DemSetup.hpp"
#include "engine/graph/Effect.hpp"

namespace cgdem::coupling {
namespace {

std::vector<graph::Task> makeTasks(const CaseParams& params, graph::SimulationState& state) {
    CouplingSystem& coupling = couplingSystemOf(params, state);
    dem::DemSystem& dem = dem::demSystemOf(params, state);
    graph::Task task;
    task.name = "coupling.gas_velocity";
    task.reads = {"gas.velocity", "dem.cells"};
    task.writes = {"coupling.parcel_gas_velocity"};
    task.body = [&coupling, &dem, gas = std::make_shared<GasLink>(state.fields)](const graph::StepContext&) {
        coupling.reconstructGasVelocity(dem.parcels, gas->fields());
    };
    return {task};
}

} // namespace

CGDEM_REGISTER_EFFECT(graph::Effect{"coupling.gas_velocity", graph::Phase::Couple,
                                    "gas velocity at each parcel reconstructed with the limited cell gradient",
                                    [](const CaseParams& p) { return coupled(p) && p.coupling.gasVelocityAtParcel == GasVelocityAtParcel::Gradient; },
                                    makeTasks});

} // namespace cgdem::coupling
