// coupling.drag: drag (implicit on the parcel side) and the Model A pressure-gradient force per parcel,
// from the gas of step n+1 and the parcels' non-fluid force averaged over the sub-steps since the last
// coupling (DemSystem::averageNonFluidForce).
#include "engine/coupling/CouplingSetup.hpp"
#include "engine/dem/DemSetup.hpp"
#include "engine/graph/Effect.hpp"

namespace cgdem::coupling {
namespace {

std::vector<graph::Task> makeTasks(const CaseParams& params, graph::SimulationState& state) {
    CouplingSystem& coupling = couplingSystemOf(params, state);
    dem::DemSystem& dem = dem::demSystemOf(params, state);
    auto nonFluid = std::make_shared<std::vector<Vec3>>();
    graph::Task task;
    task.name = "coupling.drag";
    task.reads = {"coupling.voidage", "gas.velocity", "gas.pressure", "dem.cells", "dem.force"};
    // From coupling.emms and coupling.gas_velocity when the scene has them.
    task.optionalReads = {"coupling.drag_correction", "coupling.parcel_gas_velocity"};
    task.writes = {"coupling.parcel_drag"};
    task.body = [&coupling, &dem, gas = std::make_shared<GasLink>(state.fields), nonFluid](const graph::StepContext& context) {
        const std::size_t n = dem.parcels.size();
        nonFluid->resize(n);
        for (std::size_t i = 0; i < n; ++i)
            (*nonFluid)[i] = dem.averageNonFluidForce(i);
        coupling.computeDrag(dem.parcels, *nonFluid, gas->fields(), context.dt);
    };
    return {task};
}

} // namespace

CGDEM_REGISTER_EFFECT(graph::Effect{"coupling.drag", graph::Phase::Couple,
                                    "drag law per parcel (implicit on the parcel side) and the -V grad p force",
                                    coupled, makeTasks});

} // namespace cgdem::coupling
